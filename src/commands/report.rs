//! `gaitmap report DIR`: the sweep's figures and HTML page (docs/experiment.md, "Figures").
//! A thin wrapper over [`gaitmap::report::write_report`](crate::report::write_report).

use std::path::PathBuf;

use crate::report::{self, AnalysisSource, ReportOptions};

/// Reads DIR/summary.csv, DIR/runs/*/ and DIR/effects.csv; writes DIR/report/index.html
/// with every figure beside it as SVG and PNG.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    gaitmap report runs/paper            # then open runs/paper/report/index.html\n  \
    gaitmap report runs/paper --no-media # no robot pictures or gait videos (no OpenGL needed)\n  \
    scripts/check-report runs/paper      # screenshot the page in headless Chromium, play its videos\n\n\
The page shows a picture of each robot and, for each robot's best final map, videos of up to\n\
25 of its fittest elites (50 MB in all), rendered in parallel with MuJoCo's renderer (see\n\
`gaitmap render --help`); a click on a filled cell plays its video.")]
pub struct Args {
    /// Sweep folder holding summary.csv (and runs/, effects.csv), e.g. runs/paper
    pub dir: PathBuf,
    /// Leave out the robot pictures and the elites' videos
    #[arg(long)]
    pub no_media: bool,
}

pub fn run(args: &Args) -> anyhow::Result<()> {
    // ReportError messages already name the file and the problem.
    let options = ReportOptions::with_media(!args.no_media);
    let summary = report::write_report_with(&args.dir, &options)?;
    if let AnalysisSource::Computed { reason } = &summary.analysis {
        eprintln!("note: {reason}");
    }
    if summary.unreadable_folders > 0 {
        eprintln!(
            "note: {} run folders could not be read (listed on the page)",
            summary.unreadable_folders
        );
    }
    let media = &summary.media;
    if let Some(why) = &media.unavailable {
        eprintln!("note: pictures and videos left out: {why}");
    }
    if !args.no_media && media.unavailable.is_none() {
        eprintln!(
            "media: {} robot pictures, {} videos ({} frames, {:.1} MB) in {:.1} s",
            media.stills.len(),
            media.maps.iter().map(|m| m.videos.len()).sum::<usize>(),
            media.frames,
            media.total_bytes as f64 / 1e6,
            media.wall_s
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
