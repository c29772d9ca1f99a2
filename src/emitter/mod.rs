//! Emitters: where MAP-Elites' candidates come from once the initial population is in, in
//! ask/tell form as pyribs has them. An emitter is asked for a batch of genomes, the run
//! evaluates and inserts them one by one into the map, and the emitter is told what became
//! of each ([`Outcome`]: its cell, a new cell, an improvement of an elite and by how much,
//! or rejected). So an emitter can learn from its candidates' fate.
//!
//! Each emitter is a type implementing [`Emitter`] in a file of its own, registered by name
//! in [`EMITTERS`]; a run's `map_elites.emitter` names one (a sweep factor like any
//! setting), and `map_elites.emitters` of them share the run's map, taking turns a batch
//! each ([`Scheduler`]). The default, [`paper`], is the paper's loop: one child per batch
//! from the run's parent selection and variation operator, with exactly the draws it made
//! before emitters existed.

use rand_pcg::Pcg64;

use crate::archive::{Archive, Insertion};
use crate::cma_es::CmaError;
use crate::controller::Gene;
use crate::mutation::{MutationError, MutationOperator, SomeK};
use crate::registry;

pub mod cma_me;
pub mod paper;
pub mod self_adaptive;
pub mod sigma_bandit;

/// An emitter's parameters or updates failed.
#[derive(Debug, thiserror::Error)]
pub enum EmitterError {
    #[error(transparent)]
    Mutation(#[from] MutationError),
    #[error(transparent)]
    Cma(#[from] CmaError),
    #[error("unknown emitter {name:?} (known: {known})")]
    Unknown { name: String, known: String },
    /// A checkpoint's state of an emitter that does not fit it.
    #[error("the {emitter} emitter's saved state does not fit: {why}")]
    State { emitter: &'static str, why: String },
}

/// What became of a candidate in the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// Not taken: unstable, no cell, or no better than the cell's elite.
    Rejected,
    /// Now the elite of a cell that had one.
    Improved,
    /// The first elite of its cell.
    New,
}

/// A candidate's fate, as the run tells it to emitters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    pub insertion: Insertion,
    pub fitness: f64,
    pub status: Status,
    /// The candidate's fitness less the cell's elite's before it came (the fitness itself
    /// for an empty cell): the size of an improvement, ≤ 0 for a rejected candidate, −∞
    /// for an unstable one or one without a cell.
    pub value: f64,
}

impl Outcome {
    /// Inserts a candidate (evaluated with `fitness` at the behaviour `(turn_rate,
    /// forward_speed)`, `unstable` if its evaluation was) into `archive` and says how it
    /// went. An unstable candidate is never inserted.
    pub fn insert(
        archive: &mut Archive,
        genome: &[f64],
        [turn_rate, forward_speed]: [f64; 2],
        fitness: f64,
        unstable: bool,
    ) -> Outcome {
        let cell = archive.grid().cell(turn_rate, forward_speed);
        let before = cell.and_then(|c| archive.get(c)).map(|e| e.fitness);
        let insertion = if unstable {
            Insertion {
                cell,
                inserted: false,
            }
        } else {
            archive.insert(genome, turn_rate, forward_speed, fitness)
        };
        let status = match (insertion.inserted, before) {
            (false, _) => Status::Rejected,
            (true, None) => Status::New,
            (true, Some(_)) => Status::Improved,
        };
        let value = match (unstable || cell.is_none() || fitness.is_nan(), before) {
            (true, _) => f64::NEG_INFINITY,
            (false, None) => fitness,
            (false, Some(f)) => fitness - f,
        };
        Outcome {
            insertion,
            fitness,
            status,
            value,
        }
    }

    /// A new cell or an improvement.
    pub fn added(&self) -> bool {
        self.status != Status::Rejected
    }
}

/// The candidates of one ask: genomes with the cell of the parent credited with each
/// (None when the candidate has none in the map, as CMA-ME's). The batch holds one
/// candidate per entry of `parents`; the genomes' buffers (at least as many) are reused
/// from batch to batch.
#[derive(Debug, Default)]
pub struct Batch {
    genomes: Vec<Vec<f64>>,
    parents: Vec<Option<usize>>,
}

impl Batch {
    pub fn clear(&mut self) {
        self.parents.clear();
    }

    /// A new candidate's genome buffer (emptied, its capacity kept), credited to `parent`.
    pub fn push(&mut self, parent: Option<usize>) -> &mut Vec<f64> {
        let k = self.parents.len();
        if k == self.genomes.len() {
            self.genomes.push(Vec::new());
        }
        self.parents.push(parent);
        let genome = &mut self.genomes[k];
        genome.clear();
        genome
    }

    pub fn len(&self) -> usize {
        self.parents.len()
    }

    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }

    pub fn genome(&self, i: usize) -> &[f64] {
        &self.genomes[..self.len()][i]
    }

    pub fn parent(&self, i: usize) -> Option<usize> {
        self.parents[i]
    }
}

/// A source of candidates that hears what became of them.
pub trait Emitter: Send {
    /// Fills `batch` (cleared by the caller) with this emitter's next candidates, drawing
    /// from `rng` only, in a fixed order. `archive` is not empty.
    fn ask(
        &mut self,
        archive: &Archive,
        rng: &mut Pcg64,
        batch: &mut Batch,
    ) -> Result<(), EmitterError>;

    /// The outcomes of the last ask's candidates, in the batch's order (all of them: a
    /// batch the budget cut short is never told).
    fn tell(
        &mut self,
        archive: &Archive,
        batch: &Batch,
        outcomes: &[Outcome],
        rng: &mut Pcg64,
    ) -> Result<(), EmitterError>;

    /// A candidate another source made (the initial population, another emitter) and its
    /// outcome; `parent` is the cell credited with it, if any.
    fn observe(&mut self, _parent: Option<usize>, _outcome: &Outcome) {}

    /// What the emitter has learnt so far, for `emitters.json` of the run (JSON).
    fn state(&self) -> serde_json::Value;

    /// Everything the emitter will draw and decide from, as JSON text, for a run's
    /// checkpoint: a fresh emitter of the same set-up that restores it continues
    /// identically.
    fn save(&self) -> String;

    /// Takes up a [`Emitter::save`] of an emitter of the same set-up.
    fn restore(&mut self, saved: &str) -> Result<(), EmitterError>;
}

/// An emitter's saved state of type `T` read back from `saved`, or why not.
pub(crate) fn read_saved<T: serde::de::DeserializeOwned>(
    emitter: &'static str,
    saved: &str,
) -> Result<T, EmitterError> {
    serde_json::from_str(saved).map_err(|e| EmitterError::State {
        emitter,
        why: e.to_string(),
    })
}

/// Shows `selection` what became of each candidate of `batch`, credited to its parent.
pub(crate) fn observe_batch(
    selection: &mut dyn crate::selection::ParentSelection,
    batch: &Batch,
    outcomes: &[Outcome],
) {
    for (k, o) in outcomes.iter().enumerate() {
        selection.observe(batch.parent(k), o.insertion);
    }
}

/// A parent selection's saved scores put back, or why not.
pub(crate) fn restore_selection(
    emitter: &'static str,
    selection: &mut dyn crate::selection::ParentSelection,
    scores: &[f64],
) -> Result<(), EmitterError> {
    selection
        .restore(scores)
        .map_err(|why| EmitterError::State { emitter, why })
}

/// What an emitter is built from.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    /// The paper's operator of the run: which genes get noise, what the bounds do.
    pub operator: MutationOperator,
    /// The run's mutation size σ.
    pub sigma: f64,
    /// The robot's genome layout (which genes are bounded to [−1, 1]).
    pub layout: &'a [Gene],
    /// The cells of the map.
    pub cells: usize,
    /// The paper emitter's variation operator and parent selection (`map_elites.variation`,
    /// `map_elites.selection`), which the σ bandit and self-adaptive σ select with too.
    pub variation: &'a str,
    pub selection: &'a str,
    /// σ₂ of Iso+LineDD's line term (`map_elites.line_sigma`).
    pub line_sigma: f64,
    /// The k of `some` (`map_elites.some_k`).
    pub some_k: SomeK,
    /// CMA-ME's parameters (`map_elites.cma_*`).
    pub cma: cma_me::Parameters,
    /// The σ bandit's arms (`map_elites.bandit_sigmas`).
    pub bandit_sigmas: &'a [f64],
    /// The bounds of a self-adaptive σ (`map_elites.sigma_bounds`).
    pub sigma_bounds: [f64; 2],
    /// A seed of this emitter's own (for generators an emitter keeps in its state);
    /// [`Scheduler::new`] sets it for each of its emitters, whatever the caller put here.
    pub seed: u64,
}

/// One emitter as `map_elites.emitter` names it; `build` makes it for one run.
pub type Registration =
    registry::Registration<fn(&Setup) -> Result<Box<dyn Emitter>, EmitterError>>;

/// Every emitter by name, one line each; the first is the default.
#[rustfmt::skip]
pub const EMITTERS: &[Registration] = &[
    Registration::new("paper", "the run's parent selection and variation, one child a batch", paper::build),
    Registration::new("cma-me", "CMA-ME's improvement emitter: CMA-ES ranked by new cells, then improvements", cma_me::build),
    Registration::new("sigma-bandit", "UCB1 over a list of σ, rewarded by new cells and improvements", sigma_bandit::build),
    Registration::new("self-adaptive", "each elite carries its σ, mutated log-normally before its genes", self_adaptive::build),
    Registration::new("sigma-mixture", "the σ bandit's control: each child's σ drawn uniformly from the same list", sigma_bandit::build_mixture),
];

/// The registered names, for error messages.
pub fn names() -> Vec<&'static str> {
    registry::names(EMITTERS)
}

/// The emitter named `name`, built for one run.
pub fn build(name: &str, setup: &Setup) -> Result<Box<dyn Emitter>, EmitterError> {
    let build = registry::find(EMITTERS, name).map_err(|known| EmitterError::Unknown {
        name: name.to_string(),
        known,
    })?;
    build(setup)
}

/// Several emitters sharing one map, taking turns one batch each, in order (as a pyribs
/// scheduler does).
pub struct Scheduler {
    emitters: Vec<Box<dyn Emitter>>,
    turn: usize,
}

/// The seed of emitter `index` of a run seeded with `seed`: the run's stream is left alone.
fn emitter_seed(seed: u64, index: usize) -> u64 {
    let mut h = blake3::Hasher::new();
    h.update(b"gaitmap emitter seed");
    h.update(&seed.to_le_bytes());
    h.update(&(index as u64).to_le_bytes());
    u64::from_le_bytes(h.finalize().as_bytes()[..8].try_into().expect("8 bytes"))
}

impl Scheduler {
    /// `count` emitters named `name`, emitter i with a seed of its own drawn from `seed`.
    pub fn new(
        name: &str,
        count: usize,
        setup: Setup,
        seed: u64,
    ) -> Result<Scheduler, EmitterError> {
        let emitters = (0..count.max(1))
            .map(|i| {
                build(
                    name,
                    &Setup {
                        seed: emitter_seed(seed, i),
                        ..setup
                    },
                )
            })
            .collect::<Result<_, _>>()?;
        Ok(Scheduler { emitters, turn: 0 })
    }

    /// The next emitter's batch into `batch`.
    pub fn ask(
        &mut self,
        archive: &Archive,
        rng: &mut Pcg64,
        batch: &mut Batch,
    ) -> Result<(), EmitterError> {
        batch.clear();
        self.emitters[self.turn].ask(archive, rng, batch)
    }

    /// Tells the emitter whose turn it was, lets the others observe, and passes the turn.
    pub fn tell(
        &mut self,
        archive: &Archive,
        batch: &Batch,
        outcomes: &[Outcome],
        rng: &mut Pcg64,
    ) -> Result<(), EmitterError> {
        let turn = self.turn;
        for (i, e) in self.emitters.iter_mut().enumerate() {
            if i != turn {
                for (k, o) in outcomes.iter().enumerate() {
                    e.observe(batch.parent(k), o);
                }
            }
        }
        self.emitters[turn].tell(archive, batch, outcomes, rng)?;
        self.turn = (turn + 1) % self.emitters.len();
        Ok(())
    }

    /// Every emitter observes a candidate of the initial population.
    pub fn observe(&mut self, outcome: &Outcome) {
        for e in &mut self.emitters {
            e.observe(None, outcome);
        }
    }

    /// The emitters' states, in order.
    pub fn state(&self) -> serde_json::Value {
        serde_json::Value::Array(self.emitters.iter().map(|e| e.state()).collect())
    }

    /// Whose turn it is and every emitter's [`Emitter::save`].
    pub fn save(&self) -> (usize, Vec<String>) {
        (self.turn, self.emitters.iter().map(|e| e.save()).collect())
    }

    /// Takes up a [`Scheduler::save`] of a scheduler of the same set-up.
    pub fn restore(&mut self, turn: usize, saved: &[String]) -> Result<(), EmitterError> {
        if saved.len() != self.emitters.len() || turn >= saved.len() {
            return Err(EmitterError::State {
                emitter: "scheduler",
                why: format!(
                    "{} saved emitters (turn {turn}) for {}",
                    saved.len(),
                    self.emitters.len()
                ),
            });
        }
        for (e, text) in self.emitters.iter_mut().zip(saved) {
            e.restore(text)?;
        }
        self.turn = turn;
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::archive::Grid;
    use rand::SeedableRng;

    pub(crate) fn robot3_layout() -> Vec<Gene> {
        crate::controller::genome_layout(&crate::morphology::robot("robot3").unwrap())
    }

    /// An all-hard run's set-up at σ 0.4 on a 5 × 5 map, with the default parameters.
    pub(crate) fn setup(layout: &[Gene]) -> Setup<'_> {
        Setup {
            operator: MutationOperator::AllHard,
            sigma: 0.4,
            layout,
            cells: 25,
            variation: "gaussian",
            selection: "uniform",
            line_sigma: 0.2,
            some_k: SomeK::Genes,
            cma: cma_me::Parameters::default(),
            bandit_sigmas: &[0.05, 0.1, 0.2, 0.4, 0.8],
            sigma_bounds: [0.01, 1.0],
            seed: 7,
        }
    }

    /// A 5 × 5 map with one elite of genome `genome` in its middle cell.
    pub(crate) fn one_elite(genome: &[f64]) -> Archive {
        let mut archive = Archive::new(Grid {
            resolution: 5,
            turn_rate_extent: [-1.0, 1.0],
            forward_speed_extent: [-1.0, 1.0],
        });
        archive.insert(genome, 0.0, 0.0, 1.0);
        archive
    }

    #[test]
    fn outcomes_say_new_improved_or_rejected_and_by_how_much() {
        let mut archive = one_elite(&[0.0]);
        let new = Outcome::insert(&mut archive, &[1.0], [0.9, 0.9], 2.5, false);
        assert_eq!((new.status, new.value), (Status::New, 2.5));
        let better = Outcome::insert(&mut archive, &[2.0], [0.0, 0.0], 1.75, false);
        assert_eq!((better.status, better.value), (Status::Improved, 0.75));
        let worse = Outcome::insert(&mut archive, &[3.0], [0.0, 0.0], 1.5, false);
        assert_eq!((worse.status, worse.value), (Status::Rejected, -0.25));
        let unstable = Outcome::insert(&mut archive, &[4.0], [-0.9, 0.9], 9.0, true);
        assert_eq!(unstable.status, Status::Rejected);
        assert_eq!(unstable.value, f64::NEG_INFINITY);
        assert!(archive.get(unstable.insertion.cell.unwrap()).is_none());
        assert_eq!(archive.filled(), 2);
    }

    /// Emitters take turns a batch each, the others observing: two CMA-ME emitters of
    /// λ 4 alternate, each told only its own batches.
    #[test]
    fn a_scheduler_passes_the_turn_after_each_batch() {
        let layout = robot3_layout();
        let mut archive = one_elite(&vec![0.1; layout.len()]);
        let cma = cma_me::Parameters {
            lambda: Some(4),
            ..Default::default()
        };
        let mut s = Scheduler::new(
            "cma-me",
            2,
            Setup {
                cma,
                ..setup(&layout)
            },
            3,
        )
        .unwrap();
        let mut rng = Pcg64::seed_from_u64(1);
        let mut batch = Batch::default();
        let mut firsts = Vec::new();
        for _ in 0..6 {
            s.ask(&archive, &mut rng, &mut batch).unwrap();
            assert_eq!(batch.len(), 4);
            firsts.push(batch.genome(0).to_vec());
            let outcomes: Vec<Outcome> = (0..4)
                .map(|k| Outcome::insert(&mut archive, batch.genome(k), [0.0, 0.0], 0.0, false))
                .collect();
            s.tell(&archive, &batch, &outcomes, &mut rng).unwrap();
        }
        let state = s.state();
        let batches: Vec<u64> = (0..2)
            .map(|i| state[i]["batches"].as_u64().unwrap())
            .collect();
        assert_eq!(batches, [3, 3]);
        // Each emitter has a generator of its own: their first candidates differ.
        assert_ne!(firsts[0], firsts[1]);
    }

    #[test]
    fn unknown_emitters_are_refused_with_the_known_ones() {
        let layout = robot3_layout();
        let e = build("novelty", &setup(&layout)).err().unwrap().to_string();
        assert_eq!(
            e,
            "unknown emitter \"novelty\" (known: paper, cma-me, sigma-bandit, self-adaptive, sigma-mixture)"
        );
        for r in EMITTERS {
            assert!(build(r.name, &setup(&layout)).is_ok(), "{}", r.name);
        }
    }
}
