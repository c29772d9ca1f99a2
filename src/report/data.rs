//! Reading what a sweep left on disk, as far as the figures need it: the final measures of
//! every run (`summary.csv`, through [`crate::stats::read_summary`]), each run folder's
//! identity and settings (`meta.json`), its coverage and precision at a fixed grid of
//! evaluations (`progress.csv`), and the final map of chosen runs (`archive.csv`). Every
//! file is read through its row type in [`crate::logs`].
//!
//! Run folders are found by scanning `DIR/runs/*/progress.csv`. Nothing here plots, and
//! nothing is written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::ReportError;
use crate::identity::RunSpec;
use crate::logs::{self, LogError, Meta, SummaryRow};
use crate::stats::{self, RunSummary};

/// The paper's budget, against which the marks of the traces are placed
/// (docs/experiment.md, "Figures").
pub(crate) const PAPER_BUDGET: u64 = 20_000;
/// The paper's marks: evaluations 350, 1250 and 5000 of 20 000.
pub(crate) const PAPER_MARKS: [u64; 3] = [350, 1250, 5000];

/// e.g. `r = 5, σ = 0.05, all-hard, run 3`.
pub(crate) fn describe(spec: &RunSpec) -> String {
    format!(
        "r = {}, σ = {}, {}, run {}",
        spec.resolution, spec.sigma, spec.mutation, spec.run
    )
}

/// Evaluations at which every trace is sampled, shared by all runs so they can be
/// averaged: dense early (where the measures move fastest), always including the marks
/// and the last evaluation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SampleGrid {
    pub evaluations: Vec<u64>,
    /// The mark evaluations (the paper's 350, 1250, 5000 scaled to the budget) and their
    /// positions in `evaluations`.
    pub marks: [(u64, usize); 3],
    pub budget: u64,
}

impl SampleGrid {
    /// Around 300 samples for a budget of `budget` evaluations (at least 1).
    pub fn new(budget: u64) -> SampleGrid {
        let budget = budget.max(1);
        let marks = mark_evaluations(budget);
        let mut evaluations: Vec<u64> = Vec::new();
        let steps = 200;
        for i in 0..=steps {
            // Geometric from 1 to the budget, and linear, for a smooth curve at both ends.
            let geometric = (budget as f64)
                .powf(f64::from(i) / f64::from(steps))
                .round() as u64;
            let linear = (budget as f64 * f64::from(i) / f64::from(steps)).round() as u64;
            evaluations.extend([geometric.clamp(1, budget), linear.clamp(1, budget)]);
        }
        evaluations.extend(marks);
        evaluations.sort_unstable();
        evaluations.dedup();
        let position = |e: u64| evaluations.binary_search(&e).expect("marks are sampled");
        let marks = marks.map(|m| (m, position(m)));
        SampleGrid {
            evaluations,
            marks,
            budget,
        }
    }
}

/// The paper's marks at 350/20000, 1250/20000 and 5000/20000 of `budget`, at least 1.
pub(crate) fn mark_evaluations(budget: u64) -> [u64; 3] {
    PAPER_MARKS.map(|m| {
        let scaled = (m as f64 * budget as f64 / PAPER_BUDGET as f64).round() as u64;
        scaled.clamp(1, budget.max(1))
    })
}

/// One run's coverage and precision at the evaluations of a [`SampleGrid`]. A run that
/// stopped early keeps its last map, so its last values carry forward.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Trace {
    pub coverage: Vec<f64>,
    pub precision: Vec<f64>,
}

/// The state after a run's last evaluation, from its last `progress.csv` row.
pub(crate) type FinalMeasures = logs::MapMeasures;

/// A run folder under `DIR/runs/`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RunFolder {
    pub path: PathBuf,
    /// The run's meta.json: its identity and settings (budget, extents).
    pub meta: Meta,
    pub trace: Trace,
    pub last: FinalMeasures,
}

impl RunFolder {
    pub fn spec(&self) -> &RunSpec {
        &self.meta.run
    }
    #[cfg(test)]
    pub fn budget(&self) -> u64 {
        self.meta.settings.map_elites.evaluations
    }
}

/// One filled cell of a final map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ArchiveCell {
    pub turn_index: usize,
    pub forward_index: usize,
    pub fitness: f64,
}

/// Everything read from a sweep folder.
#[derive(Debug)]
pub(crate) struct SweepData {
    pub dir: PathBuf,
    /// The rows of summary.csv.
    pub rows: Vec<SummaryRow>,
    /// One per row of summary.csv.
    pub runs: Vec<RunSummary>,
    /// Counts of the `stop_reason` column, e.g. budget: 230, tilted: 10.
    pub stop_reasons: BTreeMap<String, usize>,
    /// Sum of the `unstable_evaluations` column, when the summary has it.
    pub unstable_evaluations: Option<u64>,
    pub grid: SampleGrid,
    pub folders: Vec<RunFolder>,
    /// Folders with a progress.csv that could not be read, and why.
    pub unreadable: Vec<(PathBuf, LogError)>,
    /// The sweep-level configuration file (`sweep.toml`) as written, if present.
    pub sweep_config: Option<(String, String)>,
}

/// Sweep-level configuration files the report shows verbatim, first found wins.
const SWEEP_CONFIG_FILES: [&str; 3] = ["sweep.toml", "config.toml", "sweep.json"];

/// Reads the sweep folder `dir`: summary.csv is required, run folders are optional.
pub(crate) fn read_sweep(dir: &Path) -> Result<SweepData, ReportError> {
    if !dir.is_dir() {
        return Err(ReportError::NoDir(dir.to_path_buf()));
    }
    let summary = dir.join(logs::SUMMARY_FILE);
    if !summary.is_file() {
        return Err(ReportError::NoSummary(summary));
    }
    let rows = logs::read_summary(&summary).map_err(stats::StatsError::from)?;
    let runs = stats::from_rows(&rows, &summary)?;
    let mut stop_reasons = BTreeMap::new();
    for reason in rows.iter().filter_map(|r| r.stop_reason) {
        *stop_reasons.entry(reason.name().to_string()).or_insert(0) += 1;
    }
    let unstable_evaluations = rows
        .iter()
        .map(|r| r.unstable_evaluations)
        .sum::<Option<u64>>();

    let progress_files = find_progress_files(&dir.join("runs"))?;
    let metas: Vec<Result<Meta, LogError>> = progress_files
        .par_iter()
        .map(|p| logs::read_meta(p.parent().expect("a file in a folder")))
        .collect();
    let budget = metas
        .iter()
        .filter_map(|m| m.as_ref().ok().map(|m| m.settings.map_elites.evaluations))
        .max()
        .unwrap_or(PAPER_BUDGET);
    let grid = SampleGrid::new(budget);

    let read: Vec<(PathBuf, Result<RunFolder, LogError>)> = progress_files
        .par_iter()
        .zip(metas)
        .map(|(p, meta)| {
            let folder = p.parent().expect("a file in a folder").to_path_buf();
            let result = meta.and_then(|m| read_folder(&folder, m, &grid));
            (folder, result)
        })
        .collect();
    let mut folders = Vec::new();
    let mut unreadable = Vec::new();
    for (path, r) in read {
        match r {
            Ok(f) => folders.push(f),
            Err(why) => unreadable.push((path, why)),
        }
    }

    let sweep_config = SWEEP_CONFIG_FILES.iter().find_map(|name| {
        crate::fsutil::read_text_bounded(&dir.join(name), crate::fsutil::limits::SMALL_TEXT, false)
            .ok()
            .map(|text| (name.to_string(), text))
    });
    Ok(SweepData {
        dir: dir.to_path_buf(),
        rows,
        runs,
        stop_reasons,
        unstable_evaluations,
        grid,
        folders,
        unreadable,
        sweep_config,
    })
}

/// `runs/*/progress.csv`, sorted by path; none when `runs/` does not exist.
fn find_progress_files(runs: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let entries = match std::fs::read_dir(runs) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(source) => {
            return Err(ReportError::Read {
                path: runs.to_path_buf(),
                source,
            });
        }
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path().join(logs::PROGRESS_FILE))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    Ok(files)
}

/// One run's trace and final measures from its `progress.csv`, sampled at `grid`.
fn read_folder(folder: &Path, meta: Meta, grid: &SampleGrid) -> Result<RunFolder, LogError> {
    let read = logs::read_measures_at(folder, &grid.evaluations)?;
    let trace = Trace {
        coverage: read.at.iter().map(|m| m.measures.coverage).collect(),
        precision: read.at.iter().map(|m| m.measures.precision).collect(),
    };
    let last = read.last;
    Ok(RunFolder {
        path: folder.to_path_buf(),
        meta,
        trace,
        last,
    })
}

/// The filled cells of `folder`'s archive.csv, on the run's own r × r grid.
pub(crate) fn read_archive(folder: &RunFolder) -> Result<Vec<ArchiveCell>, ReportError> {
    let (rows, _genes) = logs::read_archive(&folder.path).map_err(stats::StatsError::from)?;
    let r = folder.spec().resolution as usize;
    rows.into_iter()
        .map(|row| {
            if row.turn_index >= r || row.forward_index >= r || !row.fitness.is_finite() {
                return Err(ReportError::Invalid {
                    path: folder.path.join(logs::ARCHIVE_FILE),
                    message: format!(
                        "cell {} ({}, {}) with fitness {} does not fit the {r} × {r} grid",
                        row.cell, row.turn_index, row.forward_index, row.fitness
                    ),
                });
            }
            Ok(ArchiveCell {
                turn_index: row.turn_index,
                forward_index: row.forward_index,
                fitness: row.fitness,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_scale_with_the_budget() {
        assert_eq!(mark_evaluations(20_000), [350, 1250, 5000]);
        assert_eq!(mark_evaluations(2_000), [35, 125, 500]);
        assert_eq!(mark_evaluations(10), [1, 1, 3]);
        let grid = SampleGrid::new(20_000);
        assert_eq!(grid.marks.map(|(e, i)| grid.evaluations[i] == e), [true; 3]);
        assert_eq!(grid.evaluations.first(), Some(&1));
        assert_eq!(grid.evaluations.last(), Some(&20_000));
        assert!(grid.evaluations.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn traces_carry_the_last_map_forward() {
        let dir = tempfile::tempdir().unwrap();
        let mut text = String::from(
            "evaluation,coverage,precision,reliability,qd_score,fitness,turn_rate,\
             forward_speed,cell,inserted,tilted,unstable\n",
        );
        // Evaluations 1..=4 of a budget of 10; the run stopped early.
        for e in 1..=4 {
            let c = f64::from(e) * 0.1;
            text.push_str(&format!(
                "{e},{c},2,{},{},1,0,0,0,1,0,0\n",
                2.0 * c,
                2.5 * c
            ));
        }
        std::fs::write(dir.path().join("progress.csv"), text).unwrap();
        let grid = SampleGrid {
            evaluations: vec![1, 3, 4, 6, 10],
            marks: [(1, 0), (3, 1), (6, 3)],
            budget: 10,
        };
        let mut settings = crate::config::RunSettings::default();
        settings.map_elites.evaluations = 10;
        let meta = Meta {
            schema_version: None,
            run: RunSpec {
                robot: "robot2".into(),
                robot_hash: String::new(),
                resolution: 5,
                sigma: 0.05,
                mutation: crate::mutation::MutationOperator::AllHard,
                factors: Default::default(),
                run: 0,
                seed: 1,
                engine: gaitmap_mujoco::engine::tag(),
            },
            settings,
            robot: None,
            gaitmap_version: "0".into(),
            git_commit: "unknown".into(),
            mujoco_version: "2.2.2".into(),
            host: "h".into(),
            started: "2026-01-01T00:00:00Z".into(),
            ended: "2026-01-01T00:00:01Z".into(),
            process_peak_rss_kib: None,
        };
        let run = read_folder(dir.path(), meta, &grid).unwrap();
        let expected = [0.1, 0.3, 0.4, 0.4, 0.4];
        for (got, want) in run.trace.coverage.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "{:?}", run.trace.coverage);
        }
        assert_eq!(run.last.evaluations, 4);
        assert!((run.last.measures.qd_score - 1.0).abs() < 1e-12);
        assert_eq!(run.budget(), 10);
    }
}
