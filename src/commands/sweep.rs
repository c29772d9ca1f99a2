//! `gaitmap sweep`: the experiment's sweep of MAP-Elites runs (docs/experiment.md, "The
//! sweep"), resumable, with the statistics at the end. A thin wrapper over
//! [`crate::sweep`].

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

use crate::config::Config;
use crate::sweep::{self, Preset, Shard, SweepError, SweepEvent, SweepOptions};

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap sweep                                   # quick preset into results/sweep-quick\n  \
    gaitmap sweep --preset paper --dry-run          # list the paper's 2880 runs and their cost\n  \
    gaitmap sweep --preset reproduce --out results/reproduce   # 2880 runs × 5000 evaluations\n  \
    gaitmap sweep --preset paper --out results/paper --threads 32\n  \
    gaitmap sweep --config configs/example.toml --runs 2 --evaluations 200\n\n\
    gaitmap sweep --preset paper --out /shared/paper --shard 3/100   # one share of many

    Running the same command again resumes: finished runs are skipped, unfinished ones redone.")]
pub struct Args {
    /// Named sweep; --config starts from the paper's defaults instead
    #[arg(long, value_enum)]
    pub preset: Option<Preset>,
    /// TOML configuration file (see configs/example.toml); unset keys keep the paper's
    /// defaults
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output folder [default: results/sweep-PRESET, or results/sweep-NAME for --config NAME.toml]
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: all cores]
    #[arg(long)]
    pub threads: Option<usize>,
    /// Runs per combination (overrides the preset or config)
    #[arg(long)]
    pub runs: Option<u32>,
    /// Evaluations per run (overrides the preset or config)
    #[arg(long)]
    pub evaluations: Option<u64>,
    /// List the runs with their seeds and the projected cost, and stop
    #[arg(long)]
    pub dry_run: bool,
    /// No progress output
    #[arg(long, short)]
    pub quiet: bool,
    /// Run only share i of n of the runs (0 <= i < n), e.g. one task of a job array; then
    /// `gaitmap merge DIR` builds the summary, statistics and report. Without it, Slurm's
    /// SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT (or Kubernetes' JOB_COMPLETION_INDEX with
    /// GAITMAP_SHARD_COUNT) are used when set
    #[arg(long, value_name = "i/n", value_parser = clap::value_parser!(Shard))]
    pub shard: Option<Shard>,
    /// A report without the robots' pictures and the elites' videos (no OpenGL needed)
    #[arg(long)]
    pub no_media: bool,
    /// Accept a budget below the initial population (then σ and the operator change
    /// nothing; for tests and timings)
    #[arg(long)]
    pub allow_short_budget: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let (config, label) = configuration(args)?;
    let threads = super::threads_flag(args.threads)?;
    config.validate()?;
    config.check_budgets(args.allow_short_budget)?;
    sweep::check_folder_names(&config)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("results/sweep-{label}")));
    // Before the dry run, which must refuse whatever the real run refuses.
    let shard = match args.shard {
        Some(s) => Some(s),
        None => Shard::from_env(|name| std::env::var(name).ok())?,
    };
    if args.dry_run {
        print!("{}", sweep::dry_run_text(&config, &out)?);
        if let Some(shard) = shard {
            let share = sweep::plan(&config)
                .iter()
                .enumerate()
                .filter(|(i, _)| shard.contains(*i))
                .count();
            println!("shard {shard}: {share} of these runs");
        }
        return Ok(());
    }
    let options = SweepOptions {
        out: out.clone(),
        threads,
        shard,
        report: crate::report::ReportOptions::with_media(!args.no_media),
        allow_short_budget: args.allow_short_budget,
    };
    super::signals::end_with_resume_hint(
        "finished runs are kept, the others will be redone",
        &super::signals::this_command(),
    );
    let progress = Progress::new(args.quiet);
    let result = sweep::execute(&config, &options, &|event| progress.event(event));
    progress.finish();
    let report = match result {
        Err(SweepError::RunsFailed { total, failures }) => {
            for f in &failures {
                eprintln!("gaitmap: run failed: {f}");
            }
            if failures.len() == total {
                anyhow::bail!(
                    "every one of the {total} runs failed (listed above): run the same command again to redo them once the cause is fixed"
                );
            }
            anyhow::bail!(
                "{} of {total} runs failed (listed above); the others are finished: run the same command again to redo the failed ones",
                failures.len()
            );
        }
        other => other?,
    };
    print_outcome(&report, &out);
    Ok(())
}

/// The sweep's configuration (the file's, or the preset's, with the flags that override
/// it) and the label of its default output folder.
fn configuration(args: &Args) -> anyhow::Result<(Config, String)> {
    if args.preset.is_some() && args.config.is_some() {
        anyhow::bail!("give either --preset or --config, not both");
    }
    let (mut config, label) = match (&args.config, args.preset) {
        (Some(path), _) => (
            Config::from_file(path)?,
            path.file_stem()
                .map_or("config".into(), |s| s.to_string_lossy().into_owned()),
        ),
        (None, preset) => {
            let p = preset.unwrap_or(Preset::Quick);
            (p.config(), p.name().to_string())
        }
    };
    if let Some(r) = args.runs {
        config.sweep.runs = r;
    }
    if let Some(e) = args.evaluations {
        // A factor of the same key would set every run's budget after the flag.
        if config.sweep.factors.contains_key("map_elites.evaluations") {
            anyhow::bail!(
                "--evaluations {e} and the sweep factor \"map_elites.evaluations\" both set the budget: drop the flag or the factor"
            );
        }
        config.map_elites.evaluations = e;
    }
    config.resolve_engine()?;
    Ok((config, label))
}

/// What a finished sweep or shard prints: the summary and the report's place, or the
/// shard's line with the merge to run next.
fn print_outcome(report: &sweep::SweepReport, out: &std::path::Path) {
    match report.shard {
        Some(shard) => println!(
            "shard {shard}: {} runs finished ({} made now, {} already done) in {:.1} s; when every shard is done: gaitmap merge {}",
            report.finished.len(),
            report.made,
            report.skipped,
            report.wall_s,
            out.display()
        ),
        None => {
            print!("{}", sweep::summary_text(report, out));
            if let Some(r) = &report.report {
                if let Some(why) = &r.media.unavailable {
                    eprintln!("note: report without pictures and videos: {why}");
                }
                println!("report: {}", r.index.display());
            }
        }
    }
}

/// Evaluations done across all runs, as a bar on a terminal or as a plain line on stderr
/// every ten seconds and at the end of each run.
struct Progress {
    quiet: bool,
    bar: OnceLock<indicatif::ProgressBar>,
    done: AtomicU64,
    total: AtomicU64,
    runs_done: AtomicUsize,
    runs_total: AtomicUsize,
    start: Instant,
    last_line: Mutex<Instant>,
}

const PLAIN_INTERVAL: Duration = Duration::from_secs(10);

impl Progress {
    fn new(quiet: bool) -> Progress {
        Progress {
            quiet,
            bar: OnceLock::new(),
            done: AtomicU64::new(0),
            total: AtomicU64::new(0),
            runs_done: AtomicUsize::new(0),
            runs_total: AtomicUsize::new(0),
            start: Instant::now(),
            last_line: Mutex::new(Instant::now()),
        }
    }

    fn event(&self, event: SweepEvent) {
        // Runs not made as planned are said even when quiet: they are not progress.
        let say = |line: String| match self.bar.get() {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        };
        match event {
            SweepEvent::RunDamaged { run, why } => {
                return say(format!("damaged {}: {why}; it will be redone", run.name()));
            }
            SweepEvent::RunSkipped { run, why, .. } => {
                say(format!("skipped {}: {why}", run.name()));
            }
            SweepEvent::RunWaiting { run, why } => {
                return say(format!(
                    "waiting for {}: {why}; it is checked when released",
                    run.name()
                ));
            }
            _ => {}
        }
        if self.quiet {
            return;
        }
        match event {
            SweepEvent::RunDamaged { .. } | SweepEvent::RunWaiting { .. } => {}
            SweepEvent::Started { runs, evaluations } => {
                self.total.store(evaluations, Ordering::Relaxed);
                self.runs_total.store(runs, Ordering::Relaxed);
                if std::io::stderr().is_terminal() {
                    let bar = indicatif::ProgressBar::new(evaluations);
                    bar.set_style(
                        indicatif::ProgressStyle::with_template(
                            "{elapsed_precise} [{bar:40}] {pos}/{len} evaluations, {msg} ETA {eta}",
                        )
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                        .progress_chars("=> "),
                    );
                    bar.set_message(format!("0/{runs} runs,"));
                    let _ = self.bar.set(bar);
                }
            }
            SweepEvent::Evaluation => self.add(1, true),
            SweepEvent::RunSkipped {
                unused_evaluations, ..
            } => {
                self.runs_done.fetch_add(1, Ordering::Relaxed);
                self.add(unused_evaluations, false);
            }
            SweepEvent::RunEnded {
                run,
                failed,
                unused_evaluations,
            } => {
                let runs = self.runs_done.fetch_add(1, Ordering::Relaxed) + 1;
                self.add(unused_evaluations, false);
                if let Some(bar) = self.bar.get() {
                    bar.set_message(format!(
                        "{runs}/{} runs,",
                        self.runs_total.load(Ordering::Relaxed)
                    ));
                } else {
                    let what = if failed { "FAILED" } else { "finished" };
                    eprintln!(
                        "{what} {}; {}",
                        run.name(),
                        self.line(self.done.load(Ordering::Relaxed))
                    );
                }
            }
        }
    }

    fn add(&self, n: u64, plain_line: bool) {
        let done = self.done.fetch_add(n, Ordering::Relaxed) + n;
        if let Some(bar) = self.bar.get() {
            bar.inc(n);
            return;
        }
        if plain_line
            && let Ok(mut last) = self.last_line.try_lock()
            && last.elapsed() >= PLAIN_INTERVAL
        {
            *last = Instant::now();
            eprintln!("{}", self.line(done));
        }
    }

    fn line(&self, done: u64) -> String {
        let total = self.total.load(Ordering::Relaxed);
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta = if done > 0 {
            format!(
                ", ETA {:.0} s",
                elapsed / done as f64 * (total - done.min(total)) as f64
            )
        } else {
            String::new()
        };
        format!(
            "sweep: {done}/{total} evaluations ({:.1} %), {}/{} runs, {elapsed:.0} s{eta}",
            100.0 * done as f64 / total.max(1) as f64,
            self.runs_done.load(Ordering::Relaxed),
            self.runs_total.load(Ordering::Relaxed)
        )
    }

    fn finish(&self) {
        if let Some(bar) = self.bar.get() {
            bar.finish_and_clear();
        }
    }
}
