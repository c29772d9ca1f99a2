//! What the statistics compare: the parameters (factors) whose values are compared, how
//! each comparison is stratified, and the measures (docs/experiment.md, "MAP-Elites" and
//! "Statistics"). The paper's five parameters and its measures are variants with their
//! titles and groupings; a study of another tool names its own ([`Parameter::Named`],
//! [`Measure::Objective`]). Vocabulary only; nothing is computed here.

use std::collections::BTreeSet;
use std::sync::Mutex;

use super::{RunSummary, Value};

/// A parameter whose values are compared (docs/experiment.md, "The sweep" and
/// "Statistics"), or a column runs are grouped by. Serialised and deserialised by its
/// [`Parameter::name`], as `effects.csv` and `reference/paper.toml` name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Parameter {
    Resolution,
    Sigma,
    Selection,
    Bounds,
    Mutation,
    /// The robot: what the paper's comparisons are grouped by first, never compared.
    Robot,
    /// Any other column of a table of runs, by its name.
    Named(&'static str),
}

/// `name` as a `&'static str`, stored once per distinct name for the process (the names
/// of a table's columns: a handful, so keeping them costs nothing and keeps the
/// vocabulary `Copy`).
fn intern(name: &str) -> &'static str {
    static NAMES: Mutex<BTreeSet<&'static str>> = Mutex::new(BTreeSet::new());
    let mut names = NAMES
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(known) = names.get(name) {
        return known;
    }
    let stored: &'static str = Box::leak(name.to_string().into_boxed_str());
    names.insert(stored);
    stored
}

impl serde::Serialize for Parameter {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Parameter {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        if name.trim().is_empty() {
            return Err(serde::de::Error::custom("an empty parameter name"));
        }
        Ok(Parameter::named(&name))
    }
}

impl Parameter {
    /// In the order of the tables.
    pub const ALL: [Parameter; 5] = [
        Parameter::Resolution,
        Parameter::Sigma,
        Parameter::Selection,
        Parameter::Bounds,
        Parameter::Mutation,
    ];

    /// The parameter called `name`: one of the paper's, or a named one.
    pub fn named(name: &str) -> Parameter {
        Parameter::ALL
            .into_iter()
            .chain([Parameter::Robot])
            .find(|p| p.name() == name)
            .unwrap_or_else(|| Parameter::Named(intern(name)))
    }

    /// The name in effects.csv (and the column of summary.csv it comes from).
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Resolution => "resolution",
            Parameter::Sigma => "sigma",
            Parameter::Selection => "selection",
            Parameter::Bounds => "bounds",
            Parameter::Mutation => "mutation",
            Parameter::Robot => "robot",
            Parameter::Named(name) => name,
        }
    }

    /// The heading of its table, in the paper's words where it has them.
    pub fn title(self) -> &'static str {
        match self {
            Parameter::Resolution => "Map resolutions",
            Parameter::Sigma => "Mutation magnitudes σ",
            Parameter::Selection => "Mutation types: selection",
            Parameter::Bounds => "Mutation types: bounds",
            Parameter::Mutation => "Mutation operators",
            Parameter::Robot => "Robots",
            Parameter::Named(name) => name,
        }
    }

    /// What the paper's comparisons of this parameter are grouped by (see the module
    /// documentation of the crate): the robot, then the other parameters whose
    /// values must be equal.
    pub fn paper_grouping(self) -> &'static [Parameter] {
        match self {
            Parameter::Resolution => &[Parameter::Robot, Parameter::Sigma],
            Parameter::Sigma => &[Parameter::Robot, Parameter::Resolution],
            // As the paper's Table III groups mutation types (footnote mr): the other half
            // of the operator is pooled.
            Parameter::Selection | Parameter::Bounds | Parameter::Mutation => {
                &[Parameter::Robot, Parameter::Sigma, Parameter::Resolution]
            }
            Parameter::Robot | Parameter::Named(_) => &[Parameter::Robot],
        }
    }

    /// This parameter's value in `run`, spelled as in summary.csv.
    pub fn value(self, run: &RunSummary) -> Value {
        match self {
            Parameter::Resolution => run.resolution.clone(),
            Parameter::Sigma => run.sigma.clone(),
            Parameter::Selection => Value::new(run.selection()),
            Parameter::Bounds => Value::new(run.bounds()),
            Parameter::Mutation => Value::new(run.mutation.as_str()),
            Parameter::Robot => Value::new(run.robot.as_str()),
            // A setting factor of the sweep (`[sweep.factors]`).
            Parameter::Named(name) => run
                .factors
                .get(name)
                .cloned()
                .unwrap_or_else(|| Value::new("")),
        }
    }
}

/// The description of a grouping for the tables, e.g. `robot, sigma` (`none` for a
/// comparison that pools every run).
pub fn grouping_text(grouped_by: &[Parameter]) -> String {
    if grouped_by.is_empty() {
        return "none".into();
    }
    grouped_by
        .iter()
        .map(|p| p.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// What a comparison measures: the Pareto delta over the objectives, or Cliff's delta on
/// one of them. Serialised and deserialised by its [`Measure::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Measure {
    /// Pareto delta d_ab over the objectives (the paper's Table III: precision, coverage).
    Pareto,
    /// Cliff's delta δ_ab on one final measure (docs/experiment.md, "MAP-Elites").
    Precision,
    Coverage,
    Reliability,
    /// Mouret & Clune (2015): the mean over the run's filled cells of its elite's fitness
    /// divided by the best fitness any run of the robot and resolution found in that cell
    /// (not the paper's precision; computed by gaitmap's `stats::normalised`).
    NormalisedPrecision,
    /// Mouret & Clune (2015): the same ratios summed and divided by the number of cells any
    /// run of the robot and resolution filled (not the paper's reliability).
    GlobalReliability,
    /// Cliff's delta on another objective of a table of runs, by its column name.
    Objective(&'static str),
}

impl serde::Serialize for Measure {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for Measure {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        if name.trim().is_empty() {
            return Err(serde::de::Error::custom("an empty measure name"));
        }
        Ok(Measure::named(&name))
    }
}

impl Measure {
    /// The paper's measures, in the order of the tables.
    pub const ALL: [Measure; 4] = [
        Measure::Pareto,
        Measure::Precision,
        Measure::Coverage,
        Measure::Reliability,
    ];

    /// Mouret & Clune's normalised measures, analysed when every run has them.
    pub const NORMALISED: [Measure; 2] = [Measure::NormalisedPrecision, Measure::GlobalReliability];

    /// Every measure of a gaitmap sweep's tables, in the order of the tables.
    pub const EVERY: [Measure; 6] = [
        Measure::Pareto,
        Measure::Precision,
        Measure::Coverage,
        Measure::Reliability,
        Measure::NormalisedPrecision,
        Measure::GlobalReliability,
    ];

    /// The measure called `name`: one of gaitmap's, or an objective of a table.
    pub fn named(name: &str) -> Measure {
        Measure::EVERY
            .into_iter()
            .find(|m| m.name() == name)
            .unwrap_or_else(|| Measure::Objective(intern(name)))
    }

    pub fn name(self) -> &'static str {
        match self {
            Measure::Pareto => "pareto",
            Measure::Precision => "precision",
            Measure::Coverage => "coverage",
            Measure::Reliability => "reliability",
            Measure::NormalisedPrecision => "normalised_precision",
            Measure::GlobalReliability => "global_reliability",
            Measure::Objective(name) => name,
        }
    }

    /// This measure of a sweep's run (not the Pareto delta, which is over a vector).
    pub fn scalar(self, run: &RunSummary) -> f64 {
        match self {
            Measure::Pareto => unreachable!("the Pareto delta is over a vector"),
            Measure::Precision => run.precision,
            Measure::Coverage => run.coverage,
            Measure::Reliability => run.reliability,
            Measure::NormalisedPrecision | Measure::GlobalReliability => {
                let n = run
                    .normalised
                    .expect("normalised measures are analysed only when every run has them");
                if self == Measure::NormalisedPrecision {
                    n.precision
                } else {
                    n.reliability
                }
            }
            Measure::Objective(name) => unreachable!("a sweep's runs have no objective {name:?}"),
        }
    }
}
