//! The sweep's report (docs/experiment.md, "Figures"): every figure of the paper as SVG and
//! PNG, and one HTML page, `DIR/report/index.html`, that shows them with the effect-size
//! tables, the partial orders, the run counts, the configuration and the versions. The page
//! works offline: its CSS is inline and its images are files beside it.
//!
//! Data flows `DIR/{summary.csv, runs/*, effects.csv}` ─▶ [`data`] ─▶ [`figures`] (with
//! [`attainment`] for the median attainment areas, drawn through [`plot`]) and [`html`].
//! No statistics are computed here: effect sizes come from `effects.csv` as `gaitmap
//! analyze` wrote it, or, when that is missing or older than `summary.csv`, from
//! [`crate::stats::analyze`] in memory (nothing is written beside the summary).

pub mod attainment;
pub mod data;
pub mod figures;
pub mod html;
pub mod media;
pub mod plot;

use std::path::{Path, PathBuf};

use crate::stats::StatsError;
use figures::FigureFile;

/// The folder inside the sweep folder that the report is written to.
pub(crate) const REPORT_DIR: &str = "report";
pub(crate) const INDEX_FILE: &str = "index.html";

/// Everything that stops a report. Messages are one line; causes are the `source`.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("sweep folder {} does not exist", .0.display())]
    NoDir(PathBuf),
    #[error("{} is missing: is this a sweep folder?", .0.display())]
    NoSummary(PathBuf),
    #[error(transparent)]
    Stats(#[from] StatsError),
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{} is not valid CSV: {source}", path.display())]
    Csv { path: PathBuf, source: csv::Error },
    #[error("{}: {message}", path.display())]
    Invalid { path: PathBuf, message: String },
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot draw figure {figure}: {message}")]
    Plot { figure: String, message: String },
}

pub use crate::stats::AnalysisSource;

/// What goes into a report besides the figures and tables.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// Robot pictures and elite videos within these limits; None: none.
    pub media: Option<media::MediaLimits>,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions::with_media(true)
    }
}

impl ReportOptions {
    /// With the default media limits, or without media.
    pub fn with_media(media: bool) -> ReportOptions {
        ReportOptions {
            media: media.then(media::MediaLimits::default),
        }
    }
}

/// What [`write_report`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSummary {
    /// `DIR/report/index.html`.
    pub index: PathBuf,
    pub figures: Vec<FigureFile>,
    /// Rows of summary.csv.
    pub runs: usize,
    /// Run folders whose progress.csv was read.
    pub run_folders: usize,
    /// Run folders that could not be read (named on the page).
    pub unreadable_folders: usize,
    pub analysis: AnalysisSource,
    pub media: media::Media,
}

/// Writes `dir/report/index.html` and its figures for the sweep folder `dir` (which must
/// hold `summary.csv`; `runs/*/` and `effects.csv` are used when present). Every file is
/// written atomically; figures of an earlier report that this one does not make are left
/// alone. With the default [`ReportOptions`]: robot pictures and elite videos too.
pub fn write_report(dir: &Path) -> Result<ReportSummary, ReportError> {
    write_report_with(dir, &ReportOptions::default())
}

/// [`write_report`] with the media chosen by `options`.
pub fn write_report_with(
    dir: &Path,
    options: &ReportOptions,
) -> Result<ReportSummary, ReportError> {
    let data = data::read_sweep(dir)?;
    let (analysis, source) = crate::stats::load_analysis(dir, &data.runs)?;
    let out = dir.join(REPORT_DIR);
    std::fs::create_dir_all(&out).map_err(|source| ReportError::Write {
        path: out.clone(),
        source,
    })?;
    // The budget analysis, when `gaitmap analyze --at` has made one.
    let budget_path = dir.join(crate::stats::budget::EFFECTS_AT_FILE);
    let budget = if budget_path.is_file() {
        crate::stats::budget::read_effects_at(&budget_path)?
    } else {
        Vec::new()
    };
    let figures = figures::write_figures(&data, &analysis, &budget, &out)?;
    let mut paper = crate::compare::compare(
        &data.rows,
        &data.runs,
        &analysis,
        &source.describe(),
        &crate::reference::paper(),
    );
    paper.not_builtin = crate::compare::not_builtin(dir, &data.rows);
    let media = match &options.media {
        Some(limits) => {
            let robots = figures::robots(&data.runs);
            let best: Vec<(String, &data::RunFolder)> = robots
                .iter()
                .filter_map(|r| figures::best_run(&data.folders, r).map(|f| (r.clone(), f)))
                .collect();
            media::write_media(&robots, &best, &out, limits)
        }
        None => media::Media::default(),
    };
    let page = html::render_page(&html::Page {
        data: &data,
        analysis: &analysis,
        source: &source,
        figures: &figures,
        media: &media,
        paper: &paper,
        budget: &budget,
    });
    let index = out.join(INDEX_FILE);
    crate::fsutil::write_atomically(&index, page.as_bytes()).map_err(|source| {
        ReportError::Write {
            path: index.clone(),
            source,
        }
    })?;
    Ok(ReportSummary {
        index,
        figures,
        runs: data.runs.len(),
        run_folders: data.folders.len(),
        unreadable_folders: data.unreadable.len(),
        analysis: source,
        media,
    })
}

/// Writes `out/report/index.html` and its figures for a table of runs (`gaitmap analyze
/// --table`): box plots of the objectives by factor value, the traces when there are any,
/// the effect sizes with their figures and orders, the effects over the budget when `--at`
/// made them. No media: a table has no gaits to show. Returns the page's path.
pub(crate) fn write_table_report(
    out: &Path,
    table: &Path,
    content: &figures::TableFigures,
) -> Result<PathBuf, ReportError> {
    let dir = out.join(REPORT_DIR);
    std::fs::create_dir_all(&dir).map_err(|source| ReportError::Write {
        path: dir.clone(),
        source,
    })?;
    let figures = figures::write_table_figures(content, &dir)?;
    let page = html::render_table_page(&html::TablePage {
        table,
        study: content.study,
        analysis: content.analysis,
        budget: content.budget,
        figures: &figures,
    });
    let index = dir.join(INDEX_FILE);
    crate::fsutil::write_atomically(&index, page.as_bytes()).map_err(|source| {
        ReportError::Write {
            path: index.clone(),
            source,
        }
    })?;
    Ok(index)
}
