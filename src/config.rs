//! The experiment's configuration: every number of docs/experiment.md, "Evaluation" to
//! "Statistics" as a default that a TOML file (`gaitmap sweep --config FILE`, see
//! `configs/example.toml`) or the command line may change. Unknown keys are errors, so a
//! typo never silently falls back to a default.
//!
//! This module parses and validates; it runs nothing. [`RunSettings`] is the part of the
//! configuration one MAP-Elites run depends on (recorded in each run's `meta.json`);
//! [`SweepConfig`] says which runs a sweep makes; the presets live in [`crate::sweep`].

pub mod factors;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::behaviour::{BehaviourConfig, TurnRateReading};
use crate::controller::ControllerSettings;
use crate::emitter::cma_me::{ParentRule, RestartRule};
use crate::evaluation::EvaluationConfig;
use crate::morphology::ROBOT_NAMES;
use crate::mutation::{MutationOperator, SomeK};

/// The largest evaluation budget of a run: 500 × the paper's 20 000, about a core-day of
/// robot2 (10⁷ × 640 steps at ~74 000 steps/s). Anything larger cannot be meant.
pub(crate) const MAX_EVALUATIONS: u64 = 10_000_000;
/// The finest map: 1 000 × 1 000 cells (the archive holds r² cells).
pub(crate) const MAX_RESOLUTION: u32 = 1_000;
/// The finest map of a sweep, whose report draws every final map: 100 × 100 cells (the
/// paper's finest is 9 × 9; at 1 000 one heat map was a 172 MB SVG). `gaitmap probe`'s
/// fine grid may go to [`MAX_RESOLUTION`].
pub(crate) const MAX_SWEEP_RESOLUTION: u32 = 100;
/// The range of a mutation's σ (the genes v0, v1 span [−1, 1]; the paper's largest σ is
/// 0.8): beyond it a sweep makes noise, or folder names hundreds of digits long.
pub(crate) const SIGMA_RANGE: (f64, f64) = (1e-4, 10.0);
/// Runs per combination of a sweep.
pub(crate) const MAX_RUNS: u32 = 10_000;
/// The widest extent of a descriptor (the paper's are ±3 rad/s and ±0.75 m/s).
pub(crate) const MAX_EXTENT_SPAN: f64 = 1e6;
/// Runs of one sweep: 35 × the paper's 2 880. Checked before the plan is built, which
/// holds every run (a plan of 10⁶ runs took over 1 GB in a dry run).
pub(crate) const MAX_PLANNED_RUNS: u128 = 100_000;
/// Bootstrap resamples of an analysis.
pub(crate) use gaitmap_stats::MAX_RESAMPLES;
/// Periods of one evaluation (pre-evaluation and sampled), and the period's length, s:
/// an evaluation keeps its samples in memory.
pub(crate) const MAX_PERIODS: u32 = 1_000;
pub(crate) const MAX_PERIOD_S: f64 = 60.0;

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
    Schema(#[from] crate::schema::SchemaError),
    #[error(transparent)]
    Robot(#[from] crate::morphology::RobotError),
    #[error(
        "the configuration's runs are made with {stated}, but this gaitmap is built with {build}: use a build of that engine (docs/engines.md) or another --out"
    )]
    OtherEngine { stated: String, build: String },
    #[error("sigma must be in [{lo}, {hi}], not {0:?}", lo = SIGMA_RANGE.0, hi = SIGMA_RANGE.1)]
    BadSigma(f64),
    #[error("resolution must be between 1 and {MAX_RESOLUTION}, not {0}")]
    BadResolution(u32),
    #[error(
        "sweep.{list} lists {value} twice: every entry makes its own runs, so each may appear once"
    )]
    Duplicate { list: &'static str, value: String },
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

/// The penalty and fitness weights of docs/experiment.md, "Behaviour and fitness" (the
/// sampling interval follows from the evaluation timing, so it is not set here).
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
    /// The Δt of b_T = Σ Δψᵢ/Δt: "average" (the whole sampled time, the default of
    /// docs/experiment.md, "Behaviour and fitness") or "literal" (the sample interval, as
    /// in b_F; 16 × larger).
    pub turn_rate_reading: TurnRateReading,
}

impl Default for BehaviourSettings {
    fn default() -> Self {
        let b = BehaviourConfig::default();
        BehaviourSettings {
            straight_radius_m: b.straight_radius_m,
            se_r_weight: b.se_r_weight,
            height_scale_m: b.height_scale_m,
            fitness_scale: b.fitness_scale,
            turn_rate_reading: b.turn_rate_reading,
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
            turn_rate_reading: self.turn_rate_reading,
            ..BehaviourConfig::default()
        })
    }
}

/// The MAP-Elites loop of docs/experiment.md, "MAP-Elites" apart from the swept parameters
/// (σ, r, operator).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MapElitesSettings {
    /// Extent of the turn-rate descriptor b_T, rad/s.
    #[serde(deserialize_with = "crate::morphology::description::exactly")]
    pub turn_rate_extent: [f64; 2],
    /// Extent of the forward-speed descriptor b_F, m/s.
    #[serde(deserialize_with = "crate::morphology::description::exactly")]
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
    /// The variation operator, a name of [`crate::variation::OPERATORS`].
    #[serde(skip_serializing_if = "is_default_variation")]
    pub variation: String,
    /// The parent selection, a name of [`crate::selection::RULES`].
    #[serde(skip_serializing_if = "is_default_selection")]
    pub selection: String,
    /// σ₂ of Iso+LineDD's line step (Vassiliades & Mouret 2018's value by default).
    #[serde(skip_serializing_if = "is_default_line_sigma")]
    pub line_sigma: f64,
    /// The k of the `some` operators: `"genes"` (the genome length) or a whole number.
    #[serde(skip_serializing_if = "is_default_some_k")]
    pub some_k: SomeK,
    /// Where candidates come from after the initial population, a name of
    /// [`crate::emitter::EMITTERS`].
    #[serde(skip_serializing_if = "is_default_emitter")]
    pub emitter: String,
    /// How many such emitters share the map, taking turns a batch each.
    #[serde(skip_serializing_if = "is_one")]
    pub emitters: usize,
    /// CMA-ME's candidates per batch λ (unset: 4 + ⌊3 ln n⌋, pyribs' default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cma_lambda: Option<usize>,
    /// CMA-ME's initial step size σ0 (unset: the run's σ).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cma_sigma0: Option<f64>,
    /// CMA-ME's parents: `"filter"` (the candidates the map took) or `"mu"`.
    #[serde(skip_serializing_if = "is_default")]
    pub cma_selection: ParentRule,
    /// CMA-ME's restarts: `"no-improvement"` or `"basic"`.
    #[serde(skip_serializing_if = "is_default")]
    pub cma_restart: RestartRule,
    /// The σ bandit's arms (and the σ mixture's).
    #[serde(skip_serializing_if = "is_default_bandit_sigmas")]
    pub bandit_sigmas: Vec<f64>,
    /// [lo, hi] of a self-adaptive σ.
    #[serde(
        skip_serializing_if = "is_default_sigma_bounds",
        deserialize_with = "crate::morphology::description::exactly"
    )]
    pub sigma_bounds: [f64; 2],
}

/// The default emitter, the paper's: the first registered.
fn default_emitter() -> String {
    crate::emitter::EMITTERS[0].name.to_string()
}

/// The σ bandit's default arms, the paper's σ values.
const DEFAULT_BANDIT_SIGMAS: [f64; 5] = [0.05, 0.1, 0.2, 0.4, 0.8];
/// The default bounds of a self-adaptive σ.
const DEFAULT_SIGMA_BOUNDS: [f64; 2] = [0.01, 1.0];
/// The most emitters a run may have, and the largest λ.
const MAX_EMITTERS: usize = 256;
const MAX_LAMBDA: usize = 10_000;
const MAX_BANDIT_ARMS: usize = 100;

fn is_default_emitter(name: &str) -> bool {
    name == default_emitter()
}

fn is_one(n: &usize) -> bool {
    *n == 1
}

fn is_default<T: Default + PartialEq>(x: &T) -> bool {
    *x == T::default()
}

fn is_default_bandit_sigmas(s: &[f64]) -> bool {
    s == DEFAULT_BANDIT_SIGMAS
}

fn is_default_sigma_bounds(b: &[f64; 2]) -> bool {
    *b == DEFAULT_SIGMA_BOUNDS
}

/// The default variation operator, the paper's: the first registered.
fn default_variation() -> String {
    crate::variation::OPERATORS[0].name.to_string()
}

/// The default parent selection, the paper's: the first registered.
fn default_selection() -> String {
    crate::selection::RULES[0].name.to_string()
}

const DEFAULT_LINE_SIGMA: f64 = 0.2;

fn is_default_variation(name: &str) -> bool {
    name == default_variation()
}

fn is_default_selection(name: &str) -> bool {
    name == default_selection()
}

fn is_default_line_sigma(sigma: &f64) -> bool {
    *sigma == DEFAULT_LINE_SIGMA
}

fn is_default_some_k(k: &SomeK) -> bool {
    *k == SomeK::default()
}

impl MapElitesSettings {
    /// Settings left out of the serialised settings (`meta.json`, `done.json`,
    /// `sweep.toml`) while they hold their defaults, so that the runs of earlier versions,
    /// which did not have them, keep their identity and seals. A sweep factor may still
    /// set them ([`factors`]).
    pub(crate) const OMITTED_WHEN_DEFAULT: [&'static str; 12] = [
        "variation",
        "selection",
        "line_sigma",
        "some_k",
        "emitter",
        "emitters",
        "cma_lambda",
        "cma_sigma0",
        "cma_selection",
        "cma_restart",
        "bandit_sigmas",
        "sigma_bounds",
    ];

    /// What a run's emitters are built from, for its `operator` at `sigma` on a genome
    /// of `layout` and a map of `cells` cells (the seed is [`crate::emitter::Scheduler`]'s).
    pub fn emitter_setup<'a>(
        &'a self,
        operator: MutationOperator,
        sigma: f64,
        layout: &'a [crate::controller::Gene],
        cells: usize,
    ) -> crate::emitter::Setup<'a> {
        crate::emitter::Setup {
            operator,
            sigma,
            layout,
            cells,
            variation: &self.variation,
            selection: &self.selection,
            line_sigma: self.line_sigma,
            some_k: self.some_k,
            cma: self.cma(),
            bandit_sigmas: &self.bandit_sigmas,
            sigma_bounds: self.sigma_bounds,
            seed: 0,
        }
    }

    /// CMA-ME's parameters.
    pub fn cma(&self) -> crate::emitter::cma_me::Parameters {
        crate::emitter::cma_me::Parameters {
            lambda: self.cma_lambda,
            sigma0: self.cma_sigma0,
            parents: self.cma_selection,
            restart: self.cma_restart,
        }
    }

    /// The emitters' parameters, their σ kept within [`SIGMA_RANGE`].
    fn validate_emitters(&self) -> Result<(), ConfigError> {
        let bad = |text: String| Err(ConfigError::Invalid(text));
        let known = crate::emitter::names();
        if !known.contains(&self.emitter.as_str()) {
            return bad(format!(
                "map_elites.emitter {:?} is unknown (known: {})",
                self.emitter,
                known.join(", ")
            ));
        }
        if !(1..=MAX_EMITTERS).contains(&self.emitters) {
            return bad(format!(
                "map_elites.emitters must be between 1 and {MAX_EMITTERS}, not {}",
                self.emitters
            ));
        }
        if let Some(l) = self.cma_lambda.filter(|l| !(2..=MAX_LAMBDA).contains(l)) {
            return bad(format!(
                "map_elites.cma_lambda must be between 2 and {MAX_LAMBDA} (CMA-ES ranks at least two candidates), not {l}"
            ));
        }
        let range = format!("[{}, {}]", SIGMA_RANGE.0, SIGMA_RANGE.1);
        if let Some(s) = self.cma_sigma0.filter(|&s| !sigma_in_range(s)) {
            return bad(format!("map_elites.cma_sigma0 must be in {range}, not {s}"));
        }
        let arms = &self.bandit_sigmas;
        if arms.is_empty() || arms.len() > MAX_BANDIT_ARMS {
            return bad(format!(
                "map_elites.bandit_sigmas must list 1 to {MAX_BANDIT_ARMS} values of σ, not {}",
                arms.len()
            ));
        }
        if let Some(s) = arms.iter().find(|&&s| !sigma_in_range(s)) {
            return bad(format!(
                "map_elites.bandit_sigmas: every σ must be in {range}, not {s}"
            ));
        }
        let [lo, hi] = self.sigma_bounds;
        if !(sigma_in_range(lo) && sigma_in_range(hi) && lo <= hi) {
            return bad(format!(
                "map_elites.sigma_bounds must be [lo, hi] with lo ≤ hi, both in {range}, not [{lo}, {hi}]"
            ));
        }
        Ok(())
    }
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
            variation: default_variation(),
            selection: default_selection(),
            line_sigma: DEFAULT_LINE_SIGMA,
            some_k: SomeK::default(),
            emitter: default_emitter(),
            emitters: 1,
            cma_lambda: None,
            cma_sigma0: None,
            cma_selection: ParentRule::default(),
            cma_restart: RestartRule::default(),
            bandit_sigmas: DEFAULT_BANDIT_SIGMAS.to_vec(),
            sigma_bounds: DEFAULT_SIGMA_BOUNDS,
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
    /// Left out while it holds its defaults (earlier runs keep their seals).
    #[serde(skip_serializing_if = "ControllerSettings::is_default")]
    pub controller: ControllerSettings,
}

impl RunSettings {
    /// Every setting within its range, with the range in the error.
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        self.validate_map_elites()?;
        self.validate_evaluation()?;
        self.validate_behaviour()
    }

    /// The map's extents, the initial σ, the budget and the initial population.
    fn validate_map_elites(&self) -> Result<(), ConfigError> {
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
            // A span of ±1e308 overflows to infinity, and the report's axes looped on it.
            if !(hi - lo <= MAX_EXTENT_SPAN
                && lo.abs() <= MAX_EXTENT_SPAN
                && hi.abs() <= MAX_EXTENT_SPAN)
            {
                return Err(ConfigError::Invalid(format!(
                    "map_elites.{name} must lie within ±{MAX_EXTENT_SPAN} with a span of at \
                     most {MAX_EXTENT_SPAN}, not [{lo}, {hi}]"
                )));
            }
        }
        check_sigma(m.initial_sigma)?;
        if m.evaluations == 0 {
            return Err(ConfigError::Invalid(
                "the evaluation budget must be at least 1".into(),
            ));
        }
        check_evaluations(m.evaluations)?;
        if m.initial_population == 0 {
            return Err(ConfigError::Invalid(
                "map_elites.initial_population must be at least 1 (MAP-Elites starts from it)"
                    .into(),
            ));
        }
        for (key, name, known) in [
            ("variation", &m.variation, crate::variation::names()),
            ("selection", &m.selection, crate::selection::names()),
        ] {
            if !known.contains(&name.as_str()) {
                return Err(ConfigError::Invalid(format!(
                    "map_elites.{key} {name:?} is unknown (known: {})",
                    known.join(", ")
                )));
            }
        }
        if !(m.line_sigma.is_finite() && (0.0..=SIGMA_RANGE.1).contains(&m.line_sigma)) {
            return Err(ConfigError::Invalid(format!(
                "map_elites.line_sigma must be in [0, {}], not {}",
                SIGMA_RANGE.1, m.line_sigma
            )));
        }
        m.validate_emitters()
    }

    /// The evaluation's period, periods, tilt limit and samples, and that a sample is a
    /// whole number of every built-in robot's time steps.
    fn validate_evaluation(&self) -> Result<(), ConfigError> {
        let e = &self.evaluation;
        if !(e.period_s.is_finite() && e.period_s > 0.0 && e.period_s <= MAX_PERIOD_S) {
            return Err(ConfigError::Invalid(format!(
                "evaluation.period_s must be positive and at most {MAX_PERIOD_S} s, not {}",
                e.period_s
            )));
        }
        for (name, n) in [
            ("pre_evaluation_periods", e.pre_evaluation_periods),
            ("evaluation_periods", e.evaluation_periods),
        ] {
            if n > MAX_PERIODS {
                return Err(ConfigError::Invalid(format!(
                    "evaluation.{name} must be at most {MAX_PERIODS}, not {n}"
                )));
            }
        }
        if !(e.tilt_limit_deg > 0.0 && e.tilt_limit_deg <= 90.0) {
            return Err(ConfigError::Invalid(format!(
                "evaluation.tilt_limit_deg must be in (0, 90] degrees from vertical, not {}",
                e.tilt_limit_deg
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
        // Every evaluation of every robot counts steps: a period must be a whole number
        // of each robot's time steps, and a sample interval too (docs/experiment.md, "Evaluation").
        for name in ROBOT_NAMES {
            // (Other robots' time steps are checked where their evaluator is made.)
            let Some(timestep_s) =
                crate::morphology::robot(name).and_then(|r| r.legged().map(|l| l.timestep_s))
            else {
                continue;
            };
            if e.steps_per_evaluation(timestep_s).is_err() {
                return Err(ConfigError::Invalid(format!(
                    "evaluation.period_s = {} s with samples_per_period = {} is not a whole \
                     number of {name}'s {} s time steps per sample",
                    e.period_s, e.samples_per_period, timestep_s
                )));
            }
        }
        Ok(())
    }

    /// The fitness's scales and weights.
    fn validate_behaviour(&self) -> Result<(), ConfigError> {
        let b = &self.behaviour;
        if !(b.height_scale_m > 0.0 && b.straight_radius_m >= 0.0) {
            return Err(ConfigError::Invalid(
                "behaviour.height_scale_m must be positive and straight_radius_m not negative"
                    .into(),
            ));
        }
        for (name, value) in [
            ("fitness_scale", b.fitness_scale),
            ("se_r_weight", b.se_r_weight),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ConfigError::Invalid(format!(
                    "behaviour.{name} must be a positive number, not {value}"
                )));
            }
        }
        Ok(())
    }

    /// Refuses a budget that ends before the initial population does, unless
    /// `allow_short_budget`: then every genome is an initial one and σ and the operator
    /// change nothing (a test or a timing may mean it; an experiment does not).
    pub(crate) fn check_budget(&self, allow_short_budget: bool) -> Result<(), ConfigError> {
        let m = &self.map_elites;
        if m.evaluations < m.initial_population && !allow_short_budget {
            return Err(ConfigError::Invalid(format!(
                "map_elites.evaluations ({}) is below map_elites.initial_population ({}): \
                 σ and the operator would change nothing; pass --allow-short-budget if \
                 that is meant",
                m.evaluations, m.initial_population
            )));
        }
        Ok(())
    }
}

/// An evaluation budget a run could use: at most [`MAX_EVALUATIONS`].
pub(crate) fn check_evaluations(evaluations: u64) -> Result<(), ConfigError> {
    if evaluations > MAX_EVALUATIONS {
        return Err(ConfigError::Invalid(format!(
            "map_elites.evaluations (--evaluations) must be at most {MAX_EVALUATIONS} \
             (about a core-day per run), not {evaluations}"
        )));
    }
    Ok(())
}

/// Which runs a sweep makes (docs/experiment.md, "The sweep") and how it is analysed
/// (docs/experiment.md, "Statistics").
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
    /// A comparison with fewer runs of a value in one of its groups is insufficient
    /// data, never significant (see [`crate::stats`], "Enough data").
    pub min_runs_per_arm: usize,
    /// The physics engine of the sweep's runs ([`gaitmap_mujoco::engine::tag`]): left out for
    /// the default engine, MuJoCo 2.2.2. A sweep fills it in from its build
    /// ([`Config::resolve_engine`]), so a folder's `sweep.toml` names its engine and a
    /// build of another engine is refused there.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine: Option<String>,
    /// Any run setting as a factor, `"section.field" = [values]` ([`factors`]): every
    /// run of the other factors is made at each value (none: the paper's four factors).
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub factors: factors::SettingFactors,
}

impl Default for SweepConfig {
    /// The paper's grid (docs/experiment.md, "The sweep").
    fn default() -> Self {
        SweepConfig {
            robots: ROBOT_NAMES
                .iter()
                .map(std::string::ToString::to_string)
                .collect(),
            sigmas: vec![0.05, 0.1, 0.2, 0.4, 0.8],
            resolutions: vec![5, 7, 9],
            mutations: MutationOperator::ALL.to_vec(),
            runs: 12,
            master_seed: 2024,
            resamples: 9_999,
            confidence: 0.99,
            analysis_seed: 1,
            min_runs_per_arm: 3,
            engine: None,
            factors: factors::SettingFactors::new(),
        }
    }
}

impl SweepConfig {
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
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
            if r > MAX_SWEEP_RESOLUTION {
                return Err(ConfigError::Invalid(format!(
                    "sweep.resolutions: {r} is beyond {MAX_SWEEP_RESOLUTION}, the finest map a sweep's report draws"
                )));
            }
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
        check_unique("robots", &self.robots, std::clone::Clone::clone)?;
        check_unique("sigmas", &self.sigmas, std::string::ToString::to_string)?;
        check_unique(
            "resolutions",
            &self.resolutions,
            std::string::ToString::to_string,
        )?;
        check_unique(
            "mutations",
            &self.mutations,
            std::string::ToString::to_string,
        )?;
        if self.runs > MAX_RUNS {
            return Err(ConfigError::Invalid(format!(
                "sweep.runs (--runs) must be at most {MAX_RUNS}, not {}",
                self.runs
            )));
        }
        if self.resamples == 0
            || self.resamples > MAX_RESAMPLES
            || !(self.confidence > 0.0 && self.confidence < 1.0)
        {
            return Err(ConfigError::Invalid(format!(
                "sweep.resamples must be in 1..={MAX_RESAMPLES} and sweep.confidence in (0, 1)"
            )));
        }
        if self.min_runs_per_arm == 0 {
            return Err(ConfigError::Invalid(
                "sweep.min_runs_per_arm must be at least 1".into(),
            ));
        }
        Ok(())
    }
}

/// A whole configuration file: the run settings and the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// `schema_version`, which a sweep folder's `sweep.toml` carries ([`crate::schema`]):
    /// checked by [`Config::from_toml`] before the rest is parsed, and no part of the
    /// configuration, so a `sweep.toml` given as `--config` is the configuration it records.
    #[serde(default, skip_serializing, rename = "schema_version")]
    file_schema: serde::de::IgnoredAny,
    pub evaluation: EvaluationConfig,
    pub behaviour: BehaviourSettings,
    pub map_elites: MapElitesSettings,
    #[serde(skip_serializing_if = "ControllerSettings::is_default")]
    pub controller: ControllerSettings,
    pub sweep: SweepConfig,
}

impl Config {
    /// Parses TOML text; `path` only names the source in errors.
    pub fn from_toml(text: &str, path: &Path) -> Result<Config, ConfigError> {
        crate::schema::check_toml(text, path)?;
        toml::from_str(text).map_err(|e| ConfigError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }

    /// Reads and parses a TOML file. The result is not yet validated (command-line
    /// overrides come first); call [`Config::validate`].
    pub fn from_file(path: &Path) -> Result<Config, ConfigError> {
        let text = crate::fsutil::read_text_bounded(path, crate::fsutil::limits::SMALL_TEXT, false)
            .map_err(|source| ConfigError::Read {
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
            controller: self.controller,
        }
    }

    /// Fills in the engine of this build when the configuration names none; refuses one
    /// that names another engine (`mujoco 2.2.2` is the default's `None`).
    pub fn resolve_engine(&mut self) -> Result<(), ConfigError> {
        use gaitmap_mujoco::engine;
        match &self.sweep.engine {
            None => self.sweep.engine = engine::tag(),
            Some(stated) if *stated == engine::describe(None) => self.sweep.engine = None,
            Some(_) => {}
        }
        self.check_engine()
    }

    /// The configuration's runs are to be made with this build's engine.
    pub(crate) fn check_engine(&self) -> Result<(), ConfigError> {
        use gaitmap_mujoco::engine;
        let build = engine::tag();
        if self.sweep.engine == build {
            return Ok(());
        }
        Err(ConfigError::OtherEngine {
            stated: engine::describe(self.sweep.engine.as_deref()),
            build: engine::describe(build.as_deref()),
        })
    }

    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        self.run_settings().validate()?;
        self.sweep.validate()?;
        self.check_plan_size()?;
        factors::check(&self.run_settings(), &self.sweep.factors)
    }

    /// The number of runs the sweep plans, counted before any plan is built: at most
    /// [`MAX_PLANNED_RUNS`].
    fn check_plan_size(&self) -> Result<(), ConfigError> {
        let s = &self.sweep;
        let runs = [
            s.robots.len(),
            s.sigmas.len(),
            s.resolutions.len(),
            s.mutations.len(),
            s.runs as usize,
        ]
        .into_iter()
        .chain(s.factors.values().map(Vec::len))
        .fold(1u128, |n, k| n.saturating_mul(k as u128));
        if runs > MAX_PLANNED_RUNS {
            return Err(ConfigError::Invalid(format!(
                "the sweep would make {runs} runs, more than the {MAX_PLANNED_RUNS} one sweep \
                 may plan: split it into several sweeps (robots × sigmas × resolutions × \
                 mutations × factor values × runs)"
            )));
        }
        Ok(())
    }

    /// [`RunSettings::check_budget`] for the settings of every combination of the setting
    /// factors' values (the settings alone when there are none).
    pub(crate) fn check_budgets(&self, allow_short_budget: bool) -> Result<(), ConfigError> {
        for values in factors::combinations(&self.sweep.factors) {
            self.settings_of(&values).check_budget(allow_short_budget)?;
        }
        Ok(())
    }

    /// The settings of a run with the setting-factor values `values` (of
    /// [`factors::combinations`]): [`Config::run_settings`] with the values put in.
    pub fn settings_of(&self, values: &factors::FactorValues) -> RunSettings {
        factors::settings_of(&self.run_settings(), &self.sweep.factors, values)
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

/// A built-in robot's name, or the path of a robot description that reads and checks
/// ([`crate::morphology::load`]).
pub(crate) fn check_robot(reference: &str) -> Result<crate::morphology::Robot, ConfigError> {
    Ok(crate::morphology::load(reference)?)
}

/// σ within [`SIGMA_RANGE`] (which a NaN is not).
fn sigma_in_range(sigma: f64) -> bool {
    (SIGMA_RANGE.0..=SIGMA_RANGE.1).contains(&sigma)
}

pub(crate) fn check_sigma(sigma: f64) -> Result<(), ConfigError> {
    if sigma_in_range(sigma) {
        Ok(())
    } else {
        Err(ConfigError::BadSigma(sigma))
    }
}

/// Each entry of a sweep list once: a repeated entry would plan the same runs twice,
/// into the same folders.
fn check_unique<T>(
    list: &'static str,
    items: &[T],
    key: impl Fn(&T) -> String,
) -> Result<(), ConfigError> {
    let mut seen = std::collections::BTreeSet::new();
    for item in items {
        let k = key(item);
        if !seen.insert(k.clone()) {
            return Err(ConfigError::Duplicate { list, value: k });
        }
    }
    Ok(())
}

pub(crate) fn check_resolution(r: u32) -> Result<(), ConfigError> {
    if (1..=MAX_RESOLUTION).contains(&r) {
        Ok(())
    } else {
        Err(ConfigError::BadResolution(r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_engine_is_the_builds_unless_the_configuration_names_another() {
        use gaitmap_mujoco::engine::{describe, tag};
        let mut c = Config::default();
        c.resolve_engine().unwrap();
        assert_eq!(c.sweep.engine, tag());
        // The default engine named is the default engine left out.
        c.sweep.engine = Some(describe(None));
        assert_eq!(c.resolve_engine().is_ok(), tag().is_none());
        c.sweep.engine = Some("mujoco 9.9.9".into());
        let e = c.resolve_engine().unwrap_err().to_string();
        assert!(
            e.contains("mujoco 9.9.9") && e.contains(&describe(tag().as_deref())),
            "{e}"
        );
        assert!(!e.contains('\n'));
        // Written only when it is not the default.
        let mut c = Config::default();
        assert!(!c.to_toml().contains("engine"));
        c.sweep.engine = Some("mujoco 4.2.0".into());
        assert!(c.to_toml().contains("engine = \"mujoco 4.2.0\""));
    }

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
    fn a_schema_version_says_how_the_file_is_written_not_what_it_configures() {
        let text = "[sweep]\nruns = 2\n";
        let before = Config::from_toml(text, Path::new("old/sweep.toml")).unwrap();
        let versioned = format!("schema_version = 1\n\n{text}");
        let now = Config::from_toml(&versioned, Path::new("new/sweep.toml")).unwrap();
        assert_eq!(now, before);
        assert!(!now.to_toml().contains("schema_version"));
        let newer = format!("schema_version = 2\n\n{text}[sweep.unknown_table]\n");
        let e = Config::from_toml(&newer, Path::new("future/sweep.toml")).unwrap_err();
        assert!(matches!(e, ConfigError::Schema(_)), "{e}");
        let msg = e.to_string();
        assert!(
            msg.starts_with("future/sweep.toml has schema_version 2, newer than the 1"),
            "{msg}"
        );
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

    /// The error of `c` (which must be invalid) names `needle`, on one line.
    fn refused(c: &Config, needle: &str) {
        let msg = c.validate().expect_err(needle).to_string();
        assert!(msg.contains(needle), "{msg} lacks {needle}");
        assert!(!msg.contains('\n'), "{msg}");
    }

    /// The emitters' parameters: each bad value refused on one line naming its key, from
    /// the file as from a sweep factor; their defaults left out of the written settings.
    #[test]
    fn bad_emitter_parameters_are_named_on_one_line() {
        for (text, needle) in [
            (
                "emitter = \"novelty\"",
                "map_elites.emitter \"novelty\" is unknown (known: paper, cma-me",
            ),
            (
                "emitters = 0",
                "map_elites.emitters must be between 1 and 256, not 0",
            ),
            (
                "cma_lambda = 1",
                "map_elites.cma_lambda must be between 2 and 10000 (CMA-ES ranks at least two candidates), not 1",
            ),
            ("cma_lambda = -3", "cma_lambda"),
            ("cma_lambda = 2.5", "cma_lambda"),
            (
                "cma_sigma0 = 0.0",
                "map_elites.cma_sigma0 must be in [0.0001, 10], not 0",
            ),
            ("cma_selection = \"best\"", "cma_selection"),
            ("cma_restart = \"never\"", "cma_restart"),
            (
                "bandit_sigmas = []",
                "map_elites.bandit_sigmas must list 1 to 100 values of σ, not 0",
            ),
            (
                "bandit_sigmas = [0.1, -0.2]",
                "map_elites.bandit_sigmas: every σ must be in [0.0001, 10], not -0.2",
            ),
            ("bandit_sigmas = [0.1, 0]", "bandit_sigmas"),
            (
                "sigma_bounds = [0.5, 0.1]",
                "map_elites.sigma_bounds must be [lo, hi] with lo ≤ hi",
            ),
            ("sigma_bounds = [0, 1]", "map_elites.sigma_bounds"),
            ("sigma_bounds = [0.1]", "sigma_bounds"),
        ] {
            let file = format!("[map_elites]\n{text}\n");
            let msg = match Config::from_toml(&file, Path::new("x.toml")) {
                Ok(c) => c.validate().expect_err(text).to_string(),
                Err(e) => e.to_string(),
            };
            assert!(msg.contains(needle), "{text}: {msg}");
            assert!(!msg.contains('\n'), "{msg}");
        }
        let c = Config::from_toml(
            "[map_elites]\nemitter = \"cma-me\"\ncma_lambda = 8\ncma_selection = \"mu\"\n",
            Path::new("x.toml"),
        )
        .unwrap();
        c.validate().unwrap();
        assert_eq!(c.map_elites.cma().lambda, Some(8));
        assert!(c.to_toml().contains("cma_selection = \"mu\""));
        let plain = Config::default().to_toml();
        for key in ["emitter", "cma_", "bandit", "sigma_bounds"] {
            assert!(!plain.contains(key), "{key} in {plain}");
        }
    }

    #[test]
    fn duplicate_list_entries_are_refused() {
        let mut c = Config::default();
        c.sweep.robots = vec!["robot2".into(), "robot2".into()];
        refused(&c, "sweep.robots lists robot2 twice");
        let mut c = Config::default();
        c.sweep.sigmas = vec![0.1, 0.4, 0.10];
        refused(&c, "sweep.sigmas lists 0.1 twice");
        let mut c = Config::default();
        c.sweep.resolutions = vec![5, 7, 5];
        refused(&c, "sweep.resolutions lists 5 twice");
        let mut c = Config::default();
        c.sweep.mutations = vec![MutationOperator::SomeSoft, MutationOperator::SomeSoft];
        refused(&c, "sweep.mutations lists some-soft twice");
    }

    #[test]
    fn counts_are_bounded_by_what_a_run_could_use() {
        let mut c = Config::default();
        c.map_elites.evaluations = u64::MAX;
        refused(&c, "at most 10000000");
        c.map_elites.evaluations = MAX_EVALUATIONS;
        c.validate().unwrap();
        let mut c = Config::default();
        c.sweep.resolutions = vec![u32::MAX];
        refused(&c, "resolution");
        let mut c = Config::default();
        c.sweep.runs = u32::MAX;
        refused(&c, "sweep.runs");
        let mut c = Config::default();
        c.sweep.resamples = usize::MAX;
        refused(&c, "sweep.resamples");
        let mut c = Config::default();
        c.evaluation.evaluation_periods = u32::MAX;
        refused(&c, "evaluation.evaluation_periods");
    }

    #[test]
    fn values_outside_their_meaning_are_refused() {
        for tilt in [0.0, -5.0, 90.5, 200.0, f64::NAN] {
            let mut c = Config::default();
            c.evaluation.tilt_limit_deg = tilt;
            refused(&c, "tilt_limit_deg");
        }
        let mut c = Config::default();
        c.evaluation.tilt_limit_deg = 90.0;
        c.validate().unwrap();
        let mut c = Config::default();
        c.behaviour.fitness_scale = -5.0;
        refused(&c, "behaviour.fitness_scale");
        let mut c = Config::default();
        c.map_elites.initial_population = 0;
        refused(&c, "initial_population");
        let mut c = Config::default();
        c.sweep.min_runs_per_arm = 0;
        refused(&c, "min_runs_per_arm");
    }

    #[test]
    fn a_period_of_fractional_time_steps_is_refused_before_any_run() {
        let mut c = Config::default();
        c.evaluation.period_s = 1.003;
        refused(&c, "evaluation.period_s = 1.003 s");
        // 0.5 s is 64 steps, 16 per sample: fine.
        c.evaluation.period_s = 0.5;
        c.validate().unwrap();
        // 1 s is 128 steps, not a multiple of 3 samples.
        c.evaluation.period_s = 1.0;
        c.evaluation.samples_per_period = 3;
        refused(&c, "samples_per_period = 3");
    }

    #[test]
    fn a_budget_below_the_initial_population_needs_permission() {
        let mut c = Config::default();
        c.map_elites.evaluations = 60;
        c.validate().unwrap();
        let settings = c.run_settings();
        let msg = settings.check_budget(false).unwrap_err().to_string();
        assert!(msg.contains("evaluations (60)") && msg.contains("--allow-short-budget"));
        settings.check_budget(true).unwrap();
        c.map_elites.evaluations = 100;
        c.run_settings().check_budget(false).unwrap();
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
