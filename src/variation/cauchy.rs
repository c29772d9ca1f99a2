//! Cauchy mutation (Yao & Liu's "fast" mutation, 1997): x' = x + σ·Cauchy(0, 1) on every
//! gene, heavy-tailed steps of scale σ; bounded genes clamped or reflected as the run's
//! operator says. docs/extending.md's worked example of adding an operator is this file.
use rand_distr::{Cauchy, Distribution};
use rand_pcg::Pcg64;

use super::genes::{apply_bounds, bounded_genes};
use super::{Setup, Variation, check_lengths};
use crate::mutation::{Bounds, MutationError};

pub struct CauchyMutation {
    cauchy: Cauchy<f64>,
    bounds: Bounds,
    bounded: Vec<bool>,
}

pub(super) fn build(setup: &Setup) -> Result<Box<dyn Variation>, MutationError> {
    let bad = |_| MutationError::BadSigma(setup.sigma);
    Ok(Box::new(CauchyMutation {
        cauchy: Cauchy::new(0.0, setup.sigma).map_err(bad)?,
        bounds: setup.operator.bounds(),
        bounded: bounded_genes(setup.layout),
    }))
}

impl Variation for CauchyMutation {
    fn vary(
        &self,
        parents: &[&[f64]],
        child: &mut Vec<f64>,
        rng: &mut Pcg64,
    ) -> Result<(), MutationError> {
        check_lengths(self.bounded.len(), parents)?;
        let genes = parents[0].iter().zip(&self.bounded);
        child.clear();
        child.extend(genes.map(|(&x, &bounded)| {
            let y = x + self.cauchy.sample(rng);
            if bounded {
                apply_bounds(self.bounds, y)
            } else {
                y
            }
        }));
        Ok(())
    }
}
