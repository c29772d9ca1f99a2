//! Effects over the budget: the comparisons of [`super::analyze`] on the maps the runs had after
//! given evaluation counts (the paper's trace marks 350, 1 250, 5 000, or any), read from
//! every run's `progress.csv` in one streaming pass each, and where a verdict changes from
//! one mark to the next. `effects-at.csv` holds every table at every mark.
//!
//! A run that ended before a mark (tilted, or a smaller budget) counts with the map it
//! ended with. `final` is the map after the last evaluation, as in `summary.csv`.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{Analysis, AnalyzeOptions, Measure, Parameter, RunSummary, StatsError};
use crate::logs::{self, SummaryRow, format};

/// Where the budget analysis is written.
pub(crate) const EFFECTS_AT_FILE: &str = "effects-at.csv";
pub(crate) const EFFECTS_AT_MARKDOWN: &str = "effects-at.md";

/// After how many evaluations a run's map is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Mark {
    After(u64),
    /// After the run's last evaluation.
    Final,
}

impl Mark {
    pub fn name(self) -> String {
        match self {
            Mark::After(n) => n.to_string(),
            Mark::Final => "final".into(),
        }
    }
}

impl std::fmt::Display for Mark {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name())
    }
}

impl std::str::FromStr for Mark {
    type Err = String;
    fn from_str(s: &str) -> Result<Mark, String> {
        match s.trim() {
            "final" => Ok(Mark::Final),
            t => match t.parse::<u64>() {
                Ok(n) if n > 0 => Ok(Mark::After(n)),
                _ => Err(format!(
                    "{t:?} is not an evaluation count (a whole number ≥ 1) or \"final\""
                )),
            },
        }
    }
}

/// `350,1250,5000,final` → the marks, ascending, `final` last; duplicates and an empty
/// list are errors.
pub(crate) fn parse_marks(list: &str) -> Result<Vec<Mark>, StatsError> {
    let bad = |why: String| StatsError::BadOption(format!("--at {list:?}: {why}"));
    let mut marks: Vec<Mark> = list
        .split(',')
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(bad)?;
    let n = marks.len();
    marks.sort();
    marks.dedup();
    if marks.len() != n {
        return Err(bad("a mark is listed twice".into()));
    }
    Ok(marks)
}

/// Every table at every mark, and the verdicts that change between marks.
#[derive(Debug, Clone, PartialEq)]
pub struct BudgetAnalysis {
    pub marks: Vec<Mark>,
    /// One per mark, in its order.
    pub analyses: Vec<Analysis>,
    /// The largest evaluation count of any run.
    pub budget: u64,
    pub changes: Vec<VerdictChange>,
}

/// How a comparison's verdict differs between two consecutive marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Change {
    /// Significant both times, in opposite directions.
    Reversed,
    /// Not significant at either mark, but the delta changed sign.
    SignFlip,
    GainedSignificance,
    LostSignificance,
}

impl Change {
    pub(crate) fn describe(self) -> &'static str {
        match self {
            Change::Reversed => "reverses (significant both times, opposite signs)",
            Change::SignFlip => "changes sign (significant at neither)",
            Change::GainedSignificance => "becomes significant",
            Change::LostSignificance => "is no longer significant",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct VerdictChange {
    pub parameter: Parameter,
    pub measure: Measure,
    pub a: String,
    pub b: String,
    pub from: (Mark, f64),
    pub to: (Mark, f64),
    pub change: Change,
}

impl VerdictChange {
    pub(crate) fn sentence(&self) -> String {
        format!(
            "{} {} vs {} ({}) {} from {} ({:+.3}) to {} ({:+.3})",
            self.parameter.name(),
            self.a,
            self.b,
            self.measure.name(),
            self.change.describe(),
            self.from.0,
            self.from.1,
            self.to.0,
            self.to.1
        )
    }
}

/// How the verdict (delta, significant) `before` differs from `after`, if it does.
fn change(before: (f64, bool), after: (f64, bool)) -> Option<Change> {
    // Group averages of exactly cancelling deltas can leave rounding noise (±1e-17).
    let sign = |d: f64| {
        if d > 1e-9 {
            1
        } else if d < -1e-9 {
            -1
        } else {
            0
        }
    };
    let (s0, s1) = (sign(before.0), sign(after.0));
    match (before.1, after.1) {
        (true, true) if s0 != s1 => Some(Change::Reversed),
        (false, true) => Some(Change::GainedSignificance),
        (true, false) => Some(Change::LostSignificance),
        (false, false) if s0 * s1 < 0 => Some(Change::SignFlip),
        _ => None,
    }
}

/// The verdicts in the rows of `effects-at.csv` that change from one mark to the next (the
/// marks in the order the file lists them), in the file's order of comparisons.
pub(crate) fn verdict_changes_in(rows: &[BudgetEffectRow]) -> Vec<VerdictChange> {
    let mut marks: Vec<&str> = Vec::new();
    for r in rows {
        if !marks.contains(&r.at.as_str()) {
            marks.push(&r.at);
        }
    }
    let mut out = Vec::new();
    for w in marks.windows(2) {
        let (Ok(m0), Ok(m1)) = (w[0].parse::<Mark>(), w[1].parse::<Mark>()) else {
            continue;
        };
        for before in rows.iter().filter(|r| r.at == w[0]) {
            let Some(after) = rows.iter().find(|r| {
                r.at == w[1]
                    && r.parameter == before.parameter
                    && r.measure == before.measure
                    && r.a == before.a
                    && r.b == before.b
            }) else {
                continue;
            };
            if let Some(change) = change(
                (before.delta, before.significant),
                (after.delta, after.significant),
            ) {
                out.push(VerdictChange {
                    parameter: before.parameter,
                    measure: before.measure,
                    a: before.a.clone(),
                    b: before.b.clone(),
                    from: (m0, before.delta),
                    to: (m1, after.delta),
                    change,
                });
            }
        }
    }
    out
}

/// The runs of `rows` with their measures after each mark: one vector of runs per mark.
/// Run folders are `dir/runs/<name>`; each `progress.csv` is streamed once, in parallel.
pub(crate) fn runs_at(
    dir: &Path,
    rows: &[SummaryRow],
    marks: &[Mark],
) -> Result<Vec<Vec<RunSummary>>, StatsError> {
    let counts: Vec<u64> = marks
        .iter()
        .filter_map(|m| match m {
            Mark::After(n) => Some(*n),
            Mark::Final => None,
        })
        .collect();
    let runs = super::from_rows(rows, &dir.join(logs::SUMMARY_FILE))?;
    let at: Vec<Vec<logs::MapMeasures>> = (0..rows.len())
        .into_par_iter()
        .map(|i| {
            let folder = super::summary::run_folder(
                dir,
                rows,
                i,
                "the run index, to find the run's folder under runs/",
            )?;
            let read = logs::read_measures_at(&folder, &counts)?;
            check_last_row(&runs[i], &read.last, &folder)?;
            Ok(read.at)
        })
        .collect::<Result<_, StatsError>>()?;
    let read: Vec<(RunSummary, Vec<logs::MapMeasures>)> = runs.into_iter().zip(at).collect();
    Ok(marks
        .iter()
        .map(|mark| {
            read.iter()
                .map(|(run, at)| match mark {
                    Mark::Final => run.clone(),
                    Mark::After(n) => {
                        let m = at[counts.iter().position(|c| c == n).expect("a count")].measures;
                        RunSummary {
                            precision: m.precision,
                            coverage: m.coverage,
                            reliability: m.reliability,
                            ..run.clone()
                        }
                    }
                })
                .collect()
        })
        .collect())
}

/// A run's `progress.csv` ends at the map its summary row states (which merge checked
/// against `archive.csv`): a progress file that says otherwise was edited or belongs to
/// another run, and the tables after each mark would read it as if it were this run's.
fn check_last_row(
    run: &RunSummary,
    last: &logs::MapMeasures,
    folder: &Path,
) -> Result<(), StatsError> {
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
    let m = &last.measures;
    let pairs = [
        ("precision", m.precision, run.precision),
        ("coverage", m.coverage, run.coverage),
        ("reliability", m.reliability, run.reliability),
    ];
    match pairs
        .iter()
        .find(|(_, ours, theirs)| !close(*ours, *theirs))
    {
        None => Ok(()),
        Some((name, progress, summary)) => Err(StatsError::BadTable {
            path: folder.join(logs::PROGRESS_FILE),
            message: format!(
                "its last row has {name} {progress}, but summary.csv has {summary} for this run: \
                 the two files disagree (edited, or copied from another run); redo the run or \
                 restore its folder"
            ),
        }),
    }
}

/// [`super::analyze`] at each mark on the sweep folder `dir`; writes `effects-at.csv` and
/// `effects-at.md` there (atomically).
pub(crate) fn analyze_dir_at(
    dir: &Path,
    marks: &[Mark],
    options: &AnalyzeOptions,
) -> Result<BudgetAnalysis, StatsError> {
    let rows = logs::read_summary(&dir.join(logs::SUMMARY_FILE))?;
    let per_mark = runs_at(dir, &rows, marks)?;
    let analyses = per_mark
        .iter()
        .map(|runs| super::analyze(runs, options))
        .collect::<Result<Vec<_>, _>>()?;
    let budget = rows.iter().filter_map(|r| r.evaluations).max().unwrap_or(0);
    conclude(dir, marks, analyses, budget)
}

/// [`super::analyze_study`] on the study after each mark (one study per mark, in their
/// order; `budget` the largest evaluation count); writes `effects-at.csv` and
/// `effects-at.md` into `dir` (atomically).
pub(crate) fn analyze_studies_at(
    dir: &Path,
    marks: &[Mark],
    studies: &[super::study::Study],
    budget: u64,
    options: &AnalyzeOptions,
) -> Result<BudgetAnalysis, StatsError> {
    let analyses = studies
        .iter()
        .map(|study| super::analyze_study(study, options))
        .collect::<Result<Vec<_>, _>>()?;
    conclude(dir, marks, analyses, budget)
}

/// The budget analysis of the tables after each mark, with the verdicts that change,
/// written into `dir`.
fn conclude(
    dir: &Path,
    marks: &[Mark],
    analyses: Vec<Analysis>,
    budget: u64,
) -> Result<BudgetAnalysis, StatsError> {
    let mut budget = BudgetAnalysis {
        marks: marks.to_vec(),
        analyses,
        budget,
        changes: Vec::new(),
    };
    let effect_rows = effect_rows(&budget);
    budget.changes = verdict_changes_in(&effect_rows);
    super::write_atomically(
        &dir.join(EFFECTS_AT_FILE),
        render_csv(&effect_rows).as_bytes(),
    )?;
    super::write_atomically(
        &dir.join(EFFECTS_AT_MARKDOWN),
        render_markdown(&budget).as_bytes(),
    )?;
    Ok(budget)
}

/// One row of `effects-at.csv`: a comparison after `at` evaluations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BudgetEffectRow {
    /// An evaluation count or `final`.
    pub at: String,
    pub parameter: Parameter,
    pub a: String,
    pub b: String,
    pub measure: Measure,
    #[serde(serialize_with = "format::float")]
    pub delta: f64,
    #[serde(serialize_with = "format::float")]
    pub ci_low: f64,
    #[serde(serialize_with = "format::float")]
    pub ci_high: f64,
    pub significant: bool,
    /// Why the comparison cannot be significant (too few runs), or empty.
    pub insufficient_data: Option<String>,
    pub groups: usize,
    pub n_a: usize,
    pub n_b: usize,
    #[serde(serialize_with = "format::float")]
    pub confidence: f64,
    pub resamples: usize,
}

/// The rows of `effects-at.csv`: every comparison at every mark, mark by mark.
pub(crate) fn effect_rows(b: &BudgetAnalysis) -> Vec<BudgetEffectRow> {
    let mut rows = Vec::new();
    for (mark, analysis) in b.marks.iter().zip(&b.analyses) {
        for c in analysis.comparisons() {
            rows.push(BudgetEffectRow {
                at: mark.name(),
                parameter: c.parameter,
                a: c.a.clone(),
                b: c.b.clone(),
                measure: c.measure,
                delta: c.delta,
                ci_low: c.interval.low,
                ci_high: c.interval.high,
                significant: c.significant,
                insufficient_data: c.insufficient_data.clone(),
                groups: c.groups,
                n_a: c.n_a,
                n_b: c.n_b,
                confidence: analysis.options.confidence,
                resamples: analysis.options.resamples,
            });
        }
    }
    rows
}

pub fn render_csv(rows: &[BudgetEffectRow]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.serialize(row).expect("CSV into memory");
    }
    String::from_utf8(w.into_inner().expect("CSV into memory")).expect("UTF-8")
}

/// Reads `effects-at.csv` back.
pub(crate) fn read_effects_at(path: &Path) -> Result<Vec<BudgetEffectRow>, StatsError> {
    let mut reader = csv::Reader::from_path(path).map_err(|e| StatsError::Csv {
        path: path.to_path_buf(),
        source: e,
    })?;
    reader
        .deserialize()
        .collect::<Result<_, _>>()
        .map_err(|e| StatsError::Csv {
            path: path.to_path_buf(),
            source: e,
        })
}

/// `+0.123`; rounding noise around 0 is `+0.000`.
fn signed(x: f64) -> String {
    if x.abs() < 5e-4 {
        "+0.000".into()
    } else {
        format!("{x:+.3}")
    }
}

/// The Pareto deltas of every pair at every mark, one table per parameter (bold:
/// significant; †: insufficient data), then the verdicts that change.
pub fn render_markdown(b: &BudgetAnalysis) -> String {
    let mut s = String::new();
    let options = &b.analyses[0].options;
    let _ = writeln!(
        s,
        "# Effects over the budget\n\nPareto delta d_ab after each number of evaluations \
         (largest budget: {}), {} % stratified bootstrap intervals, B = {}; **bold**: \
         significant; †: insufficient data. Every measure is in `{EFFECTS_AT_FILE}`.",
        b.budget,
        super::table::percent(options.confidence),
        options.resamples
    );
    let mut pairs: BTreeMap<(Parameter, usize), (String, String)> = BTreeMap::new();
    let mut groupings: BTreeMap<Parameter, String> = BTreeMap::new();
    for t in b
        .analyses
        .last()
        .into_iter()
        .flat_map(|a| &a.tables)
        .filter(|t| t.measure == Measure::Pareto)
    {
        groupings.insert(t.parameter, t.grouping());
        for (i, c) in t.comparisons.iter().enumerate() {
            pairs.insert((t.parameter, i), (c.a.clone(), c.b.clone()));
        }
    }
    let mut current = None;
    for ((parameter, _), (a, bv)) in &pairs {
        if current != Some(*parameter) {
            current = Some(*parameter);
            let _ = writeln!(
                s,
                "\n## {} (grouped by {})\n\n| a vs b | {} |\n|---|{}",
                parameter.title(),
                groupings[parameter],
                b.marks
                    .iter()
                    .map(|m| m.name())
                    .collect::<Vec<_>>()
                    .join(" | "),
                "---|".repeat(b.marks.len())
            );
        }
        let cells: Vec<String> = b
            .analyses
            .iter()
            .map(|an| {
                match an
                    .table(*parameter, Measure::Pareto)
                    .and_then(|t| t.cell(a, bv))
                {
                    None => "–".into(),
                    Some(c) if c.significant => format!("**{}**", signed(c.delta)),
                    Some(c) if c.insufficient_data.is_some() => format!("{}†", signed(c.delta)),
                    Some(c) => signed(c.delta),
                }
            })
            .collect();
        let _ = writeln!(s, "| {a} vs {bv} | {} |", cells.join(" | "));
    }
    let pareto: Vec<&VerdictChange> = b
        .changes
        .iter()
        .filter(|c| c.measure == Measure::Pareto)
        .collect();
    let _ = writeln!(s, "\n## Verdicts that change (Pareto delta)\n");
    if pareto.is_empty() {
        let _ = writeln!(
            s,
            "None: every verdict holds from the first mark to the last."
        );
    }
    for c in pareto {
        let _ = writeln!(s, "- {}", c.sentence());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_parse_sorted_with_final_last() {
        assert_eq!(
            parse_marks("final,1250, 350").unwrap(),
            vec![Mark::After(350), Mark::After(1250), Mark::Final]
        );
        for bad in ["", "350,350", "0", "-3", "later"] {
            assert!(parse_marks(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn changes_are_classified() {
        let c = |d: f64, s: bool| (d, s);
        assert_eq!(change(c(0.3, true), c(-0.3, true)), Some(Change::Reversed));
        assert_eq!(
            change(c(0.05, false), c(-0.02, false)),
            Some(Change::SignFlip)
        );
        assert_eq!(
            change(c(0.05, false), c(0.4, true)),
            Some(Change::GainedSignificance)
        );
        assert_eq!(
            change(c(0.4, true), c(0.05, false)),
            Some(Change::LostSignificance)
        );
        assert_eq!(change(c(0.4, true), c(0.2, true)), None);
        assert_eq!(change(c(0.0, false), c(-0.1, false)), None);
        assert_eq!(
            change(c(-1e-17, false), c(0.1, false)),
            None,
            "rounding noise"
        );
    }
}
