//! The sweep of SPEC §6: every combination of robot × σ × resolution × mutation operator,
//! several runs each, in parallel, resumable, with the statistics of SPEC §7 at the end.
//!
//! The run folders are the unit of truth: a run is finished when its folder's
//! completion marker is valid ([`crate::logs::Done::read_valid`]); `summary.csv` is
//! rebuilt from the markers in plan order, so it depends neither on the thread count nor
//! on the order runs finish. This module schedules runs and concludes a sweep; which runs
//! there are is [`plan`]'s business, the loop itself is [`crate::run`]'s, and what is
//! printed is the command's (it sees [`SweepEvent`]s).

mod cost;
mod plan;
mod render;
mod shard;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

pub use cost::{MEASURED_STEPS_PER_S, Projection, duration, projection};
pub use plan::{Preset, QUICK_EVALUATIONS, plan};
pub use render::{render_dry_run, render_summary};
pub use shard::{Shard, ShardError};

use crate::config::{Config, ConfigError};
use crate::identity::RunSpec;
use crate::logs::{self, Completion, Done, LogError};
use crate::morphology::Robot;
use crate::run::{self, RunError, compile_robot};
use crate::sim::Model;
use crate::stats::{self, AnalyzeOptions, StatsError};

/// A run of the sweep that failed, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", run.name())]
pub struct RunFailed {
    pub run: RunSpec,
    /// Boxed: the identity beside it is large already.
    #[source]
    pub source: Box<RunError>,
}

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Log(#[from] LogError),
    #[error(transparent)]
    Stats(#[from] StatsError),
    #[error("output folder {} is not writable: {source}", path.display())]
    Unwritable {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "{} holds a finished run made with other settings, seed or robot description; resume with the same configuration and robots or choose another --out",
        path.display()
    )]
    OtherSettings { path: PathBuf },
    #[error("cannot build a pool of {threads} threads: {message}")]
    Pool { threads: usize, message: String },
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
    #[error(transparent)]
    Shard(#[from] ShardError),
    /// Every failed run, in plan order; the finished ones stay finished.
    #[error("{} of {total} runs failed; first: {}", failures.len(), failures[0])]
    RunsFailed {
        total: usize,
        failures: Vec<RunFailed>,
    },
}

/// What a sweep reports while it works, for the command to show.
#[derive(Debug, Clone, Copy)]
pub enum SweepEvent<'a> {
    /// The runs still to make and their evaluation budget in all.
    Started { runs: usize, evaluations: u64 },
    /// One evaluation of some run is done (from any worker thread).
    Evaluation,
    /// A run ended: finished, or failed. `unused_evaluations` is the part of its budget
    /// it did not use (an early stop or a failure).
    RunEnded {
        run: &'a RunSpec,
        failed: bool,
        unused_evaluations: u64,
    },
}

/// How to carry out a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    pub out: PathBuf,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Only this share of the runs; the summary, statistics and report are then left to
    /// `gaitmap merge`.
    pub shard: Option<Shard>,
    /// What the report holds besides figures and tables (robot pictures, elite videos).
    pub report: crate::report::ReportOptions,
}

/// What a sweep did.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// Every finished run of the plan, in plan order (skipped and new ones).
    pub finished: Vec<Done>,
    /// Runs found finished and skipped.
    pub skipped: usize,
    /// Runs made now.
    pub made: usize,
    /// The analysis, when some parameter had two values.
    pub analysis: Option<stats::Analysis>,
    /// The figures and page (not for a shard).
    pub report: Option<crate::report::ReportSummary>,
    pub shard: Option<Shard>,
    pub wall_s: f64,
}

/// Everything checked before any work: the configuration, the output folder, the
/// models, and that existing run folders belong to this configuration. Returns the
/// runs still to do, with the compiled robots.
struct Prepared {
    runs: Vec<RunSpec>,
    pending: Vec<usize>,
    robots: BTreeMap<String, (Robot, std::sync::Arc<Model>)>,
}

fn prepare(config: &Config, out: &Path, shard: Option<Shard>) -> Result<Prepared, SweepError> {
    config.validate()?;
    check_writable(out)?;
    let settings = config.run_settings();
    let runs = plan(config);
    let mut pending = Vec::new();
    for (i, spec) in runs.iter().enumerate() {
        if shard.is_some_and(|s| !s.contains(i)) {
            continue;
        }
        let dir = run_dir(out, spec);
        match Done::read_valid(&dir, spec, &settings) {
            Completion::Finished(_) => {}
            Completion::Unfinished => pending.push(i),
            Completion::OtherSettings => return Err(SweepError::OtherSettings { path: dir }),
        }
    }
    let mut robots = BTreeMap::new();
    for reference in &config.sweep.robots {
        let (robot, model) = compile_robot(reference)?;
        robots.entry(robot.name.clone()).or_insert((robot, model));
    }
    Ok(Prepared {
        runs,
        pending,
        robots,
    })
}

/// Runs the sweep into `options.out`, skipping finished runs and redoing unfinished ones,
/// then rebuilds `summary.csv` and analyses it.
pub fn execute(
    config: &Config,
    options: &SweepOptions,
    on_event: &(dyn Fn(SweepEvent) + Sync),
) -> Result<SweepReport, SweepError> {
    let clock = Instant::now();
    let out = &options.out;
    let prepared = prepare(config, out, options.shard)?;
    let settings = config.run_settings();
    let text = format!(
        "# The resolved configuration of this sweep (gaitmap {}).\n{}",
        env!("CARGO_PKG_VERSION"),
        config.to_toml()
    );
    crate::fsutil::write_atomically(&out.join("sweep.toml"), text.as_bytes()).map_err(
        |source| LogError::Write {
            path: out.join("sweep.toml"),
            source,
        },
    )?;

    let budget = settings.map_elites.evaluations;
    on_event(SweepEvent::Started {
        runs: prepared.pending.len(),
        evaluations: budget * prepared.pending.len() as u64,
    });
    let threads = options
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Pool {
            threads,
            message: e.to_string(),
        })?;
    let results: Vec<Result<Done, RunFailed>> = pool.install(|| {
        prepared
            .pending
            .par_iter()
            .map(|&i| {
                let spec = &prepared.runs[i];
                let (robot, model) = &prepared.robots[&spec.robot];
                let dir = run_dir(out, spec);
                let result = (|| -> Result<Done, RunError> {
                    let folder_error = |source| LogError::Write {
                        path: dir.clone(),
                        source,
                    };
                    if dir.exists() {
                        std::fs::remove_dir_all(&dir).map_err(folder_error)?;
                    }
                    std::fs::create_dir_all(&dir).map_err(folder_error)?;
                    run::run_in_dir(spec, &settings, robot, model.clone(), &dir, &|_| {
                        on_event(SweepEvent::Evaluation)
                    })
                })();
                on_event(SweepEvent::RunEnded {
                    run: spec,
                    failed: result.is_err(),
                    unused_evaluations: result
                        .as_ref()
                        .map_or(0, |d| budget.saturating_sub(d.evaluations)),
                });
                result.map_err(|source| RunFailed {
                    run: spec.clone(),
                    source: Box::new(source),
                })
            })
            .collect()
    });
    let made = results.iter().filter(|r| r.is_ok()).count();
    let failures: Vec<RunFailed> = results.into_iter().filter_map(Result::err).collect();
    if !failures.is_empty() {
        return Err(SweepError::RunsFailed {
            total: prepared.runs.len(),
            failures,
        });
    }
    let in_scope = (0..prepared.runs.len())
        .filter(|&i| options.shard.is_none_or(|s| s.contains(i)))
        .count();
    let skipped = in_scope - prepared.pending.len();
    if options.shard.is_some() {
        // Other shards may still be running: the whole-sweep outputs wait for the merge.
        let settings = config.run_settings();
        let finished = prepared
            .runs
            .iter()
            .enumerate()
            .filter(|(i, _)| options.shard.is_some_and(|s| s.contains(*i)))
            .filter_map(
                |(_, spec)| match Done::read_valid(&run_dir(out, spec), spec, &settings) {
                    Completion::Finished(d) => Some(*d),
                    _ => None,
                },
            )
            .collect();
        return Ok(SweepReport {
            skipped,
            made,
            finished,
            analysis: None,
            report: None,
            shard: options.shard,
            wall_s: clock.elapsed().as_secs_f64(),
        });
    }
    let Conclusion {
        finished,
        analysis,
        report,
    } = conclude(config, out, &options.report)?;
    Ok(SweepReport {
        skipped,
        made,
        finished,
        analysis,
        report,
        shard: None,
        wall_s: clock.elapsed().as_secs_f64(),
    })
}

/// The whole-sweep outputs: the finished runs, their statistics and the report.
struct Conclusion {
    finished: Vec<Done>,
    analysis: Option<stats::Analysis>,
    report: Option<crate::report::ReportSummary>,
}

/// Writes the whole-sweep outputs from the finished run folders: `summary.csv`, the
/// statistics and the report.
fn conclude(
    config: &Config,
    out: &Path,
    report: &crate::report::ReportOptions,
) -> Result<Conclusion, SweepError> {
    let finished = rebuild_summary(config, out)?;
    let analysis = analyze(config, out, &finished)?;
    let report = if finished.is_empty() {
        None
    } else {
        Some(crate::report::write_report_with(out, report)?)
    };
    Ok(Conclusion {
        finished,
        analysis,
        report,
    })
}

/// What `gaitmap merge` found.
#[derive(Debug)]
pub struct Merge {
    pub finished: Vec<Done>,
    /// Runs of the plan without a valid completion marker, with their plan index.
    pub missing: Vec<(usize, RunSpec)>,
    pub analysis: Option<stats::Analysis>,
    pub report: Option<crate::report::ReportSummary>,
}

/// Rebuilds the whole-sweep outputs of `out` from its finished run folders (whichever
/// machines made them) and lists the runs still missing.
pub fn merge(
    config: &Config,
    out: &Path,
    report: &crate::report::ReportOptions,
) -> Result<Merge, SweepError> {
    config.validate()?;
    check_writable(out)?;
    let settings = config.run_settings();
    let missing = plan(config)
        .into_iter()
        .enumerate()
        .filter(|(_, spec)| {
            !matches!(
                Done::read_valid(&run_dir(out, spec), spec, &settings),
                Completion::Finished(_)
            )
        })
        .collect();
    let Conclusion {
        finished,
        analysis,
        report,
    } = conclude(config, out, report)?;
    Ok(Merge {
        finished,
        missing,
        analysis,
        report,
    })
}

/// Rewrites `out/summary.csv` from the valid markers of the plan's runs, in plan order.
pub fn rebuild_summary(config: &Config, out: &Path) -> Result<Vec<Done>, SweepError> {
    let settings = config.run_settings();
    let finished: Vec<Done> = plan(config)
        .iter()
        .filter_map(
            |spec| match Done::read_valid(&run_dir(out, spec), spec, &settings) {
                Completion::Finished(d) => Some(*d),
                _ => None,
            },
        )
        .collect();
    logs::write_summary(out, &finished.iter().collect::<Vec<_>>())?;
    Ok(finished)
}

/// The statistics of SPEC §7 over the finished runs, when a compared parameter has at
/// least two values among them.
fn analyze(
    config: &Config,
    out: &Path,
    finished: &[Done],
) -> Result<Option<stats::Analysis>, SweepError> {
    let distinct =
        |f: &dyn Fn(&Done) -> String| finished.iter().map(f).collect::<BTreeSet<String>>().len();
    let varied = distinct(&|d| d.run.resolution.to_string()) >= 2
        || distinct(&|d| d.run.sigma.to_string()) >= 2
        || distinct(&|d| d.run.mutation.to_string()) >= 2;
    if !varied {
        return Ok(None);
    }
    let options = AnalyzeOptions {
        resamples: config.sweep.resamples,
        confidence: config.sweep.confidence,
        seed: config.sweep.analysis_seed,
    };
    Ok(Some(stats::analyze_dir(out, &options)?))
}

/// The folder of a run inside the sweep folder.
pub fn run_dir(out: &Path, spec: &RunSpec) -> PathBuf {
    out.join("runs").join(spec.name())
}

/// Creates `dir` if needed and proves it writable by writing and removing a probe file.
pub fn check_writable(dir: &Path) -> Result<(), SweepError> {
    let unwritable = |source| SweepError::Unwritable {
        path: dir.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(unwritable)?;
    let probe = dir.join(format!(".gaitmap-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(unwritable)?;
    std::fs::remove_file(&probe).map_err(unwritable)
}
