//! A σ bandit (as in the dynamic-mutation work on MAP-Elites): UCB1 over a list of σ
//! (`map_elites.bandit_sigmas`, the paper's five by default). Each batch is one child of
//! the paper's operator (the run's `all`/`some` × `hard`/`soft`) at the chosen arm's σ, its
//! parent from the run's parent selection; the arm's reward is 1 when the child took a new
//! cell or improved an elite, else 0.
//!
//! UCB1 (Auer et al. 2002): every arm once, in list order, then the arm with the largest
//! r̄_i + √(2 ln t / n_i) (r̄_i its mean reward, n_i its pulls, t all pulls), the first
//! such arm on a tie. The run's σ is not used.
//!
//! `sigma-mixture` is its control: the same arms, each child's drawn uniformly and the
//! rewards only counted. What the bandit gains over it is what it learnt, not the mixing.

use rand::RngExt;
use rand_pcg::Pcg64;

use super::{Batch, Emitter, EmitterError, Outcome, Setup};
use crate::archive::Archive;
use crate::selection::{self, ParentSelection};
use crate::variation::gaussian::GaussianMutation;

/// The σ bandit: UCB1 picks the arm.
pub(super) fn build(setup: &Setup) -> Result<Box<dyn Emitter>, EmitterError> {
    build_with(setup, Rule::Ucb1)
}

/// The fixed mixture: every arm equally likely, whatever the rewards.
pub(super) fn build_mixture(setup: &Setup) -> Result<Box<dyn Emitter>, EmitterError> {
    build_with(setup, Rule::Uniform)
}

/// How an arm is picked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    Ucb1,
    Uniform,
}

impl Rule {
    fn name(self) -> &'static str {
        match self {
            Rule::Ucb1 => "sigma-bandit",
            Rule::Uniform => "sigma-mixture",
        }
    }
}

fn build_with(setup: &Setup, rule: Rule) -> Result<Box<dyn Emitter>, EmitterError> {
    let arms = setup
        .bandit_sigmas
        .iter()
        .map(|&s| GaussianMutation::new(setup.operator, s, setup.some_k, setup.layout))
        .collect::<Result<Vec<_>, _>>()?;
    if arms.is_empty() {
        return Err(crate::mutation::MutationError::BadSigma(f64::NAN).into());
    }
    Ok(Box::new(SigmaBandit {
        rule,
        pulls: vec![0; arms.len()],
        rewards: vec![0.0; arms.len()],
        sigmas: setup.bandit_sigmas.to_vec(),
        arms,
        selection: selection::build(setup.selection, setup.cells)?,
        arm: 0,
    }))
}

/// UCB1 over σ, or the uniform mixture of the same σ.
pub struct SigmaBandit {
    rule: Rule,
    sigmas: Vec<f64>,
    arms: Vec<GaussianMutation>,
    pulls: Vec<u64>,
    rewards: Vec<f64>,
    selection: Box<dyn ParentSelection>,
    /// The arm of the last ask.
    arm: usize,
}

#[derive(serde::Deserialize)]
struct Saved {
    pulls: Vec<u64>,
    rewards: Vec<f64>,
    arm: usize,
    selection: Vec<f64>,
}

/// UCB1's arm for `pulls` and summed `rewards` per arm.
pub fn ucb1(pulls: &[u64], rewards: &[f64]) -> usize {
    if let Some(untried) = pulls.iter().position(|&n| n == 0) {
        return untried;
    }
    let t: u64 = pulls.iter().sum();
    let score =
        |i: usize| rewards[i] / pulls[i] as f64 + (2.0 * (t as f64).ln() / pulls[i] as f64).sqrt();
    (1..pulls.len()).fold(0, |best, i| if score(i) > score(best) { i } else { best })
}

impl Emitter for SigmaBandit {
    fn ask(
        &mut self,
        archive: &Archive,
        rng: &mut Pcg64,
        batch: &mut Batch,
    ) -> Result<(), EmitterError> {
        self.arm = match self.rule {
            Rule::Ucb1 => ucb1(&self.pulls, &self.rewards),
            Rule::Uniform => rng.random_range(0..self.arms.len()),
        };
        let parent = self.selection.select(archive, rng);
        let genome = &archive.get(parent).expect("a filled cell").genome;
        self.arms[self.arm].mutate(genome, batch.push(Some(parent)), rng)?;
        Ok(())
    }

    fn tell(
        &mut self,
        _archive: &Archive,
        batch: &Batch,
        outcomes: &[Outcome],
        _rng: &mut Pcg64,
    ) -> Result<(), EmitterError> {
        self.pulls[self.arm] += outcomes.len() as u64;
        self.rewards[self.arm] += outcomes.iter().filter(|o| o.added()).count() as f64;
        super::observe_batch(self.selection.as_mut(), batch, outcomes);
        Ok(())
    }

    fn observe(&mut self, parent: Option<usize>, outcome: &Outcome) {
        self.selection.observe(parent, outcome.insertion);
    }

    fn save(&self) -> String {
        serde_json::json!({
            "pulls": self.pulls,
            "rewards": self.rewards,
            "arm": self.arm,
            "selection": self.selection.save(),
        })
        .to_string()
    }

    fn restore(&mut self, saved: &str) -> Result<(), EmitterError> {
        let name = self.rule.name();
        let s: Saved = super::read_saved(name, saved)?;
        let arms = self.arms.len();
        if s.pulls.len() != arms || s.rewards.len() != arms || s.arm >= arms {
            return Err(EmitterError::State {
                emitter: name,
                why: format!("{} arms saved for {arms}", s.pulls.len()),
            });
        }
        super::restore_selection(name, self.selection.as_mut(), &s.selection)?;
        (self.pulls, self.rewards, self.arm) = (s.pulls, s.rewards, s.arm);
        Ok(())
    }

    fn state(&self) -> serde_json::Value {
        serde_json::json!({
            "emitter": self.rule.name(),
            "sigmas": self.sigmas,
            "pulls": self.pulls,
            "rewards": self.rewards,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::archive::Insertion;
    use crate::emitter::Status;
    use crate::emitter::tests::{one_elite, robot3_layout, setup};
    use rand::SeedableRng;

    /// `tries` children of `emitter` from one elite, each rewarded when its step was small
    /// (RMS under 0.075: nearly all of σ 0.05's, whose RMS is about 0.05, and a few of σ
    /// 0.1's). Returns the emitter's pulls and rewards per arm, and the children rewarded.
    fn rewarded_for_small_steps(name: &str, tries: usize) -> (Vec<u64>, Vec<f64>, usize) {
        let layout = robot3_layout();
        let parent = vec![0.1; layout.len()];
        let archive = one_elite(&parent);
        let mut emitter = crate::emitter::build(name, &setup(&layout)).unwrap();
        let mut rng = Pcg64::seed_from_u64(11);
        let mut batch = Batch::default();
        let mut rewarded = 0;
        for _ in 0..tries {
            batch.clear();
            emitter.ask(&archive, &mut rng, &mut batch).unwrap();
            let child = batch.genome(0);
            let squares: f64 = child
                .iter()
                .zip(&parent)
                .map(|(c, p)| (c - p).powi(2))
                .sum();
            let small = (squares / parent.len() as f64).sqrt() < 0.075;
            rewarded += usize::from(small);
            let outcome = Outcome {
                insertion: Insertion {
                    cell: Some(12),
                    inserted: small,
                },
                fitness: 1.0,
                status: if small {
                    Status::Improved
                } else {
                    Status::Rejected
                },
                value: if small { 0.1 } else { -0.1 },
            };
            emitter
                .tell(&archive, &batch, &[outcome], &mut rng)
                .unwrap();
        }
        let state = emitter.state();
        let read = |key: &str| state[key].as_array().unwrap().clone();
        (
            read("pulls").iter().map(|p| p.as_u64().unwrap()).collect(),
            read("rewards")
                .iter()
                .map(|r| r.as_f64().unwrap())
                .collect(),
            rewarded,
        )
    }

    /// Rewarded for small steps, the bandit learns to play σ 0.05 and the mixture keeps
    /// playing every σ alike (5 000 children: 1 000 ± 85, three standard deviations,
    /// each); both count every reward, on the arm that earned it.
    #[test]
    fn the_mixture_plays_every_arm_alike_where_the_bandit_learns() {
        let (pulls, rewards, rewarded) = rewarded_for_small_steps("sigma-bandit", 5000);
        assert!(pulls[0] > 4000, "the bandit's pulls {pulls:?}");
        assert_eq!(rewards.iter().sum::<f64>(), rewarded as f64);
        let (pulls, rewards, rewarded) = rewarded_for_small_steps("sigma-mixture", 5000);
        assert_eq!(pulls.iter().sum::<u64>(), 5000);
        for &n in &pulls {
            assert!((915..=1085).contains(&n), "the mixture's pulls {pulls:?}");
        }
        assert_eq!(rewards.iter().sum::<f64>(), rewarded as f64);
        assert!(
            rewards[0] > 0.95 * pulls[0] as f64,
            "{rewards:?} of {pulls:?}"
        );
        assert!(
            rewards[1] < 0.2 * pulls[1] as f64,
            "{rewards:?} of {pulls:?}"
        );
        assert!(rewards[2..].iter().all(|&r| r == 0.0), "{rewards:?}");
    }

    #[test]
    fn ucb1_tries_every_arm_then_weighs_mean_against_doubt() {
        assert_eq!(ucb1(&[0, 0, 0], &[0.0; 3]), 0);
        assert_eq!(ucb1(&[1, 0, 3], &[1.0, 0.0, 0.0]), 1);
        // t = 20: arm 0's 5/10 + √(2 ln 20 / 10) = 1.274; arm 1's 1/9 + √(2 ln 20 / 9)
        // = 0.927; arm 2's 0/1 + √(2 ln 20) = 2.448: the barely tried one.
        assert_eq!(ucb1(&[10, 9, 1], &[5.0, 1.0, 0.0]), 2);
        // t = 1100: arm 0's 500/1000 + √(2 ln 1100 / 1000) = 0.618; 50 pulls add 0.529.
        assert_eq!(ucb1(&[1000, 50, 50], &[500.0, 10.0, 45.0]), 2);
        assert_eq!(ucb1(&[1000, 50, 50], &[900.0, 5.0, 5.0]), 0);
        // 0.2 + 0.529 = 0.729 beats 0.618 for arms 1 and 2 alike: the first of them.
        assert_eq!(ucb1(&[1000, 50, 50], &[500.0, 10.0, 10.0]), 1);
        // A tie goes to the first arm.
        assert_eq!(ucb1(&[4, 4], &[2.0, 2.0]), 0);
    }
}
