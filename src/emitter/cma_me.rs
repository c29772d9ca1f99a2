//! CMA-ME's improvement emitter (Fontaine et al. 2020; pyribs' `EvolutionStrategyEmitter`
//! with its two-stage improvement ranker): a CMA-ES search ([`crate::cma_es`]) whose
//! candidates are ranked by what they did to the map, new cells first (by fitness), then
//! improvements (by their size), then the rejected (by how far below the cell's elite).
//!
//! - **Start and restart.** The search starts from an elite drawn uniformly from the map
//!   (the initial population's), at σ0 (`map_elites.cma_sigma0`, the run's σ when unset),
//!   and starts again from another such elite when the restart rule says so:
//!   `no-improvement` (pyribs' default: no candidate of a batch was added) or `basic`
//!   (only when the distribution degenerates, [`CmaEs::should_restart`], which both rules
//!   also obey).
//! - **Parents.** `filter` (pyribs' default): the candidates the map took are the parents,
//!   their number varying from batch to batch; `mu`: the best ⌊λ/2⌋ of the ranking.
//! - **λ** (`map_elites.cma_lambda`): pyribs' default 4 + ⌊3 ln n⌋ when unset.
//! - **Bounds.** A candidate's bounded genes (v0, v1) are put back into [−1, 1] as the
//!   run's operator says (clamped for hard, reflected for soft) before it is evaluated; the
//!   search itself is told nothing of it (its samples stay as drawn).
//!
//! The search's own generator is seeded with the emitter's seed; the elites it starts from
//! are drawn from the run's stream.

use nalgebra::DVector;
use rand::RngExt;
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use super::{Batch, Emitter, EmitterError, Outcome, Setup};
use crate::archive::Archive;
use crate::cma_es::CmaEs;
use crate::mutation::Bounds;
use crate::variation::genes::{apply_bounds, bounded_genes};

/// Which candidates CMA-ES recombines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParentRule {
    /// The candidates the map took (pyribs' default).
    #[default]
    Filter,
    /// The best ⌊λ/2⌋ of the ranking.
    Mu,
}

/// When the search starts again from an elite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RestartRule {
    /// After a batch of which the map took nothing (pyribs' default), or a degenerate C.
    #[default]
    NoImprovement,
    /// Only when the distribution degenerates.
    Basic,
}

/// CMA-ME's settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Parameters {
    /// Candidates per batch; None: 4 + ⌊3 ln n⌋.
    pub lambda: Option<usize>,
    /// The initial step size; None: the run's σ.
    pub sigma0: Option<f64>,
    pub parents: ParentRule,
    pub restart: RestartRule,
}

pub(super) fn build(setup: &Setup) -> Result<Box<dyn Emitter>, EmitterError> {
    let sigma0 = setup.cma.sigma0.unwrap_or(setup.sigma);
    // The parameters' checks, before the first ask would make them.
    CmaEs::new(
        DVector::zeros(setup.layout.len().max(1)),
        sigma0,
        setup.cma.lambda,
        0,
    )?;
    Ok(Box::new(CmaMe {
        parameters: setup.cma,
        sigma0,
        seed: setup.seed,
        bounds: setup.operator.bounds(),
        bounded: bounded_genes(setup.layout),
        search: None,
        restarts: 0,
        batches: 0,
    }))
}

/// One CMA-ME emitter.
pub struct CmaMe {
    parameters: Parameters,
    sigma0: f64,
    seed: u64,
    bounds: Bounds,
    bounded: Vec<bool>,
    /// Made at the first ask, from an elite of the map.
    search: Option<CmaEs>,
    restarts: u64,
    batches: u64,
}

/// What a checkpoint keeps of a CMA-ME emitter.
#[derive(Serialize, Deserialize)]
struct Saved {
    search: Option<CmaEs>,
    restarts: u64,
    batches: u64,
}

/// A uniformly drawn elite's genome, as a mean.
fn random_elite(archive: &Archive, rng: &mut Pcg64) -> DVector<f64> {
    let pick = rng.random_range(0..archive.filled());
    let elite = archive.nth_elite(pick).expect("pick < filled cells");
    DVector::from_column_slice(&elite.genome)
}

/// The candidates' indices best first: added before rejected, new cells before
/// improvements, then by value (fitness, improvement or shortfall), ties in batch order.
pub fn improvement_ranking(outcomes: &[Outcome]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..outcomes.len()).collect();
    let value = |o: &Outcome| {
        if o.value.is_nan() {
            f64::NEG_INFINITY
        } else {
            o.value
        }
    };
    order.sort_by(|&a, &b| {
        let (x, y) = (&outcomes[a], &outcomes[b]);
        y.status.cmp(&x.status).then(value(y).total_cmp(&value(x)))
    });
    order
}

impl Emitter for CmaMe {
    fn ask(
        &mut self,
        archive: &Archive,
        rng: &mut Pcg64,
        batch: &mut Batch,
    ) -> Result<(), EmitterError> {
        let search = match &mut self.search {
            Some(s) => s,
            slot @ None => slot.insert(CmaEs::new(
                random_elite(archive, rng),
                self.sigma0,
                self.parameters.lambda,
                self.seed,
            )?),
        };
        for x in search.ask() {
            let genome = batch.push(None);
            genome.extend(x.iter().zip(&self.bounded).map(|(&v, &bounded)| {
                if bounded {
                    apply_bounds(self.bounds, v)
                } else {
                    v
                }
            }));
        }
        Ok(())
    }

    fn tell(
        &mut self,
        archive: &Archive,
        _batch: &Batch,
        outcomes: &[Outcome],
        rng: &mut Pcg64,
    ) -> Result<(), EmitterError> {
        let search = self.search.as_mut().expect("told after an ask");
        let ranking = improvement_ranking(outcomes);
        let added = outcomes.iter().filter(|o| o.added()).count();
        match self.parameters.parents {
            ParentRule::Filter if added > 0 => search.tell_parents(&ranking, added)?,
            ParentRule::Filter => {}
            ParentRule::Mu => search.tell(&ranking)?,
        }
        self.batches += 1;
        let no_improvement = self.parameters.restart == RestartRule::NoImprovement && added == 0;
        if no_improvement || search.should_restart() {
            search.reset(random_elite(archive, rng), self.sigma0)?;
            self.restarts += 1;
        }
        Ok(())
    }

    fn save(&self) -> String {
        serde_json::to_string(&Saved {
            search: self.search.clone(),
            restarts: self.restarts,
            batches: self.batches,
        })
        .expect("a CMA-ES state serialises")
    }

    fn restore(&mut self, saved: &str) -> Result<(), EmitterError> {
        let s: Saved = super::read_saved("cma-me", saved)?;
        if let Some(search) = &s.search
            && search.dimension() != self.bounded.len()
        {
            return Err(EmitterError::State {
                emitter: "cma-me",
                why: format!(
                    "a search of {} dimensions for {} genes",
                    search.dimension(),
                    self.bounded.len()
                ),
            });
        }
        (self.search, self.restarts, self.batches) = (s.search, s.restarts, s.batches);
        Ok(())
    }

    fn state(&self) -> serde_json::Value {
        serde_json::json!({
            "emitter": "cma-me",
            "batches": self.batches,
            "restarts": self.restarts,
            "sigma": self.search.as_ref().map(CmaEs::sigma),
            "generation": self.search.as_ref().map(CmaEs::generation),
            "condition_number": self.search.as_ref().map(CmaEs::condition_number),
            "mean": self.search.as_ref().map(|s| s.mean().as_slice().to_vec()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::archive::Insertion;
    use crate::emitter::Status;

    fn outcome(status: Status, value: f64) -> Outcome {
        Outcome {
            insertion: Insertion {
                cell: Some(0),
                inserted: status != Status::Rejected,
            },
            fitness: 0.0,
            status,
            value,
        }
    }

    /// New cells first by fitness, then improvements by size, then the rejected by their
    /// shortfall, unstable ones (−∞) last; ties keep the batch's order.
    #[test]
    fn the_ranking_puts_new_cells_then_improvements_first() {
        let outcomes = [
            outcome(Status::Rejected, -0.5),
            outcome(Status::Improved, 0.1),
            outcome(Status::New, 2.0),
            outcome(Status::Rejected, f64::NEG_INFINITY),
            outcome(Status::Improved, 0.7),
            outcome(Status::New, 3.0),
            outcome(Status::Rejected, -0.1),
            outcome(Status::Rejected, f64::NAN),
            outcome(Status::Improved, 0.7),
        ];
        assert_eq!(
            improvement_ranking(&outcomes),
            vec![5, 2, 4, 8, 1, 6, 0, 3, 7]
        );
    }
}
