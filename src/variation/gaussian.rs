//! The paper's variation (docs/experiment.md, "MAP-Elites"): one parent, Gaussian noise
//! N(0, σ²) on all genes or on some (each with probability 1/k), bounded genes clamped
//! (hard) or reflected (soft). The noise itself is [`crate::mutation::Mutator`], which also
//! makes the initial population.

use rand_pcg::Pcg64;

use super::{Setup, Variation};
use crate::mutation::{MutationError, Mutator};

pub(super) fn build(setup: &Setup) -> Result<Box<dyn Variation>, MutationError> {
    Ok(Box::new(Mutator::new(
        setup.operator,
        setup.sigma,
        setup.some_k,
        setup.layout,
    )?))
}

impl Variation for Mutator {
    fn vary(
        &self,
        parents: &[&[f64]],
        child: &mut Vec<f64>,
        rng: &mut Pcg64,
    ) -> Result<(), MutationError> {
        self.mutate(parents[0], child, rng)
    }
}
