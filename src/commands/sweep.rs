//! `gaitmap sweep`: the experiment's sweep of MAP-Elites runs (SPEC §6), resumable, with
//! the statistics at the end. A thin wrapper over [`crate::sweep`].

use std::path::PathBuf;

use crate::config::Config;
use crate::sweep::{self, Preset, Shard, SweepOptions};

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap sweep                                   # quick preset into results/sweep-quick\n  \
    gaitmap sweep --preset paper --dry-run          # list the paper's 2880 runs and their cost\n  \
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
    /// Output folder [default: results/sweep-<preset>, or results/sweep-<config name>]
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
    #[arg(long, value_name = "i/n")]
    pub shard: Option<String>,
    /// A report without the robots' pictures and the elites' videos (no OpenGL needed)
    #[arg(long)]
    pub no_media: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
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
        config.map_elites.evaluations = e;
    }
    if args.threads == Some(0) {
        anyhow::bail!("--threads must be at least 1");
    }
    config.validate()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("results/sweep-{label}")));
    if args.dry_run {
        print!("{}", sweep::render_dry_run(&config, &out)?);
        return Ok(());
    }
    let shard = match &args.shard {
        Some(s) => Some(s.parse::<Shard>()?),
        None => Shard::from_env(|name| std::env::var(name).ok())?,
    };
    let options = SweepOptions {
        out: out.clone(),
        threads: args.threads,
        quiet: args.quiet,
        shard,
        report: crate::report::ReportOptions::with_media(!args.no_media),
    };
    let report = sweep::execute(&config, &options)?;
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
            print!("{}", sweep::render_summary(&report, &out));
            if let Some(r) = &report.report {
                if let Some(why) = &r.media.unavailable {
                    eprintln!("note: report without pictures and videos: {why}");
                }
                println!("report: {}", r.index.display());
            }
        }
    }
    Ok(())
}
