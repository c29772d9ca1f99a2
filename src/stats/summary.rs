//! The runs the statistics compare: a sweep's `summary.csv` rows
//! ([`crate::logs::SummaryRow`], read by [`crate::logs::read_summary`]) with the parameter
//! values spelled as the tables name them, validated for analysis. This module only
//! converts and validates; it knows nothing about comparisons.

use std::path::{Path, PathBuf};

use super::{RunSummary, StatsError, Value};
use crate::logs::{self, SummaryRow};

/// A summary row for analysis, or why it cannot be one (`line` names it).
pub(crate) fn run_summary(
    row: &SummaryRow,
    path: &Path,
    line: usize,
) -> Result<RunSummary, StatsError> {
    let bad = |column: &'static str, value: String, expected: &'static str| StatsError::BadValue {
        path: path.to_path_buf(),
        line: line as u64,
        column: column.to_string(),
        value,
        expected,
    };
    if row.robot.is_empty() {
        return Err(bad("robot", String::new(), "a robot name"));
    }
    if row.resolution == 0 {
        return Err(bad("resolution", "0".into(), "a positive integer"));
    }
    if !row.sigma.is_finite() {
        return Err(bad("sigma", row.sigma.to_string(), "a finite number"));
    }
    // The measures' ranges (docs/experiment.md, "MAP-Elites"): coverage n/N, precision
    // and reliability sums of fitnesses ≥ 0.
    for (column, value, ok, expected) in [
        (
            "coverage",
            row.coverage,
            (0.0..=1.0).contains(&row.coverage),
            "a number in [0, 1]",
        ),
        (
            "precision",
            row.precision,
            row.precision.is_finite() && row.precision >= 0.0,
            "a finite number ≥ 0",
        ),
        (
            "reliability",
            row.reliability,
            row.reliability.is_finite() && row.reliability >= 0.0,
            "a finite number ≥ 0",
        ),
    ] {
        if !ok {
            return Err(bad(column, value.to_string(), expected));
        }
    }
    Ok(RunSummary {
        robot: row.robot.clone(),
        resolution: Value::new(row.resolution.to_string()),
        sigma: Value::new(row.sigma.to_string()),
        mutation: row.mutation.name().to_string(),
        precision: row.precision,
        coverage: row.coverage,
        reliability: row.reliability,
        normalised: None,
        factors: row
            .factors
            .iter()
            .map(|(k, v)| (k.clone(), Value::new(v.as_str())))
            .collect(),
    })
}

/// Reads `path` (a `summary.csv`) for analysis: at least one run, every value usable.
pub fn read_summary(path: &Path) -> Result<Vec<RunSummary>, StatsError> {
    let rows = logs::read_summary(path)?;
    from_rows(&rows, path)
}

/// [`read_summary`] of CSV text from `reader`; `path` only names the source in errors.
pub fn parse_summary<R: std::io::Read>(
    reader: R,
    path: &Path,
) -> Result<Vec<RunSummary>, StatsError> {
    let rows = logs::parse_summary(reader, path)?;
    from_rows(&rows, path)
}

/// The runs of summary rows already read from `path` (which only names them in errors):
/// at least one, every value usable, no run twice.
pub fn from_rows(rows: &[SummaryRow], path: &Path) -> Result<Vec<RunSummary>, StatsError> {
    if rows.is_empty() {
        return Err(StatsError::NoRuns {
            path: PathBuf::from(path),
        });
    }
    // Line 1 is the header.
    let runs = rows
        .iter()
        .enumerate()
        .map(|(i, row)| run_summary(row, path, i + 2))
        .collect::<Result<Vec<_>, _>>()?;
    refuse_duplicates(rows, path)?;
    Ok(runs)
}

/// The folder `dir/runs/<name>` of the run in `rows[i]` of `dir`'s summary.csv, which must
/// name its run index; `needs` says what the folder is read for.
pub(crate) fn run_folder(
    dir: &Path,
    rows: &[SummaryRow],
    i: usize,
    needs: &'static str,
) -> Result<PathBuf, StatsError> {
    let name = rows[i].run_name().ok_or_else(|| StatsError::BadValue {
        path: dir.join(logs::SUMMARY_FILE),
        // Line 1 is the header.
        line: i as u64 + 2,
        column: "run".into(),
        value: String::new(),
        expected: needs,
    })?;
    Ok(dir.join(logs::RUNS_DIR).join(name))
}

/// A run counted twice doubles its weight in every comparison (a merge of overlapping
/// copies, a summary concatenated twice). A run is its parameters and its run index, or
/// its seed when the summary has no run column; without either, rows cannot be told
/// apart and are taken as they are.
fn refuse_duplicates(rows: &[SummaryRow], path: &Path) -> Result<(), StatsError> {
    let mut seen = std::collections::HashMap::new();
    for (i, row) in rows.iter().enumerate() {
        let Some(id) = row
            .run
            .map(u64::from)
            .map(|r| (0u8, r))
            .or(row.seed.map(|s| (1, s)))
        else {
            continue;
        };
        let key = (
            row.robot.as_str(),
            row.resolution,
            row.mutation,
            row.sigma.to_bits(),
            &row.factors,
            id,
        );
        if let Some(first) = seen.insert(key, i + 2) {
            return Err(StatsError::DuplicateRun {
                path: path.to_path_buf(),
                line: i + 2,
                first,
                run: format!(
                    "{} r{} {} σ {}{} {} {}",
                    row.robot,
                    row.resolution,
                    row.mutation,
                    row.sigma,
                    row.factors
                        .iter()
                        .map(|(k, v)| format!(" {k} {v}"))
                        .collect::<String>(),
                    if id.0 == 0 { "run" } else { "seed" },
                    id.1
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "robot,resolution,mutation,sigma,run,seed,evaluations,stop_reason,\
                          precision,coverage,reliability,qd_score,max_fitness,\
                          unstable_evaluations,wall_s";

    fn parse(text: &str) -> Result<Vec<RunSummary>, StatsError> {
        parse_summary(text.as_bytes(), Path::new("summary.csv"))
    }

    #[test]
    fn parses_the_sweep_columns_by_name() {
        let text = format!(
            "{HEADER}\nrobot3,7,some-soft,0.4,2,99,20000,budget,1.5,0.25,0.375,18.4,3.0,1,12.5\n"
        );
        let runs = parse(&text).unwrap();
        assert_eq!(runs.len(), 1);
        let r = &runs[0];
        assert_eq!(r.robot, "robot3");
        assert_eq!(r.resolution, "7");
        assert_eq!(r.resolution.number(), Some(7.0));
        assert_eq!(r.sigma, "0.4");
        assert_eq!(r.sigma.number(), Some(0.4));
        assert_eq!((r.selection(), r.bounds()), ("some", "soft"));
        assert_eq!(r.mutation, "some-soft");
        assert_eq!((r.precision, r.coverage, r.reliability), (1.5, 0.25, 0.375));
    }

    #[test]
    fn column_order_does_not_matter_and_extra_columns_are_ignored() {
        let text = "extra,reliability,coverage,precision,mutation,sigma,resolution,robot\n\
                    x,0.1,0.2,0.5,all-hard,0.05,5,robot2\n";
        let runs = parse(text).unwrap();
        assert_eq!(runs[0].robot, "robot2");
        assert_eq!(runs[0].precision, 0.5);
        assert_eq!(runs[0].reliability, 0.1);
    }

    #[test]
    fn a_missing_column_is_named() {
        let text = "robot,resolution,mutation,sigma,precision,reliability\nr,5,all-hard,0.1,1,1\n";
        let err = parse(text).unwrap_err();
        assert!(matches!(err, StatsError::Input(_)), "{err:?}");
        assert!(err.to_string().contains("coverage"), "{err}");
    }

    #[test]
    fn an_unparsable_number_names_line_column_and_value() {
        let text = format!(
            "{HEADER}\nrobot3,7,some-soft,0.4,2,99,20000,budget,1.5,0.25,0.375,1,1,1,1\n\
             robot3,7,some-soft,0.4,3,99,20000,budget,1.5,abc,0.375,1,1,1,1\n"
        );
        let msg = parse(&text).unwrap_err().to_string();
        for part in ["line 3", "coverage", "abc"] {
            assert!(msg.contains(part), "{msg} lacks {part}");
        }
        assert!(!msg.contains('\n'));
    }

    #[test]
    fn nan_and_bad_names_are_rejected() {
        let nan = format!("{HEADER}\nr,7,some-soft,0.4,2,9,1,budget,NaN,0.2,0.3,1,1,1,1\n");
        assert!(matches!(parse(&nan), Err(StatsError::BadValue { .. })));
        for (text, column) in [
            (
                format!("{HEADER}\nr,7,gaussian,0.4,2,9,1,budget,1,0.2,0.3,1,1,1,1\n"),
                "mutation",
            ),
            (
                format!("{HEADER}\nr,7.5,all-soft,0.4,2,9,1,budget,1,0.2,0.3,1,1,1,1\n"),
                "resolution",
            ),
        ] {
            let err = parse(&text).unwrap_err();
            assert!(matches!(err, StatsError::Input(_)), "{err:?}");
            let msg = err.to_string();
            assert!(msg.contains("line 2") && msg.contains(column), "{msg}");
        }
    }

    #[test]
    fn a_run_listed_twice_is_refused_with_both_lines() {
        let row = "robot3,7,some-soft,0.4,2,99,20000,budget,1.5,0.25,0.375,1,1,1,1";
        let other = row.replace(",2,99,", ",3,100,");
        let text = format!("{HEADER}\n{row}\n{other}\n{row}\n");
        let err = parse(&text).unwrap_err();
        assert!(matches!(err, StatsError::DuplicateRun { .. }), "{err:?}");
        let msg = err.to_string();
        assert!(msg.contains("line 4") && msg.contains("line 2"), "{msg}");
        assert!(msg.contains("robot3 r7 some-soft σ 0.4 run 2"), "{msg}");
        // Without run and seed columns rows cannot be told apart: accepted.
        let text = "robot,resolution,mutation,sigma,precision,coverage,reliability\n\
                    r,5,all-hard,0.1,1,1,1\nr,5,all-hard,0.1,1,1,1\n";
        assert_eq!(parse(text).unwrap().len(), 2);
    }

    #[test]
    fn empty_input_and_header_only_are_errors() {
        assert!(parse("").unwrap_err().to_string().contains("empty"));
        assert!(matches!(
            parse(&format!("{HEADER}\n")),
            Err(StatsError::NoRuns { .. })
        ));
    }
}
