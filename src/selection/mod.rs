//! Parent selection: which elite of the map MAP-Elites varies next. Each rule is a type
//! implementing [`ParentSelection`] in a file of its own, registered by name in [`RULES`];
//! a run's `map_elites.selection` names one (a sweep factor like any setting). The
//! paper's rule, uniform over the filled cells, is [`uniform`] and the default;
//! [`curiosity`] is Cully & Demiris's (2018) curiosity score.

use rand_pcg::Pcg64;

use crate::archive::{Archive, Insertion};
use crate::mutation::MutationError;
use crate::registry;

pub mod curiosity;
pub mod uniform;

/// A parent-selection rule. It sees every insertion the run makes, so it can keep a
/// score per cell.
pub trait ParentSelection: Send {
    /// A filled cell of `archive` (which is not empty) whose elite becomes a parent.
    fn select(&mut self, archive: &Archive, rng: &mut Pcg64) -> usize;

    /// What became of a candidate: its `parent` cell (`None` for the initial population)
    /// and its insertion into the map (an unstable candidate is never inserted).
    fn observe(&mut self, _parent: Option<usize>, _candidate: Insertion) {}

    /// What the rule has learnt (a score per cell, or nothing), for a run's checkpoint.
    fn save(&self) -> Vec<f64> {
        Vec::new()
    }

    /// Takes up a [`ParentSelection::save`] of a rule for the same map.
    fn restore(&mut self, state: &[f64]) -> Result<(), String> {
        if state.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "{} numbers for a rule that keeps none",
                state.len()
            ))
        }
    }
}

/// One rule as `map_elites.selection` names it; `build` makes it for a map of `cells`
/// cells.
pub type Registration = registry::Registration<fn(cells: usize) -> Box<dyn ParentSelection>>;

/// Every parent-selection rule by name, one line each; the first is the default.
#[rustfmt::skip]
pub const RULES: &[Registration] = &[
    Registration::new("uniform", "the paper's: every filled cell equally likely", uniform::build),
    Registration::new("curiosity", "in proportion to the curiosity score", curiosity::build),
];

/// The registered names, for error messages.
pub fn names() -> Vec<&'static str> {
    registry::names(RULES)
}

/// The rule named `name`, built for a map of `cells` cells.
pub fn build(name: &str, cells: usize) -> Result<Box<dyn ParentSelection>, MutationError> {
    let build = registry::find(RULES, name).map_err(|known| MutationError::UnknownSelection {
        name: name.to_string(),
        known,
    })?;
    Ok(build(cells))
}
