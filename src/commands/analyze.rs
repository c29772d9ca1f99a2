//! `gaitmap analyze DIR`: effect-size tables from a sweep's `summary.csv` (SPEC §7).

use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Sweep folder holding summary.csv
    pub dir: PathBuf,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    anyhow::bail!("analyze is not implemented yet ({})", args.dir.display())
}
