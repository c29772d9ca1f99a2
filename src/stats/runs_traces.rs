//! The optional long table of traces beside a table of runs (`gaitmap analyze --table
//! runs.csv --traces traces.csv`): one row per run and evaluation count, with the run's id
//! (the column `run` unless `--run-column` says otherwise), `evaluation` and the
//! objectives' scores after that many evaluations. It gives the scores after any budget
//! (`--at`) and the traces of the report's figure. Every problem is one line naming the
//! file and the column, row or value.

use std::collections::HashMap;
use std::path::Path;

use super::StatsError;
use super::budget::Mark;
use super::runs_table::StudySpec;
use super::study::Study;
use crate::fsutil::TextReader;

/// The largest traces file read.
const MAX_TRACES_BYTES: u64 = 1 << 31;

/// The column of a traces file holding the evaluation count.
pub const EVALUATION_COLUMN: &str = "evaluation";

/// One row of a run's trace: after `evaluation` evaluations, the objectives' scores (in the
/// order of the study's objectives).
#[derive(Debug, Clone, PartialEq)]
pub struct TraceRow {
    pub evaluation: u64,
    pub scores: Vec<f64>,
}

/// Every run's trace, in the order of the study's runs, each ascending by evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Traces {
    pub runs: Vec<Vec<TraceRow>>,
}

/// A CSV reader of `path` (at most `limit` bytes) and its header.
fn reader(
    path: &Path,
    limit: u64,
    bad: &dyn Fn(String) -> StatsError,
) -> Result<(csv::Reader<TextReader<std::fs::File>>, csv::StringRecord), StatsError> {
    let file = crate::fsutil::open_bounded(path, limit).map_err(|e| bad(e.to_string()))?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(file);
    let headers = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
    if headers.iter().all(str::is_empty) {
        return Err(bad("it is empty (no header)".into()));
    }
    Ok((reader, headers))
}

/// The column `name` of `headers`, once.
fn column(
    headers: &csv::StringRecord,
    name: &str,
    why: &str,
    bad: &dyn Fn(String) -> StatsError,
) -> Result<usize, StatsError> {
    let found: Vec<usize> = (0..headers.len())
        .filter(|&i| &headers[i] == name)
        .collect();
    match found[..] {
        [i] => Ok(i),
        [] => Err(bad(format!(
            "it has no column `{name}` ({why}; its columns: {})",
            headers.iter().collect::<Vec<_>>().join(", ")
        ))),
        _ => Err(bad(format!(
            "it has the column `{name}` {} times",
            found.len()
        ))),
    }
}

/// The ids in the column `run_column` of the table of runs, one per run in the order of its
/// rows (as [`super::runs_table::read_table`] reads them); each id once.
pub fn read_ids(table: &Path, run_column: &str) -> Result<Vec<String>, StatsError> {
    let bad = |message: String| StatsError::BadTable {
        path: table.to_path_buf(),
        message,
    };
    let (mut reader, headers) = reader(table, super::runs_table::MAX_TABLE_BYTES, &bad)?;
    let at = column(
        &headers,
        run_column,
        "the run ids the traces refer to; name it with --run-column",
        &bad,
    )?;
    let mut ids = Vec::new();
    let mut seen = HashMap::new();
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| bad(e.to_string()))?
    {
        let line = record.position().map_or(0, csv::Position::line);
        let id = record[at].to_string();
        if id.is_empty() {
            return Err(bad(format!(
                "line {line}: the run id `{run_column}` is empty"
            )));
        }
        if let Some(first) = seen.insert(id.clone(), line) {
            return Err(bad(format!(
                "line {line}: run `{id}` is already on line {first} (a run id is one row)"
            )));
        }
        ids.push(id);
    }
    Ok(ids)
}

/// Reads the traces at `path` of the runs `ids` (the table's order), with the objectives of
/// `spec`. Every run has at least one row; every row's run is in the table.
pub fn read_traces(
    path: &Path,
    run_column: &str,
    ids: &[String],
    spec: &StudySpec,
) -> Result<Traces, StatsError> {
    let bad = |message: String| StatsError::BadTable {
        path: path.to_path_buf(),
        message,
    };
    let (mut reader, headers) = reader(path, MAX_TRACES_BYTES, &bad)?;
    let run_at = column(&headers, run_column, "the run each row belongs to", &bad)?;
    let evaluation_at = column(
        &headers,
        EVALUATION_COLUMN,
        "the evaluation count of each row",
        &bad,
    )?;
    let score_at: Vec<usize> = spec
        .objectives
        .iter()
        .map(|o| column(&headers, &o.name, "an objective of the study", &bad))
        .collect::<Result<_, _>>()?;
    let index: HashMap<&str, usize> = ids
        .iter()
        .enumerate()
        .map(|(i, id)| (id.as_str(), i))
        .collect();
    let mut runs: Vec<Vec<TraceRow>> = vec![Vec::new(); ids.len()];
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| bad(e.to_string()))?
    {
        let line = record.position().map_or(0, csv::Position::line);
        let id = &record[run_at];
        let Some(&run) = index.get(id) else {
            return Err(bad(format!(
                "line {line}: run `{id}` is not in the table of runs"
            )));
        };
        let text = &record[evaluation_at];
        let Ok(evaluation) = text.parse::<u64>() else {
            return Err(bad(format!(
                "line {line}: `{EVALUATION_COLUMN}` `{text}` is not a whole number ≥ 0"
            )));
        };
        let mut scores = Vec::with_capacity(score_at.len());
        for &i in &score_at {
            let text = &record[i];
            match text.parse::<f64>() {
                Ok(x) if x.is_finite() => scores.push(x),
                _ => {
                    return Err(bad(format!(
                        "line {line}: objective `{}` `{text}` is not a finite number",
                        &headers[i]
                    )));
                }
            }
        }
        runs[run].push(TraceRow { evaluation, scores });
    }
    for (id, rows) in ids.iter().zip(&mut runs) {
        if rows.is_empty() {
            return Err(bad(format!("run `{id}` of the table has no rows")));
        }
        rows.sort_by_key(|r| r.evaluation);
        if let Some(w) = rows.windows(2).find(|w| w[0].evaluation == w[1].evaluation) {
            return Err(bad(format!(
                "run `{id}` has two rows at evaluation {}",
                w[0].evaluation
            )));
        }
    }
    Ok(Traces { runs })
}

impl Traces {
    /// The row of run `run` in force after `evaluation` evaluations: the last at or
    /// before it.
    pub fn row_at(&self, run: usize, evaluation: u64) -> Option<&TraceRow> {
        let rows = &self.runs[run];
        let after = rows.partition_point(|r| r.evaluation <= evaluation);
        after.checked_sub(1).map(|i| &rows[i])
    }

    /// The largest evaluation count of any row.
    pub fn last_evaluation(&self) -> u64 {
        self.runs
            .iter()
            .filter_map(|r| r.last())
            .map(|r| r.evaluation)
            .max()
            .unwrap_or(0)
    }

    /// `study` with every run's scores after each mark (`final`: the table's own scores).
    /// A run without a row at or before a mark is an error naming it and its first row.
    pub fn studies_at(
        &self,
        study: &Study,
        ids: &[String],
        marks: &[Mark],
    ) -> Result<Vec<Study>, StatsError> {
        marks
            .iter()
            .map(|&mark| {
                let Mark::After(n) = mark else {
                    return Ok(study.clone());
                };
                let mut at = study.clone();
                for (i, run) in at.runs.iter_mut().enumerate() {
                    let Some(row) = self.row_at(i, n) else {
                        return Err(StatsError::BadOption(format!(
                            "--at {n}: run `{}` has no trace row at or before evaluation {n} \
                             (its first is at {}); choose a later mark",
                            ids[i], self.runs[i][0].evaluation
                        )));
                    };
                    run.scores.clone_from(&row.scores);
                }
                Ok(at)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn traces(rows: &[&[(u64, f64)]]) -> Traces {
        Traces {
            runs: rows
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|&(evaluation, x)| TraceRow {
                            evaluation,
                            scores: vec![x],
                        })
                        .collect()
                })
                .collect(),
        }
    }

    #[test]
    fn the_row_in_force_is_the_last_at_or_before_the_mark() {
        let t = traces(&[&[(10, 1.0), (20, 2.0), (40, 4.0)]]);
        assert_eq!(t.row_at(0, 9), None);
        assert_eq!(t.row_at(0, 10).map(|r| r.scores[0]), Some(1.0));
        assert_eq!(t.row_at(0, 39).map(|r| r.scores[0]), Some(2.0));
        assert_eq!(t.row_at(0, 1000).map(|r| r.scores[0]), Some(4.0));
        assert_eq!(t.last_evaluation(), 40);
    }
}
