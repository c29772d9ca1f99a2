//! What a run leaves on disk and how a sweep reads it back.
//!
//! A run folder holds `progress.csv` (one row per evaluation, streamed into a temporary
//! file and renamed when the run ends), `archive.csv` (the final map), `meta.json`
//! (resolved configuration, versions, host, times) and `done.json`, the completion marker,
//! written last. Every file appears under its final name only when complete, and
//! `done.json` records the others' sizes and BLAKE3 hashes and a hash of its own values,
//! so a folder is finished exactly when its marker reads back and agrees with itself and
//! with the files beside it ([`Done::read_valid`]); a same-size change of any file (bit
//! rot, a bad copy) makes the run *damaged*, to be redone. The sweep's `summary.csv` is
//! rebuilt from the markers ([`write_summary`]).
//!
//! Each file format has one typed definition here — [`ProgressRow`], [`ArchiveRow`],
//! [`Meta`], [`Done`], [`SummaryRow`] — used by the writers and by every reader (resume,
//! merge, statistics, report), so a renamed column is a compile error, not a silent
//! mismatch. The file names are defined here too.

pub use gaitmap_stats::columns::{Columns, missing_columns, optional_by_serde, row_error};
pub use gaitmap_stats::spelling as format;

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use serde::{Deserialize, Serialize};

use crate::archive::{Archive, Measures};
use crate::config::RunSettings;
use crate::controller::Gene;
use crate::fsutil::write_atomically;
use crate::identity::{RunOutcome, RunSpec, Step, StopReason};
use crate::morphology::Source;
use crate::provenance::{git_commit, host_name, peak_rss_kib, rfc3339};

pub const PROGRESS_FILE: &str = "progress.csv";
pub const ARCHIVE_FILE: &str = "archive.csv";
pub const EMITTERS_FILE: &str = "emitters.json";
pub const META_FILE: &str = "meta.json";
pub(crate) const DONE_FILE: &str = "done.json";
pub(crate) const SUMMARY_FILE: &str = "summary.csv";

/// The largest files a sweep writes, with room to spare, so that a damaged or hostile
/// folder is refused before it is read ([`crate::fsutil::open_bounded`]). summary.csv:
/// a row of about 250 bytes per run, a million runs.
pub(crate) const MAX_SUMMARY_BYTES: u64 = 256 << 20;
/// archive.csv: at most 100 × 100 cells of a few hundred genes.
pub(crate) const MAX_ARCHIVE_BYTES: u64 = 1 << 30;
/// progress.csv: a row of about 250 bytes per evaluation, 10⁷ evaluations.
pub(crate) const MAX_PROGRESS_BYTES: u64 = 4 << 30;
/// The folder of a sweep that holds one folder per run.
pub(crate) const RUNS_DIR: &str = "runs";
/// The streamed progress log's name until the run ends.
const PROGRESS_PARTIAL: &str = ".progress.csv.partial";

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
    #[error("{} is not a valid {what}: {message}", path.display())]
    Invalid {
        path: PathBuf,
        what: &'static str,
        message: String,
    },
    #[error(transparent)]
    Schema(#[from] crate::schema::SchemaError),
}

/// One row of `progress.csv`: the map's measures after an evaluation, the candidate's
/// descriptors and what became of it. Written by position under the header
/// [`ProgressRow::columns`] (the measures' fields stand in place of `measures`); read by
/// column name, as [`ProgressMeasures`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub(crate) struct ProgressRow {
    pub evaluation: u64,
    pub measures: Measures,
    /// The candidate's fitness and descriptors.
    #[serde(serialize_with = "format::float")]
    pub fitness: f64,
    #[serde(serialize_with = "format::float")]
    pub turn_rate: f64,
    #[serde(serialize_with = "format::float")]
    pub forward_speed: f64,
    /// The candidate's cell (empty for NaN descriptors).
    pub cell: Option<usize>,
    #[serde(serialize_with = "format::flag")]
    pub inserted: bool,
    #[serde(serialize_with = "format::flag")]
    pub tilted: bool,
    #[serde(serialize_with = "format::flag")]
    pub unstable: bool,
}

/// What the readers of `progress.csv` need of a row: the evaluation and the map's
/// measures after it, read by column name ([`read_measures_at`]), so that the file's other
/// columns and their order do not matter. Its fields are columns of [`ProgressRow`] (a unit
/// test checks), flat because the csv crate reads no nested struct by name.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub(crate) struct ProgressMeasures {
    pub evaluation: u64,
    pub coverage: f64,
    pub precision: f64,
    pub reliability: f64,
    pub qd_score: f64,
}

impl Columns for ProgressMeasures {
    const OPTIONAL: &'static [&'static str] = &[];
}

impl ProgressMeasures {
    fn map(self) -> MapMeasures {
        MapMeasures {
            evaluations: self.evaluation,
            measures: Measures {
                coverage: self.coverage,
                precision: self.precision,
                reliability: self.reliability,
                qd_score: self.qd_score,
            },
        }
    }
}

impl ProgressRow {
    pub fn new(step: &Step) -> ProgressRow {
        let b = &step.result.behaviour;
        ProgressRow {
            evaluation: step.evaluation,
            measures: step.measures,
            fitness: b.fitness,
            turn_rate: b.turn_rate,
            forward_speed: b.forward_speed,
            cell: step.cell,
            inserted: step.inserted,
            tilted: step.result.tilted,
            unstable: step.result.unstable,
        }
    }

    /// The header of `progress.csv`: `evaluation,coverage,precision,reliability,qd_score,
    /// fitness,…`.
    pub(crate) fn columns() -> Vec<&'static str> {
        format::column_names(&ProgressRow::default())
    }
}

/// One row of `archive.csv`: a filled cell, its grid coordinates, the elite's descriptors,
/// fitness and genome (one column per gene, named as in `gaitmap genome`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArchiveRow {
    pub cell: usize,
    pub turn_index: usize,
    pub forward_index: usize,
    #[serde(serialize_with = "format::float")]
    pub turn_rate: f64,
    #[serde(serialize_with = "format::float")]
    pub forward_speed: f64,
    #[serde(serialize_with = "format::float")]
    pub fitness: f64,
    /// The gene columns, in genome order (the last columns of the row).
    #[serde(serialize_with = "format::floats")]
    pub genome: Vec<f64>,
}

impl ArchiveRow {
    /// The columns before the genes, in the order of the fields above.
    pub(crate) const FIXED_COLUMNS: [&'static str; 6] = [
        "cell",
        "turn_index",
        "forward_index",
        "turn_rate",
        "forward_speed",
        "fitness",
    ];
}

/// One row of `summary.csv`: a finished run's identity and final measures. The analysis
/// needs the parameters and the three measures; the other columns may be absent in a
/// summary written by another tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    pub robot: String,
    pub resolution: u32,
    pub mutation: crate::mutation::MutationOperator,
    #[serde(serialize_with = "format::float")]
    pub sigma: f64,
    #[serde(default)]
    pub run: Option<u32>,
    #[serde(default)]
    pub seed: Option<u64>,
    #[serde(default)]
    pub evaluations: Option<u64>,
    #[serde(default)]
    pub stop_reason: Option<StopReason>,
    #[serde(serialize_with = "format::float")]
    pub precision: f64,
    #[serde(serialize_with = "format::float")]
    pub coverage: f64,
    #[serde(serialize_with = "format::float")]
    pub reliability: f64,
    #[serde(default, serialize_with = "format::option_float")]
    pub qd_score: Option<f64>,
    #[serde(default, serialize_with = "format::option_float")]
    pub max_fitness: Option<f64>,
    #[serde(default)]
    pub unstable_evaluations: Option<u64>,
    #[serde(default, serialize_with = "format::option_millis")]
    pub wall_s: Option<f64>,
    /// The run's values of the sweep's setting factors: one column each, named by its key
    /// (`map_elites.initial_population`), after `sigma` ([`write_summary`]); a column of
    /// summary.csv is a factor's when its name has a dot.
    #[serde(skip)]
    pub factors: crate::config::factors::FactorValues,
}

impl SummaryRow {
    /// The name of the run's folder under `runs/` (as [`RunSpec::name`]), when the row has
    /// its run index.
    pub(crate) fn run_name(&self) -> Option<String> {
        Some(
            RunSpec {
                robot: self.robot.clone(),
                // The folder name does not depend on it.
                robot_hash: String::new(),
                resolution: self.resolution,
                sigma: self.sigma,
                mutation: self.mutation,
                factors: self.factors.clone(),
                run: self.run?,
                seed: self.seed.unwrap_or(0),
                engine: None,
            }
            .name(),
        )
    }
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

/// `progress.csv`, streamed row by row through a fixed-size buffer.
pub(crate) struct ProgressLog {
    writer: csv::Writer<BufWriter<File>>,
    partial: PathBuf,
    path: PathBuf,
    /// Removes the partial log if the process is interrupted.
    _interrupt: crate::interrupt::Registered,
}

impl ProgressLog {
    pub fn create(dir: &Path) -> Result<ProgressLog, LogError> {
        let partial = dir.join(PROGRESS_PARTIAL);
        let (file, registered) = crate::interrupt::guard_file(&partial, || File::create(&partial))
            .map_err(write_err(&partial))?;
        // Rows are written by position under the header of their flattened field names.
        let mut writer = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(BufWriter::new(file));
        writer
            .write_record(ProgressRow::columns())
            .map_err(csv_err(&partial))?;
        Ok(ProgressLog {
            writer,
            partial,
            path: dir.join(PROGRESS_FILE),
            _interrupt: registered,
        })
    }

    /// Takes up the log a checkpoint kept at `kept` ([`ProgressLog::keep`]), cut back to
    /// its first `bytes` (the rows up to the checkpoint), and goes on appending to it.
    pub fn resume(dir: &Path, kept: &Path, bytes: u64) -> Result<ProgressLog, LogError> {
        let partial = dir.join(PROGRESS_PARTIAL);
        let reopen = || -> std::io::Result<File> {
            if partial.exists() {
                std::fs::remove_file(&partial)?;
            }
            if std::fs::hard_link(kept, &partial).is_err() {
                std::fs::copy(kept, &partial)?;
            }
            let file = std::fs::OpenOptions::new().write(true).open(&partial)?;
            if file.metadata()?.len() < bytes {
                return Err(std::io::Error::other(format!(
                    "{} is shorter than its checkpoint's {bytes} bytes",
                    kept.display()
                )));
            }
            file.set_len(bytes)?;
            let mut file = file;
            std::io::Seek::seek(&mut file, std::io::SeekFrom::End(0))?;
            Ok(file)
        };
        let (file, registered) =
            crate::interrupt::guard_file(&partial, reopen).map_err(write_err(&partial))?;
        Ok(ProgressLog {
            writer: csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(BufWriter::new(file)),
            partial,
            path: dir.join(PROGRESS_FILE),
            _interrupt: registered,
        })
    }

    /// Writes out and syncs the rows so far, and keeps the log under the name `kept` too
    /// (a hard link, or a copy where links are not to be had), which an interrupt leaves;
    /// returns the log's length, the rows a checkpoint covers.
    pub fn keep(&mut self, kept: &Path) -> Result<u64, LogError> {
        let partial = self.partial.clone();
        self.writer.flush().map_err(write_err(&partial))?;
        let file = self.writer.get_ref().get_ref();
        file.sync_data().map_err(write_err(&partial))?;
        let bytes = file.metadata().map_err(write_err(&partial))?.len();
        let linked = std::fs::metadata(kept).is_ok_and(|k| k.len() == bytes);
        if !linked {
            let _ = std::fs::remove_file(kept);
            if std::fs::hard_link(&partial, kept).is_err() {
                std::fs::copy(&partial, kept).map_err(write_err(kept))?;
            }
        }
        Ok(bytes)
    }

    pub fn write(&mut self, step: &Step) -> Result<(), LogError> {
        self.writer
            .serialize(ProgressRow::new(step))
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

/// `archive.csv`: one [`ArchiveRow`] per filled cell, in cell order.
pub(crate) fn write_archive(
    dir: &Path,
    archive: &Archive,
    layout: &[Gene],
) -> Result<(), LogError> {
    let path = dir.join(ARCHIVE_FILE);
    // The gene columns are named after the genome layout, so the header is written by
    // hand: the fixed columns, then the genes.
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    let header = ArchiveRow::FIXED_COLUMNS
        .iter()
        .map(std::string::ToString::to_string)
        .chain(layout.iter().map(|g| g.name.clone()));
    w.write_record(header).map_err(csv_err(&path))?;
    for (cell, e) in archive.elites() {
        let (turn_index, forward_index) = archive.grid().coordinates(cell);
        let row = ArchiveRow {
            cell,
            turn_index,
            forward_index,
            turn_rate: e.turn_rate,
            forward_speed: e.forward_speed,
            fitness: e.fitness,
            genome: e.genome.clone(),
        };
        w.serialize(&row).map_err(csv_err(&path))?;
    }
    let bytes = w.into_inner().map_err(|e| LogError::Write {
        path: path.clone(),
        source: std::io::Error::other(e.to_string()),
    })?;
    atomically(&path, &bytes)
}

/// `emitters.json`: what a run's emitters learnt by its end (their JSON states, in order),
/// for runs whose emitter is not the paper's.
pub(crate) fn write_emitters(dir: &Path, state: &serde_json::Value) -> Result<(), LogError> {
    let path = dir.join(EMITTERS_FILE);
    let mut bytes = serde_json::to_vec_pretty(state).map_err(|e| LogError::Write {
        path: path.clone(),
        source: std::io::Error::other(e.to_string()),
    })?;
    bytes.push(b'\n');
    atomically(&path, &bytes)
}

/// Reads `dir/archive.csv` (see [`write_archive`]): its rows and the gene names of its
/// header.
pub(crate) fn read_archive(dir: &Path) -> Result<(Vec<ArchiveRow>, Vec<String>), LogError> {
    let path = dir.join(ARCHIVE_FILE);
    let invalid = |message: String| LogError::Invalid {
        path: path.clone(),
        what: "archive.csv",
        message,
    };
    let file =
        crate::fsutil::open_bounded(&path, MAX_ARCHIVE_BYTES).map_err(|source| LogError::Read {
            path: path.clone(),
            source,
        })?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(file);
    let headers = reader
        .headers()
        .map_err(|e| read_or_invalid(&path, "archive.csv", e))?
        .clone();
    let fixed: Vec<&str> = headers
        .iter()
        .take(ArchiveRow::FIXED_COLUMNS.len())
        .collect();
    if fixed != ArchiveRow::FIXED_COLUMNS {
        return Err(invalid(format!(
            "its first columns are {fixed:?}, not {:?}",
            ArchiveRow::FIXED_COLUMNS
        )));
    }
    let genes: Vec<String> = headers
        .iter()
        .skip(ArchiveRow::FIXED_COLUMNS.len())
        .map(String::from)
        .collect();
    let mut rows = Vec::new();
    let mut cells = std::collections::BTreeMap::new();
    for record in reader.records() {
        let record = record.map_err(|e| read_or_invalid(&path, "archive.csv", e))?;
        // By position: the genes are the trailing fields.
        let row: ArchiveRow = record
            .deserialize(None)
            .map_err(|e| invalid(row_error(&e, &headers, &record)))?;
        // Fitness is max(0, …) (docs/experiment.md, "Behaviour and fitness"): a NaN or
        // negative one would turn comparisons.
        let valid = row.fitness.is_finite()
            && row.fitness >= 0.0
            && row.turn_rate.is_finite()
            && row.forward_speed.is_finite();
        if !valid {
            return Err(invalid(format!(
                "line {}: fitness {}, turn rate {}, forward speed {}: fitness must be a finite number ≥ 0 and the descriptors finite",
                record.position().map_or(0, csv::Position::line),
                row.fitness,
                row.turn_rate,
                row.forward_speed
            )));
        }
        if row.genome.len() != genes.len() {
            return Err(invalid(format!(
                "line {}: {} genes, the header names {}",
                record.position().map_or(0, csv::Position::line),
                row.genome.len(),
                genes.len()
            )));
        }
        let line = record.position().map_or(0, csv::Position::line);
        once_per_cell(&mut cells, &row, line).map_err(invalid)?;
        rows.push(row);
    }
    Ok((rows, genes))
}

/// A map holds one elite per cell: a second row of a cell (or of its grid position) would
/// count it twice. `seen` maps each cell and position read so far to its line.
fn once_per_cell(
    seen: &mut std::collections::BTreeMap<(&'static str, (usize, usize)), u64>,
    row: &ArchiveRow,
    line: u64,
) -> Result<(), String> {
    for (what, key) in [
        ("cell", (row.cell, usize::MAX)),
        ("grid position", (row.turn_index, row.forward_index)),
    ] {
        if let Some(first) = seen.insert((what, key), line) {
            return Err(format!(
                "line {line}: the {what} of line {first} again (cell {}, turn index {}, forward index {}): a map holds one elite per cell",
                row.cell, row.turn_index, row.forward_index
            ));
        }
    }
    Ok(())
}

/// A CSV error while reading `path`: an I/O error stays one, anything else means the file
/// is not what it should be.
fn read_or_invalid(path: &Path, what: &'static str, e: csv::Error) -> LogError {
    if e.is_io_error() {
        match e.into_kind() {
            csv::ErrorKind::Io(source) => LogError::Read {
                path: path.to_path_buf(),
                source,
            },
            _ => unreachable!("checked is_io_error"),
        }
    } else {
        LogError::Invalid {
            path: path.to_path_buf(),
            what,
            message: e.to_string(),
        }
    }
}

/// The map's measures after some evaluation of a run, from a `progress.csv` row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MapMeasures {
    /// The evaluation of the row (0: before the first, an empty map).
    pub evaluations: u64,
    pub measures: Measures,
}

impl MapMeasures {
    /// The map before the first evaluation.
    pub(crate) const EMPTY: MapMeasures = MapMeasures {
        evaluations: 0,
        measures: Measures {
            coverage: 0.0,
            precision: 0.0,
            reliability: 0.0,
            qd_score: 0.0,
        },
    };
}

/// A run's map after each of some evaluation counts, and after its last row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MeasuresAt {
    /// One per requested mark, in its order.
    pub at: Vec<MapMeasures>,
    pub last: MapMeasures,
}

/// Streams `dir/progress.csv` once (memory independent of its length) and returns the map
/// after each of `marks` evaluations (ascending): the state after the last row whose
/// evaluation is at most the mark. A run that ended before a mark keeps its final map.
/// Columns are found by name ([`ProgressMeasures`]); a header without one of them is
/// refused, naming it, before any row is read.
pub(crate) fn read_measures_at(dir: &Path, marks: &[u64]) -> Result<MeasuresAt, LogError> {
    debug_assert!(marks.windows(2).all(|w| w[0] <= w[1]), "marks ascending");
    let path = dir.join(PROGRESS_FILE);
    let invalid = |message: String| LogError::Invalid {
        path: path.clone(),
        what: "progress.csv",
        message,
    };
    let file = crate::fsutil::open_bounded(&path, MAX_PROGRESS_BYTES)
        .map_err(|e| invalid(e.to_string()))?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(file);
    let headers = reader
        .headers()
        .map_err(|e| invalid(e.to_string()))?
        .clone();
    if let Some(missing) = missing_columns::<ProgressMeasures>(&headers) {
        return Err(invalid(missing));
    }
    let mut at = Vec::with_capacity(marks.len());
    let mut last = MapMeasures::EMPTY;
    let mut record = csv::StringRecord::new();
    let mut rows = 0u64;
    while reader
        .read_record(&mut record)
        .map_err(|e| invalid(e.to_string()))?
    {
        rows += 1;
        let row = record
            .deserialize::<ProgressMeasures>(Some(&headers))
            .map_err(|e| invalid(row_error(&e, &headers, &record)))?
            .map();
        // Marks before this evaluation see the map as it was after the previous row.
        while at.len() < marks.len() && marks[at.len()] < row.evaluations {
            at.push(last);
        }
        if !row.measures.is_finite() {
            return Err(invalid(format!("row {rows}: a measure is not finite")));
        }
        last = row;
    }
    if rows == 0 {
        return Err(invalid("it has no rows".into()));
    }
    at.resize(marks.len(), last);
    Ok(MeasuresAt { at, last })
}

/// `meta.json`: how the run was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// The version of the file's format ([`crate::schema`]); None in files written before
    /// it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub schema_version: Option<u32>,
    pub run: RunSpec,
    pub settings: RunSettings,
    /// The robot's description (and MJCF) as the run used it; None in run folders made
    /// before robots were descriptions.
    #[serde(default)]
    pub robot: Option<Source>,
    pub gaitmap_version: String,
    pub git_commit: String,
    pub mujoco_version: String,
    pub host: String,
    /// RFC 3339 UTC.
    pub started: String,
    pub ended: String,
    /// Peak resident memory of the whole process so far (VmHWM), KiB; shared by the
    /// runs of a sweep process.
    pub process_peak_rss_kib: Option<u64>,
}

pub fn write_meta(
    dir: &Path,
    spec: &RunSpec,
    settings: &RunSettings,
    robot: &Source,
    started: SystemTime,
    ended: SystemTime,
) -> Result<(), LogError> {
    let meta = Meta {
        schema_version: Some(crate::schema::SCHEMA_VERSION),
        run: spec.clone(),
        settings: settings.clone(),
        robot: Some(robot.clone()),
        gaitmap_version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: git_commit(),
        mujoco_version: gaitmap_mujoco::version_string(),
        host: host_name(),
        started: rfc3339(started),
        ended: rfc3339(ended),
        process_peak_rss_kib: peak_rss_kib(),
    };
    let text = serde_json::to_string_pretty(&meta).expect("meta serialises");
    atomically(&dir.join(META_FILE), format!("{text}\n").as_bytes())
}

/// Reads `dir/meta.json`.
pub(crate) fn read_meta(dir: &Path) -> Result<Meta, LogError> {
    let path = dir.join(META_FILE);
    let text = crate::fsutil::read_text_bounded(&path, crate::fsutil::limits::RUN_RECORD, false)
        .map_err(|source| LogError::Read {
            path: path.clone(),
            source,
        })?;
    crate::schema::check_json(&text, &path)?;
    serde_json::from_str(&text).map_err(|e| LogError::Invalid {
        path,
        what: "meta.json",
        message: e.to_string(),
    })
}

/// The completion marker `done.json`: the run's identity and settings, its final
/// measures (the `summary.csv` row) and the sizes of the files it wrote.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Done {
    /// The version of the file's format ([`crate::schema`]); None in markers written
    /// before it was recorded, which then seal the same bytes as they always did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub schema_version: Option<u32>,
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
    /// BLAKE3 of progress.csv, archive.csv and meta.json, hex (absent in markers written
    /// before hashes were recorded: those are checked by size only).
    #[serde(default)]
    pub file_blake3: Option<[String; 3]>,
    /// BLAKE3 of `emitters.json`, hex, for a run that wrote one (absent for the paper's
    /// emitter, and in markers of gaitmap before 2026-12-24, whose `emitters.json` was not
    /// checked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub emitters_blake3: Option<String>,
    /// BLAKE3 of this marker's canonical bytes without this field ([`Done::seal`]), hex:
    /// a changed value of the marker itself (a digit of `precision`) is caught too.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub marker_blake3: Option<String>,
}

/// What [`Done::read_valid`] found in a run folder.
#[derive(Debug, Clone, PartialEq)]
pub enum Completion {
    /// A valid marker for the expected run and settings.
    Finished(Box<Done>),
    /// No folder, or no marker: the run must be done.
    Unfinished,
    /// A marker that does not agree with itself or with the files beside it: the run
    /// must be redone. Says what disagrees.
    Damaged(String),
    /// A valid marker for a run of this name made with another seed or other settings.
    OtherSettings,
    /// A marker of a newer format than this build reads ([`crate::schema`]): the run is
    /// neither redone nor counted, and whoever meets it stops with this error.
    Newer(crate::schema::SchemaError),
}

const LOGGED_FILES: [&str; 3] = [PROGRESS_FILE, ARCHIVE_FILE, META_FILE];

/// The seal of `done.json` as the markers of earlier versions wrote it, before and after
/// sealing (their seal was the hash of the file's text with the seal null).
const LEGACY_SEAL_KEY: &str = "\"marker_blake3\": ";
const LEGACY_UNSEALED: &str = "\"marker_blake3\": null";

fn file_bytes(dir: &Path) -> Option<[u64; 3]> {
    let mut sizes = [0; 3];
    for (s, name) in sizes.iter_mut().zip(LOGGED_FILES) {
        *s = std::fs::metadata(dir.join(name)).ok()?.len();
    }
    Some(sizes)
}

/// BLAKE3 of a file, hex, read in a streaming fashion (memory does not grow with it).
pub fn file_blake3(path: &Path) -> std::io::Result<String> {
    let mut hasher = blake3::Hasher::new();
    hasher.update_reader(File::open(path)?)?;
    Ok(hasher.finalize().to_hex().to_string())
}

fn logged_hashes(dir: &Path) -> std::io::Result<[String; 3]> {
    let mut hashes: [String; 3] = Default::default();
    for (h, name) in hashes.iter_mut().zip(LOGGED_FILES) {
        *h = file_blake3(&dir.join(name))?;
    }
    Ok(hashes)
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
        let emitters = dir.join(EMITTERS_FILE);
        let emitters_blake3 = if emitters.exists() {
            Some(file_blake3(&emitters).map_err(|source| LogError::Read {
                path: emitters,
                source,
            })?)
        } else {
            None
        };
        let file_blake3 = logged_hashes(dir).map_err(|source| LogError::Read {
            path: dir.to_path_buf(),
            source,
        })?;
        let m = &outcome.measures;
        Ok(Done {
            schema_version: Some(crate::schema::SCHEMA_VERSION),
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
            file_blake3: Some(file_blake3),
            emitters_blake3,
            marker_blake3: None,
        })
    }

    /// The marker's seal: the BLAKE3, hex, of its canonical bytes, which are its compact
    /// JSON without the seal field. serde_json writes the fields in declaration order and
    /// each float in its shortest form that parses back to the same value (and, with its
    /// `float_roundtrip` feature, parses it back exactly), so the bytes are a function of
    /// the values alone: a reader re-derives them from the struct it parsed, whatever the
    /// file's layout.
    pub(crate) fn seal(&self) -> String {
        let unsealed = Done {
            marker_blake3: None,
            ..self.clone()
        };
        let bytes = serde_json::to_vec(&unsealed).expect("marker serialises");
        blake3::hash(&bytes).to_hex().to_string()
    }

    /// Writes `done.json` (pretty JSON), sealed ([`Done::seal`]).
    pub fn write(&self, dir: &Path) -> Result<(), LogError> {
        let sealed = Done {
            marker_blake3: Some(self.seal()),
            ..self.clone()
        };
        let text = serde_json::to_string_pretty(&sealed).expect("marker serialises");
        atomically(&dir.join(DONE_FILE), format!("{text}\n").as_bytes())
    }

    /// Whether `recorded` is the seal of `text` as earlier versions made it (the hash of
    /// the text with the seal null), so that their finished runs are not redone.
    fn legacy_seal_holds(text: &str, recorded: &str) -> bool {
        let unsealed = text.replacen(
            &format!("{LEGACY_SEAL_KEY}\"{recorded}\""),
            LEGACY_UNSEALED,
            1,
        );
        blake3::hash(unsealed.as_bytes()).to_hex().as_str() == recorded
    }

    /// Whether `dir` holds the finished run `spec` made with `settings`: the marker
    /// reads back, its own hash holds, it names this run and settings, and every logged
    /// file has the recorded size and hash (hashing reads the files: the cost of
    /// verifying, measured in docs/performance.md).
    pub fn read_valid(dir: &Path, spec: &RunSpec, settings: &RunSettings) -> Completion {
        let Ok(text) = crate::fsutil::read_text_bounded(
            &dir.join(DONE_FILE),
            crate::fsutil::limits::RUN_RECORD,
            false,
        ) else {
            return Completion::Unfinished;
        };
        let damaged = |why: String| Completion::Damaged(why);
        match crate::schema::check_json(&text, &dir.join(DONE_FILE)) {
            Ok(_) => {}
            Err(e @ crate::schema::SchemaError::Newer { .. }) => return Completion::Newer(e),
            Err(e) => return damaged(e.to_string()),
        }
        let done = match serde_json::from_str::<Done>(&text) {
            Ok(d) => d,
            Err(e) => return damaged(format!("done.json does not read back ({e})")),
        };
        if let Some(recorded) = &done.marker_blake3
            && done.seal() != *recorded
            && !Self::legacy_seal_holds(&text, recorded)
        {
            return damaged("done.json's values differ from its own hash".into());
        }
        for (i, name) in LOGGED_FILES.iter().enumerate() {
            let size = match std::fs::metadata(dir.join(name)) {
                Ok(m) => m.len(),
                Err(_) => return damaged(format!("{name} is missing")),
            };
            if size != done.file_bytes[i] {
                return damaged(format!(
                    "{name} has {size} bytes, done.json recorded {}",
                    done.file_bytes[i]
                ));
            }
        }
        // A whole run of another seed or configuration is never silently replaced.
        if done.run != *spec || done.settings != *settings {
            return Completion::OtherSettings;
        }
        // Every file with a recorded hash: the three logged ones, and emitters.json.
        let hashed = done
            .file_blake3
            .iter()
            .flat_map(|hashes| LOGGED_FILES.iter().zip(hashes))
            .chain(done.emitters_blake3.iter().map(|h| (&EMITTERS_FILE, h)));
        for (name, recorded) in hashed {
            match file_blake3(&dir.join(name)) {
                Ok(h) if h == *recorded => {}
                Ok(_) => return damaged(format!("{name} differs from its hash in done.json")),
                Err(e) => return damaged(format!("{name} cannot be read ({e})")),
            }
        }
        if let Err(why) = done.measures_match_archive(dir) {
            return damaged(why);
        }
        Completion::Finished(Box::new(done))
    }

    /// The marker's final measures are its archive's, recomputed from `archive.csv`: a
    /// seal proves that a marker is whole, not who wrote it, and a marker of an earlier
    /// version has none, so a hand-edited precision would otherwise reach `summary.csv`.
    fn measures_match_archive(&self, dir: &Path) -> Result<(), String> {
        let (rows, _) = read_archive(dir).map_err(|e| format!("archive.csv: {e}"))?;
        let cells = f64::from(self.run.resolution).powi(2);
        let n = rows.len() as f64;
        let qd_score: f64 = rows.iter().map(|r| r.fitness).sum();
        let max_fitness = rows.iter().map(|r| r.fitness).fold(0.0, f64::max);
        let expected = [
            (
                "precision",
                if rows.is_empty() { 0.0 } else { qd_score / n },
                self.precision,
            ),
            ("coverage", n / cells, self.coverage),
            ("reliability", qd_score / cells, self.reliability),
            ("qd_score", qd_score, self.qd_score),
            ("max_fitness", max_fitness, self.max_fitness),
        ];
        for (name, from_archive, recorded) in expected {
            if (from_archive - recorded).abs() > 1e-9 * from_archive.abs().max(1.0) {
                return Err(format!(
                    "done.json's {name} ({recorded}) is not its archive.csv's ({from_archive})"
                ));
            }
        }
        Ok(())
    }

    /// The run's row of `summary.csv`.
    pub(crate) fn summary_row(&self) -> SummaryRow {
        let r = &self.run;
        SummaryRow {
            robot: r.robot.clone(),
            resolution: r.resolution,
            mutation: r.mutation,
            sigma: r.sigma,
            run: Some(r.run),
            seed: Some(r.seed),
            evaluations: Some(self.evaluations),
            stop_reason: Some(self.stop_reason),
            precision: self.precision,
            coverage: self.coverage,
            reliability: self.reliability,
            qd_score: Some(self.qd_score),
            max_fitness: Some(self.max_fitness),
            unstable_evaluations: Some(self.unstable_evaluations),
            wall_s: Some(self.wall_s),
            factors: r.factors.clone(),
        }
    }
}

/// Writes `summary.csv` with one row per finished run, in the order given. The setting
/// factors' columns (their keys in order) follow `sigma`; without any, the file is as it
/// always was.
pub(crate) fn write_summary(root: &Path, runs: &[&Done]) -> Result<(), LogError> {
    let path = root.join(SUMMARY_FILE);
    let keys: std::collections::BTreeSet<&String> =
        runs.iter().flat_map(|d| d.run.factors.keys()).collect();
    let columns = summary_columns();
    let after = columns.iter().position(|c| c == "sigma").expect("a column") + 1;
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    // The header is written even when there are no rows.
    let mut header: Vec<String> = columns.clone();
    header.splice(after..after, keys.iter().map(|k| (*k).clone()));
    w.write_record(&header).map_err(csv_err(&path))?;
    for d in runs {
        let row = d.summary_row();
        if keys.is_empty() {
            w.serialize(row).map_err(csv_err(&path))?;
            continue;
        }
        let mut fields = row_fields(&row).map_err(csv_err(&path))?;
        let values = keys
            .iter()
            .map(|k| row.factors.get(*k).cloned().unwrap_or_default());
        fields.splice(after..after, values);
        w.write_record(&fields).map_err(csv_err(&path))?;
    }
    let bytes = w.into_inner().map_err(|e| LogError::Write {
        path: path.clone(),
        source: std::io::Error::other(e.to_string()),
    })?;
    atomically(&path, &bytes)
}

/// A summary row's fields as serde writes them (without the factors' columns).
fn row_fields(row: &SummaryRow) -> Result<Vec<String>, csv::Error> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.serialize(row)?;
    let bytes = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(bytes.as_slice());
    let record = r.records().next().expect("one row was written")?;
    Ok(record.iter().map(str::to_string).collect())
}

/// The columns of `summary.csv`: [`SummaryRow`]'s field names, in order.
pub(crate) fn summary_columns() -> Vec<String> {
    gaitmap_stats::columns::field_names::<SummaryRow>()
}

impl Columns for SummaryRow {
    const OPTIONAL: &'static [&'static str] = &[
        "run",
        "seed",
        "evaluations",
        "stop_reason",
        "qd_score",
        "max_fitness",
        "unstable_evaluations",
        "wall_s",
    ];
}

/// Reads a `summary.csv`: its rows, by column name (extra columns are ignored). An empty
/// file, a missing column or a bad value is an error that names the file, the line and
/// the column.
pub fn read_summary(path: &Path) -> Result<Vec<SummaryRow>, LogError> {
    let file =
        crate::fsutil::open_bounded(path, MAX_SUMMARY_BYTES).map_err(|source| LogError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    parse_summary(file, path)
}

/// [`read_summary`] from any reader; `path` only names the source in errors.
pub fn parse_summary<R: std::io::Read>(
    reader: R,
    path: &Path,
) -> Result<Vec<SummaryRow>, LogError> {
    let invalid = |message: String| LogError::Invalid {
        path: path.to_path_buf(),
        what: "summary.csv",
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(reader);
    let headers = reader
        .headers()
        .map_err(|e| read_or_invalid(path, "summary.csv", e))?
        .clone();
    if headers.iter().all(str::is_empty) {
        return Err(invalid("it is empty (no header line)".into()));
    }
    if let Some(missing) = missing_columns::<SummaryRow>(&headers) {
        return Err(invalid(missing));
    }
    // The setting factors' columns: the names with a dot.
    let factors: Vec<usize> = (0..headers.len())
        .filter(|&i| headers[i].contains('.'))
        .collect();
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| read_or_invalid(path, "summary.csv", e))?;
        let mut row: SummaryRow = record
            .deserialize(Some(&headers))
            .map_err(|e| invalid(row_error(&e, &headers, &record)))?;
        row.factors = factors
            .iter()
            .map(|&i| (headers[i].to_string(), record[i].to_string()))
            .collect();
        rows.push(row);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_header_is_the_row_type() {
        assert_eq!(
            summary_columns().join(","),
            "robot,resolution,mutation,sigma,run,seed,evaluations,stop_reason,precision,\
             coverage,reliability,qd_score,max_fitness,unstable_evaluations,wall_s"
        );
    }

    #[test]
    fn the_optional_columns_are_those_serde_fills_in() {
        let summary = a_marker().summary_row();
        let optional = optional_by_serde(&summary);
        assert_eq!(optional, SummaryRow::OPTIONAL);
        // A header without two required columns names both, before any row is read.
        let headers =
            csv::StringRecord::from(vec!["robot", "resolution", "mutation", "sigma", "coverage"]);
        assert_eq!(
            missing_columns::<SummaryRow>(&headers).as_deref(),
            Some("it has no columns `precision`, `reliability`")
        );
    }

    #[test]
    fn progress_rows_are_written_under_the_header_earlier_versions_wrote_and_read_by_name() {
        // As gaitmap has always written progress.csv (the measures' fields flat).
        assert_eq!(
            ProgressRow::columns().join(","),
            "evaluation,coverage,precision,reliability,qd_score,fitness,turn_rate,\
             forward_speed,cell,inserted,tilted,unstable"
        );
        let dir = std::env::temp_dir().join(format!("gaitmap-progress-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = "evaluation,coverage,precision,reliability,qd_score,fitness,turn_rate,\
                    forward_speed,cell,inserted,tilted,unstable\n\
                    1,0.04,3,0.12,3,3,0.1,0.2,4,1,0,0\n\
                    2,0.08,2.5,0.2,5,2,-0.5,0.1,,0,0,0\n";
        std::fs::write(dir.join(PROGRESS_FILE), text).unwrap();
        let read = read_measures_at(&dir, &[1]).unwrap();
        let after = |evaluations, coverage, precision, reliability, qd_score| MapMeasures {
            evaluations,
            measures: Measures {
                coverage,
                precision,
                reliability,
                qd_score,
            },
        };
        assert_eq!(read.at, [after(1, 0.04, 3.0, 0.12, 3.0)]);
        assert_eq!(read.last, after(2, 0.08, 2.5, 0.2, 5.0));
        // Read by name: the columns in another order (the fields moved with them) and
        // without those a reader does not need read the same.
        let reordered = "unstable,qd_score,tilted,reliability,precision,coverage,evaluation\n\
                         0,3,0,0.12,3,0.04,1\n\
                         0,5,0,0.2,2.5,0.08,2\n";
        std::fs::write(dir.join(PROGRESS_FILE), reordered).unwrap();
        assert_eq!(read_measures_at(&dir, &[1]).unwrap(), read);
        // A missing column is named, with the file.
        std::fs::write(
            dir.join(PROGRESS_FILE),
            text.replacen(",qd_score,", ",qd,", 1),
        )
        .unwrap();
        let e = read_measures_at(&dir, &[1]).unwrap_err().to_string();
        assert!(
            e.ends_with("progress.csv is not a valid progress.csv: it has no column `qd_score`"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn progress_readers_read_columns_the_writer_writes() {
        let written = ProgressRow::columns();
        for column in gaitmap_stats::columns::field_names::<ProgressMeasures>() {
            assert!(written.contains(&column.as_str()), "{column}");
        }
    }

    fn a_marker() -> Done {
        let config = crate::config::Config::default();
        Done {
            // As markers were written before the field: their seals must keep holding.
            schema_version: None,
            run: crate::sweep::plan(&config)[0].clone(),
            settings: config.run_settings(),
            evaluations: 20_000,
            stop_reason: StopReason::Budget,
            precision: 5.123_456_789_012_345,
            // serde_json without float_roundtrip read this back as …515 (one ULP off):
            // the quick preset's summary.csv had 27 such values.
            coverage: 0.185_185_185_185_185_17,
            reliability: 1.0 / 3.0,
            qd_score: 12.5,
            max_fitness: 6.0,
            unstable_evaluations: 0,
            physics_steps: 12_800_000,
            wall_s: 501.25,
            file_bytes: [10, 20, 30],
            file_blake3: None,
            emitters_blake3: None,
            marker_blake3: None,
        }
    }

    #[test]
    fn the_seal_is_of_the_values_not_of_the_files_layout() {
        let tmp = tempfile::tempdir().unwrap();
        let done = a_marker();
        done.write(tmp.path()).unwrap();
        let text = std::fs::read_to_string(tmp.path().join(DONE_FILE)).unwrap();
        let back: Done = serde_json::from_str(&text).unwrap();
        // Every float reads back to the same bits (summary.csv is made from these).
        assert_eq!(back.coverage.to_bits(), done.coverage.to_bits());
        assert_eq!(back.precision.to_bits(), done.precision.to_bits());
        let recorded = back.marker_blake3.clone().expect("sealed");
        assert_eq!(back.seal(), recorded);
        // The same values laid out otherwise (compact, no newline) keep their seal.
        let compact: Done = serde_json::from_str(&serde_json::to_string(&back).unwrap()).unwrap();
        assert_eq!(compact.seal(), recorded);
        // One value changed in its last digit breaks it.
        let changed: Done =
            serde_json::from_str(&text.replace("5.123456789012345", "5.123456789012346")).unwrap();
        assert_ne!(changed.seal(), recorded);
    }

    #[test]
    fn markers_with_and_without_a_schema_version_keep_their_seals() {
        // A marker as versions before schema_version wrote it: its canonical bytes, and so
        // its seal, are what they were (no key, not even a null one).
        let old = a_marker();
        assert!(
            !serde_json::to_string(&old)
                .unwrap()
                .contains("schema_version")
        );
        let tmp = tempfile::tempdir().unwrap();
        old.write(tmp.path()).unwrap();
        let text = std::fs::read_to_string(tmp.path().join(DONE_FILE)).unwrap();
        assert!(!text.contains("schema_version"), "{text}");
        let back: Done = serde_json::from_str(&text).unwrap();
        assert_eq!(back.schema_version, None);
        assert_eq!(Some(back.seal()), back.marker_blake3);
        // A new one says its version first, and seals it.
        let new = Done {
            schema_version: Some(crate::schema::SCHEMA_VERSION),
            ..a_marker()
        };
        new.write(tmp.path()).unwrap();
        let text = std::fs::read_to_string(tmp.path().join(DONE_FILE)).unwrap();
        assert!(
            text.starts_with("{\n  \"schema_version\": 1,\n  \"run\""),
            "{text}"
        );
        let back: Done = serde_json::from_str(&text).unwrap();
        let recorded = back.marker_blake3.clone().unwrap();
        assert_eq!(back.seal(), recorded);
        let stripped: Done =
            serde_json::from_str(&text.replacen("  \"schema_version\": 1,\n", "", 1)).unwrap();
        assert_ne!(stripped.seal(), recorded, "the version is part of the seal");
    }

    #[test]
    fn files_of_a_newer_schema_are_refused_not_redone() {
        let tmp = tempfile::tempdir().unwrap();
        let done = a_marker();
        // A newer format may have fields this build does not know.
        let text = serde_json::to_string_pretty(&done).unwrap().replacen(
            '{',
            "{\n  \"schema_version\": 2,\n  \"new_field\": [],",
            1,
        );
        std::fs::write(tmp.path().join(DONE_FILE), &text).unwrap();
        let Completion::Newer(e) = Done::read_valid(tmp.path(), &done.run, &done.settings) else {
            panic!("a newer marker is neither finished nor damaged");
        };
        let e = e.to_string();
        assert!(
            e.contains("done.json has schema_version 2, newer than the 1"),
            "{e}"
        );
        std::fs::write(tmp.path().join(META_FILE), &text).unwrap();
        let e = read_meta(tmp.path()).unwrap_err().to_string();
        assert!(
            e.contains("meta.json has schema_version 2, newer than the 1"),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1);
    }

    #[test]
    fn markers_sealed_as_earlier_versions_did_still_hold() {
        // The earlier rule: the hash of the pretty text with the seal null.
        let unsealed = format!("{}\n", serde_json::to_string_pretty(&a_marker()).unwrap())
            .replacen(
                "\"file_blake3\": null",
                "\"file_blake3\": null,\n  \"marker_blake3\": null",
                1,
            );
        assert!(unsealed.contains(LEGACY_UNSEALED), "{unsealed}");
        let hash = blake3::hash(unsealed.as_bytes()).to_hex().to_string();
        let sealed = unsealed.replacen(LEGACY_UNSEALED, &format!("{LEGACY_SEAL_KEY}\"{hash}\""), 1);
        assert!(Done::legacy_seal_holds(&sealed, &hash));
        assert!(!Done::legacy_seal_holds(
            &sealed.replace("501.25", "501.26"),
            &hash
        ));
    }
}
