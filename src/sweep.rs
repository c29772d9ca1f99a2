//! The sweep of SPEC §6: every combination of robot × σ × resolution × mutation operator,
//! several runs each, in parallel, resumable, with the statistics of SPEC §7 at the end.
//!
//! The run folders are the unit of truth: a run is finished when its folder's
//! completion marker is valid ([`crate::logs::Done::read_valid`]); `summary.csv` is
//! rebuilt from the markers in plan order, so it depends neither on the thread count nor
//! on the order runs finish. Every run's seed comes from the master seed and the run's
//! identity ([`derive_seed`]). This module plans, schedules and reports; the loop itself
//! is [`crate::run`].

use std::collections::{BTreeMap, BTreeSet};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::config::{Config, ConfigError};
use crate::logs::{self, Completion, Done, LogError};
use crate::morphology::Robot;
use crate::mutation::MutationOperator;
use crate::run::{self, RunError, RunSpec, compile_robot};
use crate::sim::Model;
use crate::stats::{self, AnalyzeOptions, StatsError};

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
        "{} holds a finished run made with other settings or seed; resume with the same configuration or choose another --out",
        path.display()
    )]
    OtherSettings { path: PathBuf },
    #[error("cannot build a pool of {threads} threads: {message}")]
    Pool { threads: usize, message: String },
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
    #[error("{0}")]
    Shard(String),
    #[error("{failed} of {total} runs failed; first: {first}")]
    RunsFailed {
        failed: usize,
        total: usize,
        first: String,
    },
}

/// The named sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Preset {
    /// Every factor varied at two values (robot, σ, resolution) or four (operators), 3
    /// runs each, 800 evaluations: under ten minutes on two cores.
    Quick,
    /// SPEC §6 in full: 4 robots × 5 σ × 3 resolutions × 4 operators × 12 runs × 20 000
    /// evaluations.
    Paper,
}

impl Preset {
    pub fn name(self) -> &'static str {
        match self {
            Preset::Quick => "quick",
            Preset::Paper => "paper",
        }
    }

    pub fn config(self) -> Config {
        let mut c = Config::default();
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

/// Evaluations per run of the quick preset.
pub const QUICK_EVALUATIONS: u64 = 800;

/// Physics steps per second of one core, per robot: the single-thread pipeline rates of
/// `gaitmap bench` (release build) on the 2-core development machine. Used by `--dry-run`
/// to project core-hours; `gaitmap bench` measures them on your machine.
pub const MEASURED_STEPS_PER_S: [(&str, f64); 4] = [
    ("robot2", 73_500.0),
    ("robot3", 61_800.0),
    ("robot4", 63_000.0),
    ("robot5", 46_800.0),
];

fn steps_per_s(robot: &str) -> f64 {
    MEASURED_STEPS_PER_S
        .iter()
        .find(|(r, _)| *r == robot)
        .map_or(45_000.0, |(_, s)| *s)
}

/// SplitMix64's finaliser: a bijective mix of 64 bits.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64-bit FNV-1a of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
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

/// Every run of the sweep in its fixed order: robot, σ, resolution, operator, run index
/// (each in the order the configuration lists them).
pub fn plan(config: &Config) -> Vec<RunSpec> {
    let s = &config.sweep;
    let mut runs = Vec::new();
    for robot in &s.robots {
        for &sigma in &s.sigmas {
            for &resolution in &s.resolutions {
                for &mutation in &s.mutations {
                    for run in 0..s.runs {
                        let id = run::identity(robot, sigma, resolution, mutation, run);
                        runs.push(RunSpec {
                            robot: robot.clone(),
                            resolution,
                            sigma,
                            mutation,
                            run,
                            seed: derive_seed(s.master_seed, &id),
                        });
                    }
                }
            }
        }
    }
    runs
}

/// One share of a sweep's runs: run `i` of the plan belongs to shard `i mod count`. The
/// plan order interleaves robots, σ, resolutions and operators, so every shard gets the
/// same number of runs (±1) and a like mix of cheap and expensive ones, and the split
/// depends only on the configuration — never on which machine runs which shard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = SweepError;

    /// `i/n` with 0 ≤ i < n.
    fn from_str(s: &str) -> Result<Shard, SweepError> {
        let bad = || {
            SweepError::Shard(format!(
                "--shard {s:?} is not i/n with 0 <= i < n (e.g. 0/4)"
            ))
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let shard = Shard {
            index: i.trim().parse().map_err(|_| bad())?,
            count: n.trim().parse().map_err(|_| bad())?,
        };
        if shard.count == 0 || shard.index >= shard.count {
            return Err(bad());
        }
        Ok(shard)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The shard a job array assigns through the environment: Slurm's
    /// `SLURM_ARRAY_TASK_ID` (less `SLURM_ARRAY_TASK_MIN`) of `SLURM_ARRAY_TASK_COUNT`, or
    /// Kubernetes' `JOB_COMPLETION_INDEX` of `GAITMAP_SHARD_COUNT` (an indexed Job's
    /// completions, which Kubernetes does not export). None outside a job array.
    pub fn from_env(var: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, SweepError> {
        let number = |name: &str| -> Result<Option<usize>, SweepError> {
            var(name)
                .map(|v| {
                    v.trim().parse().map_err(|_| {
                        SweepError::Shard(format!("{name}={v:?} is not a whole number"))
                    })
                })
                .transpose()
        };
        let (index, count, source) = if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let count = number("SLURM_ARRAY_TASK_COUNT")?.ok_or_else(|| {
                SweepError::Shard(
                    "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not".into(),
                )
            })?;
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let index = id.checked_sub(min).ok_or_else(|| {
                SweepError::Shard(format!(
                    "SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}"
                ))
            })?;
            (
                index,
                count,
                "SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT",
            )
        } else if let Some(index) = number("JOB_COMPLETION_INDEX")? {
            let count = number("GAITMAP_SHARD_COUNT")?.ok_or_else(|| {
                SweepError::Shard("JOB_COMPLETION_INDEX is set: give the number of shards in GAITMAP_SHARD_COUNT or use --shard i/n".into())
            })?;
            (index, count, "JOB_COMPLETION_INDEX, GAITMAP_SHARD_COUNT")
        } else {
            return Ok(None);
        };
        if count == 0 || index >= count {
            return Err(SweepError::Shard(format!(
                "shard {index} of {count} from {source} is out of range (the array must be contiguous)"
            )));
        }
        Ok(Some(Shard { index, count }))
    }

    pub fn contains(&self, plan_index: usize) -> bool {
        plan_index % self.count == self.index
    }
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

/// What `--dry-run` prints: the runs and the projected cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Projection {
    pub runs: usize,
    pub evaluations: u64,
    pub physics_steps: u64,
    pub core_hours: f64,
}

/// Projected cost of `runs` at the full budget (early stops only make it cheaper).
pub fn projection(config: &Config, runs: &[RunSpec]) -> Result<Projection, SweepError> {
    let budget = config.map_elites.evaluations;
    let dt = crate::morphology::robot("robot2").map_or(1.0 / 128.0, |r| r.timestep_s);
    let per_evaluation = config
        .evaluation
        .steps_per_evaluation(dt)
        .map_err(|e| ConfigError::Invalid(e.to_string()))?;
    let mut steps = 0u64;
    let mut seconds = 0.0;
    for r in runs {
        let s = budget * per_evaluation;
        steps += s;
        seconds += s as f64 / steps_per_s(&r.robot);
    }
    Ok(Projection {
        runs: runs.len(),
        evaluations: budget * runs.len() as u64,
        physics_steps: steps,
        core_hours: seconds / 3600.0,
    })
}

/// Evaluations done across all runs, as a bar on a terminal or as plain lines on stderr.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    done: AtomicU64,
    total: u64,
    runs_done: AtomicUsize,
    runs_total: usize,
    start: Instant,
    last_line: Mutex<Instant>,
}

const PLAIN_INTERVAL: Duration = Duration::from_secs(10);

impl Progress {
    fn new(total: u64, runs_total: usize, quiet: bool) -> Progress {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let bar = indicatif::ProgressBar::new(total);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} evaluations, {msg} ETA {eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar.set_message(format!("0/{runs_total} runs,"));
            bar
        });
        Progress {
            bar,
            done: AtomicU64::new(0),
            total,
            runs_done: AtomicUsize::new(0),
            runs_total,
            start: Instant::now(),
            last_line: Mutex::new(Instant::now()),
        }
    }

    fn evaluation(&self, quiet: bool) {
        self.add(1, quiet);
    }

    fn add(&self, n: u64, quiet: bool) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        if let Some(bar) = &self.bar {
            bar.inc(n);
        } else if !quiet
            && let Ok(mut last) = self.last_line.try_lock()
            && last.elapsed() >= PLAIN_INTERVAL
        {
            *last = Instant::now();
            eprintln!("{}", self.line(done));
        }
    }

    fn line(&self, done: u64) -> String {
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta = if done > 0 {
            format!(
                ", ETA {:.0} s",
                elapsed / done as f64 * (self.total - done.min(self.total)) as f64
            )
        } else {
            String::new()
        };
        format!(
            "sweep: {done}/{} evaluations ({:.1} %), {}/{} runs, {elapsed:.0} s{eta}",
            self.total,
            100.0 * done as f64 / self.total.max(1) as f64,
            self.runs_done.load(Ordering::Relaxed),
            self.runs_total
        )
    }

    fn run_finished(&self, name: &str, skipped_evaluations: u64, quiet: bool) {
        let runs = self.runs_done.fetch_add(1, Ordering::Relaxed) + 1;
        self.add(skipped_evaluations, true);
        if let Some(bar) = &self.bar {
            bar.set_message(format!("{runs}/{} runs,", self.runs_total));
        } else if !quiet {
            eprintln!(
                "finished {name}; {}",
                self.line(self.done.load(Ordering::Relaxed))
            );
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// How to carry out a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    pub out: PathBuf,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// No progress output.
    pub quiet: bool,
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
    for name in &config.sweep.robots {
        if !robots.contains_key(name) {
            robots.insert(name.clone(), compile_robot(name)?);
        }
    }
    Ok(Prepared {
        runs,
        pending,
        robots,
    })
}

/// Runs the sweep into `options.out`, skipping finished runs and redoing unfinished ones,
/// then rebuilds `summary.csv` and analyses it.
pub fn execute(config: &Config, options: &SweepOptions) -> Result<SweepReport, SweepError> {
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
    let progress = Progress::new(
        budget * prepared.pending.len() as u64,
        prepared.pending.len(),
        options.quiet,
    );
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
    let quiet = options.quiet;
    let results: Vec<Result<Done, String>> = pool.install(|| {
        prepared
            .pending
            .par_iter()
            .map(|&i| {
                let spec = &prepared.runs[i];
                let (robot, model) = &prepared.robots[&spec.robot];
                let dir = run_dir(out, spec);
                let result = (|| -> Result<Done, SweepError> {
                    if dir.exists() {
                        std::fs::remove_dir_all(&dir).map_err(|source| LogError::Write {
                            path: dir.clone(),
                            source,
                        })?;
                    }
                    std::fs::create_dir_all(&dir).map_err(|source| LogError::Write {
                        path: dir.clone(),
                        source,
                    })?;
                    Ok(run::run_in_dir(
                        spec,
                        &settings,
                        robot,
                        model.clone(),
                        &dir,
                        &|_| progress.evaluation(quiet),
                    )?)
                })();
                let skipped = result
                    .as_ref()
                    .map_or(0, |d| budget.saturating_sub(d.evaluations));
                progress.run_finished(&spec.name(), skipped, quiet);
                result.map_err(|e| format!("{}: {e}", spec.name()))
            })
            .collect()
    });
    progress.finish();
    let made = results.iter().filter(|r| r.is_ok()).count();
    let failures: Vec<String> = results.into_iter().filter_map(Result::err).collect();

    if let Some(first) = failures.first() {
        return Err(SweepError::RunsFailed {
            failed: failures.len(),
            total: prepared.runs.len(),
            first: first.clone(),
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

/// The summary printed at the end of a sweep: mean final measures per parameter value and
/// the partial orders the analysis found.
pub fn render_summary(report: &SweepReport, out: &Path) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "sweep: {} runs finished ({} made now, {} already done) in {:.1} s; {}",
        report.finished.len(),
        report.made,
        report.skipped,
        report.wall_s,
        out.join(logs::SUMMARY_FILE).display()
    );
    type Key = fn(&Done) -> String;
    let parameters: [(&str, Key); 4] = [
        ("robot", |d| d.run.robot.clone()),
        ("resolution", |d| d.run.resolution.to_string()),
        ("sigma", |d| d.run.sigma.to_string()),
        ("mutation", |d| d.run.mutation.to_string()),
    ];
    let _ = writeln!(
        s,
        "\n{:<11} {:<10} {:>5} {:>10} {:>10} {:>12} {:>12}",
        "parameter", "value", "runs", "precision", "coverage", "reliability", "max_fitness"
    );
    for (name, key) in parameters {
        let mut groups: BTreeMap<String, Vec<&Done>> = BTreeMap::new();
        for d in &report.finished {
            groups.entry(key(d)).or_default().push(d);
        }
        for (value, runs) in groups {
            let mean =
                |f: fn(&Done) -> f64| runs.iter().map(|d| f(d)).sum::<f64>() / runs.len() as f64;
            let _ = writeln!(
                s,
                "{name:<11} {value:<10} {:>5} {:>10.4} {:>10.4} {:>12.4} {:>12.4}",
                runs.len(),
                mean(|d| d.precision),
                mean(|d| d.coverage),
                mean(|d| d.reliability),
                mean(|d| d.max_fitness),
            );
        }
    }
    if let Some(a) = &report.analysis {
        let _ = writeln!(
            s,
            "\nOrders from significant effects ({} % intervals, B = {}); full tables in {}:",
            a.options.confidence * 100.0,
            a.options.resamples,
            out.join("effects.md").display()
        );
        for t in &a.tables {
            let order = t
                .order
                .render(&t.values, crate::stats::order::Notation::Unicode);
            let order = if order.is_empty() {
                "no significant difference".to_string()
            } else {
                order
            };
            let _ = writeln!(
                s,
                "  {:<12} {:<11} {order}",
                t.measure.name(),
                t.parameter.name()
            );
        }
    }
    s
}

/// "4.2 min", "3.1 h", "12.0 days".
fn duration(seconds: f64) -> String {
    if seconds < 3600.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 3.0 * 86_400.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} days", seconds / 86_400.0)
    }
}

/// The `--dry-run` listing: every run with its seed and folder, and the projection.
pub fn render_dry_run(config: &Config, out: &Path) -> Result<String, SweepError> {
    use std::fmt::Write;
    config.validate()?;
    let runs = plan(config);
    let settings = config.run_settings();
    let p = projection(config, &runs)?;
    let mut s = String::new();
    let _ = writeln!(s, "{:<40} {:>20}  status", "run", "seed");
    let mut finished = 0;
    for spec in &runs {
        let status = match Done::read_valid(&run_dir(out, spec), spec, &settings) {
            Completion::Finished(_) => {
                finished += 1;
                "finished"
            }
            Completion::Unfinished => "to do",
            Completion::OtherSettings => "CONFLICT: other settings",
        };
        let _ = writeln!(s, "{:<40} {:>20}  {status}", spec.name(), spec.seed);
    }
    let rate: Vec<String> = config
        .sweep
        .robots
        .iter()
        .map(|r| format!("{r} {:.0}", steps_per_s(r)))
        .collect();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let _ = writeln!(
        s,
        "\n{} runs ({} finished) × {} evaluations = {} evaluations, {} physics steps;\n\
         projected {:.2} core-hours ({} wall on {cores} free cores) at the \
         measured single-core rates in steps/s ({}; release build on the 2-core \
         development machine, see sweep::MEASURED_STEPS_PER_S).\n\
         Output: {}",
        p.runs,
        finished,
        config.map_elites.evaluations,
        p.evaluations,
        p.physics_steps,
        p.core_hours,
        duration(p.core_hours * 3600.0 / cores as f64),
        rate.join(", "),
        out.display()
    );
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FNV-1a and SplitMix64 written out independently, bit by bit as their references
    /// define them, to pin the seed derivation.
    fn reference_seed(master: u64, identity: &str) -> u64 {
        let mut h = 14_695_981_039_346_656_037u64;
        for b in identity.bytes() {
            h = (h ^ b as u64).wrapping_mul(1_099_511_628_211);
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
    fn fnv_and_splitmix_match_published_values() {
        // FNV-1a 64 test vectors (Fowler–Noll–Vo reference): "" and "a".
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        // SplitMix64 seeded with 0: first output.
        assert_eq!(splitmix64(0), 0xe220a8397b1dcdaf);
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

    #[test]
    fn paper_projection_counts_steps() {
        let c = Preset::Paper.config();
        let p = projection(&c, &plan(&c)).unwrap();
        assert_eq!(p.runs, 2880);
        assert_eq!(p.evaluations, 2880 * 20_000);
        assert_eq!(p.physics_steps, 2880 * 20_000 * 640);
    }
}

#[cfg(test)]
mod shard_tests {
    use super::*;

    #[test]
    fn shards_parse_and_reject_out_of_range() {
        assert_eq!(
            "2/5".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 5 }
        );
        for bad in ["5/5", "0/0", "-1/3", "1", "a/b", "1/3/4"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn the_environment_of_a_job_array_picks_the_shard() {
        let env = |pairs: &'static [(&'static str, &'static str)]| {
            move |name: &str| {
                pairs
                    .iter()
                    .find(|(k, _)| *k == name)
                    .map(|(_, v)| v.to_string())
            }
        };
        assert_eq!(Shard::from_env(env(&[])).unwrap(), None);
        assert_eq!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "10")
            ]))
            .unwrap(),
            Some(Shard {
                index: 4,
                count: 10
            })
        );
        // An array declared --array=1-10 counts from 1.
        assert_eq!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "10"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_COUNT", "10")
            ]))
            .unwrap(),
            Some(Shard {
                index: 9,
                count: 10
            })
        );
        assert_eq!(
            Shard::from_env(env(&[
                ("JOB_COMPLETION_INDEX", "0"),
                ("GAITMAP_SHARD_COUNT", "3")
            ]))
            .unwrap(),
            Some(Shard { index: 0, count: 3 })
        );
        assert!(Shard::from_env(env(&[("JOB_COMPLETION_INDEX", "0")])).is_err());
        assert!(
            Shard::from_env(env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "3")
            ]))
            .is_err()
        );
    }

    #[test]
    fn the_paper_sweep_splits_evenly_over_a_job_array() {
        let runs = plan(&Preset::Paper.config());
        assert_eq!(runs.len(), 2880);
        let count = 1000;
        let mut sizes = vec![0usize; count];
        for i in 0..runs.len() {
            let shard = (0..count)
                .find(|&k| Shard { index: k, count }.contains(i))
                .unwrap();
            sizes[shard] += 1;
        }
        let (min, max) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
        assert!(max - min <= 1, "shard sizes {min}..{max}");
        // Each run is in exactly one shard.
        assert_eq!(sizes.iter().sum::<usize>(), 2880);
        // 100 shards: every shard holds runs of every robot (costs are mixed, not lumped).
        for k in 0..100 {
            let s = Shard {
                index: k,
                count: 100,
            };
            let mut names: Vec<&str> = runs
                .iter()
                .enumerate()
                .filter(|(i, _)| s.contains(*i))
                .map(|(_, r)| r.robot.as_str())
                .collect();
            names.sort();
            names.dedup();
            assert_eq!(names.len(), 4, "shard {k} holds only {names:?}");
        }
    }
}
