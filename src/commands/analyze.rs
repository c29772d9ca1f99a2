//! `gaitmap analyze DIR`: effect-size tables from a sweep's `summary.csv` (SPEC §7). A thin
//! wrapper over [`gaitmap::stats::analyze_dir`](crate::stats::analyze_dir).

use std::path::PathBuf;

use crate::stats::{self, AnalyzeOptions};

/// Reads DIR/summary.csv, writes DIR/effects.csv, DIR/effects.md and DIR/effects.tex, and
/// prints the Markdown tables.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap analyze runs/paper\n  \
    gaitmap analyze runs/paper --resamples 999 --seed 7      # quick look\n  \
    gaitmap analyze runs/paper --confidence 0.95\n  \
    gaitmap analyze runs/paper --at 350,1250,5000,final     # the tables after each budget\n  \
    gaitmap analyze runs/paper --normalised                 # + Mouret & Clune's measures")]
pub struct Args {
    /// Sweep folder holding summary.csv, e.g. runs/paper; the tables are written there too
    pub dir: PathBuf,

    /// Bootstrap resamples B per comparison, e.g. --resamples 999 for a quick look
    #[arg(long, default_value_t = AnalyzeOptions::default().resamples)]
    pub resamples: usize,

    /// Coverage of the bootstrap intervals; significant when the interval excludes 0,
    /// e.g. --confidence 0.95
    #[arg(long, default_value_t = AnalyzeOptions::default().confidence)]
    pub confidence: f64,

    /// Seed of the bootstrap (same seed, same intervals), e.g. --seed 7
    #[arg(long, default_value_t = AnalyzeOptions::default().seed)]
    pub seed: u64,

    /// Fewest runs of each value in every group for a comparison to count; with fewer it
    /// is "insufficient data", never significant
    #[arg(long, default_value_t = AnalyzeOptions::default().min_runs_per_arm)]
    pub min_runs: usize,

    /// Instead of the final tables: the same tables from the maps after each of these
    /// evaluation counts (read from every run's progress.csv; `final` = after the last
    /// evaluation), written to DIR/effects-at.csv and DIR/effects-at.md with the verdicts
    /// that change, e.g. --at 350,1250,5000,final
    #[arg(long, value_name = "LIST", conflicts_with = "normalised")]
    pub at: Option<String>,

    /// Also compare Mouret & Clune's (2015) normalised measures, normalised_precision and
    /// global_reliability: each cell scaled by the best fitness any run of the robot and
    /// resolution found there (read from every run's archive.csv)
    #[arg(long)]
    pub normalised: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let options = AnalyzeOptions {
        resamples: args.resamples,
        confidence: args.confidence,
        seed: args.seed,
        min_runs_per_arm: args.min_runs,
    };
    if let Some(list) = &args.at {
        let marks = stats::budget::parse_marks(list)?;
        eprintln!(
            "analyze: the tables after {} evaluations, from {}/runs/*/progress.csv",
            marks
                .iter()
                .map(|m| m.name())
                .collect::<Vec<_>>()
                .join(", "),
            args.dir.display()
        );
        let budget = stats::budget::analyze_dir_at(&args.dir, &marks, &options)?;
        print!("{}", stats::budget::render_markdown(&budget));
        eprintln!(
            "wrote {}, {}",
            args.dir.join(stats::budget::EFFECTS_AT_FILE).display(),
            args.dir.join(stats::budget::EFFECTS_AT_MARKDOWN).display()
        );
        return Ok(());
    }
    // StatsError messages already name the file and the problem.
    let analysis = stats::analyze_dir_with(&args.dir, &options, args.normalised)?;
    print!("{}", stats::render_markdown(&analysis));
    if analysis.tables.is_empty() {
        eprintln!("note: {}", stats::table::no_tables_reason(&analysis));
    }
    let written: Vec<String> = stats::OUTPUT_FILES
        .iter()
        .map(|f| args.dir.join(f).display().to_string())
        .collect();
    eprintln!("wrote {}", written.join(", "));
    Ok(())
}
