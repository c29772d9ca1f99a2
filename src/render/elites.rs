//! The elites of a finished run, read back for filming: the run's identity and settings
//! from `done.json` (or `meta.json`), its final map from `archive.csv` with each elite's
//! genome checked against the robot's gene names.

use std::path::{Path, PathBuf};

use crate::config::RunSettings;
use crate::controller::genome_layout;
use crate::logs::{ARCHIVE_FILE, DONE_FILE, META_FILE};
use crate::morphology::robot;
use crate::run::RunSpec;

#[derive(Debug, thiserror::Error)]
pub enum ElitesError {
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

/// One elite of a final map, as `archive.csv` holds it.
#[derive(Debug, Clone, PartialEq)]
pub struct Elite {
    pub cell: usize,
    pub turn_index: usize,
    pub forward_index: usize,
    /// b_T when it was evaluated in the run, rad/s.
    pub turn_rate: f64,
    /// b_F when it was evaluated in the run, m/s.
    pub forward_speed: f64,
    pub fitness: f64,
    pub genome: Vec<f64>,
}

/// A run folder's identity, settings and final map.
#[derive(Debug, Clone, PartialEq)]
pub struct RunElites {
    pub dir: PathBuf,
    pub spec: RunSpec,
    pub settings: RunSettings,
    pub elites: Vec<Elite>,
}

#[derive(serde::Deserialize)]
struct Identity {
    run: RunSpec,
    settings: RunSettings,
}

fn read(path: &Path) -> Result<String, ElitesError> {
    std::fs::read_to_string(path).map_err(|e| ElitesError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Reads the run folder `dir`.
pub fn read_run(dir: &Path) -> Result<RunElites, ElitesError> {
    let identity_file = [DONE_FILE, META_FILE]
        .iter()
        .map(|f| dir.join(f))
        .find(|p| p.is_file())
        .ok_or_else(|| ElitesError::NotARun(dir.to_path_buf()))?;
    // done.json and meta.json both carry `run` and `settings` (and more, ignored here).
    let identity: Identity =
        serde_json::from_str(&read(&identity_file)?).map_err(|e| ElitesError::Invalid {
            path: identity_file.clone(),
            message: e.to_string(),
        })?;
    let r = robot(&identity.run.robot).ok_or_else(|| ElitesError::UnknownRobot {
        path: identity_file.clone(),
        robot: identity.run.robot.clone(),
    })?;
    let genes: Vec<String> = genome_layout(&r).into_iter().map(|g| g.name).collect();
    let path = dir.join(ARCHIVE_FILE);
    let invalid = |message: String| ElitesError::Invalid {
        path: path.clone(),
        message,
    };
    let mut reader = csv::Reader::from_path(&path).map_err(|e| ElitesError::Read {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let header = reader
        .headers()
        .map_err(|e| invalid(e.to_string()))?
        .clone();
    let fixed = [
        "cell",
        "turn_index",
        "forward_index",
        "turn_rate",
        "forward_speed",
        "fitness",
    ];
    let names: Vec<&str> = header.iter().collect();
    if names.len() != fixed.len() + genes.len()
        || names[..fixed.len()] != fixed
        || names[fixed.len()..].iter().zip(&genes).any(|(a, b)| a != b)
    {
        return Err(invalid(format!(
            "the columns are not {} followed by {}'s {} genes",
            fixed.join(", "),
            r.name,
            genes.len()
        )));
    }
    let mut elites = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| invalid(e.to_string()))?;
        let number = |i: usize| -> Result<f64, ElitesError> {
            record
                .get(i)
                .and_then(|v| v.trim().parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| invalid(format!("row {}: bad {}", row + 1, names[i])))
        };
        let index = |i: usize| -> Result<usize, ElitesError> {
            record
                .get(i)
                .and_then(|v| v.trim().parse::<usize>().ok())
                .ok_or_else(|| invalid(format!("row {}: bad {}", row + 1, names[i])))
        };
        elites.push(Elite {
            cell: index(0)?,
            turn_index: index(1)?,
            forward_index: index(2)?,
            turn_rate: number(3)?,
            forward_speed: number(4)?,
            fitness: number(5)?,
            genome: (fixed.len()..names.len())
                .map(number)
                .collect::<Result<_, _>>()?,
        });
    }
    Ok(RunElites {
        dir: dir.to_path_buf(),
        spec: identity.run,
        settings: identity.settings,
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
