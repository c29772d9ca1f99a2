//! Reading what a sweep left on disk, as far as the figures need it: the final measures of
//! every run (`summary.csv`, through [`crate::stats::read_summary`]), each run folder's
//! identity (`meta.json`), its coverage and precision at a fixed grid of evaluations
//! (`progress.csv`), and the final map of chosen runs (`archive.csv`).
//!
//! Run folders are found by scanning `DIR/runs/*/progress.csv`; their identity comes from
//! `meta.json`, and only when that is missing from the folder name. Nothing here plots,
//! and nothing is written.

use std::collections::BTreeMap;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::ReportError;
use crate::stats::{self, Parameter, RunSummary};

/// The paper's budget, against which the marks of the traces are placed (SPEC §8).
pub const PAPER_BUDGET: u64 = 20_000;
/// The paper's marks: evaluations 350, 1250 and 5000 of 20 000.
pub const PAPER_MARKS: [u64; 3] = [350, 1250, 5000];

/// Map extents when a run's meta does not say (SPEC §5): turn rate, rad/s.
pub const TURN_RATE_EXTENT: [f64; 2] = [-3.0, 3.0];
/// Forward speed, m/s.
pub const FORWARD_SPEED_EXTENT: [f64; 2] = [-0.75, 0.75];

/// The parameters a run is identified by, spelled as in `summary.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunIdentity {
    pub robot: String,
    pub resolution: u32,
    pub sigma: String,
    pub mutation: String,
    /// Index among the runs of one combination, when known.
    pub run: Option<u32>,
}

impl RunIdentity {
    /// This run's value of `parameter`, as [`Parameter::value`] spells it for summaries.
    pub fn value(&self, parameter: Parameter) -> String {
        match parameter {
            Parameter::Resolution => self.resolution.to_string(),
            Parameter::Sigma => self.sigma.clone(),
            Parameter::Mutation => self.mutation.clone(),
            Parameter::Selection => self
                .mutation
                .split_once('-')
                .map_or("", |(s, _)| s)
                .to_string(),
            Parameter::Bounds => self
                .mutation
                .split_once('-')
                .map_or("", |(_, b)| b)
                .to_string(),
        }
    }

    /// e.g. `r = 5, σ = 0.05, all-hard, run 3`.
    pub fn describe(&self) -> String {
        let run = self.run.map(|r| format!(", run {r}")).unwrap_or_default();
        format!(
            "r = {}, σ = {}, {}{run}",
            self.resolution, self.sigma, self.mutation
        )
    }
}

/// Evaluations at which every trace is sampled, shared by all runs so they can be
/// averaged: dense early (where the measures move fastest), always including the marks
/// and the last evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleGrid {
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
pub fn mark_evaluations(budget: u64) -> [u64; 3] {
    PAPER_MARKS.map(|m| {
        let scaled = (m as f64 * budget as f64 / PAPER_BUDGET as f64).round() as u64;
        scaled.clamp(1, budget.max(1))
    })
}

/// One run's coverage and precision at the evaluations of a [`SampleGrid`]. A run that
/// stopped early keeps its last map, so its last values carry forward.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    pub coverage: Vec<f64>,
    pub precision: Vec<f64>,
}

/// The state after a run's last evaluation, from its last `progress.csv` row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinalMeasures {
    pub evaluations: u64,
    pub coverage: f64,
    pub precision: f64,
    pub reliability: f64,
    pub qd_score: f64,
}

/// A run folder under `DIR/runs/`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFolder {
    pub path: PathBuf,
    pub identity: RunIdentity,
    /// The run's evaluation budget (from meta, else its last evaluation).
    pub budget: u64,
    pub turn_rate_extent: [f64; 2],
    pub forward_speed_extent: [f64; 2],
    /// The run's meta.json, if any.
    pub meta: Option<serde_json::Value>,
    pub trace: Trace,
    pub last: FinalMeasures,
}

/// One filled cell of a final map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArchiveCell {
    pub turn_index: usize,
    pub forward_index: usize,
    pub fitness: f64,
}

/// Everything read from a sweep folder.
#[derive(Debug, Clone)]
pub struct SweepData {
    pub dir: PathBuf,
    /// One per row of summary.csv.
    pub runs: Vec<RunSummary>,
    /// Counts of the optional `stop_reason` column, e.g. budget: 230, tilted: 10.
    pub stop_reasons: BTreeMap<String, usize>,
    /// Sum of the optional `unstable_evaluations` column.
    pub unstable_evaluations: Option<u64>,
    pub grid: SampleGrid,
    pub folders: Vec<RunFolder>,
    /// Folders with a progress.csv that could not be read, and why.
    pub unreadable: Vec<(PathBuf, String)>,
    /// The sweep-level configuration file (`sweep.toml`) as written, if present.
    pub sweep_config: Option<(String, String)>,
}

/// Sweep-level configuration files the report shows verbatim, first found wins.
const SWEEP_CONFIG_FILES: [&str; 3] = ["sweep.toml", "config.toml", "sweep.json"];

/// Reads the sweep folder `dir`: summary.csv is required, run folders are optional.
pub fn read_sweep(dir: &Path) -> Result<SweepData, ReportError> {
    if !dir.is_dir() {
        return Err(ReportError::NoDir(dir.to_path_buf()));
    }
    let summary = dir.join("summary.csv");
    if !summary.is_file() {
        return Err(ReportError::NoSummary(summary));
    }
    let runs = stats::read_summary(&summary)?;
    let (stop_reasons, unstable_evaluations) = optional_summary_columns(&summary)?;

    let progress_files = find_progress_files(&dir.join("runs"))?;
    let heads: Vec<Result<FolderHead, String>> = progress_files
        .par_iter()
        .map(|p| read_head(p.parent().expect("a file in a folder")))
        .collect();
    let budget = heads
        .iter()
        .filter_map(|h| h.as_ref().ok().map(|h| h.budget))
        .max()
        .unwrap_or(PAPER_BUDGET);
    let grid = SampleGrid::new(budget);

    let read: Vec<(PathBuf, Result<RunFolder, String>)> = progress_files
        .par_iter()
        .zip(heads)
        .map(|(p, head)| {
            let folder = p.parent().expect("a file in a folder").to_path_buf();
            let result = head.and_then(|h| read_folder(&folder, h, &grid));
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
        std::fs::read_to_string(dir.join(name))
            .ok()
            .map(|text| (name.to_string(), text))
    });
    Ok(SweepData {
        dir: dir.to_path_buf(),
        runs,
        stop_reasons,
        unstable_evaluations,
        grid,
        folders,
        unreadable,
        sweep_config,
    })
}

/// `stop_reason` counts and the `unstable_evaluations` total, when the columns exist
/// (they are not needed by the statistics, so [`stats::read_summary`] skips them).
type OptionalColumns = (BTreeMap<String, usize>, Option<u64>);

fn optional_summary_columns(path: &Path) -> Result<OptionalColumns, ReportError> {
    let csv_error = |source| ReportError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(csv_error)?;
    let headers = reader.headers().map_err(csv_error)?.clone();
    let column = |name: &str| headers.iter().position(|h| h == name);
    let (stop, unstable) = (column("stop_reason"), column("unstable_evaluations"));
    let mut reasons = BTreeMap::new();
    let mut total = unstable.map(|_| 0u64);
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        if let Some(reason) = stop.and_then(|i| record.get(i)) {
            *reasons.entry(reason.to_string()).or_insert(0) += 1;
        }
        if let (Some(t), Some(n)) = (
            total.as_mut(),
            unstable.and_then(|i| record.get(i)?.parse::<u64>().ok()),
        ) {
            *t += n;
        }
    }
    Ok((reasons, total))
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
        .map(|e| e.path().join("progress.csv"))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    Ok(files)
}

/// What is known of a run folder before its progress is read.
struct FolderHead {
    identity: RunIdentity,
    budget: u64,
    turn_rate_extent: [f64; 2],
    forward_speed_extent: [f64; 2],
    meta: Option<serde_json::Value>,
}

fn read_head(folder: &Path) -> Result<FolderHead, String> {
    let meta: Option<serde_json::Value> = match std::fs::read_to_string(folder.join("meta.json")) {
        Ok(text) => {
            Some(serde_json::from_str(&text).map_err(|e| format!("meta.json is not JSON: {e}"))?)
        }
        Err(_) => None,
    };
    let identity = match &meta {
        Some(m) => identity_from_meta(m).ok_or("meta.json has no run identity")?,
        None => identity_from_name(folder)
            .ok_or("no meta.json, and the folder name does not say which run it is")?,
    };
    let settings = meta
        .as_ref()
        .and_then(|m| m.pointer("/settings/map_elites"));
    let extent = |key: &str, default: [f64; 2]| {
        settings
            .and_then(|s| s.get(key))
            .and_then(|v| serde_json::from_value::<[f64; 2]>(v.clone()).ok())
            .filter(|[lo, hi]| lo < hi)
            .unwrap_or(default)
    };
    let budget = match settings.and_then(|s| s.get("evaluations")?.as_u64()) {
        Some(b) => b,
        None => last_evaluation(&folder.join("progress.csv"))?,
    };
    Ok(FolderHead {
        identity,
        budget,
        turn_rate_extent: extent("turn_rate_extent", TURN_RATE_EXTENT),
        forward_speed_extent: extent("forward_speed_extent", FORWARD_SPEED_EXTENT),
        meta,
    })
}

/// The identity in `meta.json`'s `run` object (robot, resolution, sigma, mutation, run).
fn identity_from_meta(meta: &serde_json::Value) -> Option<RunIdentity> {
    let run = meta.get("run")?;
    let text = |key: &str| -> Option<String> {
        match run.get(key)? {
            serde_json::Value::String(s) => Some(s.clone()),
            // Numbers as Rust prints an f64, the way summary.csv spells them.
            serde_json::Value::Number(n) => n.as_f64().map(|x| x.to_string()),
            _ => None,
        }
    };
    Some(RunIdentity {
        robot: text("robot")?,
        resolution: u32::try_from(run.get("resolution")?.as_u64()?).ok()?,
        sigma: text("sigma")?,
        mutation: text("mutation")?,
        run: run
            .get("run")
            .and_then(|r| r.as_u64())
            .and_then(|r| u32::try_from(r).ok()),
    })
}

/// The fallback: a folder named like `robot2-r5-all-hard-s0.05-00`.
fn identity_from_name(folder: &Path) -> Option<RunIdentity> {
    let name = folder.file_name()?.to_str()?;
    let parts: Vec<&str> = name.split('-').collect();
    let [robot, resolution, selection, bounds, sigma, run] = parts[..] else {
        return None;
    };
    Some(RunIdentity {
        robot: robot.to_string(),
        resolution: resolution.strip_prefix('r')?.parse().ok()?,
        sigma: sigma.strip_prefix('s')?.parse::<f64>().ok()?.to_string(),
        mutation: format!("{selection}-{bounds}"),
        run: run.parse().ok(),
    })
}

/// Column positions in progress.csv.
struct ProgressColumns {
    evaluation: usize,
    coverage: usize,
    precision: usize,
    reliability: usize,
    qd_score: usize,
}

impl ProgressColumns {
    fn find(headers: &csv::ByteRecord) -> Result<ProgressColumns, String> {
        let column = |name: &str| {
            headers
                .iter()
                .position(|h| h == name.as_bytes())
                .ok_or_else(|| format!("progress.csv has no column `{name}`"))
        };
        Ok(ProgressColumns {
            evaluation: column("evaluation")?,
            coverage: column("coverage")?,
            precision: column("precision")?,
            reliability: column("reliability")?,
            qd_score: column("qd_score")?,
        })
    }
}

fn number<T: std::str::FromStr>(record: &csv::ByteRecord, i: usize) -> Option<T> {
    std::str::from_utf8(record.get(i)?)
        .ok()?
        .trim()
        .parse()
        .ok()
}

/// The evaluation count of the last row, read from the file's tail.
fn last_evaluation(path: &Path) -> Result<u64, String> {
    let mut file = std::fs::File::open(path).map_err(|e| format!("cannot open: {e}"))?;
    let header = {
        let mut reader = csv::ReaderBuilder::new().from_reader(&mut file);
        reader
            .byte_headers()
            .map_err(|e| format!("progress.csv: {e}"))?
            .clone()
    };
    let columns = ProgressColumns::find(&header)?;
    let len = file.metadata().map_err(|e| e.to_string())?.len();
    let start = len.saturating_sub(64 * 1024);
    file.seek(SeekFrom::Start(start))
        .map_err(|e| e.to_string())?;
    let mut tail = String::new();
    file.read_to_string(&mut tail)
        .map_err(|e| format!("progress.csv: {e}"))?;
    tail.lines()
        .rev()
        .filter_map(|line| {
            let field = line.split(',').nth(columns.evaluation)?;
            field.trim().parse::<u64>().ok()
        })
        .next()
        .ok_or_else(|| "progress.csv has no rows".to_string())
}

fn read_folder(folder: &Path, head: FolderHead, grid: &SampleGrid) -> Result<RunFolder, String> {
    let path = folder.join("progress.csv");
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(&path)
        .map_err(|e| format!("progress.csv: {e}"))?;
    let columns = ProgressColumns::find(reader.byte_headers().map_err(|e| e.to_string())?)?;
    let samples = &grid.evaluations;
    let mut trace = Trace {
        coverage: Vec::with_capacity(samples.len()),
        precision: Vec::with_capacity(samples.len()),
    };
    // The map before the first evaluation is empty.
    let mut last = FinalMeasures {
        evaluations: 0,
        coverage: 0.0,
        precision: 0.0,
        reliability: 0.0,
        qd_score: 0.0,
    };
    let mut record = csv::ByteRecord::new();
    let mut row = 0u64;
    while reader
        .read_byte_record(&mut record)
        .map_err(|e| format!("progress.csv: {e}"))?
    {
        row += 1;
        let bad = |what: &str| format!("progress.csv row {row}: bad {what}");
        let evaluation: u64 =
            number(&record, columns.evaluation).ok_or_else(|| bad("evaluation"))?;
        // Samples before this evaluation see the map as it was after the previous row.
        while trace.coverage.len() < samples.len() && samples[trace.coverage.len()] < evaluation {
            trace.coverage.push(last.coverage);
            trace.precision.push(last.precision);
        }
        let value = |i: usize, what: &str| {
            number::<f64>(&record, i)
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(what))
        };
        last = FinalMeasures {
            evaluations: evaluation,
            coverage: value(columns.coverage, "coverage")?,
            precision: value(columns.precision, "precision")?,
            reliability: value(columns.reliability, "reliability")?,
            qd_score: value(columns.qd_score, "qd_score")?,
        };
    }
    if row == 0 {
        return Err("progress.csv has no rows".into());
    }
    // Samples at or after the last evaluation: the final map carries forward.
    trace.coverage.resize(samples.len(), last.coverage);
    trace.precision.resize(samples.len(), last.precision);
    Ok(RunFolder {
        path: folder.to_path_buf(),
        identity: head.identity,
        budget: head.budget,
        turn_rate_extent: head.turn_rate_extent,
        forward_speed_extent: head.forward_speed_extent,
        meta: head.meta,
        trace,
        last,
    })
}

/// The filled cells of `folder`'s archive.csv. Grid coordinates come from the
/// `turn_index`/`forward_index` columns when present, else from the descriptors by the
/// cell formula of SPEC §5 (edge cells take what lies outside the extents).
pub fn read_archive(folder: &RunFolder) -> Result<Vec<ArchiveCell>, ReportError> {
    let path = folder.path.join("archive.csv");
    let csv_error = |source| ReportError::Csv {
        path: path.clone(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(&path)
        .map_err(csv_error)?;
    let headers = reader.headers().map_err(csv_error)?.clone();
    let column = |name: &str| headers.iter().position(|h| h == name);
    let r = folder.identity.resolution as usize;
    let fitness = column("fitness").ok_or_else(|| ReportError::Invalid {
        path: path.clone(),
        message: "no column `fitness`".into(),
    })?;
    let indices = column("turn_index").zip(column("forward_index"));
    let descriptors = column("turn_rate").zip(column("forward_speed"));
    if indices.is_none() && descriptors.is_none() {
        return Err(ReportError::Invalid {
            path,
            message: "neither turn_index/forward_index nor turn_rate/forward_speed columns".into(),
        });
    }
    let mut cells = Vec::new();
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(csv_error)?;
        let bad = |what: &str| ReportError::Invalid {
            path: path.clone(),
            message: format!("row {}: bad {what}", line + 1),
        };
        let get = |i: usize| record.get(i).unwrap_or("");
        let fitness: f64 = get(fitness)
            .parse()
            .ok()
            .filter(|f: &f64| f.is_finite())
            .ok_or_else(|| bad("fitness"))?;
        let (turn_index, forward_index) = match (indices, descriptors) {
            (Some((t, f)), _) => (
                get(t).parse().map_err(|_| bad("turn_index"))?,
                get(f).parse().map_err(|_| bad("forward_index"))?,
            ),
            (None, Some((t, f))) => {
                let value = |i: usize, what: &str| get(i).parse::<f64>().map_err(|_| bad(what));
                (
                    cell_index(value(t, "turn_rate")?, folder.turn_rate_extent, r),
                    cell_index(value(f, "forward_speed")?, folder.forward_speed_extent, r),
                )
            }
            (None, None) => unreachable!("checked above"),
        };
        if turn_index >= r || forward_index >= r {
            return Err(bad("cell (outside the r × r grid)"));
        }
        cells.push(ArchiveCell {
            turn_index,
            forward_index,
            fitness,
        });
    }
    Ok(cells)
}

/// ⌊(b − lo)/(hi − lo)·r⌋ clamped to the grid (SPEC §5).
fn cell_index(b: f64, [lo, hi]: [f64; 2], r: usize) -> usize {
    let i = ((b - lo) / (hi - lo) * r as f64).floor();
    if i.is_nan() || i < 0.0 {
        0
    } else {
        (i as usize).min(r.saturating_sub(1))
    }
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
    fn identity_from_a_folder_name() {
        let id = identity_from_name(Path::new("runs/robot2-r5-all-hard-s0.05-03")).unwrap();
        assert_eq!(
            id,
            RunIdentity {
                robot: "robot2".into(),
                resolution: 5,
                sigma: "0.05".into(),
                mutation: "all-hard".into(),
                run: Some(3),
            }
        );
        assert!(identity_from_name(Path::new("whatever")).is_none());
    }

    #[test]
    fn identity_from_meta_spells_sigma_like_the_summary() {
        let meta = serde_json::json!({
            "run": {"robot": "robot3", "resolution": 7, "sigma": 0.1,
                    "mutation": "some-soft", "run": 2, "seed": 99}
        });
        let id = identity_from_meta(&meta).unwrap();
        assert_eq!(id.sigma, 0.1f64.to_string());
        assert_eq!(id.value(Parameter::Selection), "some");
        assert_eq!(id.value(Parameter::Bounds), "soft");
        assert_eq!(id.value(Parameter::Resolution), "7");
    }

    #[test]
    fn cell_index_clamps_to_the_edges() {
        assert_eq!(cell_index(-3.0, TURN_RATE_EXTENT, 5), 0);
        assert_eq!(cell_index(0.0, TURN_RATE_EXTENT, 5), 2);
        assert_eq!(cell_index(3.0, TURN_RATE_EXTENT, 5), 4);
        assert_eq!(cell_index(-9.0, TURN_RATE_EXTENT, 5), 0);
        assert_eq!(cell_index(f64::NAN, TURN_RATE_EXTENT, 5), 0);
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
        let head = FolderHead {
            identity: identity_from_name(Path::new("robot2-r5-all-hard-s0.05-00")).unwrap(),
            budget: 10,
            turn_rate_extent: TURN_RATE_EXTENT,
            forward_speed_extent: FORWARD_SPEED_EXTENT,
            meta: None,
        };
        let run = read_folder(dir.path(), head, &grid).unwrap();
        let expected = [0.1, 0.3, 0.4, 0.4, 0.4];
        for (got, want) in run.trace.coverage.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "{:?}", run.trace.coverage);
        }
        assert_eq!(run.last.evaluations, 4);
        assert!((run.last.qd_score - 1.0).abs() < 1e-12);
        assert_eq!(
            last_evaluation(&dir.path().join("progress.csv")).unwrap(),
            4
        );
    }
}
