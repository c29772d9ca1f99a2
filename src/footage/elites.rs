//! The elites of a finished run, read back for filming: the run's identity and settings
//! from `done.json` (or `meta.json`), its final map from `archive.csv` with each elite's
//! genome checked against the robot's gene names, and the robot itself as `meta.json`
//! records its description.

use std::path::{Path, PathBuf};

use crate::config::RunSettings;
use crate::controller::genome_layout;
use crate::identity::RunSpec;
use crate::logs::{self, ARCHIVE_FILE, ArchiveRow, DONE_FILE, Done, LogError, META_FILE};
use crate::morphology::{Robot, description::from_source, robot};

#[derive(Debug, thiserror::Error)]
pub(crate) enum ElitesError {
    #[error("{} is not a run folder (no done.json or meta.json)", .0.display())]
    NotARun(PathBuf),
    #[error("cannot read {}: {message}", path.display())]
    Read { path: PathBuf, message: String },
    #[error("{} names robot {robot:?}, which gaitmap does not know", path.display())]
    UnknownRobot { path: PathBuf, robot: String },
    #[error("{}: {message}", path.display())]
    Invalid { path: PathBuf, message: String },
    #[error("cell {cell} of {} is empty; filled cells: {filled}", path.display())]
    EmptyCell {
        path: PathBuf,
        cell: usize,
        filled: String,
    },
    #[error("{} has no elites", .0.display())]
    NoElites(PathBuf),
}

/// One elite of a final map: a row of `archive.csv`.
pub type Elite = ArchiveRow;

/// A run folder's identity, settings and final map.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RunElites {
    pub dir: PathBuf,
    pub spec: RunSpec,
    /// The robot the run was made with.
    pub robot: Robot,
    pub settings: RunSettings,
    pub elites: Vec<Elite>,
}

/// The run's identity and settings, from its completion marker or, for a run that has not
/// finished writing, its `meta.json`.
fn identity(dir: &Path) -> Result<(PathBuf, RunSpec, RunSettings), ElitesError> {
    let done = dir.join(DONE_FILE);
    if done.is_file() {
        let text =
            crate::fsutil::read_text_bounded(&done, crate::fsutil::limits::RUN_RECORD, false)
                .map_err(|e| ElitesError::Read {
                    path: done.clone(),
                    message: e.to_string(),
                })?;
        let d: Done = serde_json::from_str(&text).map_err(|e| ElitesError::Invalid {
            path: done.clone(),
            message: e.to_string(),
        })?;
        return Ok((done, d.run, d.settings));
    }
    let meta_path = dir.join(META_FILE);
    if !meta_path.is_file() {
        return Err(ElitesError::NotARun(dir.to_path_buf()));
    }
    let meta = logs::read_meta(dir).map_err(|e| ElitesError::Invalid {
        path: meta_path.clone(),
        message: e.to_string(),
    })?;
    Ok((meta_path, meta.run, meta.settings))
}

/// The robot a run folder was made with: the description its `meta.json` records, or,
/// in folders made before robots were descriptions, the built-in robot of its name.
pub(crate) fn run_robot(
    dir: &Path,
    spec: &RunSpec,
    identity_file: &Path,
) -> Result<Robot, ElitesError> {
    if let Ok(meta) = logs::read_meta(dir)
        && let Some(source) = &meta.robot
    {
        return from_source(source).map_err(|e| ElitesError::Invalid {
            path: dir.join(META_FILE),
            message: e.to_string(),
        });
    }
    robot(&spec.robot).ok_or_else(|| ElitesError::UnknownRobot {
        path: identity_file.to_path_buf(),
        robot: spec.robot.clone(),
    })
}

/// Reads the run folder `dir`.
pub(crate) fn read_run(dir: &Path) -> Result<RunElites, ElitesError> {
    let (identity_file, spec, settings) = identity(dir)?;
    let r = run_robot(dir, &spec, &identity_file)?;
    let genes: Vec<String> = genome_layout(&r).into_iter().map(|g| g.name).collect();
    let path = dir.join(ARCHIVE_FILE);
    let (elites, columns) = logs::read_archive(dir).map_err(|e| match e {
        LogError::Read { source, .. } => ElitesError::Read {
            path: path.clone(),
            message: source.to_string(),
        },
        other => ElitesError::Invalid {
            path: path.clone(),
            message: other.to_string(),
        },
    })?;
    if columns != genes {
        return Err(ElitesError::Invalid {
            path,
            message: format!(
                "its gene columns are not {}'s {} genes ({})",
                r.name,
                genes.len(),
                genes.join(", ")
            ),
        });
    }
    Ok(RunElites {
        dir: dir.to_path_buf(),
        spec,
        robot: r,
        settings,
        elites,
    })
}

impl RunElites {
    /// The elite in `cell`, or an error listing the filled cells.
    pub fn cell(&self, cell: usize) -> Result<&Elite, ElitesError> {
        self.elites
            .iter()
            .find(|e| e.cell == cell)
            .ok_or_else(|| ElitesError::EmptyCell {
                path: self.dir.join(ARCHIVE_FILE),
                cell,
                filled: {
                    let mut cells: Vec<usize> = self.elites.iter().map(|e| e.cell).collect();
                    cells.sort_unstable();
                    let list: Vec<String> = cells.iter().map(usize::to_string).collect();
                    if list.is_empty() {
                        "none".into()
                    } else {
                        list.join(", ")
                    }
                },
            })
    }

    /// The fittest elite (the first in the file among equals).
    pub fn best(&self) -> Result<&Elite, ElitesError> {
        self.elites
            .iter()
            .reduce(|a, b| if b.fitness > a.fitness { b } else { a })
            .ok_or_else(|| ElitesError::NoElites(self.dir.join(ARCHIVE_FILE)))
    }
}
