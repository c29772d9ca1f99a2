//! Self-adaptive σ (as in the evolution strategies): every elite carries its own σ, and a
//! child's σ is its parent's mutated log-normally, σ' = σ·exp(τ N(0, 1)) with τ = 1/√n (n
//! genes), kept within `map_elites.sigma_bounds`, before its genes are mutated by the
//! paper's operator (the run's `all`/`some` × `hard`/`soft`) at σ'. A child the map takes
//! leaves its σ' in its cell.
//!
//! Cells filled by the initial population, or by another emitter, carry the run's σ. The
//! parent comes from the run's parent selection; the σ draw comes before the genes', from
//! the run's stream.

use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;

use super::{Batch, Emitter, EmitterError, Outcome, Setup};
use crate::archive::Archive;
use crate::selection::{self, ParentSelection};
use crate::variation::gaussian::{GaussianMutation, normal};

pub(super) fn build(setup: &Setup) -> Result<Box<dyn Emitter>, EmitterError> {
    Ok(Box::new(SelfAdaptive::new(setup)?))
}

impl SelfAdaptive {
    fn new(setup: &Setup) -> Result<SelfAdaptive, EmitterError> {
        let [lo, hi] = setup.sigma_bounds;
        let start = setup.sigma.clamp(lo, hi);
        Ok(SelfAdaptive {
            mutation: GaussianMutation::new(setup.operator, start, setup.some_k, setup.layout)?,
            tau: 1.0 / (setup.layout.len().max(1) as f64).sqrt(),
            bounds: setup.sigma_bounds,
            start,
            sigmas: vec![start; setup.cells],
            selection: selection::build(setup.selection, setup.cells)?,
            child_sigma: start,
        })
    }
}

#[derive(serde::Deserialize)]
struct Saved {
    sigmas: Vec<f64>,
    child_sigma: f64,
    selection: Vec<f64>,
}

/// The paper's operator with a σ per elite.
pub struct SelfAdaptive {
    mutation: GaussianMutation,
    tau: f64,
    bounds: [f64; 2],
    /// The σ a cell's elite came with (the run's σ, clamped into the bounds, until an own
    /// child takes the cell).
    start: f64,
    sigmas: Vec<f64>,
    selection: Box<dyn ParentSelection>,
    /// σ' of the last ask's child.
    child_sigma: f64,
}

impl Emitter for SelfAdaptive {
    fn ask(
        &mut self,
        archive: &Archive,
        rng: &mut Pcg64,
        batch: &mut Batch,
    ) -> Result<(), EmitterError> {
        let parent = self.selection.select(archive, rng);
        let z: f64 = StandardNormal.sample(rng);
        let [lo, hi] = self.bounds;
        self.child_sigma = (self.sigmas[parent] * (self.tau * z).exp()).clamp(lo, hi);
        let genome = &archive.get(parent).expect("a filled cell").genome;
        self.mutation.mutate_with(
            &normal(self.child_sigma)?,
            genome,
            batch.push(Some(parent)),
            rng,
        )?;
        Ok(())
    }

    fn tell(
        &mut self,
        _archive: &Archive,
        batch: &Batch,
        outcomes: &[Outcome],
        _rng: &mut Pcg64,
    ) -> Result<(), EmitterError> {
        for o in outcomes {
            if let (true, Some(cell)) = (o.insertion.inserted, o.insertion.cell) {
                self.sigmas[cell] = self.child_sigma;
            }
        }
        super::observe_batch(self.selection.as_mut(), batch, outcomes);
        Ok(())
    }

    fn observe(&mut self, parent: Option<usize>, outcome: &Outcome) {
        if let (true, Some(cell)) = (outcome.insertion.inserted, outcome.insertion.cell) {
            self.sigmas[cell] = self.start;
        }
        self.selection.observe(parent, outcome.insertion);
    }

    fn save(&self) -> String {
        serde_json::json!({
            "sigmas": self.sigmas,
            "child_sigma": self.child_sigma,
            "selection": self.selection.save(),
        })
        .to_string()
    }

    fn restore(&mut self, saved: &str) -> Result<(), EmitterError> {
        let s: Saved = super::read_saved("self-adaptive", saved)?;
        if s.sigmas.len() != self.sigmas.len() {
            return Err(EmitterError::State {
                emitter: "self-adaptive",
                why: format!("{} σ for {} cells", s.sigmas.len(), self.sigmas.len()),
            });
        }
        super::restore_selection("self-adaptive", self.selection.as_mut(), &s.selection)?;
        (self.sigmas, self.child_sigma) = (s.sigmas, s.child_sigma);
        Ok(())
    }

    fn state(&self) -> serde_json::Value {
        serde_json::json!({
            "emitter": "self-adaptive",
            "tau": self.tau,
            "sigma_bounds": self.bounds,
            "sigmas": self.sigmas,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emitter::tests::{one_elite, robot3_layout, setup};
    use rand::SeedableRng;

    /// ln(σ'/σ) of a child is N(0, τ²), τ = 1/√n, within the bounds; its unbounded genes
    /// then move by σ' N(0, 1).
    #[test]
    fn a_childs_sigma_is_its_parents_mutated_log_normally() {
        let layout = robot3_layout();
        let n = layout.len() as f64;
        let parent = vec![0.0; layout.len()];
        let archive = one_elite(&parent);
        let mut e = SelfAdaptive::new(&setup(&layout)).unwrap();
        let (mut logs, mut steps) = (Vec::new(), Vec::new());
        let mut batch = Batch::default();
        for seed in 0..4000 {
            batch.clear();
            e.ask(&archive, &mut Pcg64::seed_from_u64(seed), &mut batch)
                .unwrap();
            logs.push((e.child_sigma / 0.4).ln());
            for (gene, x) in layout.iter().zip(batch.genome(0)) {
                if !gene.kind.is_bounded() {
                    steps.push(x / e.child_sigma);
                }
            }
        }
        let (mean, sd) = mean_sd(&logs);
        assert!(mean.abs() < 0.01, "mean ln(σ'/σ) {mean}");
        assert!(
            (sd - 1.0 / n.sqrt()).abs() < 0.01,
            "sd {sd}, τ {}",
            1.0 / n.sqrt()
        );
        let (mean, sd) = mean_sd(&steps);
        assert!(mean.abs() < 0.02 && (sd - 1.0).abs() < 0.02, "{mean} {sd}");

        // At the upper bound a child's σ never exceeds it.
        let mut near = SelfAdaptive {
            bounds: [0.01, 0.41],
            ..SelfAdaptive::new(&setup(&layout)).unwrap()
        };
        for seed in 0..200 {
            batch.clear();
            near.ask(&archive, &mut Pcg64::seed_from_u64(seed), &mut batch)
                .unwrap();
            assert!((0.01..=0.41).contains(&near.child_sigma));
        }
    }

    fn mean_sd(x: &[f64]) -> (f64, f64) {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        (mean, var.sqrt())
    }
}
