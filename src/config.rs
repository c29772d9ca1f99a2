//! The experiment's configuration: every number of SPEC §3–§7 as a default that a TOML
//! file (`gaitmap sweep --config FILE`, see `configs/example.toml`) or the command line may
//! change. Unknown keys are errors, so a typo never silently falls back to a default.
//!
//! This module parses and validates; it runs nothing. [`RunSettings`] is the part of the
//! configuration one MAP-Elites run depends on (recorded in each run's `meta.json`);
//! [`SweepConfig`] says which runs a sweep makes; the presets live in [`crate::sweep`].

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::behaviour::BehaviourConfig;
use crate::evaluation::EvaluationConfig;
use crate::morphology::ROBOT_NAMES;
use crate::mutation::MutationOperator;

/// Bad configuration: named, one line, before any work starts.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read config file {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("malformed config file {}: {}", path.display(), one_line(message))]
    Parse { path: PathBuf, message: String },
    #[error(transparent)]
    Robot(#[from] crate::morphology::RobotError),
    #[error("sigma must be a positive finite number, not {0}")]
    BadSigma(f64),
    #[error("resolution must be at least 1, not {0}")]
    BadResolution(u32),
    #[error("{0}")]
    Invalid(String),
}

/// TOML errors span several lines (with a caret under the culprit); keep the first
/// meaningful ones on one line.
fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.chars().all(|c| "|^ ".contains(c)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The penalty and fitness weights of SPEC §4 (the sampling interval follows from the
/// evaluation timing, so it is not set here).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BehaviourSettings {
    /// Above this turn radius (m) the straight-line formulas apply.
    pub straight_radius_m: f64,
    /// Weight of SE_R in the penalty.
    pub se_r_weight: f64,
    /// Height scale h₀ of the height term 10^(−h̄/h₀), m.
    pub height_scale_m: f64,
    /// Fitness = max(0, −fitness_scale · log10(penalty)).
    pub fitness_scale: f64,
}

impl Default for BehaviourSettings {
    fn default() -> Self {
        let b = BehaviourConfig::default();
        BehaviourSettings {
            straight_radius_m: b.straight_radius_m,
            se_r_weight: b.se_r_weight,
            height_scale_m: b.height_scale_m,
            fitness_scale: b.fitness_scale,
        }
    }
}

impl BehaviourSettings {
    /// The descriptor configuration for an evaluation with timing `evaluation`.
    pub fn behaviour_config(&self, evaluation: &EvaluationConfig) -> BehaviourConfig {
        evaluation.behaviour(BehaviourConfig {
            straight_radius_m: self.straight_radius_m,
            se_r_weight: self.se_r_weight,
            height_scale_m: self.height_scale_m,
            fitness_scale: self.fitness_scale,
            ..BehaviourConfig::default()
        })
    }
}

/// The MAP-Elites loop of SPEC §5 apart from the swept parameters (σ, r, operator).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapElitesSettings {
    /// Extent of the turn-rate descriptor b_T, rad/s.
    pub turn_rate_extent: [f64; 2],
    /// Extent of the forward-speed descriptor b_F, m/s.
    pub forward_speed_extent: [f64; 2],
    /// Genomes of the initial population (each the neutral genome mutated).
    pub initial_population: u64,
    /// σ of the mutation that makes the initial population.
    pub initial_sigma: f64,
    /// Operator that makes the initial population.
    pub initial_mutation: MutationOperator,
    /// Evaluation budget of a run, the initial population included.
    pub evaluations: u64,
    /// A run stops early after this many consecutive tilted evaluations (0: never).
    pub tilted_stop: u64,
}

impl Default for MapElitesSettings {
    fn default() -> Self {
        MapElitesSettings {
            turn_rate_extent: [-3.0, 3.0],
            forward_speed_extent: [-0.75, 0.75],
            initial_population: 100,
            initial_sigma: 0.5,
            initial_mutation: MutationOperator::AllHard,
            evaluations: 20_000,
            tilted_stop: 20,
        }
    }
}

/// Everything one run depends on besides its identity and seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RunSettings {
    pub evaluation: EvaluationConfig,
    pub behaviour: BehaviourSettings,
    pub map_elites: MapElitesSettings,
}

impl RunSettings {
    pub fn validate(&self) -> Result<(), ConfigError> {
        let m = &self.map_elites;
        for (name, [lo, hi]) in [
            ("turn_rate_extent", m.turn_rate_extent),
            ("forward_speed_extent", m.forward_speed_extent),
        ] {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(ConfigError::Invalid(format!(
                    "map_elites.{name} must be [lo, hi] with lo < hi, not [{lo}, {hi}]"
                )));
            }
        }
        check_sigma(m.initial_sigma)?;
        if m.evaluations == 0 {
            return Err(ConfigError::Invalid(
                "the evaluation budget must be at least 1".into(),
            ));
        }
        let e = &self.evaluation;
        if !(e.period_s.is_finite() && e.period_s > 0.0) {
            return Err(ConfigError::Invalid(format!(
                "evaluation.period_s must be positive, not {}",
                e.period_s
            )));
        }
        if e.evaluation_periods == 0 || e.samples_per_period == 0 {
            return Err(ConfigError::Invalid(
                "evaluation.evaluation_periods and samples_per_period must be at least 1".into(),
            ));
        }
        if e.evaluation_periods * e.samples_per_period < 2 {
            return Err(ConfigError::Invalid(
                "an evaluation needs at least 3 samples (evaluation_periods × samples_per_period ≥ 2)"
                    .into(),
            ));
        }
        let b = &self.behaviour;
        if !(b.height_scale_m > 0.0 && b.straight_radius_m >= 0.0) {
            return Err(ConfigError::Invalid(
                "behaviour.height_scale_m must be positive and straight_radius_m not negative"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// Which runs a sweep makes (SPEC §6) and how it is analysed (SPEC §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepConfig {
    pub robots: Vec<String>,
    pub sigmas: Vec<f64>,
    pub resolutions: Vec<u32>,
    pub mutations: Vec<MutationOperator>,
    /// Runs per combination.
    pub runs: u32,
    /// Every run's seed is derived from this and the run's identity.
    pub master_seed: u64,
    /// Bootstrap resamples of the analysis at the end of the sweep.
    pub resamples: usize,
    /// Coverage of the analysis' bootstrap intervals.
    pub confidence: f64,
    /// Seed of the analysis' bootstrap.
    pub analysis_seed: u64,
}

impl Default for SweepConfig {
    /// The paper's grid (SPEC §6).
    fn default() -> Self {
        SweepConfig {
            robots: ROBOT_NAMES.iter().map(|s| s.to_string()).collect(),
            sigmas: vec![0.05, 0.1, 0.2, 0.4, 0.8],
            resolutions: vec![5, 7, 9],
            mutations: MutationOperator::ALL.to_vec(),
            runs: 12,
            master_seed: 2024,
            resamples: 9_999,
            confidence: 0.99,
            analysis_seed: 1,
        }
    }
}

impl SweepConfig {
    pub fn validate(&self) -> Result<(), ConfigError> {
        let mut names = std::collections::BTreeMap::new();
        for r in &self.robots {
            let robot = check_robot(r)?;
            if let Some(other) = names.insert(robot.name.clone(), r)
                && other != r
            {
                return Err(ConfigError::Invalid(format!(
                    "sweep.robots: {other} and {r} are both called {}; robot names must differ",
                    robot.name
                )));
            }
        }
        for &s in &self.sigmas {
            check_sigma(s)?;
        }
        for &r in &self.resolutions {
            check_resolution(r)?;
        }
        let empty = [
            ("robots", self.robots.is_empty()),
            ("sigmas", self.sigmas.is_empty()),
            ("resolutions", self.resolutions.is_empty()),
            ("mutations", self.mutations.is_empty()),
            ("runs", self.runs == 0),
        ];
        if let Some((name, _)) = empty.iter().find(|(_, e)| *e) {
            return Err(ConfigError::Invalid(format!(
                "sweep.{name} is empty: the sweep would make no runs"
            )));
        }
        if self.resamples == 0 || !(self.confidence > 0.0 && self.confidence < 1.0) {
            return Err(ConfigError::Invalid(
                "sweep.resamples must be ≥ 1 and sweep.confidence in (0, 1)".into(),
            ));
        }
        Ok(())
    }
}

/// A whole configuration file: the run settings and the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    pub evaluation: EvaluationConfig,
    pub behaviour: BehaviourSettings,
    pub map_elites: MapElitesSettings,
    pub sweep: SweepConfig,
}

impl Config {
    /// Parses TOML text; `path` only names the source in errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<Config, ConfigError> {
        toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Reads and parses a TOML file. The result is not yet validated (command-line
    /// overrides come first); call [`Config::validate`].
    pub fn from_file(path: &Path) -> Result<Config, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text, path)
    }

    pub fn run_settings(&self) -> RunSettings {
        RunSettings {
            evaluation: self.evaluation,
            behaviour: self.behaviour,
            map_elites: self.map_elites.clone(),
        }
    }

    pub fn validate(&self) -> Result<(), ConfigError> {
        self.run_settings().validate()?;
        self.sweep.validate()
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

/// A built-in robot's name, or the path of a robot description that reads and checks
/// ([`crate::morphology::load`]).
pub fn check_robot(reference: &str) -> Result<crate::morphology::Robot, ConfigError> {
    Ok(crate::morphology::load(reference)?)
}

pub fn check_sigma(sigma: f64) -> Result<(), ConfigError> {
    if sigma.is_finite() && sigma > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::BadSigma(sigma))
    }
}

pub fn check_resolution(r: u32) -> Result<(), ConfigError> {
    if r >= 1 {
        Ok(())
    } else {
        Err(ConfigError::BadResolution(r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers() {
        let c = Config::default();
        c.validate().unwrap();
        assert_eq!(c.map_elites.evaluations, 20_000);
        assert_eq!(c.map_elites.initial_population, 100);
        assert_eq!(c.sweep.robots.len() * c.sweep.sigmas.len(), 20);
        assert_eq!(c.sweep.resolutions, vec![5, 7, 9]);
        assert_eq!(c.sweep.runs, 12);
    }

    #[test]
    fn partial_tables_keep_the_other_defaults() {
        let c = Config::from_toml(
            "[map_elites]\nevaluations = 50\n[sweep]\nmutations = [\"some-soft\"]\n",
            Path::new("x.toml"),
        )
        .unwrap();
        assert_eq!(c.map_elites.evaluations, 50);
        assert_eq!(c.map_elites.tilted_stop, 20);
        assert_eq!(c.sweep.mutations, vec![MutationOperator::SomeSoft]);
        assert_eq!(c.sweep.runs, 12);
    }

    #[test]
    fn typos_are_errors_on_one_line() {
        for text in [
            "[map_elites]\nevaluatons = 5\n",
            "[sweeep]\n",
            "[sweep]\nmutations = [\"all-hrad\"]\n",
            "[sweep\n",
        ] {
            let e = Config::from_toml(text, Path::new("x.toml")).unwrap_err();
            let msg = e.to_string();
            assert!(!msg.contains('\n'), "{msg}");
            assert!(msg.contains("x.toml"), "{msg}");
        }
    }

    #[test]
    fn bad_values_are_named() {
        let mut c = Config::default();
        c.sweep.sigmas = vec![0.1, 0.0];
        assert!(c.validate().unwrap_err().to_string().contains("sigma"));
        let mut c = Config::default();
        c.sweep.robots = vec!["robot9".into()];
        assert!(c.validate().unwrap_err().to_string().contains("robot9"));
        let mut c = Config::default();
        c.sweep.resolutions = vec![0];
        assert!(c.validate().unwrap_err().to_string().contains("resolution"));
        let mut c = Config::default();
        c.map_elites.turn_rate_extent = [1.0, 1.0];
        assert!(c.validate().is_err());
    }

    #[test]
    fn the_example_file_parses_and_shows_the_defaults() {
        let text = include_str!("../configs/example.toml");
        let c = Config::from_toml(text, Path::new("configs/example.toml")).unwrap();
        c.validate().unwrap();
        assert_eq!(c, Config::default());
    }

    #[test]
    fn round_trips_through_toml() {
        let c = Config::default();
        let back = Config::from_toml(&c.to_toml(), Path::new("x.toml")).unwrap();
        assert_eq!(c, back);
    }
}
