//! What a robot can reach, measured before a sweep: a few MAP-Elites runs on a fine grid
//! over twice the configured map's extents, and the envelope of the descriptors their
//! elites reached, how much of the configured map that covers at the sweep's resolutions,
//! and how often the robot tipped over or went unstable.
//!
//! The runs are ordinary [`crate::run::map_elites`] runs (the same evaluation protocol,
//! operators, budget rules and tilted early stop), only on another grid; their seeds come
//! from the master seed and `probe/<robot>/run=<i>`. This module measures; it writes no
//! files and prints nothing (progress goes to a callback).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::archive::{Archive, Grid};
use crate::config::{ConfigError, RunSettings, check_sigma};
use crate::controller::genome_layout;
use crate::evaluation::Evaluator;
use crate::identity::{RunSpec, StopReason, derive_seed};
use crate::morphology::Robot;
use crate::mutation::{MutationOperator, SomeK};
use crate::run::{RunError, grid_at, map_elites};
use crate::stats::median;
use crate::variation::gaussian::GaussianMutation;
use gaitmap_mujoco::Model;

/// What to probe with.
#[derive(Debug, Clone)]
pub struct ProbeOptions {
    pub runs: u32,
    /// Evaluation budget of each run.
    pub evaluations: u64,
    pub sigma: f64,
    pub mutation: MutationOperator,
    /// The fine grid's resolution (over twice the configured extents).
    pub resolution: u32,
    /// The sweep resolutions at which the configured map's coverage is reported.
    pub map_resolutions: Vec<u32>,
    pub threads: usize,
    pub master_seed: u64,
    /// Elites of each run re-evaluated for the noise and step measures (0: none).
    pub noise_elites: usize,
    /// Re-evaluations of each of them, each from another starting state.
    pub noise_repeats: usize,
    /// The σ whose one-mutation steps are measured, with each of `step_mutations`.
    pub step_sigmas: Vec<f64>,
    /// The operators whose steps are measured (e.g. all-hard and some-hard, to see how
    /// far one mutation of every gene moves a gait against one of about one gene).
    pub step_mutations: Vec<MutationOperator>,
}

impl Default for ProbeOptions {
    fn default() -> Self {
        ProbeOptions {
            runs: 2,
            evaluations: 5_000,
            sigma: 0.4,
            mutation: MutationOperator::AllHard,
            resolution: 40,
            map_resolutions: vec![5, 7, 9],
            threads: 1,
            master_seed: 2024,
            noise_elites: 8,
            noise_repeats: 4,
            step_sigmas: vec![0.05, 0.2, 0.8],
            step_mutations: vec![MutationOperator::AllHard],
        }
    }
}

/// [lo, hi] of one descriptor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    fn empty() -> Range {
        Range {
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
    fn include(&mut self, x: f64) {
        self.min = self.min.min(x);
        self.max = self.max.max(x);
    }
}

/// The fraction of the configured map's r × r cells that hold at least one elite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reach {
    pub resolution: u32,
    /// Over the union of all runs' elites.
    pub union: f64,
    /// Median over the runs, each run's elites alone.
    pub median_run: f64,
}

/// How far one mutation with `mutation` at `sigma` moves a gait: the median over
/// re-evaluated elites and mutants of |Δb_T| (rad/s) and |Δb_F| (m/s) from the elite's
/// mean descriptors, and the share of mutants that land in another cell of the configured
/// map than that mean (at each of the report's resolutions). The median tells how far a
/// step goes; the share, how often one leaves its cell, which is what fills a map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MutationStep {
    pub mutation: MutationOperator,
    pub sigma: f64,
    pub turn_rate: f64,
    pub forward_speed: f64,
    pub leaves_cell: Vec<CellShare>,
}

/// A share of mutants at one map resolution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CellShare {
    pub resolution: u32,
    pub share: f64,
}

/// How noisy and how sensitive the descriptors are (issue: calibrating on the paper's
/// boxes). Noise: the standard deviation of b_T and b_F over re-evaluations of one elite,
/// each from the state another elite left (the continuing simulation of docs/experiment.md,
/// "Evaluation"), median over the elites. Steps: [`MutationStep`] for each measured σ.
/// Noise alone fills neighbouring cells at any σ; steps much wider than a cell skip over
/// cells.
///
/// Fitness is noisy the same way, and a cell keeps its best evaluation, so an elite's
/// stored fitness is partly luck: `fitness_excess` is the stored fitness minus the mean of
/// its re-evaluations (median over the elites). A map's precision carries that excess.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    pub elites: usize,
    pub repeats: usize,
    pub noise_turn_rate: f64,
    pub noise_forward_speed: f64,
    /// Standard deviation of fitness over re-evaluations of one elite (median).
    pub noise_fitness: f64,
    /// Stored fitness minus the mean re-evaluated fitness (median over the elites).
    pub fitness_excess: f64,
    pub steps: Vec<MutationStep>,
}

/// One probe run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeRun {
    pub seed: u64,
    pub evaluations: u64,
    pub stop_reason: StopReason,
    pub tilted_evaluations: u64,
    pub unstable_evaluations: u64,
    /// Elites on the fine grid.
    pub elites: usize,
    /// Precision of the fine map (mean fitness of its elites).
    pub precision: f64,
    pub turn_rate: Range,
    pub forward_speed: Range,
}

/// What [`probe`] found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProbeReport {
    pub robot: String,
    pub sigma: f64,
    pub mutation: MutationOperator,
    pub evaluations_per_run: u64,
    pub initial_population: u64,
    pub fine_resolution: u32,
    /// The configured map's extents.
    pub turn_rate_extent: [f64; 2],
    pub forward_speed_extent: [f64; 2],
    /// Envelope of all runs' elites, rad/s and m/s.
    pub turn_rate: Range,
    pub forward_speed: Range,
    pub reach: Vec<Reach>,
    /// The configured map's cells reached by the initial population alone (the first
    /// `initial_population` evaluations, unstable ones left out).
    pub initial_reach: Vec<Reach>,
    /// Descriptor noise and mutation steps (None when `noise_elites` is 0).
    pub sensitivity: Option<Sensitivity>,
    /// Runs that ended by the tilted rule.
    pub tilted_stops: u32,
    /// Tilted evaluations per 1 000 evaluations, all runs together.
    pub tilted_per_1000: f64,
    /// Evaluations MuJoCo found unstable (BADQACC), all runs together.
    pub unstable_evaluations: u64,
    /// Median over the runs of the fine map's precision.
    pub median_precision: f64,
    /// Extents that would hold the envelope: turn rate symmetric, rounded out to 0.25 rad/s;
    /// forward speed rounded out to 0.05 m/s.
    pub suggested_turn_rate_extent: [f64; 2],
    pub suggested_forward_speed_extent: [f64; 2],
    pub runs: Vec<ProbeRun>,
}

/// A progress event: `run` (0-based) finished its `evaluation`-th evaluation.
#[derive(Debug, Clone, Copy)]
pub struct ProbeProgress {
    pub evaluations_done: u64,
    pub evaluations_total: u64,
}

/// Doubles an extent about its centre.
fn widened([lo, hi]: [f64; 2]) -> [f64; 2] {
    let (c, h) = (0.5 * (lo + hi), hi - lo);
    [c - h, c + h]
}

/// `x` rounded away from the middle to a multiple of `step` (a unit fraction: 0.25, 0.05).
fn round_out(x: f64, step: f64, up: bool) -> f64 {
    let r = if up {
        (x / step - 1e-9).ceil()
    } else {
        (x / step + 1e-9).floor()
    };
    // Dividing by the whole number of steps per unit gives the nearest double to the
    // rounded value (0.7, not 14 × 0.05 = 0.7000000000000001).
    r / step.recip().round()
}

/// Cells of the configured r × r map that the elites fall in.
fn reached_cells<'a>(
    elites: impl Iterator<Item = (f64, f64)> + 'a,
    settings: &RunSettings,
    r: u32,
) -> usize {
    let grid = grid_at(settings, r as usize);
    let mut seen = vec![false; grid.cells()];
    for cell in elites.filter_map(|(t, f)| grid.cell(t, f)) {
        seen[cell] = true;
    }
    seen.iter().filter(|&&s| s).count()
}

/// What one probe run yields.
struct RunResult {
    run: ProbeRun,
    archive: Archive,
    /// Descriptors of the initial population's stable evaluations.
    initial: Vec<(f64, f64)>,
    samples: Vec<ElitePerturbation>,
}

/// One re-evaluated elite: its descriptors' spread and mean, and its mutants' descriptors.
struct ElitePerturbation {
    noise_turn_rate: f64,
    noise_forward_speed: f64,
    noise_fitness: f64,
    /// Stored fitness minus the mean of its re-evaluations.
    fitness_excess: f64,
    /// The mean (b_T, b_F) of its re-evaluations.
    mean: (f64, f64),
    /// Per (operator, σ) of [`step_plan`]: (b_T, b_F) of each mutant.
    steps: Vec<Vec<(f64, f64)>>,
}

/// The (operator, σ) pairs whose steps are measured, operators outermost.
fn step_plan(options: &ProbeOptions) -> Vec<(MutationOperator, f64)> {
    options
        .step_mutations
        .iter()
        .flat_map(|&m| options.step_sigmas.iter().map(move |&s| (m, s)))
        .collect()
}

/// Whether `point` lies in another cell of `grid` than `centre`.
fn leaves_cell(centre: (f64, f64), point: (f64, f64), grid: &Grid) -> bool {
    grid.cell(centre.0, centre.1) != grid.cell(point.0, point.1)
}

fn sample_sd(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// Re-evaluates up to `noise_elites` elites of `archive` (evenly spaced over its cells)
/// `noise_repeats` times each, every time right after another elite chosen at random (so
/// from another starting state), then evaluates `noise_repeats` mutants of it per step
/// operator and σ. Unstable evaluations are left out.
fn measure_sensitivity(
    robot: &Robot,
    evaluator: &mut Evaluator,
    archive: &Archive,
    options: &ProbeOptions,
    some_k: SomeK,
    rng: &mut Pcg64,
) -> Result<Vec<ElitePerturbation>, RunError> {
    let filled = archive.filled();
    let (count, repeats) = (options.noise_elites.min(filled), options.noise_repeats);
    if count == 0 || repeats < 2 {
        return Ok(Vec::new());
    }
    let layout = genome_layout(robot);
    let mutators = step_plan(options)
        .into_iter()
        .map(|(m, s)| GaussianMutation::new(m, s, some_k, &layout))
        .collect::<Result<Vec<_>, _>>()?;
    let mut child = Vec::with_capacity(layout.len());
    let mut out = Vec::with_capacity(count);
    for k in 0..count {
        let elite = archive
            .nth_elite(k * filled / count)
            .expect("index < filled");
        let (mut turn, mut forward, mut fitness) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..repeats {
            let other = archive
                .nth_elite(rng.random_range(0..filled))
                .expect("index < filled");
            evaluator.evaluate(&other.genome)?;
            let e = evaluator.evaluate(&elite.genome)?;
            if !e.unstable {
                turn.push(e.behaviour.turn_rate);
                forward.push(e.behaviour.forward_speed);
                fitness.push(e.behaviour.fitness);
            }
        }
        if turn.len() < 2 {
            continue;
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let (t0, f0) = (mean(&turn), mean(&forward));
        let mut steps = Vec::with_capacity(mutators.len());
        for mutator in &mutators {
            let mut moved = Vec::with_capacity(repeats);
            for _ in 0..repeats {
                mutator.mutate(&elite.genome, &mut child, rng)?;
                let e = evaluator.evaluate(&child)?;
                if !e.unstable {
                    moved.push((e.behaviour.turn_rate, e.behaviour.forward_speed));
                }
            }
            steps.push(moved);
        }
        out.push(ElitePerturbation {
            noise_turn_rate: sample_sd(&turn),
            noise_forward_speed: sample_sd(&forward),
            noise_fitness: sample_sd(&fitness),
            fitness_excess: elite.fitness - mean(&fitness),
            mean: (t0, f0),
            steps,
        });
    }
    Ok(out)
}

/// Medians over all runs' re-evaluated elites (None when there are none).
fn summarise_sensitivity(
    options: &ProbeOptions,
    settings: &RunSettings,
    samples: Vec<&ElitePerturbation>,
) -> Option<Sensitivity> {
    if samples.is_empty() {
        return None;
    }
    let steps = step_plan(options)
        .into_iter()
        .enumerate()
        .map(|(i, (mutation, sigma))| {
            // (elite's mean, mutant) of every mutant of this operator and σ.
            let moved: Vec<((f64, f64), (f64, f64))> = samples
                .iter()
                .flat_map(|s| s.steps[i].iter().map(|&m| (s.mean, m)))
                .collect();
            let leaves_cell = options
                .map_resolutions
                .iter()
                .map(|&r| {
                    let grid = grid_at(settings, r as usize);
                    let left = moved.iter().filter(|&&(c, m)| leaves_cell(c, m, &grid));
                    CellShare {
                        resolution: r,
                        share: left.count() as f64 / moved.len().max(1) as f64,
                    }
                })
                .collect();
            MutationStep {
                mutation,
                sigma,
                turn_rate: median(moved.iter().map(|(c, m)| (m.0 - c.0).abs()).collect()),
                forward_speed: median(moved.iter().map(|(c, m)| (m.1 - c.1).abs()).collect()),
                leaves_cell,
            }
        })
        .collect();
    Some(Sensitivity {
        elites: samples.len(),
        repeats: options.noise_repeats,
        noise_turn_rate: median(samples.iter().map(|s| s.noise_turn_rate).collect()),
        noise_forward_speed: median(samples.iter().map(|s| s.noise_forward_speed).collect()),
        noise_fitness: median(samples.iter().map(|s| s.noise_fitness).collect()),
        fitness_excess: median(samples.iter().map(|s| s.fitness_excess).collect()),
        steps,
    })
}

/// Probes `robot` with `options.runs` MAP-Elites runs in parallel on `options.threads`
/// threads. `progress` sees the evaluation count of all runs together, from any thread.
pub fn probe(
    robot: &Robot,
    model: Arc<Model>,
    settings: &RunSettings,
    options: &ProbeOptions,
    progress: &(dyn Fn(ProbeProgress) + Sync),
) -> Result<ProbeReport, RunError> {
    check_sigma(options.sigma)?;
    for &s in &options.step_sigmas {
        check_sigma(s)?;
    }
    if options.runs == 0 || options.resolution == 0 || options.threads == 0 {
        return Err(ConfigError::Invalid(
            "a probe needs at least one run, thread and cell (runs, threads, resolution ≥ 1)"
                .into(),
        )
        .into());
    }
    let mut fine = settings.clone();
    fine.map_elites.evaluations = options.evaluations;
    fine.map_elites.turn_rate_extent = widened(settings.map_elites.turn_rate_extent);
    fine.map_elites.forward_speed_extent = widened(settings.map_elites.forward_speed_extent);
    fine.validate()?;

    let runs = ProbeRuns {
        robot,
        model,
        fine,
        options,
        done: AtomicU64::new(0),
        total: options.evaluations * u64::from(options.runs),
        progress,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| {
            ConfigError::Invalid(format!("cannot start {} threads: {e}", options.threads))
        })?;
    let results: Vec<RunResult> = pool.install(|| {
        (0..options.runs)
            .into_par_iter()
            .map(|i| runs.one(i))
            .collect::<Result<_, _>>()
    })?;
    Ok(report(robot, settings, options, results))
}

/// What every run of one probe shares.
struct ProbeRuns<'a> {
    robot: &'a Robot,
    model: Arc<Model>,
    /// The sweep's settings on the fine, widened grid.
    fine: RunSettings,
    options: &'a ProbeOptions,
    /// Evaluations done by all runs together, of `total`.
    done: AtomicU64,
    total: u64,
    progress: &'a (dyn Fn(ProbeProgress) + Sync),
}

impl ProbeRuns<'_> {
    /// Run `i`: an ordinary MAP-Elites run on the fine grid, what its initial genomes
    /// reached, and its elites' noise and mutation steps.
    fn one(&self, i: u32) -> Result<RunResult, RunError> {
        let (robot, options, fine) = (self.robot, self.options, &self.fine);
        let spec = RunSpec {
            factors: Default::default(),
            robot: robot.name.clone(),
            robot_hash: robot.source.hash.clone(),
            resolution: options.resolution,
            sigma: options.sigma,
            mutation: options.mutation,
            run: i,
            seed: derive_seed(
                options.master_seed,
                &format!("probe/{}/run={i}", robot.seed_key()),
            ),
            engine: gaitmap_mujoco::engine::tag(),
        };
        let mut evaluator = Evaluator::new(
            robot,
            self.model.clone(),
            fine.evaluation,
            fine.behaviour.behaviour_config(&fine.evaluation),
            fine.controller.phase_unit,
        )?;
        let mut tilted = 0u64;
        let mut initial = Vec::new();
        let outcome = map_elites(&spec, fine, robot, &mut evaluator, |step| {
            tilted += u64::from(step.result.tilted);
            if step.evaluation <= fine.map_elites.initial_population && !step.result.unstable {
                let b = &step.result.behaviour;
                initial.push((b.turn_rate, b.forward_speed));
            }
            self.count_one();
            Ok(())
        })?;
        let (mut turn_rate, mut forward_speed) = (Range::empty(), Range::empty());
        for (_, e) in outcome.archive.elites() {
            turn_rate.include(e.turn_rate);
            forward_speed.include(e.forward_speed);
        }
        let run = ProbeRun {
            seed: spec.seed,
            evaluations: outcome.evaluations,
            stop_reason: outcome.stop_reason,
            tilted_evaluations: tilted,
            unstable_evaluations: outcome.unstable_evaluations,
            elites: outcome.archive.filled(),
            precision: outcome.measures.precision,
            turn_rate,
            forward_speed,
        };
        let mut rng = Pcg64::seed_from_u64(derive_seed(
            options.master_seed,
            &format!("probe/{}/run={i}/sensitivity", robot.seed_key()),
        ));
        let samples = measure_sensitivity(
            robot,
            &mut evaluator,
            &outcome.archive,
            options,
            self.fine.map_elites.some_k,
            &mut rng,
        )?;
        Ok(RunResult {
            run,
            archive: outcome.archive,
            initial,
            samples,
        })
    }

    /// Counts one evaluation, and tells `progress` every 50 and at the end.
    fn count_one(&self) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if n.is_multiple_of(50) || n == self.total {
            (self.progress)(ProbeProgress {
                evaluations_done: n,
                evaluations_total: self.total,
            });
        }
    }
}

/// The fraction of the map's cells at each of `options.map_resolutions` that the points
/// of all runs together, and of the median run, fall in.
fn reach_of(
    options: &ProbeOptions,
    settings: &RunSettings,
    runs: &[Vec<(f64, f64)>],
) -> Vec<Reach> {
    options
        .map_resolutions
        .iter()
        .map(|&r| {
            let cells = f64::from(r * r);
            Reach {
                resolution: r,
                union: reached_cells(runs.iter().flatten().copied(), settings, r) as f64 / cells,
                median_run: median(
                    runs.iter()
                        .map(|p| reached_cells(p.iter().copied(), settings, r) as f64 / cells)
                        .collect(),
                ),
            }
        })
        .collect()
}

/// The probe's report from its runs' results.
fn report(
    robot: &Robot,
    settings: &RunSettings,
    options: &ProbeOptions,
    results: Vec<RunResult>,
) -> ProbeReport {
    let initial: Vec<Vec<(f64, f64)>> = results.iter().map(|r| r.initial.clone()).collect();
    let elites: Vec<Vec<(f64, f64)>> = results
        .iter()
        .map(|r| {
            r.archive
                .elites()
                .map(|(_, e)| (e.turn_rate, e.forward_speed))
                .collect()
        })
        .collect();
    let sensitivity = summarise_sensitivity(
        options,
        settings,
        results.iter().flat_map(|r| r.samples.iter()).collect(),
    );
    let runs: Vec<ProbeRun> = results.into_iter().map(|r| r.run).collect();
    let (mut turn_rate, mut forward_speed) = (Range::empty(), Range::empty());
    for run in &runs {
        turn_rate.include(run.turn_rate.min);
        turn_rate.include(run.turn_rate.max);
        forward_speed.include(run.forward_speed.min);
        forward_speed.include(run.forward_speed.max);
    }
    let evaluations: u64 = runs.iter().map(|r| r.evaluations).sum();
    let tilted: u64 = runs.iter().map(|r| r.tilted_evaluations).sum();
    let turn = round_out(turn_rate.min.abs().max(turn_rate.max.abs()), 0.25, true);
    ProbeReport {
        robot: robot.name.clone(),
        sigma: options.sigma,
        mutation: options.mutation,
        evaluations_per_run: options.evaluations,
        initial_population: settings.map_elites.initial_population,
        fine_resolution: options.resolution,
        turn_rate_extent: settings.map_elites.turn_rate_extent,
        forward_speed_extent: settings.map_elites.forward_speed_extent,
        turn_rate,
        forward_speed,
        reach: reach_of(options, settings, &elites),
        initial_reach: reach_of(options, settings, &initial),
        sensitivity,
        tilted_stops: runs
            .iter()
            .filter(|r| r.stop_reason == StopReason::Tilted)
            .count() as u32,
        tilted_per_1000: 1000.0 * tilted as f64 / evaluations.max(1) as f64,
        unstable_evaluations: runs.iter().map(|r| r.unstable_evaluations).sum(),
        median_precision: median(runs.iter().map(|r| r.precision).collect()),
        suggested_turn_rate_extent: [-turn, turn],
        suggested_forward_speed_extent: [
            round_out(forward_speed.min, 0.05, false),
            round_out(forward_speed.max, 0.05, true),
        ],
        runs,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers() {
        assert_eq!(widened([-3.0, 3.0]), [-6.0, 6.0]);
        // Printed as the configuration would be written, without binary noise.
        assert_eq!(round_out(-0.69, 0.05, false).to_string(), "-0.7");
        assert_eq!(round_out(0.801, 0.05, true).to_string(), "0.85");
        assert_eq!(round_out(2.01, 0.25, true).to_string(), "2.25");
        assert_eq!(widened([0.0, 1.0]), [-0.5, 1.5]);
        assert_eq!(round_out(0.52, 0.05, true), 0.55);
        assert!((round_out(-0.31, 0.05, false) + 0.35).abs() < 1e-12);
        assert!((round_out(0.5, 0.05, true) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn reached_cells_count_distinct_cells_of_the_configured_map() {
        let settings = RunSettings::default();
        // Three elites in two cells of the 5×5 map, one beyond the extents (edge cell).
        let elites = [(0.0, 0.0), (0.1, 0.05), (9.0, -2.0)];
        assert_eq!(reached_cells(elites.iter().copied(), &settings, 5), 2);
        assert_eq!(reached_cells(elites.iter().copied(), &settings, 1), 1);
    }

    #[test]
    fn a_mutant_leaves_its_cell_when_either_descriptor_crosses_an_edge() {
        // 5 × 5 over ±3 rad/s × ±0.75 m/s: cells 1.2 rad/s by 0.3 m/s, the middle one
        // [-0.6, 0.6) × [-0.15, 0.15).
        let settings = RunSettings::default();
        let (five, nine) = (grid_at(&settings, 5), grid_at(&settings, 9));
        let centre = (0.0, 0.0);
        assert!(!leaves_cell(centre, (0.59, 0.149), &five));
        assert!(leaves_cell(centre, (0.61, 0.0), &five));
        assert!(leaves_cell(centre, (0.0, -0.151), &five));
        // At 9 × 9 the middle cell is [-1/3, 1/3) rad/s: 0.59 rad/s is in the next.
        assert!(leaves_cell(centre, (0.59, 0.0), &nine));
        // Beyond the extents is the edge cell, as in the archive.
        assert!(!leaves_cell((2.9, 0.0), (40.0, 0.0), &five));
    }
}
