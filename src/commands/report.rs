//! `gaitmap report DIR`: the sweep's figures and HTML page (SPEC §8). A thin wrapper over
//! [`gaitmap::report::write_report`](crate::report::write_report).

use std::path::PathBuf;

use crate::report::{self, AnalysisSource};

/// Reads DIR/summary.csv, DIR/runs/*/ and DIR/effects.csv; writes DIR/report/index.html
/// with every figure beside it as SVG and PNG.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap report runs/paper            # then open runs/paper/report/index.html\n  \
    scripts/check-report runs/paper      # screenshot the page in headless Chromium")]
pub struct Args {
    /// Sweep folder holding summary.csv (and runs/, effects.csv), e.g. runs/paper
    pub dir: PathBuf,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    // ReportError messages already name the file and the problem.
    let summary = report::write_report(&args.dir)?;
    if let AnalysisSource::Computed { reason } = &summary.analysis {
        eprintln!("note: {reason}");
    }
    if summary.unreadable_folders > 0 {
        eprintln!(
            "note: {} run folders could not be read (listed on the page)",
            summary.unreadable_folders
        );
    }
    eprintln!(
        "wrote {} ({} figures as SVG and PNG; {} runs, {} run folders)",
        summary.index.display(),
        summary.figures.len(),
        summary.runs,
        summary.run_folders
    );
    Ok(())
}
