//! A table of runs from any tool (pyribs, QDax, sferes2, a spreadsheet): one row per run,
//! a column per factor, grouping column and objective, read into a [`Study`] by what the
//! user says the columns are (`gaitmap analyze --table`). Every problem is one line naming
//! the file and the column, row or value.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use super::study::{Direction, Factor, Objective, Study, StudyRun};
use super::{Measure, Parameter, StatsError, Value};

/// The largest table read (a 100 000-run table of a few columns is a few MB).
pub const MAX_TABLE_BYTES: u64 = 1 << 30;

/// An objective as the command line gives it: `name:max` or `name:min`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjectiveSpec {
    pub name: String,
    pub direction: Direction,
}

impl FromStr for ObjectiveSpec {
    type Err = StatsError;
    fn from_str(s: &str) -> Result<Self, StatsError> {
        let bad = |why: String| StatsError::BadStudy(format!("objective `{s}`: {why}"));
        let Some((name, direction)) = s.rsplit_once(':') else {
            return Err(bad(format!(
                "no direction; write `{s}:max` or `{s}:min` (larger or smaller is better)"
            )));
        };
        let direction = match direction.trim() {
            "max" | "maximise" | "maximize" => Direction::Maximise,
            "min" | "minimise" | "minimize" => Direction::Minimise,
            other => return Err(bad(format!("`{other}` is not a direction (max or min)"))),
        };
        let name = name.trim();
        if name.is_empty() {
            return Err(bad("no column name".into()));
        }
        Ok(ObjectiveSpec {
            name: name.to_string(),
            direction,
        })
    }
}

/// A factor as the command line gives it: `name` (every other run pooled) or
/// `name:g1+g2` (compared inside groups of equal g1 and g2).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FactorSpec {
    pub name: String,
    pub grouped_by: Vec<String>,
}

impl FromStr for FactorSpec {
    type Err = StatsError;
    fn from_str(s: &str) -> Result<Self, StatsError> {
        let bad = |why: &str| StatsError::BadStudy(format!("factor `{s}`: {why}"));
        let (name, groups) = s.split_once(':').unwrap_or((s, ""));
        let name = name.trim();
        if name.is_empty() {
            return Err(bad("no column name"));
        }
        let grouped_by: Vec<String> = if groups.trim().is_empty() {
            Vec::new()
        } else {
            let parts: Vec<&str> = groups.split('+').map(str::trim).collect();
            if parts.iter().any(|g| g.is_empty()) {
                return Err(bad("an empty grouping column (write `name:g1+g2`)"));
            }
            parts.into_iter().map(str::to_string).collect()
        };
        if grouped_by.iter().any(|g| g == name) {
            return Err(bad("a factor cannot be grouped by itself"));
        }
        let distinct: BTreeSet<&String> = grouped_by.iter().collect();
        if distinct.len() != grouped_by.len() {
            return Err(bad("a grouping column twice"));
        }
        Ok(FactorSpec {
            name: name.to_string(),
            grouped_by,
        })
    }
}

/// What a table's columns are: its objectives and factors (the command line's
/// `--objectives` and `--factor`, or a study file's `objectives` and `factors`).
#[derive(Debug, Clone, PartialEq)]
pub struct StudySpec {
    pub objectives: Vec<ObjectiveSpec>,
    pub factors: Vec<FactorSpec>,
}

/// A study file (`gaitmap analyze --study FILE.toml`): the same content as the flags.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// The table of runs, relative to the study file's folder.
    pub table: Option<PathBuf>,
    /// e.g. `["qd:max", "cost:min"]`.
    pub objectives: Vec<String>,
    /// e.g. `["lr:task", "algo:task+lr"]`.
    pub factors: Vec<String>,
}

impl StudyFile {
    /// Reads `path`; a relative `table` is taken from the study file's folder.
    pub fn read(path: &Path) -> Result<(StudySpec, Option<PathBuf>), StatsError> {
        let text =
            crate::bounded::read_text_bounded(path, crate::bounded::limits::SMALL_TEXT, false)
                .map_err(|source| StatsError::Io {
                    path: path.to_path_buf(),
                    source,
                })?;
        let file: StudyFile = toml::from_str(&text).map_err(|e| {
            StatsError::BadStudy(format!(
                "{}: {}",
                path.display(),
                e.message().replace('\n', " ")
            ))
        })?;
        let table = file
            .table
            .map(|t| path.parent().unwrap_or(Path::new(".")).join(t));
        let spec = StudySpec::parse(&file.objectives, &file.factors)?;
        Ok((spec, table))
    }
}

impl StudySpec {
    /// The spec of these objectives and factors, each as the command line spells it
    /// (a comma-separated list may stand for several objectives).
    pub fn parse<S: AsRef<str>>(objectives: &[S], factors: &[S]) -> Result<StudySpec, StatsError> {
        let objectives: Vec<ObjectiveSpec> = objectives
            .iter()
            .flat_map(|o| {
                o.as_ref()
                    .split(',')
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
            .filter(|o| !o.trim().is_empty())
            .map(|o| o.trim().parse())
            .collect::<Result<_, _>>()?;
        let factors: Vec<FactorSpec> = factors
            .iter()
            .map(|f| f.as_ref().trim().parse())
            .collect::<Result<_, _>>()?;
        let spec = StudySpec {
            objectives,
            factors,
        };
        spec.check()?;
        Ok(spec)
    }

    fn check(&self) -> Result<(), StatsError> {
        let bad = |why: String| Err(StatsError::BadStudy(why));
        if self.objectives.len() < 2 {
            return bad(format!(
                "{} objective(s) given; the Pareto delta needs at least two (e.g. \
                 --objectives qd:max,cost:min)",
                self.objectives.len()
            ));
        }
        if self.factors.is_empty() {
            return bad("no factor to compare (e.g. --factor lr or --factor lr:task)".into());
        }
        let mut seen = BTreeSet::new();
        for name in self.objectives.iter().map(|o| &o.name) {
            if !seen.insert(name) {
                return bad(format!("objective `{name}` given twice"));
            }
        }
        let mut factors = BTreeSet::new();
        for f in &self.factors {
            if !factors.insert(&f.name) {
                return bad(format!("factor `{}` given twice", f.name));
            }
            if seen.contains(&f.name) {
                return bad(format!("`{}` is both an objective and a factor", f.name));
            }
            if let Some(g) = f.grouped_by.iter().find(|g| seen.contains(g)) {
                return bad(format!(
                    "factor `{}` is grouped by the objective `{g}`",
                    f.name
                ));
            }
        }
        Ok(())
    }
}

/// Reads the table at `path` as `spec` says: one run per row, by column name (extra
/// columns are ignored; CRLF line ends and quoted fields as CSV has them).
pub fn read_table(path: &Path, spec: &StudySpec) -> Result<Study, StatsError> {
    let file =
        crate::bounded::open_bounded(path, MAX_TABLE_BYTES).map_err(|e| StatsError::BadTable {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    parse_table(file, path, spec)
}

/// [`read_table`] of CSV text from `input`; `path` only names the source in errors (the
/// Python package reads a data frame or rows this way, with the messages of the CLI).
pub fn parse_table<R: std::io::Read>(
    input: R,
    path: &Path,
    spec: &StudySpec,
) -> Result<Study, StatsError> {
    let bad = |message: String| StatsError::BadTable {
        path: path.to_path_buf(),
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(input);
    let headers = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
    if headers.iter().all(str::is_empty) {
        return Err(bad("it is empty (no header)".into()));
    }
    // Every column the study names, once, in the order of first mention.
    let mut columns: Vec<String> = Vec::new();
    for f in &spec.factors {
        for c in std::iter::once(&f.name).chain(&f.grouped_by) {
            if !columns.contains(c) {
                columns.push(c.clone());
            }
        }
    }
    let index = |name: &str| -> Result<usize, StatsError> {
        let found: Vec<usize> = (0..headers.len())
            .filter(|&i| &headers[i] == name)
            .collect();
        match found[..] {
            [i] => Ok(i),
            [] => Err(bad(missing_column(name, &headers))),
            _ => Err(bad(format!(
                "it has the column `{name}` {} times",
                found.len()
            ))),
        }
    };
    let value_at: Vec<usize> = columns.iter().map(|c| index(c)).collect::<Result<_, _>>()?;
    let score_at: Vec<usize> = spec
        .objectives
        .iter()
        .map(|o| index(&o.name))
        .collect::<Result<_, _>>()?;
    let runs = read_runs(&mut reader, &headers, &columns, &value_at, &score_at, &bad)?;
    if runs.is_empty() {
        return Err(bad("it has a header but no runs".into()));
    }
    let study = study_of(spec, &columns, runs);
    check_values(&study, spec).map_err(bad)?;
    Ok(study)
}

/// The rows as runs: the study's columns' values and the objectives' scores.
fn read_runs<R: std::io::Read>(
    reader: &mut csv::Reader<R>,
    headers: &csv::StringRecord,
    columns: &[String],
    value_at: &[usize],
    score_at: &[usize],
    bad: &dyn Fn(String) -> StatsError,
) -> Result<Vec<StudyRun>, StatsError> {
    let mut runs = Vec::new();
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| bad(e.to_string()))?
    {
        let line = record.position().map_or(0, csv::Position::line);
        let mut values = Vec::with_capacity(value_at.len());
        for (c, &i) in columns.iter().zip(value_at) {
            let text = &record[i];
            if text.is_empty() {
                return Err(bad(format!("line {line}: column `{c}` is empty")));
            }
            values.push(Value::new(text));
        }
        let mut scores = Vec::with_capacity(score_at.len());
        for &i in score_at {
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
        runs.push(StudyRun { values, scores });
    }
    Ok(runs)
}

/// The study of the runs read under `spec`.
fn study_of(spec: &StudySpec, columns: &[String], runs: Vec<StudyRun>) -> Study {
    let columns: Vec<Parameter> = columns.iter().map(|c| Parameter::named(c)).collect();
    Study {
        factors: spec
            .factors
            .iter()
            .map(|f| Factor {
                parameter: Parameter::named(&f.name),
                grouped_by: f.grouped_by.iter().map(|g| Parameter::named(g)).collect(),
            })
            .collect(),
        columns,
        objectives: spec
            .objectives
            .iter()
            .map(|o| Objective {
                measure: Measure::named(&o.name),
                direction: o.direction,
            })
            .collect(),
        pareto: (0..spec.objectives.len()).collect(),
        runs,
    }
}

/// A factor needs two values to compare, and no column spells one number two ways.
fn check_values(study: &Study, spec: &StudySpec) -> Result<(), String> {
    for (column, parameter) in study.columns.iter().enumerate() {
        let values = super::in_order(study.runs.iter().map(|r| r.values[column].clone()));
        if let Some((a, b)) = super::value::two_spellings(&values) {
            return Err(format!(
                "column `{}` spells one number as `{a}` and as `{b}`, which would be two \
                 values of it with the runs split between them: write it one way",
                parameter.name()
            ));
        }
    }
    for f in &spec.factors {
        let column = study.column(Parameter::named(&f.name));
        let values = super::in_order(study.runs.iter().map(|r| r.values[column].clone()));
        if values.len() < 2 {
            return Err(format!(
                "factor `{}` has one value (`{}`) in all {} runs: nothing to compare",
                f.name,
                values[0],
                study.runs.len()
            ));
        }
    }
    Ok(())
}

/// "it has no column `x`", with the header's column of the nearest spelling when one is
/// close (a typo).
fn missing_column(name: &str, headers: &csv::StringRecord) -> String {
    let nearest = headers
        .iter()
        .map(|h| (edit_distance(&h.to_lowercase(), &name.to_lowercase()), h))
        .min();
    match nearest {
        Some((d, h)) if d <= 2.max(name.len() / 4) => {
            format!("it has no column `{name}` (did you mean `{h}`?)")
        }
        _ => format!(
            "it has no column `{name}` (its columns: {})",
            headers.iter().collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Levenshtein distance between two short strings.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != cb));
            diagonal = above;
        }
    }
    row[b.len()]
}
