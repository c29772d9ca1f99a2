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

use crate::archive::{Archive, cell_index};
use crate::config::{ConfigError, RunSettings, check_sigma};
use crate::evaluation::Evaluator;
use crate::identity::{RunSpec, StopReason, derive_seed};
use crate::morphology::Robot;
use crate::mutation::MutationOperator;
use crate::run::{RunError, map_elites};
use crate::sim::Model;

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
    pub fine_resolution: u32,
    /// The configured map's extents.
    pub turn_rate_extent: [f64; 2],
    pub forward_speed_extent: [f64; 2],
    /// Envelope of all runs' elites, rad/s and m/s.
    pub turn_rate: Range,
    pub forward_speed: Range,
    pub reach: Vec<Reach>,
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

fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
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
    let me = &settings.map_elites;
    let mut seen = vec![false; (r * r) as usize];
    for (t, f) in elites {
        if let (Some(i), Some(j)) = (
            cell_index(t, me.turn_rate_extent, r as usize),
            cell_index(f, me.forward_speed_extent, r as usize),
        ) {
            seen[i * r as usize + j] = true;
        }
    }
    seen.iter().filter(|&&s| s).count()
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

    let done = AtomicU64::new(0);
    let total = options.evaluations * u64::from(options.runs);
    let one_run = |i: u32| -> Result<(ProbeRun, Archive), RunError> {
        let spec = RunSpec {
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
        };
        let mut evaluator = Evaluator::new(
            robot,
            model.clone(),
            fine.evaluation,
            fine.behaviour.behaviour_config(&fine.evaluation),
        )?;
        let mut tilted = 0u64;
        let outcome = map_elites(&spec, &fine, robot, &mut evaluator, |step| {
            tilted += u64::from(step.result.tilted);
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if n.is_multiple_of(50) || n == total {
                progress(ProbeProgress {
                    evaluations_done: n,
                    evaluations_total: total,
                });
            }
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
            elites: outcome.measures.filled,
            precision: outcome.measures.precision,
            turn_rate,
            forward_speed,
        };
        Ok((run, outcome.archive))
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| {
            ConfigError::Invalid(format!("cannot start {} threads: {e}", options.threads))
        })?;
    let results: Vec<(ProbeRun, Archive)> = pool.install(|| {
        (0..options.runs)
            .into_par_iter()
            .map(one_run)
            .collect::<Result<_, _>>()
    })?;

    let (mut turn_rate, mut forward_speed) = (Range::empty(), Range::empty());
    for (run, _) in &results {
        turn_rate.include(run.turn_rate.min);
        turn_rate.include(run.turn_rate.max);
        forward_speed.include(run.forward_speed.min);
        forward_speed.include(run.forward_speed.max);
    }
    let points = |a: &Archive| -> Vec<(f64, f64)> {
        a.elites()
            .map(|(_, e)| (e.turn_rate, e.forward_speed))
            .collect()
    };
    let all: Vec<(f64, f64)> = results.iter().flat_map(|(_, a)| points(a)).collect();
    let reach = options
        .map_resolutions
        .iter()
        .map(|&r| {
            let cells = f64::from(r * r);
            Reach {
                resolution: r,
                union: reached_cells(all.iter().copied(), settings, r) as f64 / cells,
                median_run: median(
                    results
                        .iter()
                        .map(|(_, a)| {
                            reached_cells(points(a).into_iter(), settings, r) as f64 / cells
                        })
                        .collect(),
                ),
            }
        })
        .collect();
    let evaluations: u64 = results.iter().map(|(r, _)| r.evaluations).sum();
    let tilted: u64 = results.iter().map(|(r, _)| r.tilted_evaluations).sum();
    let turn = round_out(turn_rate.min.abs().max(turn_rate.max.abs()), 0.25, true);
    let runs: Vec<ProbeRun> = results.into_iter().map(|(r, _)| r).collect();
    Ok(ProbeReport {
        robot: robot.name.to_string(),
        sigma: options.sigma,
        mutation: options.mutation,
        evaluations_per_run: options.evaluations,
        fine_resolution: options.resolution,
        turn_rate_extent: settings.map_elites.turn_rate_extent,
        forward_speed_extent: settings.map_elites.forward_speed_extent,
        turn_rate,
        forward_speed,
        reach,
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
    })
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
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
    }

    #[test]
    fn reached_cells_count_distinct_cells_of_the_configured_map() {
        let settings = RunSettings::default();
        // Three elites in two cells of the 5×5 map, one beyond the extents (edge cell).
        let elites = [(0.0, 0.0), (0.1, 0.05), (9.0, -2.0)];
        assert_eq!(reached_cells(elites.iter().copied(), &settings, 5), 2);
        assert_eq!(reached_cells(elites.iter().copied(), &settings, 1), 1);
    }
}
