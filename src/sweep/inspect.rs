//! What a sweep folder holds, run by run (`gaitmap inspect`): every run of the plan its
//! `sweep.toml` gives, with its identity and its state on disk, so that people and scripts
//! never read a run's identity off its folder's name (a robot's name may contain `-`).
//!
//! A run's state is what the sweep itself would find: its completion marker verified as a
//! resume verifies it ([`crate::logs::Done::read_valid`]), its claim judged as a claimer
//! judges it ([`super::claim`]). Inspecting only reads: it takes no claim, clears nothing
//! and writes no file, so it is safe beside a running sweep.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::claim::{self, Holder};
use super::{SWEEP_FILE, SweepError, completions, plan};
use crate::config::Config;
use crate::config::factors::FactorValues;
use crate::identity::{RunSpec, StopReason};
use crate::logs::{Completion, RUNS_DIR};
use crate::mutation::MutationOperator;

/// A sweep folder's runs and their states: the document `gaitmap inspect --json` prints
/// (its fields are documented in docs/file-formats.md, "gaitmap inspect --json").
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inspection {
    /// The version of this document's layout ([`crate::schema::SCHEMA_VERSION`]).
    pub schema_version: u32,
    /// The sweep folder, as given.
    pub dir: PathBuf,
    /// The physics engine of the sweep's runs ([`crate::sim::engine::describe`]).
    pub engine: String,
    /// How many runs are in each state.
    pub counts: Counts,
    /// Every run of the plan, in plan order.
    pub runs: Vec<InspectedRun>,
    /// Folders under `runs/` that are no run of the plan, by name.
    pub unplanned: Vec<String>,
}

/// One run of the plan: its identity (as [`RunSpec`] has it) and its state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InspectedRun {
    /// The run folder's name.
    pub name: String,
    /// The run folder, relative to the sweep folder: `runs/NAME`.
    pub folder: String,
    pub robot: String,
    pub robot_hash: String,
    pub sigma: f64,
    pub resolution: u32,
    pub mutation: MutationOperator,
    /// The run's values of the sweep's setting factors (empty without any).
    pub factors: FactorValues,
    pub run: u32,
    pub seed: u64,
    pub state: State,
    /// A finished run's evaluations and why it stopped.
    pub evaluations: Option<u64>,
    pub stop_reason: Option<StopReason>,
    /// What is wrong with a damaged run, or why a claim could not be read.
    pub why: Option<String>,
    /// Who holds a claimed run, as its `claim.json` records it.
    pub claim: Option<ClaimRecord>,
}

/// What a run folder is on disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum State {
    /// Its completion marker is valid: the run is done.
    Finished,
    /// A process holds it (or held it and left a stale claim): `claim.json` is there.
    Claimed,
    /// Its marker disagrees with itself or with the files beside it: a sweep redoes it.
    Damaged,
    /// It holds a finished run of this name made with other settings or seed.
    OtherSettings,
    /// A folder without a valid marker or a claim: a run that was interrupted.
    Unfinished,
    /// In the plan, but there is no folder.
    Missing,
}

impl State {
    const ALL: [State; 6] = [
        State::Finished,
        State::Claimed,
        State::Damaged,
        State::OtherSettings,
        State::Unfinished,
        State::Missing,
    ];

    pub fn name(self) -> &'static str {
        match self {
            State::Finished => "finished",
            State::Claimed => "claimed",
            State::Damaged => "damaged",
            State::OtherSettings => "other_settings",
            State::Unfinished => "unfinished",
            State::Missing => "missing",
        }
    }
}

/// The runs in each state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Counts {
    pub finished: usize,
    pub claimed: usize,
    pub damaged: usize,
    pub other_settings: usize,
    pub unfinished: usize,
    pub missing: usize,
}

impl Counts {
    fn of(runs: &[InspectedRun]) -> Counts {
        let mut c = Counts::default();
        for r in runs {
            *c.slot(r.state) += 1;
        }
        c
    }

    fn slot(&mut self, state: State) -> &mut usize {
        match state {
            State::Finished => &mut self.finished,
            State::Claimed => &mut self.claimed,
            State::Damaged => &mut self.damaged,
            State::OtherSettings => &mut self.other_settings,
            State::Unfinished => &mut self.unfinished,
            State::Missing => &mut self.missing,
        }
    }

    /// How many runs are in `state`.
    pub fn get(mut self, state: State) -> usize {
        *self.slot(state)
    }
}

/// A claim as its file records it, and whether it is stale ([`Holder::is_stale`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ClaimRecord {
    pub host: String,
    pub pid: u32,
    /// RFC 3339 UTC.
    pub started: String,
    pub heartbeat_unix_s: u64,
    /// A sweep would take it over: its holder is gone, or its heartbeat too old.
    pub stale: bool,
}

/// Why a folder cannot be inspected.
#[derive(Debug, thiserror::Error)]
pub enum InspectError {
    #[error("{}: no such folder", .0.display())]
    NoFolder(PathBuf),
    #[error(
        "{} is not a sweep folder: it has no {SWEEP_FILE} (gaitmap sweep writes one when it starts)",
        .0.display()
    )]
    NotASweep(PathBuf),
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    #[error(transparent)]
    Sweep(#[from] SweepError),
}

/// The runs of the sweep folder `dir` and their states, in plan order.
pub fn inspect(dir: &Path) -> Result<Inspection, InspectError> {
    if !dir.is_dir() {
        return Err(InspectError::NoFolder(dir.to_path_buf()));
    }
    let sweep_file = dir.join(SWEEP_FILE);
    if !sweep_file.exists() {
        return Err(InspectError::NotASweep(dir.to_path_buf()));
    }
    let config = Config::from_file(&sweep_file)?;
    config.validate()?;
    let runs = plan(&config);
    let all: Vec<usize> = (0..runs.len()).collect();
    let mut inspected = Vec::with_capacity(runs.len());
    for (spec, completion) in runs.iter().zip(completions(&config, dir, &runs, &all)) {
        if let Completion::Newer(e) = completion {
            return Err(SweepError::from(e).into());
        }
        inspected.push(inspect_run(dir, spec, completion));
    }
    Ok(Inspection {
        schema_version: crate::schema::SCHEMA_VERSION,
        dir: dir.to_path_buf(),
        engine: crate::sim::engine::describe(config.sweep.engine.as_deref()),
        counts: Counts::of(&inspected),
        unplanned: unplanned(dir, &runs),
        runs: inspected,
    })
}

/// One run's state: finished when its marker is valid; otherwise its claim, if any, says
/// who works on it (a damaged run being redone is claimed); then what the marker said.
fn inspect_run(dir: &Path, spec: &RunSpec, completion: Completion) -> InspectedRun {
    let folder = format!("{RUNS_DIR}/{}", spec.name());
    let path = dir.join(&folder);
    let mut run = InspectedRun {
        name: spec.name(),
        folder,
        robot: spec.robot.clone(),
        robot_hash: spec.robot_hash.clone(),
        sigma: spec.sigma,
        resolution: spec.resolution,
        mutation: spec.mutation,
        factors: spec.factors.clone(),
        run: spec.run,
        seed: spec.seed,
        state: State::Missing,
        evaluations: None,
        stop_reason: None,
        why: None,
        claim: None,
    };
    if let Completion::Finished(done) = &completion {
        run.state = State::Finished;
        run.evaluations = Some(done.evaluations);
        run.stop_reason = Some(done.stop_reason);
        return run;
    }
    if path.join(claim::CLAIM_FILE).exists() {
        run.state = State::Claimed;
        match claim::read_holder(&path) {
            Some(holder) => run.claim = Some(record(&holder)),
            None => run.why = Some(format!("its {} does not read", claim::CLAIM_FILE)),
        }
        return run;
    }
    match completion {
        Completion::Damaged(why) => {
            run.state = State::Damaged;
            run.why = Some(why);
        }
        Completion::OtherSettings => run.state = State::OtherSettings,
        _ if path.is_dir() => run.state = State::Unfinished,
        _ => {}
    }
    run
}

fn record(holder: &Holder) -> ClaimRecord {
    let now = crate::provenance::unix_time_s();
    let this_host = crate::provenance::host_name();
    ClaimRecord {
        host: holder.host.clone(),
        pid: holder.pid,
        started: holder.started.clone(),
        heartbeat_unix_s: holder.heartbeat_unix_s,
        stale: holder.is_stale(&this_host, now, crate::provenance::process_alive),
    }
}

/// The folders under `dir/runs/` that are no run of `runs`, sorted.
fn unplanned(dir: &Path, runs: &[RunSpec]) -> Vec<String> {
    let names: std::collections::BTreeSet<String> = runs.iter().map(RunSpec::name).collect();
    let mut others: Vec<String> = std::fs::read_dir(dir.join(RUNS_DIR))
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| !names.contains(name))
        .collect();
    others.sort();
    others
}

/// `gaitmap inspect`'s text: an aligned table of the runs (identity, state and what the
/// state says), the folders that are no run of the plan, and one line of counts.
pub fn render_inspection(inspection: &Inspection) -> String {
    let keys: Vec<&String> = inspection
        .runs
        .first()
        .map(|r| r.factors.keys().collect())
        .unwrap_or_default();
    let mut header: Vec<String> = ["robot", "sigma", "resolution", "mutation"]
        .map(String::from)
        .to_vec();
    header.extend(keys.iter().map(|k| (*k).clone()));
    header.extend(["run", "state", "detail"].map(String::from));
    let mut rows = vec![header];
    for r in &inspection.runs {
        let mut row = vec![
            r.robot.clone(),
            r.sigma.to_string(),
            r.resolution.to_string(),
            r.mutation.to_string(),
        ];
        row.extend(
            keys.iter()
                .map(|k| r.factors.get(*k).cloned().unwrap_or_default()),
        );
        row.extend([r.run.to_string(), r.state.name().to_string(), detail(r)]);
        rows.push(row);
    }
    let mut s = aligned(&rows);
    if !inspection.unplanned.is_empty() {
        s.push_str(&format!(
            "\n{} folders under {RUNS_DIR}/ are no run of this sweep's plan: {}\n",
            inspection.unplanned.len(),
            inspection.unplanned.join(", ")
        ));
    }
    let counts: Vec<String> = State::ALL
        .iter()
        .map(|&state| format!("{} {}", inspection.counts.get(state), state.name()))
        .collect();
    s.push_str(&format!(
        "\n{} runs in {}: {}\n",
        inspection.runs.len(),
        inspection.dir.display(),
        counts.join(", ")
    ));
    s
}

/// What a run's state says beyond its name, for the table.
fn detail(r: &InspectedRun) -> String {
    match (r.state, &r.claim) {
        (State::Finished, _) => format!(
            "{} evaluations, {}",
            r.evaluations.unwrap_or(0),
            r.stop_reason.map_or("?", StopReason::name)
        ),
        (State::Claimed, Some(c)) => {
            let holder = Holder {
                host: c.host.clone(),
                pid: c.pid,
                started: c.started.clone(),
                heartbeat_unix_s: c.heartbeat_unix_s,
                token: String::new(),
            };
            let stale = if c.stale {
                " (stale: a sweep would take it over)"
            } else {
                ""
            };
            format!("by {}{stale}", holder.describe())
        }
        (State::OtherSettings, _) => "a finished run of other settings or seed".into(),
        (State::Unfinished, _) => "no valid done.json and no claim: interrupted".into(),
        _ => r.why.clone().unwrap_or_default(),
    }
}

/// Rows of cells as columns padded to their widest cell (the last column unpadded).
fn aligned(rows: &[Vec<String>]) -> String {
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..columns)
        .map(|i| {
            rows.iter()
                .filter_map(|r| r.get(i))
                .map(|c| c.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut s = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if i + 1 == row.len() {
                    c.clone()
                } else {
                    format!("{c:<w$}", w = widths[i])
                }
            })
            .collect();
        s.push_str(cells.join("  ").trim_end());
        s.push('\n');
    }
    s
}
