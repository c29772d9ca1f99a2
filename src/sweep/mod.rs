//! The sweep of docs/experiment.md, "The sweep": every combination of robot × σ ×
//! resolution × mutation operator, several runs each, in parallel, resumable, with the
//! statistics of docs/experiment.md, "Statistics" at the end.
//!
//! The run folders are the unit of truth: a run is finished when its folder's
//! completion marker is valid ([`crate::logs::Done::read_valid`]); `summary.csv` is
//! rebuilt from the markers in plan order, so it depends neither on the thread count nor
//! on the order runs finish. This module schedules runs and concludes a sweep; which runs
//! there are is [`plan`]'s business, the loop itself is [`crate::run`]'s, and what is
//! printed is the command's (it sees [`SweepEvent`]s).

pub mod claim;
pub(crate) mod cost;
mod inspect;
mod plan;
mod shard;
mod text;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

pub use cost::{MEASURED_STEPS_PER_S, Projection, duration, projection};
pub use inspect::{
    ClaimRecord, Counts, InspectError, InspectedRun, Inspection, State, inspect, render_inspection,
};
pub use plan::{Preset, QUICK_EVALUATIONS, check_folder_names, plan};
pub use shard::{Shard, ShardError};
pub use text::{dry_run_text, summary_text};

use crate::config::{Config, ConfigError};
use crate::identity::RunSpec;
use crate::logs::{self, Completion, Done, LogError};
use crate::morphology::Robot;
use crate::run::{self, RunError, compile_robot};
use crate::stats::{self, AnalyzeOptions, StatsError};
use claim::{ClaimError, Claims};
use gaitmap_mujoco::Model;

/// A run of the sweep that failed, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", run.name())]
pub struct RunFailed {
    pub run: RunSpec,
    pub source: WorkError,
}

/// Why one run of a sweep could not be made.
#[derive(Debug, thiserror::Error)]
pub enum WorkError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Claim(#[from] ClaimError),
    #[error(transparent)]
    Schema(#[from] crate::schema::SchemaError),
    #[error("cannot clear {} for the run: {source}", path.display())]
    Clear {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "{} now holds a finished run made with other settings or seed (another sweep on this folder?); left as it is",
        path.display()
    )]
    OtherSettings { path: PathBuf },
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
        "{} holds a finished run made with other settings, seed, robot description or engine; resume with the same configuration and robots or choose another --out",
        path.display()
    )]
    OtherSettings { path: PathBuf },
    #[error(
        "{} does not hold this configuration's sweep: {reason}; nothing was written (wrong --config?)",
        path.display()
    )]
    NotThisSweep { path: PathBuf, reason: String },
    #[error(
        "{} is the folder of another configuration's sweep ({difference}); nothing was written: choose another --out, or resume that sweep with --config {}",
        path.display(), path.join(SWEEP_FILE).display()
    )]
    OtherSweep { path: PathBuf, difference: String },
    #[error("cannot build a pool of {threads} threads: {message}")]
    Pool { threads: usize, message: String },
    #[error("cannot start the thread that renews the runs' claims: {0}; nothing was run")]
    Heartbeat(#[source] std::io::Error),
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
    #[error(transparent)]
    Shard(#[from] ShardError),
    #[error(transparent)]
    Claim(#[from] claim::ClaimError),
    #[error(transparent)]
    Schema(#[from] crate::schema::SchemaError),
    /// Every failed run, in plan order; the finished ones stay finished.
    #[error("{} of {total} runs failed; first: {}", failures.len(), failures[0])]
    RunsFailed {
        total: usize,
        failures: Vec<RunFailed>,
    },
    /// Runs skipped because another live process holds them; everything else is done.
    #[error(
        "{} of {total} runs are being made by another process and were skipped (first: {}); run the same command again when it has finished",
        held.len(), held[0]
    )]
    Held {
        total: usize,
        /// One line per skipped run, naming its holder.
        held: Vec<String>,
    },
}

/// What a sweep reports while it works, for the command to show.
#[derive(Debug, Clone, Copy)]
pub(crate) enum SweepEvent<'a> {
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
    /// A finished run's files disagree with its marker: it is redone. `why` says what.
    RunDamaged { run: &'a RunSpec, why: &'a str },
    /// A shard waits for another live process to release this run (then checks or makes
    /// it); `why` is one line naming the holder.
    RunWaiting { run: &'a RunSpec, why: &'a str },
    /// A run was not made here: another process holds it, or finished it meanwhile.
    /// `why` is one line naming the holder.
    RunSkipped {
        run: &'a RunSpec,
        why: &'a str,
        unused_evaluations: u64,
    },
}

/// How to carry out a sweep.
#[derive(Debug, Clone)]
pub(crate) struct SweepOptions {
    pub out: PathBuf,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Only this share of the runs; the summary, statistics and report are then left to
    /// `gaitmap merge`.
    pub shard: Option<Shard>,
    /// What the report holds besides figures and tables (robot pictures, elite videos).
    pub report: crate::report::ReportOptions,
    /// Accept a budget below the initial population ([`crate::config::RunSettings::check_budget`]).
    pub allow_short_budget: bool,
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
    /// Each run's settings ([`Config::settings_of`] its setting-factor values).
    settings: Vec<crate::config::RunSettings>,
    pending: Vec<usize>,
    robots: BTreeMap<String, (Robot, std::sync::Arc<Model>)>,
}

fn prepare(
    config: &Config,
    options: &SweepOptions,
    on_event: &(dyn Fn(SweepEvent) + Sync),
) -> Result<Prepared, SweepError> {
    let (out, shard) = (options.out.as_path(), options.shard);
    config.validate()?;
    config.check_budgets(options.allow_short_budget)?;
    // Filled in from the build by Config::resolve_engine.
    config.check_engine()?;
    check_writable(out)?;
    // `runs/` as a file or a link would fail every run, one by one.
    claim::check_plain_folder(&out.join("runs"))?;
    own_folder(config, out)?;
    remove_stale_report_temporaries(out);
    let runs = plan(config);
    let in_scope: Vec<usize> = (0..runs.len())
        .filter(|&i| shard.is_none_or(|s| s.contains(i)))
        .collect();
    let mut pending = Vec::new();
    for (i, completion) in in_scope
        .iter()
        .zip(completions(config, out, &runs, &in_scope))
    {
        let spec = &runs[*i];
        match completion {
            Completion::Finished(_) => {}
            Completion::Unfinished => pending.push(*i),
            Completion::Damaged(why) => {
                on_event(SweepEvent::RunDamaged {
                    run: spec,
                    why: &why,
                });
                pending.push(*i);
            }
            Completion::OtherSettings => {
                return Err(SweepError::OtherSettings {
                    path: run_dir(out, spec),
                });
            }
            Completion::Newer(e) => return Err(e.into()),
        }
    }
    let mut robots = BTreeMap::new();
    for reference in &config.sweep.robots {
        let (robot, model) = compile_robot(reference)?;
        robots.entry(robot.name.clone()).or_insert((robot, model));
    }
    Ok(Prepared {
        settings: run_settings(config, &runs),
        runs,
        pending,
        robots,
    })
}

/// Runs the sweep into `options.out`, skipping finished runs and redoing unfinished ones,
/// then rebuilds `summary.csv` and analyses it. The steps: [`prepare`] (check everything,
/// find what is left), [`Work::all`] (the pending runs on the thread pool),
/// [`Work::wait_for_held`] (a shard only), [`tally`] (failures and runs still held end
/// the sweep with an error), then [`conclude`] (a whole sweep only; a shard leaves the
/// whole-sweep outputs to the merge).
pub(crate) fn execute(
    config: &Config,
    options: &SweepOptions,
    on_event: &(dyn Fn(SweepEvent) + Sync),
) -> Result<SweepReport, SweepError> {
    let clock = Instant::now();
    let prepared = prepare(config, options, on_event)?;
    // The plan's runs this process answers for: its shard's, or all.
    let scope: Vec<usize> = (0..prepared.runs.len())
        .filter(|&i| options.shard.is_none_or(|s| s.contains(i)))
        .collect();
    on_event(SweepEvent::Started {
        runs: prepared.pending.len(),
        evaluations: prepared
            .pending
            .iter()
            .map(|&i| prepared.settings[i].map_elites.evaluations)
            .sum(),
    });
    let claims = Claims::start().map_err(SweepError::Heartbeat)?;
    let work = Work {
        prepared: &prepared,
        out: &options.out,
        claims: &claims,
        on_event,
        pool: thread_pool(options.threads)?,
    };
    // A shard waits for runs another live process holds, so those are not reported as
    // skipped yet; a whole sweep reports them and fails.
    let waits = options.shard.is_some();
    let mut results = work.all(waits);
    if waits {
        work.wait_for_held(&mut results);
    }
    drop(claims);
    let made = tally(&prepared, results)?;
    let finished = completions(config, &options.out, &prepared.runs, &scope)
        .into_iter()
        .filter_map(|c| match c {
            Completion::Finished(d) => Some(*d),
            _ => None,
        })
        .collect();
    let Conclusion {
        finished,
        analysis,
        report,
    } = match options.shard {
        None => conclude(config, &options.out, finished, &options.report)?,
        Some(_) => Conclusion {
            finished,
            analysis: None,
            report: None,
        },
    };
    Ok(SweepReport {
        skipped: scope.len() - made,
        made,
        finished,
        analysis,
        report,
        shard: options.shard,
        wall_s: clock.elapsed().as_secs_f64(),
    })
}

/// The pool of `threads` workers (default: one per core).
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, SweepError> {
    let threads = threads.unwrap_or_else(crate::provenance::cores);
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Pool {
            threads,
            message: e.to_string(),
        })
}

/// What making the pending runs needs, for each attempt at one.
struct Work<'a> {
    prepared: &'a Prepared,
    out: &'a Path,
    claims: &'a Claims,
    on_event: &'a (dyn Fn(SweepEvent) + Sync),
    pool: rayon::ThreadPool,
}

impl Work<'_> {
    /// Every pending run once, on the pool, in plan order; each outcome is reported as it
    /// comes, except runs held by another process when `held_later` (they are waited for).
    fn all(&self, held_later: bool) -> Vec<Worked> {
        self.pool.install(|| {
            self.prepared
                .pending
                .par_iter()
                .map(|&i| {
                    let result = self.attempt(i);
                    if !(held_later && matches!(result, Worked::Held(_))) {
                        self.report(i, &result);
                    }
                    result
                })
                .collect()
        })
    }

    /// A job array's task is judged by its exit status (the merge waits `afterok` on all
    /// of them), so a task must not fail a share another live copy of it (the same task
    /// submitted twice, or requeued while the old one still runs) is finishing. It waits
    /// for that copy to release each run, then checks its done.json like any finished
    /// run, or makes the run if the copy gave up (or died: its claim goes stale after
    /// `claim::STALE_AFTER` and is taken over).
    fn wait_for_held(&self, results: &mut [Worked]) {
        for (k, &i) in self.prepared.pending.iter().enumerate() {
            let spec = &self.prepared.runs[i];
            let Worked::Held(why) = &results[k] else {
                continue;
            };
            (self.on_event)(SweepEvent::RunWaiting { run: spec, why });
            while matches!(results[k], Worked::Held(_)) {
                std::thread::sleep(HELD_POLL);
                results[k] = self.pool.install(|| self.attempt(i));
            }
            self.report(i, &results[k]);
        }
    }

    fn attempt(&self, i: usize) -> Worked {
        let spec = &self.prepared.runs[i];
        let (robot, model) = &self.prepared.robots[&spec.robot];
        make_one(
            spec,
            &self.prepared.settings[i],
            (robot, model),
            self.out,
            self.claims,
            &|| {
                (self.on_event)(SweepEvent::Evaluation);
            },
        )
    }

    fn report(&self, i: usize, result: &Worked) {
        let spec = &self.prepared.runs[i];
        let budget = self.prepared.settings[i].map_elites.evaluations;
        (self.on_event)(match result {
            Worked::Made(d) => SweepEvent::RunEnded {
                run: spec,
                failed: false,
                unused_evaluations: budget.saturating_sub(d.evaluations),
            },
            Worked::Failed(_) => SweepEvent::RunEnded {
                run: spec,
                failed: true,
                unused_evaluations: 0,
            },
            Worked::Held(why) => SweepEvent::RunSkipped {
                run: spec,
                why,
                unused_evaluations: budget,
            },
            Worked::FinishedMeanwhile => SweepEvent::RunSkipped {
                run: spec,
                why: "finished by another process meanwhile",
                unused_evaluations: budget,
            },
        });
    }
}

/// The runs made now; failed runs, or runs another process still holds, are the sweep's
/// error (every one of them named).
fn tally(prepared: &Prepared, results: Vec<Worked>) -> Result<usize, SweepError> {
    let mut made = 0;
    let mut failures = Vec::new();
    let mut held = Vec::new();
    for (&i, r) in prepared.pending.iter().zip(results) {
        let spec = &prepared.runs[i];
        match r {
            Worked::Made(_) => made += 1,
            Worked::Failed(source) => failures.push(RunFailed {
                run: spec.clone(),
                source,
            }),
            Worked::Held(why) => held.push(format!("{}: {why}", spec.name())),
            Worked::FinishedMeanwhile => {}
        }
    }
    let total = prepared.runs.len();
    if !failures.is_empty() {
        return Err(SweepError::RunsFailed { total, failures });
    }
    if !held.is_empty() {
        return Err(SweepError::Held { total, held });
    }
    Ok(made)
}

/// How often a shard looks whether a run held by another process has been released.
const HELD_POLL: std::time::Duration = std::time::Duration::from_secs(1);

/// What became of one pending run.
enum Worked {
    Made(Box<Done>),
    Failed(WorkError),
    /// Another live process holds it: one line naming the holder.
    Held(String),
    /// Another process finished it between the plan and the claim.
    FinishedMeanwhile,
}

/// Makes the run `spec` of the sweep in `out` under its claim ([`make_run`]): clears its
/// folder, runs it while the claim is renewed, and reports each evaluation.
fn make_one(
    spec: &RunSpec,
    settings: &crate::config::RunSettings,
    (robot, model): (&Robot, &std::sync::Arc<Model>),
    out: &Path,
    claims: &Claims,
    on_evaluation: &(dyn Fn() + Sync),
) -> Worked {
    let dir = run_dir(out, spec);
    make_run(spec, settings, &dir, claims, &|claim| {
        claim.clear_folder().map_err(|source| WorkError::Clear {
            path: dir.clone(),
            source,
        })?;
        Ok(run::run_in_dir(
            spec,
            settings,
            robot,
            model.clone(),
            &dir,
            &|_| {
                on_evaluation();
                stop_unless_owned(claim)
            },
        )?)
    })
}

/// Makes one run under its claim: claims the folder (or leaves it to its live holder),
/// looks again whether it is finished (another process may have finished it since the
/// plan was made), lets `work` clear and fill it, and releases the claim. A folder is
/// never cleared without the claim, and never when it holds a finished run.
fn make_run(
    spec: &RunSpec,
    settings: &crate::config::RunSettings,
    dir: &Path,
    claims: &Claims,
    work: &dyn Fn(&claim::Claim) -> Result<Done, WorkError>,
) -> Worked {
    let claim = match claims.acquire(dir) {
        Ok(c) => c,
        Err(ClaimError::Held { holder, .. }) => {
            return Worked::Held(format!("held by {}", holder.describe()));
        }
        Err(e) => return Worked::Failed(e.into()),
    };
    match Done::read_valid(dir, spec, settings) {
        Completion::Finished(_) => return Worked::FinishedMeanwhile,
        Completion::OtherSettings => {
            return Worked::Failed(WorkError::OtherSettings {
                path: dir.to_path_buf(),
            });
        }
        Completion::Newer(e) => return Worked::Failed(e.into()),
        Completion::Unfinished | Completion::Damaged(_) => {}
    }
    let result = work(&claim);
    // A run stopped for its claim's trouble says so, not "stopped".
    if let Err(e) = claim.verify() {
        return Worked::Failed(e.into());
    }
    match result {
        Ok(done) => Worked::Made(Box::new(done)),
        Err(e) => Worked::Failed(e),
    }
}

/// What a run asks after every evaluation: it goes on only while its claim is renewed
/// and still this process's, so nothing is written on a folder someone else may have
/// taken over ([`claim::Claim::trouble`]).
pub(crate) fn stop_unless_owned(claim: &claim::Claim) -> Result<(), RunError> {
    claim
        .trouble()
        .map_err(|e| RunError::Stopped(e.to_string()))
}

/// The file that says which configuration a sweep folder belongs to: its resolved
/// configuration, written when the first sweep starts there.
pub(crate) const SWEEP_FILE: &str = "sweep.toml";

/// Makes `out` this configuration's sweep folder, or refuses before anything is written
/// when it is another's. The first sweep creates `sweep.toml` atomically (of two sweeps
/// starting at once exactly one creates it); every later one, running or not, compares its
/// configuration with the one there, so the same configuration (a resume, another shard)
/// works on and any other is refused, whether the first sweep is running or finished.
fn own_folder(config: &Config, out: &Path) -> Result<(), SweepError> {
    let path = out.join(SWEEP_FILE);
    let text = sweep_file_text(config);
    let write_error = |source| LogError::Write {
        path: path.clone(),
        source,
    };
    match crate::fsutil::create_new_atomically(&path, text.as_bytes()) {
        Ok(()) => return Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(e) => return Err(write_error(e).into()),
    }
    let theirs = match Config::from_file(&path) {
        Ok(c) => c,
        // A sweep of a newer gaitmap: not another configuration's, this build's to leave.
        Err(e @ ConfigError::Schema(_)) => return Err(e.into()),
        Err(e) => {
            return Err(SweepError::OtherSweep {
                path: out.to_path_buf(),
                difference: format!("its {SWEEP_FILE} does not read as a configuration: {e}"),
            });
        }
    };
    if theirs == *config {
        return Ok(());
    }
    Err(SweepError::OtherSweep {
        path: out.to_path_buf(),
        difference: first_difference(&theirs.to_toml(), &config.to_toml()),
    })
}

/// The text of a sweep folder's `sweep.toml`: the version of its format
/// ([`crate::schema`]), then the resolved configuration.
pub fn sweep_file_text(config: &Config) -> String {
    format!(
        "# The resolved configuration of this sweep (gaitmap {}).\n{} = {}\n\n{}",
        env!("CARGO_PKG_VERSION"),
        crate::schema::KEY,
        crate::schema::SCHEMA_VERSION,
        config.to_toml()
    )
}

/// The first line where two resolved configurations differ, for the refusal's message:
/// `evaluations = 12 there, evaluations = 13 here`.
fn first_difference(theirs: &str, ours: &str) -> String {
    let (mut a, mut b) = (theirs.lines(), ours.lines());
    loop {
        match (a.next(), b.next()) {
            (Some(x), Some(y)) if x == y => {}
            (x, y) => {
                let say = |l: Option<&str>| l.map_or("nothing".to_string(), |l| format!("`{l}`"));
                return format!("{} there, {} here", say(x), say(y));
            }
        }
    }
}

/// The whole-sweep outputs: the finished runs, their statistics and the report.
struct Conclusion {
    finished: Vec<Done>,
    analysis: Option<stats::Analysis>,
    report: Option<crate::report::ReportSummary>,
}

/// What each of the runs `indices` of `runs` (the plan) is on disk, verified in
/// parallel (verifying hashes every logged file).
fn completions(
    config: &Config,
    out: &Path,
    runs: &[RunSpec],
    indices: &[usize],
) -> Vec<Completion> {
    let settings = run_settings(config, runs);
    indices
        .par_iter()
        .map(|&i| Done::read_valid(&run_dir(out, &runs[i]), &runs[i], &settings[i]))
        .collect()
}

/// Each run's settings: the configuration's with the run's setting-factor values put in
/// (one per combination of values, shared).
pub(crate) fn run_settings(config: &Config, runs: &[RunSpec]) -> Vec<crate::config::RunSettings> {
    let mut made: BTreeMap<&crate::config::factors::FactorValues, crate::config::RunSettings> =
        BTreeMap::new();
    runs.iter()
        .map(|r| {
            made.entry(&r.factors)
                .or_insert_with(|| config.settings_of(&r.factors))
                .clone()
        })
        .collect()
}

/// Writes the whole-sweep outputs from the finished runs, all three together:
/// `summary.csv`, the statistics (or none, when nothing varies: old tables would describe
/// other runs) and the report.
fn conclude(
    config: &Config,
    out: &Path,
    finished: Vec<Done>,
    report: &crate::report::ReportOptions,
) -> Result<Conclusion, SweepError> {
    logs::write_summary(out, &finished.iter().collect::<Vec<_>>())?;
    let analysis = analyze(config, out, &finished)?;
    if analysis.is_none() {
        for name in stats::OUTPUT_FILES {
            let _ = std::fs::remove_file(out.join(name));
        }
    }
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
    /// Runs of the plan without a valid completion marker, with their plan index and,
    /// for a damaged one, what is wrong with it.
    pub missing: Vec<(usize, RunSpec, Option<String>)>,
    pub analysis: Option<stats::Analysis>,
    pub report: Option<crate::report::ReportSummary>,
}

/// Rebuilds the whole-sweep outputs of `out` from its finished run folders (whichever
/// machines made them) and lists the runs still missing.
///
/// Nothing is written unless the folder is this configuration's sweep: a run folder
/// finished with other settings or seed, finished run folders that are not runs of this
/// plan, or no finished run of it at all, make merge refuse with one line and leave
/// `summary.csv`, `effects.*` and `report/` as they were.
pub fn merge(
    config: &Config,
    out: &Path,
    report: &crate::report::ReportOptions,
) -> Result<Merge, SweepError> {
    config.validate()?;
    check_writable(out)?;
    remove_stale_report_temporaries(out);
    let runs = plan(config);
    let all: Vec<usize> = (0..runs.len()).collect();
    let mut finished = Vec::new();
    let mut missing = Vec::new();
    for (i, completion) in completions(config, out, &runs, &all)
        .into_iter()
        .enumerate()
    {
        match completion {
            Completion::Finished(d) => finished.push(*d),
            Completion::Unfinished => missing.push((i, runs[i].clone(), None)),
            Completion::Damaged(why) => missing.push((i, runs[i].clone(), Some(why))),
            Completion::OtherSettings => {
                return Err(SweepError::NotThisSweep {
                    path: out.to_path_buf(),
                    reason: format!(
                        "{} was made with other settings, seed or engine",
                        run_dir(out, &runs[i]).display()
                    ),
                });
            }
            Completion::Newer(e) => return Err(e.into()),
        }
    }
    let names: BTreeSet<String> = runs.iter().map(RunSpec::name).collect();
    let foreign: Vec<String> = std::fs::read_dir(out.join("runs"))
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().join(logs::DONE_FILE).is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| !names.contains(name))
        .collect();
    if let Some(first) = foreign.first() {
        return Err(SweepError::NotThisSweep {
            path: out.to_path_buf(),
            reason: format!(
                "{} finished run folders are not runs of this configuration (e.g. runs/{first})",
                foreign.len()
            ),
        });
    }
    if finished.is_empty() {
        return Err(SweepError::NotThisSweep {
            path: out.to_path_buf(),
            reason: format!(
                "none of the {} runs of this configuration is finished",
                runs.len()
            ),
        });
    }
    let Conclusion {
        finished,
        analysis,
        report,
    } = conclude(config, out, finished, report)?;
    Ok(Merge {
        finished,
        missing,
        analysis,
        report,
    })
}

/// The statistics of docs/experiment.md, "Statistics" over the finished runs, when a
/// compared parameter (one of the paper's or a setting factor) has at least two values
/// among them.
fn analyze(
    config: &Config,
    out: &Path,
    finished: &[Done],
) -> Result<Option<stats::Analysis>, SweepError> {
    let varies = |parameter: stats::Parameter| {
        let values = finished.iter().map(|d| d.run.value_of(parameter));
        stats::in_order(values).len() >= 2
    };
    let setting_factors = config
        .sweep
        .factors
        .keys()
        .map(|k| stats::Parameter::named(k));
    let varied = [
        stats::Parameter::Resolution,
        stats::Parameter::Sigma,
        stats::Parameter::Mutation,
    ]
    .into_iter()
    .chain(setting_factors)
    .any(varies);
    if !varied {
        return Ok(None);
    }
    let options = AnalyzeOptions {
        resamples: config.sweep.resamples,
        confidence: config.sweep.confidence,
        seed: config.sweep.analysis_seed,
        min_runs_per_arm: config.sweep.min_runs_per_arm,
    };
    Ok(Some(stats::analyze_dir(out, &options)?))
}

/// The folder of a run inside the sweep folder.
pub fn run_dir(out: &Path, spec: &RunSpec) -> PathBuf {
    out.join("runs").join(spec.name())
}

/// Creates `dir` if needed and proves it writable by writing and removing a probe file.
/// What a killed process of this host left behind at the top of a sweep folder: the
/// report step's temporary files (a summary, a figure, a video being encoded). Run folders
/// are cleared when claimed.
fn remove_stale_report_temporaries(out: &Path) {
    for dir in [
        out.to_path_buf(),
        out.join("report"),
        out.join("report/media"),
    ] {
        crate::fsutil::remove_stale_temporaries(&dir);
    }
}

pub(crate) fn check_writable(dir: &Path) -> Result<(), SweepError> {
    let unwritable = |source| SweepError::Unwritable {
        path: dir.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(unwritable)?;
    let probe = dir.join(format!(".gaitmap-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(unwritable)?;
    std::fs::remove_file(&probe).map_err(unwritable)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1 robot2 run of 300 evaluations: long enough for many heartbeats of 1 ms.
    fn one_run() -> (Config, RunSpec) {
        let mut config = Config::from_toml(
            "[map_elites]\nevaluations = 300\ninitial_population = 10\n\n[sweep]\n\
             robots = [\"robot2\"]\nsigmas = [0.2]\nresolutions = [5]\n\
             mutations = [\"all-hard\"]\nruns = 1\n",
            Path::new("one.toml"),
        )
        .unwrap();
        config.resolve_engine().unwrap();
        let spec = plan(&config).remove(0);
        (config, spec)
    }

    /// The hole this closes: renewals that failed were dropped (`let _ = write_holder`),
    /// so the run went on writing while its claim aged towards "stale" and could be taken
    /// over. Now the run stops at its next evaluation, unfinished, and says why.
    #[test]
    fn a_run_whose_claim_renewals_fail_stops_with_an_error() {
        let tmp = tempfile::tempdir().unwrap();
        let (config, spec) = one_run();
        let (robot, model) = compile_robot("robot2").unwrap();
        let failing: fn(&Path, &claim::Holder) -> std::io::Result<()> =
            |_, _| Err(std::io::Error::other("no space left on the claim's disk"));
        let claims = Claims::with(std::time::Duration::from_millis(1), failing).unwrap();
        let evaluations = std::sync::atomic::AtomicU64::new(0);
        let worked = make_one(
            &spec,
            &config.run_settings(),
            (&robot, &model),
            tmp.path(),
            &claims,
            &|| {
                evaluations.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                // The first evaluations wait for a beat, so the test does not depend on
                // how fast this machine evaluates.
                std::thread::sleep(std::time::Duration::from_millis(2));
            },
        );
        let Worked::Failed(WorkError::Claim(e)) = worked else {
            panic!("the run was not stopped for its claim");
        };
        let msg = e.to_string();
        assert!(msg.contains("cannot renew the claim of"), "{msg}");
        assert!(msg.contains("no space left on the claim's disk"), "{msg}");
        let made = evaluations.load(std::sync::atomic::Ordering::Relaxed);
        assert!(made < 300, "stopped early: {made} evaluations");
        let dir = run_dir(tmp.path(), &spec);
        assert!(
            !dir.join(logs::DONE_FILE).exists(),
            "not counted as finished"
        );
        assert!(!dir.join(claim::CLAIM_FILE).exists(), "released");
    }
}
