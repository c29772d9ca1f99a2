//! The paper's statistics of a gaitmap sweep (docs/experiment.md, "Statistics"): the
//! crate `gaitmap-stats` computes them for any table of runs, and this module feeds it a
//! sweep's files and writes its tables beside them.
//!
//! Data flows `summary.csv` ─▶ [`summary`] ─▶ [`analyze`] (grouping, Cliff's and the
//! Pareto delta, the stratified bootstrap, the orders) ─▶ `effects.{csv,md,tex}`
//! ([`analyze_dir`]). [`normalised`] adds Mouret & Clune's measures from every run's
//! `archive.csv`, [`budget`] the same analysis after fewer evaluations from every run's
//! `progress.csv`, and [`runs_traces`] that of a table of another tool's traces. Everything
//! `gaitmap-stats` defines is re-exported here, so the rest of gaitmap names one
//! `stats`. Figures are not made here.

pub mod budget;
pub mod normalised;
pub mod runs_traces;
pub mod summary;

use std::path::{Path, PathBuf};

pub use gaitmap_stats::*;
pub use summary::{from_rows, read_summary};

impl From<crate::logs::LogError> for StatsError {
    fn from(e: crate::logs::LogError) -> StatsError {
        StatsError::Input(Box::new(e))
    }
}

/// Where an analysis comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum AnalysisSource {
    /// `DIR/effects.csv`, as `gaitmap analyze` wrote it.
    File(PathBuf),
    /// Computed on the spot with these options, because effects.csv was missing or
    /// older than summary.csv.
    Computed { reason: String },
}

impl AnalysisSource {
    /// Where the effect sizes come from, in one line: the file, or why they were computed.
    pub fn describe(&self) -> String {
        match self {
            AnalysisSource::File(p) => p.display().to_string(),
            AnalysisSource::Computed { reason } => reason.clone(),
        }
    }
}

/// `dir/effects.csv` when it is at least as new as `dir/summary.csv` (whose rows are
/// `runs`), else a fresh analysis with the default options (nothing is written).
pub fn load_analysis(
    dir: &Path,
    runs: &[RunSummary],
) -> Result<(Analysis, AnalysisSource), StatsError> {
    let effects = dir.join(OUTPUT_FILES[0]);
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let reason = match (
        modified(&effects),
        modified(&dir.join(crate::logs::SUMMARY_FILE)),
    ) {
        (None, _) => "effects.csv is missing".to_string(),
        (Some(e), Some(s)) if e < s => "effects.csv is older than summary.csv".to_string(),
        _ => {
            let analysis = read_effects(&effects, runs.len())?;
            return Ok((analysis, AnalysisSource::File(effects)));
        }
    };
    let options = AnalyzeOptions::default();
    let analysis = analyze(runs, &options)?;
    Ok((
        analysis,
        AnalysisSource::Computed {
            reason: format!(
                "{reason}; computed here with B = {}, {} % intervals, seed {} \
                 (run `gaitmap analyze` to write the tables)",
                options.resamples,
                options.confidence * 100.0,
                options.seed
            ),
        },
    ))
}

/// Reads `dir/summary.csv`, analyses it and writes `dir/effects.csv`, `dir/effects.md` and
/// `dir/effects.tex`, each atomically (temporary file, then rename). The sweep calls this
/// at its end; `gaitmap analyze` is a thin wrapper.
pub fn analyze_dir(dir: &Path, options: &AnalyzeOptions) -> Result<Analysis, StatsError> {
    analyze_dir_with(dir, options, false)
}

/// [`analyze_dir`], with Mouret & Clune's normalised measures as extra tables when
/// `normalised` (read from every run's `archive.csv`, [`normalised`]).
pub fn analyze_dir_with(
    dir: &Path,
    options: &AnalyzeOptions,
    normalised: bool,
) -> Result<Analysis, StatsError> {
    let path = dir.join(crate::logs::SUMMARY_FILE);
    let rows = crate::logs::read_summary(&path)?;
    let mut runs = from_rows(&rows, &path)?;
    if normalised {
        normalised::attach(dir, &rows, &mut runs)?;
    }
    let analysis = analyze(&runs, options)?;
    write_tables(dir, &analysis)?;
    Ok(analysis)
}

/// Writes `analysis` as `dir/effects.csv`, `dir/effects.md` and `dir/effects.tex`, each
/// atomically (temporary file, then rename; `dir` is made if missing), and returns their
/// paths.
pub fn write_tables(dir: &Path, analysis: &Analysis) -> Result<Vec<PathBuf>, StatsError> {
    std::fs::create_dir_all(dir).map_err(|source| StatsError::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let outputs = [
        render_csv(analysis),
        render_markdown(analysis),
        render_latex(analysis),
    ];
    let mut written = Vec::new();
    for (name, text) in OUTPUT_FILES.iter().zip(&outputs) {
        let path = dir.join(name);
        write_atomically(&path, text.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), StatsError> {
    crate::fsutil::write_atomically(path, bytes).map_err(|source| StatsError::Write {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quick() -> AnalyzeOptions {
        AnalyzeOptions {
            resamples: 499,
            ..AnalyzeOptions::default()
        }
    }

    #[test]
    fn the_config_default_of_the_fewest_runs_is_the_statistics_one() {
        assert_eq!(
            crate::config::SweepConfig::default().min_runs_per_arm,
            MIN_RUNS_PER_ARM
        );
    }

    #[test]
    fn analyze_dir_writes_all_outputs_and_leaves_no_temporary_files() {
        let dir = tempfile::tempdir().unwrap();
        let mut text =
            String::from("robot,resolution,mutation,sigma,precision,coverage,reliability\n");
        for i in 0..6 {
            text.push_str(&format!(
                "r,5,all-hard,0.1,{},0.5,0.5\nr,7,all-hard,0.1,0.{i},0.4,0.1\n",
                2 + i
            ));
        }
        std::fs::write(dir.path().join("summary.csv"), text).unwrap();
        let analysis = analyze_dir(dir.path(), &quick()).unwrap();
        assert_eq!(analysis.runs, 12);
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            ["effects.csv", "effects.md", "effects.tex", "summary.csv"]
        );
        let md = std::fs::read_to_string(dir.path().join("effects.md")).unwrap();
        assert_eq!(md, render_markdown(&analysis));
    }
}
