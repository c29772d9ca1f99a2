//! Which runs a sweep makes: the named presets and the plan, every combination of robot
//! × σ × resolution × mutation operator × run index in a fixed order, each with the seed
//! its identity gives ([`crate::identity::derive_seed`]).

use crate::config::{Config, ConfigError};
use crate::controller::PhaseUnit;
use crate::identity::{RunSpec, derive_seed, identity};
use crate::mutation::{MutationOperator, SomeK};

/// The named sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// Every factor varied at two values (robot, σ, resolution) or four (operators), 3
    /// runs each, 800 evaluations: under ten minutes on two cores.
    Quick,
    /// The paper's full factorial (4 robots × 5 σ × 3 resolutions × 4 operators) with its
    /// 12 runs, but 5 000 evaluations instead of 20 000: a quarter of the paper's cost,
    /// overnight on an 8-core workstation or within the hour on 64 cores.
    Reproduce,
    /// docs/experiment.md, "The sweep" in full: 4 robots × 5 σ × 3 resolutions × 4
    /// operators × 12 runs × 20 000 evaluations.
    Paper,
}

impl Preset {
    pub fn name(self) -> &'static str {
        match self {
            Preset::Quick => "quick",
            Preset::Reproduce => "reproduce",
            Preset::Paper => "paper",
        }
    }

    pub fn config(self) -> Config {
        let mut c = Config::default();
        c.map_elites.some_k = PRESET_SOME_K;
        c.controller.phase_unit = PRESET_PHASE_UNIT;
        if self == Preset::Reproduce {
            c.map_elites.evaluations = REPRODUCE_EVALUATIONS;
        }
        if self == Preset::Quick {
            c.sweep.robots = vec!["robot2".into(), "robot3".into()];
            c.sweep.sigmas = vec![0.1, 0.4];
            c.sweep.resolutions = vec![5, 9];
            c.sweep.mutations = MutationOperator::ALL.to_vec();
            c.sweep.runs = 3;
            c.sweep.resamples = 999;
            c.map_elites.evaluations = QUICK_EVALUATIONS;
        }
        c
    }
}

/// The k of `some` the presets use, chosen with the phase unit by the readings' study on
/// robot3 (docs/readings.md: at k ≤ 2 `some` is `all`, at k ≥ 8 it stays apart; at 4 the
/// two differ in no Pareto delta, as the paper's Table III finds, and σ 0.2 loses least
/// precision). A configuration file that names no `map_elites.some_k` gets the reading
/// of earlier versions, the genome length, so that every folder made before keeps its
/// meaning; the shipped configurations name it.
pub const PRESET_SOME_K: SomeK = SomeK::Fixed(4);

/// The unit of a phase gene the presets use (see [`PRESET_SOME_K`]): in radians, `all`'s
/// coverage rises with σ from 0.05 to 0.2 to 0.8 as the paper's does; in periods σ 0.2
/// already covers almost as much as 0.8. A configuration file that names none gets
/// periods.
pub const PRESET_PHASE_UNIT: PhaseUnit = PhaseUnit::Radian;

/// Evaluations per run of the quick preset.
pub const QUICK_EVALUATIONS: u64 = 800;

/// Evaluations per run of the reproduce preset (one of the paper's trace marks).
pub(crate) const REPRODUCE_EVALUATIONS: u64 = 5_000;

/// Every run of the sweep in its fixed order: robot, σ, resolution, operator, the setting
/// factors' values (keys in order, the first slowest), run index (each in the order the
/// configuration lists them). A robot is named by its
/// description's name and content hash; one that does not load (the configuration is
/// validated first, [`Config::validate`]) keeps the text it was given and an empty hash,
/// and fails where its runs are made.
pub fn plan(config: &Config) -> Vec<RunSpec> {
    let s = &config.sweep;
    let combinations = crate::config::factors::combinations(&s.factors);
    let mut runs = Vec::new();
    for reference in &s.robots {
        let (robot, robot_hash) = crate::morphology::load(reference).map_or_else(
            |_| (reference.clone(), String::new()),
            |r| (r.name, r.source.hash),
        );
        let key = crate::morphology::seed_key(&robot, &robot_hash);
        for &sigma in &s.sigmas {
            for &resolution in &s.resolutions {
                for &mutation in &s.mutations {
                    for values in &combinations {
                        for run in 0..s.runs {
                            let id = identity(&key, sigma, resolution, mutation, values, run);
                            runs.push(RunSpec {
                                robot: robot.clone(),
                                robot_hash: robot_hash.clone(),
                                resolution,
                                sigma,
                                mutation,
                                factors: values.clone(),
                                run,
                                seed: derive_seed(s.master_seed, &id),
                                engine: s.engine.clone(),
                            });
                        }
                    }
                }
            }
        }
    }
    runs
}

/// The most bytes a file name may have (Linux's NAME_MAX, and most file systems').
const MAX_FOLDER_NAME: usize = 255;

/// Every run folder's name fits in a file name: a long robot name with many setting factors
/// can pass it, and the sweep would then fail at its first run, after the dry run had
/// listed the plan as fine.
pub fn check_folder_names(config: &Config) -> Result<(), ConfigError> {
    let longest = plan(config)
        .iter()
        .map(RunSpec::name)
        .max_by_key(String::len)
        .unwrap_or_default();
    if longest.len() > MAX_FOLDER_NAME {
        return Err(ConfigError::Invalid(format!(
            "a run folder's name would be {} bytes, more than the {MAX_FOLDER_NAME} a file name \
             may have ({}…): sweep fewer setting factors at once, or give the robot a shorter name",
            longest.len(),
            longest.chars().take(60).collect::<String>()
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;
    use crate::identity::RunSpec;

    /// FNV-1a and SplitMix64 written out independently, bit by bit as their references
    /// define them, to pin the seed derivation.
    fn reference_seed(master: u64, identity: &str) -> u64 {
        let mut h = 14_695_981_039_346_656_037u64;
        for b in identity.bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(1_099_511_628_211);
        }
        let mix = |x: u64| {
            let mut z = x.wrapping_add(11_400_714_819_323_198_485);
            z = (z ^ (z >> 30)).wrapping_mul(13_787_848_793_156_543_929);
            z = (z ^ (z >> 27)).wrapping_mul(10_723_151_780_598_845_931);
            z ^ (z >> 31)
        };
        mix(h ^ mix(master))
    }

    #[test]
    fn seeds_are_stable_and_distinct() {
        let c = Preset::Paper.config();
        let runs = plan(&c);
        assert_eq!(runs.len(), 4 * 5 * 3 * 4 * 12);
        for r in runs.iter().take(50) {
            assert_eq!(r.seed, reference_seed(c.sweep.master_seed, &r.identity()));
        }
        let seeds: BTreeSet<u64> = runs.iter().map(|r| r.seed).collect();
        assert_eq!(seeds.len(), runs.len());
        let names: BTreeSet<String> = runs.iter().map(RunSpec::name).collect();
        assert_eq!(names.len(), runs.len());
        // A run's seed does not depend on what else is in the sweep.
        let mut small = c.clone();
        small.sweep.robots = vec!["robot4".into()];
        small.sweep.sigmas = vec![0.4];
        for r in plan(&small) {
            let same = runs.iter().find(|x| x.name() == r.name()).unwrap();
            assert_eq!(same.seed, r.seed);
        }
        // Pinned value: robot2/sigma=0.05/resolution=5/mutation=all-hard/run=0, master 2024.
        assert_eq!(
            derive_seed(
                2024,
                "robot2/sigma=0.05/resolution=5/mutation=all-hard/run=0"
            ),
            reference_seed(
                2024,
                "robot2/sigma=0.05/resolution=5/mutation=all-hard/run=0"
            )
        );
        assert_ne!(derive_seed(1, "x"), derive_seed(2, "x"));
    }

    #[test]
    fn quick_preset_varies_every_factor() {
        let c = Preset::Quick.config();
        c.validate().unwrap();
        assert!(c.sweep.robots.len() >= 2);
        assert!(c.sweep.sigmas.len() >= 2);
        assert!(c.sweep.resolutions.len() >= 2);
        assert!(c.sweep.mutations.len() >= 2);
        assert!(c.sweep.runs >= 3);
    }
}
