//! A run's checkpoint, so that a run killed mid-way resumes where it was and ends exactly
//! as it would have uninterrupted: `checkpoint.json` in the run folder, written through a
//! temporary name every [`EVERY`] evaluations (at the end of a batch), with the
//! evaluations logged so far kept under `checkpoint-progress.csv` (a hard link to the
//! partial log, which an interrupt does not remove). It holds everything the loop goes on
//! from: the run's random stream, the map, the emitters' saved states and whose turn it
//! is, the counters, and the simulation's state (the run is one continuing simulation).
//!
//! It resumes only the run it was written for: its `run` is a hash of the run's identity
//! and settings, and anything else (another run, a damaged file, a log shorter than the
//! checkpoint says) is ignored and the run starts again from nothing. A finished run has
//! none: the files go before `done.json` is written.

use std::path::{Path, PathBuf};

use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use crate::archive::Archive;
use crate::config::RunSettings;
use crate::identity::RunSpec;
use crate::logs::LogError;
use gaitmap_mujoco::SimState;

/// Evaluations between two checkpoints.
pub const EVERY: u64 = 500;
pub const FILE: &str = "checkpoint.json";
/// The rows of `progress.csv` up to the checkpoint (and maybe beyond: cut back on resume).
pub const PROGRESS: &str = "checkpoint-progress.csv";

/// One elite of the map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedElite {
    pub cell: usize,
    pub genome: Vec<f64>,
    pub turn_rate: f64,
    pub forward_speed: f64,
    pub fitness: f64,
}

/// The state of a run between two batches.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    pub schema_version: u32,
    /// [`run_key`] of the run it belongs to.
    pub run: String,
    pub evaluations: u64,
    pub tilted_in_a_row: u64,
    pub unstable: u64,
    /// The evaluator's physics steps when the run began.
    pub steps_before: u64,
    /// The evaluator's count of unstable evaluations.
    pub unstable_total: u64,
    /// Bytes of the progress log that hold the rows up to here.
    pub progress_bytes: u64,
    pub rng: Pcg64,
    pub elites: Vec<SavedElite>,
    pub turn: usize,
    pub emitters: Vec<String>,
    pub sim: SimState,
    /// Wall-clock seconds the run had taken up to here, over every process that worked on
    /// it (0 in checkpoints written before it was recorded).
    #[serde(default)]
    pub wall_s: f64,
}

/// What a run folder adds to the loop's state in a checkpoint: whose it is ([`run_key`]),
/// how long its progress log is, and the wall time so far.
pub struct Stamp<'a> {
    pub run: &'a str,
    pub progress_bytes: u64,
    pub wall_s: f64,
}

/// The hash that ties a checkpoint to one run: its identity and settings as JSON.
pub fn run_key(spec: &RunSpec, settings: &RunSettings) -> String {
    let text = serde_json::to_string(&(spec, settings)).expect("a run's identity serialises");
    blake3::hash(text.as_bytes()).to_hex().to_string()
}

/// The map of a checkpoint's elites on `archive` (empty, of the run's grid), or why not.
pub fn fill(archive: &mut Archive, elites: &[SavedElite]) -> Result<(), String> {
    for e in elites {
        let insertion = archive.insert(&e.genome, e.turn_rate, e.forward_speed, e.fitness);
        if insertion.cell != Some(e.cell) || !insertion.inserted {
            return Err(format!("its elite of cell {} does not fit the map", e.cell));
        }
    }
    Ok(())
}

/// The map's elites, for a checkpoint.
pub fn elites(archive: &Archive) -> Vec<SavedElite> {
    archive
        .elites()
        .map(|(cell, e)| SavedElite {
            cell,
            genome: e.genome.clone(),
            turn_rate: e.turn_rate,
            forward_speed: e.forward_speed,
            fitness: e.fitness,
        })
        .collect()
}

/// The checkpoint in `dir` for the run `key`, if there is a readable one with its log.
pub fn read(dir: &Path, key: &str) -> Option<Checkpoint> {
    let text = std::fs::read_to_string(dir.join(FILE)).ok()?;
    let c: Checkpoint = serde_json::from_str(&text).ok()?;
    let log = std::fs::metadata(dir.join(PROGRESS)).ok()?;
    (c.schema_version == crate::schema::SCHEMA_VERSION
        && c.run == key
        && log.len() >= c.progress_bytes)
        .then_some(c)
}

/// Writes `c` into `dir` through a temporary name.
pub fn write(dir: &Path, c: &Checkpoint) -> Result<(), LogError> {
    let path = dir.join(FILE);
    let failed = |source| LogError::Write {
        path: path.clone(),
        source,
    };
    let text = serde_json::to_string(c).map_err(|e| failed(std::io::Error::other(e)))?;
    crate::fsutil::write_atomically(&path, text.as_bytes()).map_err(failed)
}

/// Removes a checkpoint's files from `dir` (those there).
pub fn remove(dir: &Path) -> Result<(), LogError> {
    for name in [FILE, PROGRESS] {
        let path = dir.join(name);
        match std::fs::remove_file(&path) {
            Err(source) if source.kind() != std::io::ErrorKind::NotFound => {
                return Err(LogError::Write { path, source });
            }
            _ => {}
        }
    }
    Ok(())
}

/// The kept log's path in `dir`.
pub fn progress(dir: &Path) -> PathBuf {
    dir.join(PROGRESS)
}
