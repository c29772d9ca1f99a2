//! `gaitmap compare DIR`: a sweep's Table III and robot3 medians beside the paper's. A
//! thin wrapper over [`crate::compare`].

use std::path::PathBuf;

use crate::compare;
use crate::reference;

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap compare results/sweep-quick\n  \
    gaitmap compare results/reproduce --json > against-the-paper.json\n\n\
    Uses DIR/effects.csv when it is newer than DIR/summary.csv (run `gaitmap analyze DIR`\n\
    to write it), else computes the effect sizes in memory. Cells, orders and medians the\n\
    sweep has no runs for are listed as not in this sweep.")]
pub struct Args {
    /// Sweep folder holding summary.csv, e.g. results/sweep-quick
    pub dir: PathBuf,
    /// Print one JSON object instead of the text
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let c = compare::compare_dir(&args.dir, &reference::paper())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&c)?);
    } else {
        print!("{}", compare::render_text(&c));
    }
    Ok(())
}
