//! Reading a sweep's `summary.csv`: one row per run with its parameters and final measures
//! (SPEC §5, §6). Columns are found by header name, extra columns are ignored. This module
//! only parses and validates; it knows nothing about comparisons.

use std::io::Read;
use std::path::{Path, PathBuf};

use super::StatsError;

/// The columns analysis needs; any others in the file are ignored.
pub const REQUIRED_COLUMNS: [&str; 7] = [
    "robot",
    "resolution",
    "sigma",
    "mutation",
    "precision",
    "coverage",
    "reliability",
];

/// The final state of one run, as far as the statistics of SPEC §7 need it.
///
/// Parameter values are kept as the strings in the file (they name the table rows); the
/// numeric ones are also parsed, for validation and for ordering.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub robot: String,
    pub resolution: String,
    pub resolution_cells: u32,
    pub sigma: String,
    pub sigma_value: f64,
    /// Mutation operator name, `selection-bounds`, e.g. `some-soft` (SPEC §5).
    pub mutation: String,
    pub precision: f64,
    pub coverage: f64,
    pub reliability: f64,
}

impl RunSummary {
    /// The selection half of the operator name (`all` or `some`).
    pub fn selection(&self) -> &str {
        self.mutation.split_once('-').map_or("", |(s, _)| s)
    }

    /// The bounds half of the operator name (`hard` or `soft`).
    pub fn bounds(&self) -> &str {
        self.mutation.split_once('-').map_or("", |(_, b)| b)
    }
}

/// Reads `path` (a `summary.csv`).
pub fn read_summary(path: &Path) -> Result<Vec<RunSummary>, StatsError> {
    let file = std::fs::File::open(path).map_err(|source| StatsError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_summary(file, path)
}

/// Parses summary CSV text from `reader`; `path` only names the source in errors.
pub fn parse_summary<R: Read>(reader: R, path: &Path) -> Result<Vec<RunSummary>, StatsError> {
    let csv_error = |source| StatsError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(reader);
    let headers = reader.headers().map_err(csv_error)?.clone();
    if headers.is_empty() || headers.iter().all(str::is_empty) {
        return Err(StatsError::Empty {
            path: path.to_path_buf(),
        });
    }
    let mut index = [0usize; REQUIRED_COLUMNS.len()];
    for (slot, name) in index.iter_mut().zip(REQUIRED_COLUMNS) {
        *slot =
            headers
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| StatsError::MissingColumn {
                    path: path.to_path_buf(),
                    column: name,
                })?;
    }
    let [
        robot,
        resolution,
        sigma,
        mutation,
        precision,
        coverage,
        reliability,
    ] = index;

    let mut runs = Vec::new();
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(0, |p| p.line());
        let field = |column: usize| record.get(column).unwrap_or("");
        let bad = |column: usize, what: &'static str| StatsError::BadValue {
            path: path.to_path_buf(),
            line,
            column: headers.get(column).unwrap_or("").to_string(),
            value: field(column).to_string(),
            expected: what,
        };
        let number = |column: usize| -> Result<f64, StatsError> {
            field(column)
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(column, "a finite number"))
        };
        let mutation_name = field(mutation);
        match mutation_name.split_once('-') {
            Some((s, b)) if !s.is_empty() && !b.is_empty() => {}
            _ => return Err(bad(mutation, "an operator name like some-soft")),
        }
        if field(robot).is_empty() {
            return Err(bad(robot, "a robot name"));
        }
        runs.push(RunSummary {
            robot: field(robot).to_string(),
            resolution: field(resolution).to_string(),
            resolution_cells: field(resolution)
                .parse::<u32>()
                .ok()
                .filter(|&r| r > 0)
                .ok_or_else(|| bad(resolution, "a positive integer"))?,
            sigma: field(sigma).to_string(),
            sigma_value: number(sigma)?,
            mutation: mutation_name.to_string(),
            precision: number(precision)?,
            coverage: number(coverage)?,
            reliability: number(reliability)?,
        });
    }
    if runs.is_empty() {
        return Err(StatsError::NoRuns {
            path: PathBuf::from(path),
        });
    }
    Ok(runs)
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
        assert_eq!(r.resolution_cells, 7);
        assert_eq!(r.sigma, "0.4");
        assert_eq!(r.sigma_value, 0.4);
        assert_eq!((r.selection(), r.bounds()), ("some", "soft"));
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
        assert!(matches!(
            err,
            StatsError::MissingColumn {
                column: "coverage",
                ..
            }
        ));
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
        let nan = format!("{HEADER}\nr,7,some-soft,0.4,2,9,1,b,NaN,0.2,0.3,1,1,1,1\n");
        assert!(matches!(parse(&nan), Err(StatsError::BadValue { .. })));
        let op = format!("{HEADER}\nr,7,gaussian,0.4,2,9,1,b,1,0.2,0.3,1,1,1,1\n");
        assert!(matches!(parse(&op), Err(StatsError::BadValue { .. })));
        let res = format!("{HEADER}\nr,7.5,all-soft,0.4,2,9,1,b,1,0.2,0.3,1,1,1,1\n");
        assert!(matches!(parse(&res), Err(StatsError::BadValue { .. })));
    }

    #[test]
    fn empty_input_and_header_only_are_errors() {
        assert!(matches!(parse(""), Err(StatsError::Empty { .. })));
        assert!(matches!(
            parse(&format!("{HEADER}\n")),
            Err(StatsError::NoRuns { .. })
        ));
    }
}
