//! Variation: how MAP-Elites makes a child genome from parents drawn from the map. Each
//! operator is a type implementing [`Variation`] in a file of its own, registered by name
//! in [`OPERATORS`]; a run's `map_elites.variation` names one (a sweep factor like any
//! setting). Today's four Gaussian operators of docs/experiment.md, "MAP-Elites" are
//! [`gaussian`], the default; [`iso_line_dd`] is Vassiliades & Mouret's (2018) Iso+LineDD.
//!
//! Every operator is built from the same [`Setup`]: the run's operator name
//! (`all`/`some` × `hard`/`soft`), σ and genome layout, so σ and the paper's operators
//! keep a meaning under every variation (each operator's file says which).

use rand_pcg::Pcg64;

use crate::controller::Gene;
use crate::mutation::{MutationError, MutationOperator, SomeK};
use crate::registry;

pub mod cauchy;
pub mod gaussian;
pub(crate) mod genes;
pub mod iso_line_dd;

/// A variation operator: writes a child made from `parents` (genomes of elites).
pub trait Variation: Send + Sync {
    /// How many parents one child is made from, each drawn from the map by the run's
    /// parent selection (the first is the one credited with the child).
    fn parents(&self) -> usize {
        1
    }

    /// Writes the child into `child` (resized; no allocation once it has the capacity).
    /// Draws from `rng` only, in a fixed order, so a seed fixes the child.
    fn vary(
        &self,
        parents: &[&[f64]],
        child: &mut Vec<f64>,
        rng: &mut Pcg64,
    ) -> Result<(), MutationError>;
}

/// What an operator is built from.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    /// The paper's operator of the run: which genes get noise, what the bounds do.
    pub operator: MutationOperator,
    /// The run's mutation size σ.
    pub sigma: f64,
    /// The robot's genome layout (which genes are bounded to [−1, 1]).
    pub layout: &'a [Gene],
    /// σ₂ of Iso+LineDD's line term (`map_elites.line_sigma`).
    pub line_sigma: f64,
    /// The k of `some` (`map_elites.some_k`).
    pub some_k: SomeK,
}

/// One operator as `map_elites.variation` names it; `build` makes it for one run.
pub type Registration =
    registry::Registration<fn(&Setup) -> Result<Box<dyn Variation>, MutationError>>;

/// Every variation operator by name, one line each; the first is the default.
#[rustfmt::skip]
pub const OPERATORS: &[Registration] = &[
    Registration::new("gaussian", "the paper's N(0, σ²) on all or some genes", gaussian::build),
    Registration::new("iso-line-dd", "x + σ·N(0, I) + σ₂·(y − x)·N(0, 1)", iso_line_dd::build),
    Registration::new("cauchy", "Cauchy steps of scale σ on every gene", cauchy::build),
];

/// The registered names, for error messages.
pub fn names() -> Vec<&'static str> {
    registry::names(OPERATORS)
}

/// The operator named `name`, built for one run.
pub fn build(name: &str, setup: &Setup) -> Result<Box<dyn Variation>, MutationError> {
    let build =
        registry::find(OPERATORS, name).map_err(|known| MutationError::UnknownVariation {
            name: name.to_string(),
            known,
        })?;
    build(setup)
}

/// The parents' genomes fit the layout.
pub(crate) fn check_lengths(expected: usize, parents: &[&[f64]]) -> Result<(), MutationError> {
    match parents.iter().find(|p| p.len() != expected) {
        Some(p) => Err(MutationError::WrongLength {
            expected,
            got: p.len(),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot3_layout() -> Vec<Gene> {
        crate::controller::genome_layout(&crate::morphology::robot("robot3").unwrap())
    }

    /// The set-up of an all-hard run at `sigma` with the default line σ.
    fn all_hard(sigma: f64, layout: &[Gene]) -> Setup<'_> {
        Setup {
            operator: MutationOperator::AllHard,
            sigma,
            layout,
            line_sigma: 0.2,
            some_k: SomeK::Genes,
        }
    }

    #[test]
    fn unknown_names_are_refused_with_the_known_ones() {
        let layout = robot3_layout();
        let setup = all_hard(0.2, &layout);
        let e = build("lévy", &setup).err().unwrap().to_string();
        assert!(
            e.contains("lévy") && e.contains("gaussian, iso-line-dd, cauchy"),
            "{e}"
        );
        for r in OPERATORS {
            assert!(build(r.name, &setup).is_ok(), "{}", r.name);
        }
    }

    /// The shipped example: x + Cauchy(0, σ) per gene in gene order, bounded genes
    /// clamped (hard); the median absolute step of a Cauchy(0, σ) is σ.
    #[test]
    fn cauchy_adds_a_cauchy_step_of_scale_sigma_to_every_gene() {
        use rand::SeedableRng;
        use rand_distr::{Cauchy, Distribution};
        let layout = robot3_layout();
        let v = build("cauchy", &all_hard(0.1, &layout)).unwrap();
        assert_eq!(v.parents(), 1);
        let x = vec![0.25; layout.len()];
        let mut child = Vec::new();
        let mut steps = Vec::new();
        for seed in 0..400 {
            v.vary(&[&x], &mut child, &mut Pcg64::seed_from_u64(seed))
                .unwrap();
            let mut rng = Pcg64::seed_from_u64(seed);
            let cauchy = Cauchy::new(0.0, 0.1).unwrap();
            for (i, gene) in layout.iter().enumerate() {
                let y: f64 = 0.25 + cauchy.sample(&mut rng);
                let want = if gene.kind.is_bounded() {
                    y.clamp(-1.0, 1.0)
                } else {
                    steps.push((child[i] - 0.25).abs());
                    y
                };
                assert_eq!(child[i], want, "seed {seed}, gene {i}");
            }
        }
        steps.sort_by(f64::total_cmp);
        let median = steps[steps.len() / 2];
        assert!((median - 0.1).abs() < 0.01, "median |step| {median}");
    }
}
