//! What a run leaves on disk and how a sweep reads it back.
//!
//! A run folder holds `progress.csv` (one row per evaluation, streamed into a temporary
//! file and renamed when the run ends), `archive.csv` (the final map), `meta.json`
//! (resolved configuration, versions, host, times) and `done.json`, the completion marker,
//! written last. Every file appears under its final name only when complete, and
//! `done.json` records the others' sizes, so a folder is finished exactly when its marker
//! reads back and agrees with the files beside it ([`Done::read_valid`]). The sweep's
//! `summary.csv` is rebuilt from the markers ([`write_summary`]).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::config::RunSettings;
use crate::controller::Gene;
use crate::fsutil::write_atomically;
use crate::identity::{RunOutcome, RunSpec, Step, StopReason};
use crate::provenance::{git_commit, host_name, peak_rss_kib, rfc3339};

pub const PROGRESS_FILE: &str = "progress.csv";
pub const ARCHIVE_FILE: &str = "archive.csv";
pub const META_FILE: &str = "meta.json";
pub const DONE_FILE: &str = "done.json";
pub const SUMMARY_FILE: &str = "summary.csv";
/// The streamed progress log's name until the run ends.
const PROGRESS_PARTIAL: &str = ".progress.csv.partial";

/// The columns of `progress.csv`.
pub const PROGRESS_COLUMNS: [&str; 12] = [
    "evaluation",
    "coverage",
    "precision",
    "reliability",
    "qd_score",
    "fitness",
    "turn_rate",
    "forward_speed",
    "cell",
    "inserted",
    "tilted",
    "unstable",
];

/// The columns of `summary.csv`, exactly.
pub const SUMMARY_COLUMNS: [&str; 15] = [
    "robot",
    "resolution",
    "mutation",
    "sigma",
    "run",
    "seed",
    "evaluations",
    "stop_reason",
    "precision",
    "coverage",
    "reliability",
    "qd_score",
    "max_fitness",
    "unstable_evaluations",
    "wall_s",
];

#[derive(Debug, thiserror::Error)]
pub enum LogError {
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
}

fn write_err(path: &Path) -> impl FnOnce(std::io::Error) -> LogError + '_ {
    move |source| LogError::Write {
        path: path.to_path_buf(),
        source,
    }
}

fn csv_err(path: &Path) -> impl FnOnce(csv::Error) -> LogError + '_ {
    move |e| LogError::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    }
}

fn atomically(path: &Path, bytes: &[u8]) -> Result<(), LogError> {
    write_atomically(path, bytes).map_err(write_err(path))
}

fn flag(b: bool) -> &'static str {
    if b { "1" } else { "0" }
}

/// `progress.csv`, streamed row by row through a fixed-size buffer.
pub struct ProgressLog {
    writer: csv::Writer<BufWriter<File>>,
    partial: PathBuf,
    path: PathBuf,
    row: Vec<String>,
}

impl ProgressLog {
    pub fn create(dir: &Path) -> Result<ProgressLog, LogError> {
        let partial = dir.join(PROGRESS_PARTIAL);
        let file = File::create(&partial).map_err(write_err(&partial))?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(file));
        writer
            .write_record(PROGRESS_COLUMNS)
            .map_err(csv_err(&partial))?;
        Ok(ProgressLog {
            writer,
            partial,
            path: dir.join(PROGRESS_FILE),
            row: Vec::with_capacity(PROGRESS_COLUMNS.len()),
        })
    }

    pub fn write(&mut self, step: &Step) -> Result<(), LogError> {
        let m = &step.measures;
        let b = &step.result.behaviour;
        self.row.clear();
        self.row.extend([
            step.evaluation.to_string(),
            m.coverage.to_string(),
            m.precision.to_string(),
            m.reliability.to_string(),
            m.qd_score.to_string(),
            b.fitness.to_string(),
            b.turn_rate.to_string(),
            b.forward_speed.to_string(),
            step.cell.map_or_else(String::new, |c| c.to_string()),
            flag(step.inserted).to_string(),
            flag(step.result.tilted).to_string(),
            flag(step.result.unstable).to_string(),
        ]);
        self.writer
            .write_record(&self.row)
            .map_err(csv_err(&self.partial))
    }

    /// Flushes, syncs and renames the log to `progress.csv`.
    pub fn finish(self) -> Result<(), LogError> {
        let ProgressLog {
            writer,
            partial,
            path,
            ..
        } = self;
        let buffered = writer.into_inner().map_err(|e| LogError::Write {
            path: partial.clone(),
            source: std::io::Error::other(e.to_string()),
        })?;
        let file = buffered.into_inner().map_err(|e| LogError::Write {
            path: partial.clone(),
            source: e.into_error(),
        })?;
        file.sync_all().map_err(write_err(&partial))?;
        drop(file);
        std::fs::rename(&partial, &path).map_err(write_err(&path))
    }
}

/// `archive.csv`: one row per filled cell with its grid coordinates, descriptors,
/// fitness and genome (one column per gene, named as in `gaitmap genome`).
pub fn write_archive(dir: &Path, archive: &Archive, layout: &[Gene]) -> Result<(), LogError> {
    let path = dir.join(ARCHIVE_FILE);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "cell",
        "turn_index",
        "forward_index",
        "turn_rate",
        "forward_speed",
        "fitness",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(layout.iter().map(|g| g.name.clone()));
    w.write_record(&header).map_err(csv_err(&path))?;
    for (cell, e) in archive.elites() {
        let (t, f) = archive.grid().coordinates(cell);
        let mut row = vec![
            cell.to_string(),
            t.to_string(),
            f.to_string(),
            e.turn_rate.to_string(),
            e.forward_speed.to_string(),
            e.fitness.to_string(),
        ];
        row.extend(e.genome.iter().map(f64::to_string));
        w.write_record(&row).map_err(csv_err(&path))?;
    }
    let bytes = w.into_inner().map_err(|e| LogError::Write {
        path: path.clone(),
        source: std::io::Error::other(e.to_string()),
    })?;
    atomically(&path, &bytes)
}

/// `meta.json`: how the run was made.
#[derive(Debug, Serialize)]
struct Meta<'a> {
    run: &'a RunSpec,
    settings: &'a RunSettings,
    gaitmap_version: &'static str,
    git_commit: String,
    mujoco_version: String,
    host: String,
    started: String,
    ended: String,
    /// Peak resident memory of the whole process so far (VmHWM), KiB; shared by the
    /// runs of a sweep process.
    process_peak_rss_kib: Option<u64>,
}

pub fn write_meta(
    dir: &Path,
    spec: &RunSpec,
    settings: &RunSettings,
    started: SystemTime,
    ended: SystemTime,
) -> Result<(), LogError> {
    let meta = Meta {
        run: spec,
        settings,
        gaitmap_version: env!("CARGO_PKG_VERSION"),
        git_commit: git_commit(),
        mujoco_version: crate::sim::version_string(),
        host: host_name(),
        started: rfc3339(started),
        ended: rfc3339(ended),
        process_peak_rss_kib: peak_rss_kib(),
    };
    let text = serde_json::to_string_pretty(&meta).expect("meta serialises");
    atomically(&dir.join(META_FILE), format!("{text}\n").as_bytes())
}

/// The completion marker `done.json`: the run's identity and settings, its final
/// measures (the `summary.csv` row) and the sizes of the files it wrote.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Done {
    pub run: RunSpec,
    pub settings: RunSettings,
    pub evaluations: u64,
    pub stop_reason: StopReason,
    pub precision: f64,
    pub coverage: f64,
    pub reliability: f64,
    pub qd_score: f64,
    pub max_fitness: f64,
    pub unstable_evaluations: u64,
    pub physics_steps: u64,
    pub wall_s: f64,
    /// Byte sizes of progress.csv, archive.csv and meta.json.
    pub file_bytes: [u64; 3],
}

/// What [`Done::read_valid`] found in a run folder.
#[derive(Debug, Clone, PartialEq)]
pub enum Completion {
    /// A valid marker for the expected run and settings.
    Finished(Box<Done>),
    /// No folder, or no readable, consistent marker: the run must be (re)done.
    Unfinished,
    /// A valid marker for a run of this name made with another seed or other settings.
    OtherSettings,
}

const LOGGED_FILES: [&str; 3] = [PROGRESS_FILE, ARCHIVE_FILE, META_FILE];

fn file_bytes(dir: &Path) -> Option<[u64; 3]> {
    let mut sizes = [0; 3];
    for (s, name) in sizes.iter_mut().zip(LOGGED_FILES) {
        *s = std::fs::metadata(dir.join(name)).ok()?.len();
    }
    Some(sizes)
}

impl Done {
    pub fn new(
        spec: &RunSpec,
        settings: &RunSettings,
        outcome: &RunOutcome,
        wall_s: f64,
        dir: &Path,
    ) -> Result<Done, LogError> {
        let file_bytes = file_bytes(dir).ok_or_else(|| LogError::Read {
            path: dir.to_path_buf(),
            source: std::io::Error::other("a log file is missing"),
        })?;
        let m = &outcome.measures;
        Ok(Done {
            run: spec.clone(),
            settings: settings.clone(),
            evaluations: outcome.evaluations,
            stop_reason: outcome.stop_reason,
            precision: m.precision,
            coverage: m.coverage,
            reliability: m.reliability,
            qd_score: m.qd_score,
            max_fitness: outcome.max_fitness,
            unstable_evaluations: outcome.unstable_evaluations,
            physics_steps: outcome.physics_steps,
            wall_s,
            file_bytes,
        })
    }

    pub fn write(&self, dir: &Path) -> Result<(), LogError> {
        let text = serde_json::to_string_pretty(self).expect("marker serialises");
        atomically(&dir.join(DONE_FILE), format!("{text}\n").as_bytes())
    }

    /// Whether `dir` holds the finished run `spec` made with `settings`.
    pub fn read_valid(dir: &Path, spec: &RunSpec, settings: &RunSettings) -> Completion {
        let Ok(text) = std::fs::read_to_string(dir.join(DONE_FILE)) else {
            return Completion::Unfinished;
        };
        let Ok(done) = serde_json::from_str::<Done>(&text) else {
            return Completion::Unfinished;
        };
        if file_bytes(dir) != Some(done.file_bytes) {
            return Completion::Unfinished;
        }
        // A whole run of another seed or configuration is never silently replaced.
        if done.run != *spec || done.settings != *settings {
            return Completion::OtherSettings;
        }
        Completion::Finished(Box::new(done))
    }

    fn summary_row(&self) -> Vec<String> {
        let r = &self.run;
        vec![
            r.robot.clone(),
            r.resolution.to_string(),
            r.mutation.to_string(),
            r.sigma.to_string(),
            r.run.to_string(),
            r.seed.to_string(),
            self.evaluations.to_string(),
            self.stop_reason.name().to_string(),
            self.precision.to_string(),
            self.coverage.to_string(),
            self.reliability.to_string(),
            self.qd_score.to_string(),
            self.max_fitness.to_string(),
            self.unstable_evaluations.to_string(),
            format!("{:.3}", self.wall_s),
        ]
    }
}

/// Writes `summary.csv` with one row per finished run, in the order given.
pub fn write_summary(root: &Path, runs: &[&Done]) -> Result<(), LogError> {
    let path = root.join(SUMMARY_FILE);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(SUMMARY_COLUMNS).map_err(csv_err(&path))?;
    for d in runs {
        w.write_record(d.summary_row()).map_err(csv_err(&path))?;
    }
    let bytes = w.into_inner().map_err(|e| LogError::Write {
        path: path.clone(),
        source: std::io::Error::other(e.to_string()),
    })?;
    atomically(&path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_columns_satisfy_the_analysis() {
        for c in crate::stats::summary::REQUIRED_COLUMNS {
            assert!(SUMMARY_COLUMNS.contains(&c), "{c}");
        }
    }
}
