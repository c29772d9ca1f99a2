//! `gaitmap inspect DIR`: a sweep folder's runs with their identity and state (finished,
//! claimed and by whom, damaged, missing, …), as a table or as JSON for scripts. A thin
//! wrapper over [`crate::sweep::inspect`].

use std::path::PathBuf;

use crate::sweep;

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap inspect results/sweep-quick\n  \
    gaitmap inspect results/paper --json > runs.json\n\n\
    The runs are the plan of DIR/sweep.toml, in plan order; each is finished (its done.json\n\
    verified, as a resume verifies it), claimed (claim.json names the host and pid), damaged\n\
    (a sweep redoes it), other_settings, unfinished (a folder without either) or missing (no\n\
    folder). Only reads: safe beside a running sweep. The JSON's fields are listed in\n\
    docs/file-formats.md.")]
pub struct Args {
    /// Sweep folder (holding the sweep.toml that `gaitmap sweep` wrote, and runs/)
    pub dir: PathBuf,
    /// Print one JSON document instead of the table
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    let inspection = sweep::inspect(&args.dir)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&inspection)?);
    } else {
        print!("{}", sweep::render_inspection(&inspection));
    }
    Ok(())
}
