//! `gaitmap merge DIR`: after a sharded sweep, rebuilds `summary.csv` from the finished
//! run folders, runs the statistics and writes the report, and lists the runs still
//! missing with the command that would finish them. A thin wrapper over
//! [`crate::sweep::merge`].

use std::path::PathBuf;

use crate::config::Config;
use crate::sweep;

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap merge results/paper                      # uses results/paper/sweep.toml\n  \
    gaitmap merge results/paper --config paper.toml\n\n\
    Exits with status 3 when runs are missing (after writing what the finished runs give).")]
pub struct Args {
    /// Sweep folder (holding runs/ and the sweep.toml that `gaitmap sweep` wrote)
    pub dir: PathBuf,
    /// The sweep's configuration [default: DIR/sweep.toml]
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// A report without the robots' pictures and the elites' videos (no OpenGL needed)
    #[arg(long)]
    pub no_media: bool,
}

/// Exit status when the sweep is not complete.
pub(crate) const INCOMPLETE: i32 = 3;

pub fn run(args: &Args) -> anyhow::Result<()> {
    let config_path = args
        .config
        .clone()
        .unwrap_or_else(|| args.dir.join("sweep.toml"));
    if !config_path.is_file() {
        anyhow::bail!(
            "{} not found: give the sweep's configuration with --config (no sweep has started in {}?)",
            config_path.display(),
            args.dir.display()
        );
    }
    let mut config = Config::from_file(&config_path)?;
    // The folder's own sweep.toml names its engine (nothing: the default). A configuration
    // given by hand that names none means this build's, as it does for a sweep.
    if args.config.is_some() && config.sweep.engine.is_none() {
        config.sweep.engine = gaitmap_mujoco::engine::tag();
    }
    let report = crate::report::ReportOptions::with_media(!args.no_media);
    // The library's messages name the folder and the reason on one line.
    let merge = sweep::merge(&config, &args.dir, &report)?;
    let total = merge.finished.len() + merge.missing.len();
    println!(
        "merge: {} of {total} runs finished; {}",
        merge.finished.len(),
        args.dir.join(crate::logs::SUMMARY_FILE).display()
    );
    if let Some(r) = &merge.report {
        if let Some(why) = &r.media.unavailable {
            eprintln!("note: report without pictures and videos: {why}");
        }
        println!("report: {}", r.index.display());
    }
    if merge.missing.is_empty() {
        return Ok(());
    }
    println!("missing or unfinished ({}):", merge.missing.len());
    for (_, spec, damaged) in &merge.missing {
        match damaged {
            Some(why) => println!("  {} (damaged: {why}; it will be redone)", spec.name()),
            None => println!("  {}", spec.name()),
        }
    }
    println!(
        "finish them with (resumes, skipping finished runs):\n  gaitmap sweep --config {} --out {}",
        super::signals::shell_quote(&config_path.to_string_lossy()),
        super::signals::shell_quote(&args.dir.to_string_lossy())
    );
    std::process::exit(INCOMPLETE);
}
