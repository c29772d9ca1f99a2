//! Who a run is and how it ended: the identity of a run (the swept parameters, its index
//! among equal runs and the seed derived from them), why it stopped, what it reports per
//! evaluation and at the end. Leaf types that the loop ([`crate::run`]), its logs
//! ([`crate::logs`]), the sweep and the statistics share; nothing here runs anything.

use gaitmap_stats::{Parameter, Value};
use serde::{Deserialize, Serialize};

use crate::archive::{Archive, Measures};
use crate::config::factors::FactorValues;
use crate::config::{ConfigError, check_resolution, check_sigma};
use crate::evaluation::Evaluation;
use crate::mutation::MutationOperator;

/// Who a run is: the swept parameters, its index among equal runs, and its seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// The robot's name (its description's `name`).
    pub robot: String,
    /// The content hash of the robot's description ([`crate::morphology::Source`]):
    /// resume and merge count a finished run only for the same version of its robot.
    /// Empty in run folders made before robots were descriptions, which therefore count
    /// as runs of another robot (a sweep does not resume into them).
    #[serde(default)]
    pub robot_hash: String,
    pub resolution: u32,
    pub sigma: f64,
    pub mutation: MutationOperator,
    /// The run's values of the sweep's setting factors (`[sweep.factors]`), key → value
    /// as [`crate::config::factors::spell`] writes it; empty when only the paper's four
    /// factors vary (and then absent from the files, as before there were any).
    #[serde(default, skip_serializing_if = "FactorValues::is_empty")]
    pub factors: FactorValues,
    /// Index among the runs of one combination, from 0.
    pub run: u32,
    pub seed: u64,
    /// The physics engine the run is made with ([`gaitmap_mujoco::engine::tag`]): `None` for
    /// the default, MuJoCo 2.2.2, and then absent from the files, as before there was a
    /// second engine. Part of the run's identity (a run of another engine is another run)
    /// but not of its seed, so both engines' runs of one sweep draw the same numbers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
}

impl RunSpec {
    /// This run's value of `parameter`, spelled as in summary.csv (the statistics'
    /// parameters, [`gaitmap_stats::Parameter`]).
    pub fn value_of(&self, parameter: Parameter) -> Value {
        Value::new(match parameter {
            Parameter::Resolution => self.resolution.to_string(),
            Parameter::Sigma => self.sigma.to_string(),
            Parameter::Mutation => self.mutation.name().to_string(),
            Parameter::Selection => self.mutation.gene_choice().name().to_string(),
            Parameter::Bounds => self.mutation.bounds().name().to_string(),
            Parameter::Robot => self.robot.clone(),
            Parameter::Named(name) => self.factors.get(name).cloned().unwrap_or_default(),
        })
    }

    /// The folder name, e.g. `robot2-r5-all-hard-s0.05-00`; with setting factors, their
    /// values before the run index: `robot2-r5-all-hard-s0.05-map_elites.initial_population=20-00`.
    pub fn name(&self) -> String {
        let factors: String = self
            .factors
            .iter()
            .map(|(k, v)| format!("{k}={v}-"))
            .collect();
        format!(
            "{}-r{}-{}-s{}-{factors}{:02}",
            self.robot, self.resolution, self.mutation, self.sigma, self.run
        )
    }

    /// The identity the seed is derived from (everything but the seed), in a fixed text
    /// form: `robot2/sigma=0.05/resolution=5/mutation=all-hard/run=0`. The robot part is
    /// [`crate::morphology::seed_key`]: the name for the built-in robots, name@hash for
    /// any other description (`crab@0123456789abcdef/sigma=…`).
    pub fn identity(&self) -> String {
        identity(
            &crate::morphology::seed_key(&self.robot, &self.robot_hash),
            self.sigma,
            self.resolution,
            self.mutation,
            &self.factors,
            self.run,
        )
    }

    /// The robot is checked where it is loaded ([`crate::morphology::load`]).
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        check_resolution(self.resolution)?;
        check_sigma(self.sigma)
    }
}

/// See [`RunSpec::identity`]. f64's `Display` is the shortest text that reads back as the
/// same number, so the identity of σ = 0.05 is "0.05" on every platform. Setting factors
/// come before the run index, in key order: `…/mutation=all-hard/map_elites.initial_population=20/run=0`
/// (without any, the identity is what it always was).
pub fn identity(
    robot: &str,
    sigma: f64,
    resolution: u32,
    mutation: MutationOperator,
    factors: &FactorValues,
    run: u32,
) -> String {
    let factors: String = factors.iter().map(|(k, v)| format!("{k}={v}/")).collect();
    format!("{robot}/sigma={sigma}/resolution={resolution}/mutation={mutation}/{factors}run={run}")
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StopReason {
    /// The evaluation budget was spent.
    Budget,
    /// The robot was tilted for the configured number of consecutive evaluations.
    Tilted,
}

impl StopReason {
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Budget => "budget",
            StopReason::Tilted => "tilted",
        }
    }
}

/// One evaluation of a run as it is logged.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a> {
    /// 1-based evaluation count.
    pub evaluation: u64,
    /// The genome just evaluated.
    pub genome: &'a [f64],
    /// The map's measures after this evaluation.
    pub measures: Measures,
    pub result: Evaluation,
    /// The candidate's cell (None for NaN descriptors).
    pub cell: Option<usize>,
    pub inserted: bool,
}

/// How a run ended.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub evaluations: u64,
    pub stop_reason: StopReason,
    pub measures: Measures,
    pub max_fitness: f64,
    pub unstable_evaluations: u64,
    pub physics_steps: u64,
    /// What the run's emitters learnt, one JSON value each ([`crate::emitter`]).
    pub emitters: serde_json::Value,
    pub archive: Archive,
}

/// SplitMix64's finaliser: a bijective mix of 64 bits.
pub(crate) fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64-bit FNV-1a of `bytes`.
pub(crate) fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xCBF2_9CE4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01B3);
    }
    h
}

/// A run's seed: `splitmix64(fnv1a64(identity) ^ splitmix64(master_seed))`. Fixed,
/// portable arithmetic, so the seed of a run is the same on every machine and release.
pub fn derive_seed(master_seed: u64, identity: &str) -> u64 {
    splitmix64(fnv1a64(identity.as_bytes()) ^ splitmix64(master_seed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_spelled_like_the_summary() {
        let spec = RunSpec {
            robot: "robot3".into(),
            robot_hash: String::new(),
            resolution: 7,
            sigma: 0.1,
            mutation: crate::mutation::MutationOperator::SomeSoft,
            factors: Default::default(),
            run: 2,
            seed: 99,
            engine: None,
        };
        assert_eq!(spec.value_of(Parameter::Sigma), 0.1f64.to_string());
        assert_eq!(spec.value_of(Parameter::Selection), "some");
        assert_eq!(spec.value_of(Parameter::Bounds), "soft");
        assert_eq!(spec.value_of(Parameter::Resolution), "7");
        assert_eq!(spec.value_of(Parameter::Mutation), "some-soft");
    }

    #[test]
    fn names_and_identities() {
        let s = RunSpec {
            robot: "robot2".into(),
            robot_hash: crate::morphology::robots::builtin_hash("robot2").unwrap(),
            resolution: 5,
            sigma: 0.05,
            mutation: MutationOperator::SomeSoft,
            factors: FactorValues::new(),
            run: 0,
            seed: 11,
            engine: None,
        };
        assert_eq!(s.name(), "robot2-r5-some-soft-s0.05-00");
        assert_eq!(
            s.identity(),
            "robot2/sigma=0.05/resolution=5/mutation=some-soft/run=0"
        );
        // Any other version of a robot has its hash in the identity, so its own seeds.
        let other = RunSpec {
            robot_hash: "0123456789abcdef".into(),
            ..s
        };
        assert_eq!(
            other.identity(),
            "robot2@0123456789abcdef/sigma=0.05/resolution=5/mutation=some-soft/run=0"
        );
        // A setting factor's value goes before the run index in both.
        let swept = RunSpec {
            factors: [(
                "map_elites.initial_population".to_string(),
                "20".to_string(),
            )]
            .into(),
            ..other.clone()
        };
        assert_eq!(
            swept.name(),
            "robot2-r5-some-soft-s0.05-map_elites.initial_population=20-00"
        );
        assert_eq!(
            swept.identity(),
            "robot2@0123456789abcdef/sigma=0.05/resolution=5/mutation=some-soft/\
             map_elites.initial_population=20/run=0"
        );
        // Without factors, nothing about the run's files changes: no `factors` key.
        assert!(!serde_json::to_string(&other).unwrap().contains("factors"));
    }

    #[test]
    fn fnv_and_splitmix_match_published_values() {
        // FNV-1a 64 test vectors (Fowler–Noll–Vo reference): "" and "a".
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        // SplitMix64 seeded with 0: first output.
        assert_eq!(splitmix64(0), 0xe220a8397b1dcdaf);
    }
}
