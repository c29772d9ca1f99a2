//! Our results against the paper's: its Table III (Pareto deltas, docs/experiment.md,
//! "Statistics") cell by cell beside ours, the orders beneath it side by side, and robot3's
//! final medians beside the ones read off its box-plot figure ([`crate::reference`]). Only
//! what both have is compared, and how our sweep is smaller than the paper's is stated with
//! it.
//!
//! This module compares results it is given; it runs nothing and writes nothing (the
//! command and the report render it).

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::Path;

use serde::Serialize;

use crate::logs::{self, SummaryRow};
use crate::reference::{Reference, TableCell};
use crate::stats::order::Notation;
use crate::stats::{self, Analysis, Measure, Parameter, RunSummary, StatsError};

/// The sub-tables of Table III, in the paper's order.
pub(crate) const TABLE_PARAMETERS: [Parameter; 3] = [
    Parameter::Resolution,
    Parameter::Selection,
    Parameter::Sigma,
];

/// The measures of the box-plot figure.
pub(crate) const BOX_MEASURES: [Measure; 3] =
    [Measure::Coverage, Measure::Reliability, Measure::Precision];

/// The robot whose box plots the paper shows.
pub(crate) const BOX_ROBOT: &str = "robot3";

/// How big a sweep is, against the paper's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepSize {
    pub runs: usize,
    pub robots: Vec<String>,
    pub sigmas: Vec<String>,
    pub resolutions: Vec<String>,
    pub mutations: Vec<String>,
    /// Fewest and most runs of one robot × σ × resolution × operator combination.
    pub runs_per_combination: [usize; 2],
    /// The largest evaluation count of a run (its budget, unless every run stopped early).
    pub evaluations: Option<u64>,
}

/// One cell of Table III beside ours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellComparison {
    pub parameter: Parameter,
    pub a: String,
    pub b: String,
    pub paper_delta: f64,
    pub paper_half_width: f64,
    pub paper_significant: bool,
    /// Our delta and interval, when our sweep has both values.
    pub ours: Option<OurCell>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OurCell {
    pub delta: f64,
    pub low: f64,
    pub high: f64,
    pub significant: bool,
    /// Why our comparison cannot be significant (too few runs), if so.
    pub insufficient_data: Option<String>,
    pub sign_agrees: bool,
    pub significance_agrees: bool,
    /// The paper's delta lies inside our interval.
    pub paper_inside: bool,
}

/// An order beneath Table III, theirs and ours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderComparison {
    pub parameter: Parameter,
    pub paper: String,
    pub ours: Option<String>,
}

/// A robot3 box-plot median beside ours.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MedianComparison {
    pub measure: Measure,
    pub parameter: Parameter,
    pub value: String,
    pub paper: f64,
    /// The paper's box: first and third quartile.
    pub paper_q1: f64,
    pub paper_q3: f64,
    /// Our median and the number of runs it is over, when we have such runs.
    pub ours: Option<(f64, usize)>,
}

impl MedianComparison {
    /// Our median lies inside the paper's box (q1 ≤ m ≤ q3); None without our runs.
    pub fn inside(&self) -> Option<bool> {
        self.ours
            .map(|(m, _)| self.paper_q1 <= m && m <= self.paper_q3)
    }
}

/// Everything [`compare`] found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperComparison {
    pub size: SweepSize,
    /// Where our sweep is smaller than the paper's, one sentence each.
    pub smaller: Vec<String>,
    pub cells: Vec<CellComparison>,
    pub orders: Vec<OrderComparison>,
    pub medians: Vec<MedianComparison>,
    /// Cells compared, and those agreeing in sign and significance.
    pub compared: usize,
    pub agreeing: usize,
    /// Where our effect sizes come from.
    pub analysis: String,
    /// Set when the paper's σ 0.05 was compared with this sweep's σ 0.01 (its Table I
    /// prints 0.01, its results say 0.05): one sentence.
    pub sigma_reading: Option<String>,
    /// The coverage of our intervals, as the effects say (the paper's are 99 %).
    pub confidence: f64,
    /// The paper's robot names whose runs here are of another description with that name
    /// (not gaitmap's built-in robot): compared with the paper's robot all the same.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub not_builtin: Vec<String>,
}

impl PaperComparison {
    /// `k/30 robot3 boxes: our median inside the paper's q1–q3` (the calibration's
    /// measure; boxes without our runs are named).
    pub(crate) fn boxes_line(&self) -> String {
        let inside = self
            .medians
            .iter()
            .filter(|m| m.inside() == Some(true))
            .count();
        let missing = self.medians.iter().filter(|m| m.ours.is_none()).count();
        let mut s = format!(
            "{inside}/{} {BOX_ROBOT} boxes: our median inside the paper's q1–q3",
            self.medians.len()
        );
        if missing > 0 {
            let _ = write!(s, " ({missing} without runs in this sweep)");
        }
        s
    }

    /// `k/n cells agree in sign and significance (of the paper's m)`.
    pub(crate) fn summary_line(&self) -> String {
        let mut s = format!(
            "{}/{} cells agree in sign and significance",
            self.agreeing, self.compared
        );
        if self.compared < self.cells.len() {
            let _ = write!(
                s,
                " ({} of the paper's {} cells have both values in this sweep)",
                self.compared,
                self.cells.len()
            );
        }
        s
    }
}

fn distinct(rows: &[SummaryRow], f: impl Fn(&SummaryRow) -> String) -> Vec<String> {
    stats::in_order(rows.iter().map(|r| stats::Value::new(f(r))))
        .into_iter()
        .map(|v| v.text().to_string())
        .collect()
}

/// The size of the sweep whose summary rows are `rows`.
pub(crate) fn sweep_size(rows: &[SummaryRow]) -> SweepSize {
    let mut combos: BTreeMap<(String, String, u32, String), usize> = BTreeMap::new();
    for r in rows {
        *combos
            .entry((
                r.robot.clone(),
                r.sigma.to_string(),
                r.resolution,
                r.mutation.to_string(),
            ))
            .or_default() += 1;
    }
    SweepSize {
        runs: rows.len(),
        robots: distinct(rows, |r| r.robot.clone()),
        sigmas: distinct(rows, |r| r.sigma.to_string()),
        resolutions: distinct(rows, |r| r.resolution.to_string()),
        mutations: distinct(rows, |r| r.mutation.to_string()),
        runs_per_combination: [
            combos.values().copied().min().unwrap_or(0),
            combos.values().copied().max().unwrap_or(0),
        ],
        evaluations: rows.iter().filter_map(|r| r.evaluations).max(),
    }
}

/// The ways `size` falls short of the paper's setup (Table I; σ as in its results).
fn smaller(size: &SweepSize, reference: &Reference) -> Vec<String> {
    let setup = &reference.setup;
    let mut out = Vec::new();
    let paper_robots: Vec<String> = setup.robots.iter().map(|r| r.name.clone()).collect();
    let paper_sigmas: Vec<String> = reference
        .table3_values(Parameter::Sigma)
        .iter()
        .map(|s| our_value(Parameter::Sigma, s, &size.sigmas).to_string())
        .collect();
    let paper_resolutions: Vec<String> = setup.resolutions.iter().map(u32::to_string).collect();
    for (what, ours, theirs) in [
        ("robots", &size.robots, &paper_robots),
        ("σ values", &size.sigmas, &paper_sigmas),
        ("resolutions", &size.resolutions, &paper_resolutions),
    ] {
        let missing: Vec<&str> = theirs
            .iter()
            .filter(|v| !ours.contains(v))
            .map(String::as_str)
            .collect();
        if !missing.is_empty() {
            out.push(format!(
                "{what}: {} of the paper's {} (missing {})",
                theirs.len() - missing.len(),
                theirs.len(),
                missing.join(", ")
            ));
        }
    }
    if size.mutations.len() < 4 {
        out.push(format!(
            "mutation operators: {} of 4 ({})",
            size.mutations.len(),
            size.mutations.join(", ")
        ));
    }
    let paper_runs = setup.runs_per_combination as usize;
    if size.runs_per_combination[0] < paper_runs {
        out.push(format!(
            "runs per combination: {}–{} instead of {paper_runs}",
            size.runs_per_combination[0], size.runs_per_combination[1]
        ));
    }
    if let Some(e) = size.evaluations
        && e < u64::from(setup.evaluations)
    {
        out.push(format!(
            "evaluations per run: {e} instead of {}",
            setup.evaluations
        ));
    }
    out
}

/// The σ that the paper's results call 0.05 and its Table I prints as 0.01.
const PAPER_SIGMA: &str = "0.05";
const PRINTED_SIGMA: &str = "0.01";

/// This sweep's name for the paper's value `value` of `parameter`: itself, except that a
/// sweep with σ 0.01 and without σ 0.05 (the σ list of the paper's Table I as printed)
/// has its 0.01 compared with the paper's 0.05.
fn our_value<'a>(parameter: Parameter, value: &'a str, sigmas: &[String]) -> &'a str {
    let has = |v: &str| sigmas.iter().any(|s| s == v);
    if parameter == Parameter::Sigma
        && value == PAPER_SIGMA
        && !has(PAPER_SIGMA)
        && has(PRINTED_SIGMA)
    {
        PRINTED_SIGMA
    } else {
        value
    }
}

fn cell(paper: &TableCell, analysis: &Analysis, sigmas: &[String]) -> CellComparison {
    let a = our_value(paper.parameter, &paper.a, sigmas);
    let b = our_value(paper.parameter, &paper.b, sigmas);
    let ours = analysis
        .table(paper.parameter, Measure::Pareto)
        .and_then(|t| t.cell(a, b))
        .map(|c| OurCell {
            delta: c.delta,
            low: c.interval.low,
            high: c.interval.high,
            significant: c.significant,
            insufficient_data: c.insufficient_data.clone(),
            sign_agrees: c.delta.signum() == paper.delta.signum(),
            significance_agrees: c.significant == paper.bold,
            paper_inside: c.interval.low <= paper.delta && paper.delta <= c.interval.high,
        });
    CellComparison {
        parameter: paper.parameter,
        a: paper.a.clone(),
        b: paper.b.clone(),
        paper_delta: paper.delta,
        paper_half_width: paper.half_width,
        paper_significant: paper.bold,
        ours,
    }
}

fn measure_of(run: &RunSummary, m: Measure) -> f64 {
    match m {
        Measure::Coverage => run.coverage,
        Measure::Reliability => run.reliability,
        Measure::Precision => run.precision,
        Measure::Pareto
        | Measure::NormalisedPrecision
        | Measure::GlobalReliability
        | Measure::Objective(_) => {
            unreachable!("the box plots show the paper's three measures")
        }
    }
}

/// The coverage of the paper's intervals (its Table III: 99 %).
const PAPER_CONFIDENCE: f64 = 0.99;

/// Compares the analysis of `runs` (whose summary rows are `rows`) with the paper.
pub fn compare(
    rows: &[SummaryRow],
    runs: &[RunSummary],
    analysis: &Analysis,
    analysis_source: &str,
    reference: &Reference,
) -> PaperComparison {
    let size = sweep_size(rows);
    let sigmas = &size.sigmas;
    let cells: Vec<CellComparison> = reference
        .table3
        .iter()
        .map(|c| cell(c, analysis, sigmas))
        .collect();
    let sigma_reading =
        (our_value(Parameter::Sigma, PAPER_SIGMA, sigmas) == PRINTED_SIGMA).then(|| {
            format!(
                "the paper's σ {PAPER_SIGMA} (its results) is compared with this sweep's σ \
                 {PRINTED_SIGMA} (its Table I as printed)"
            )
        });
    let compared = cells.iter().filter(|c| c.ours.is_some()).count();
    let agreeing = cells
        .iter()
        .filter_map(|c| c.ours.as_ref())
        .filter(|o| o.sign_agrees && o.significance_agrees)
        .count();
    let orders = TABLE_PARAMETERS
        .iter()
        .filter_map(|&p| {
            let paper = reference.order(p)?.text.clone();
            let ours = analysis
                .table(p, Measure::Pareto)
                .map(|t| t.order.render(&t.values, Notation::Unicode));
            Some(OrderComparison {
                parameter: p,
                paper,
                ours,
            })
        })
        .collect();
    let robot3: Vec<&RunSummary> = runs.iter().filter(|r| r.robot == BOX_ROBOT).collect();
    let medians = reference
        .robot3_boxplot
        .iter()
        .map(|b| {
            let value = our_value(b.parameter, &b.value, sigmas);
            let values: Vec<f64> = robot3
                .iter()
                .filter(|r| b.parameter.value(r) == value)
                .map(|r| measure_of(r, b.measure))
                .collect();
            let n = values.len();
            MedianComparison {
                measure: b.measure,
                parameter: b.parameter,
                value: b.value.clone(),
                paper: b.median,
                paper_q1: b.q1,
                paper_q3: b.q3,
                ours: (n > 0).then(|| (stats::median(values), n)),
            }
        })
        .collect();
    PaperComparison {
        smaller: smaller(&size, reference),
        size,
        cells,
        orders,
        medians,
        compared,
        agreeing,
        analysis: analysis_source.to_string(),
        sigma_reading,
        confidence: analysis.options.confidence,
        not_builtin: Vec::new(),
    }
}

/// [`compare`] on a sweep folder: its summary.csv and its effect sizes (effects.csv when
/// current, else computed in memory).
pub(crate) fn compare_dir(
    dir: &Path,
    reference: &Reference,
) -> Result<PaperComparison, StatsError> {
    let path = dir.join(logs::SUMMARY_FILE);
    let rows = logs::read_summary(&path)?;
    let runs = stats::from_rows(&rows, &path)?;
    let (analysis, source) = stats::load_analysis(dir, &runs)?;
    let mut comparison = compare(&rows, &runs, &analysis, &source.describe(), reference);
    comparison.not_builtin = not_builtin(dir, &rows);
    Ok(comparison)
}

/// The built-in robots' names whose runs in `dir` are of another description with that
/// name, as their first run's `meta.json` says (a row without a readable folder says
/// nothing).
pub(crate) fn not_builtin(dir: &Path, rows: &[SummaryRow]) -> Vec<String> {
    let mut seen = BTreeSet::new();
    let mut other = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        if !crate::morphology::ROBOT_NAMES.contains(&row.robot.as_str())
            || !seen.insert(row.robot.clone())
        {
            continue;
        }
        let meta = stats::summary::run_folder(dir, rows, i, "the run index")
            .ok()
            .and_then(|folder| logs::read_meta(&folder).ok());
        if let Some(meta) = meta
            && crate::morphology::seed_key(&row.robot, &meta.run.robot_hash) != row.robot
        {
            other.push(row.robot.clone());
        }
    }
    other
}

/// `+0.123` with a real minus sign.
fn signed(x: f64) -> String {
    let s = format!("{x:+.3}");
    s.replacen('-', "−", 1)
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

/// The comparison as text for a terminal (or a Markdown file).
pub(crate) fn render_text(c: &PaperComparison) -> String {
    let mut s = String::new();
    let size = &c.size;
    let _ = writeln!(
        s,
        "Against the paper (Samuelsen & Glette, Table III and robot3's box plots)\n\
         This sweep: {} runs; robots {}; σ {}; resolutions {}; operators {}; {}–{} runs per \
         combination; {} evaluations per run.",
        size.runs,
        size.robots.join(", "),
        size.sigmas.join(", "),
        size.resolutions.join(", "),
        size.mutations.join(", "),
        size.runs_per_combination[0],
        size.runs_per_combination[1],
        size.evaluations
            .map_or_else(|| "unknown".to_string(), |e| e.to_string())
    );
    if c.smaller.is_empty() {
        s.push_str("It has the paper's full size (4 robots × 5 σ × 3 resolutions × 4 operators × 12 runs × 20 000 evaluations).\n");
    } else {
        let _ = writeln!(s, "Smaller than the paper's: {}.", c.smaller.join("; "));
    }
    let _ = writeln!(s, "Effect sizes: {}.", c.analysis);
    if let Some(note) = &c.sigma_reading {
        let _ = writeln!(s, "σ: {note}.");
    }
    for name in &c.not_builtin {
        let _ = writeln!(
            s,
            "Note: {name} here is another robot description called {name}, not gaitmap's built-in {name}; it is compared with the paper's {name} all the same."
        );
    }
    table3_text(&mut s, c);
    let _ = writeln!(s, "\n{}", c.summary_line());
    let _ = writeln!(s, "\nOrders (paper | ours):");
    for o in &c.orders {
        let ours = match &o.ours {
            Some(x) if x.is_empty() => "no significant difference".to_string(),
            Some(x) => x.clone(),
            None => "not in this sweep".into(),
        };
        let _ = writeln!(s, "  {:<11} {} | {ours}", o.parameter.name(), o.paper);
    }
    medians_text(&mut s, c);
    let _ = writeln!(s, "\n{}", c.boxes_line());
    s
}

/// Table III beside ours, cell by cell, with the reasons for insufficient data.
fn table3_text(s: &mut String, c: &PaperComparison) {
    let percent = c.confidence * 100.0;
    let _ = writeln!(
        s,
        "\nTable III, Pareto delta d_ab (paper: printed value ± half-width; ours: delta [{percent} % interval])"
    );
    if (c.confidence - PAPER_CONFIDENCE).abs() > 1e-9 {
        let _ = writeln!(
            s,
            "note: our intervals are {percent} %, the paper's 99 %: the sig and signif columns \
             compare significance at two levels (analyze with --confidence 0.99 to compare like \
             with like)"
        );
    }
    let _ = writeln!(
        s,
        "{:<11} {:>5} {:>5}  {:>17} {:>4}  {:>24} {:>4}  {:>5} {:>6} {:>7}",
        "parameter", "a", "b", "paper", "sig", "ours", "sig", "sign", "signif", "inside"
    );
    for cell in &c.cells {
        let paper = format!(
            "{} ± {:.3}",
            signed(cell.paper_delta),
            cell.paper_half_width
        );
        let (ours, sig, sign, signif, inside) = match &cell.ours {
            Some(o) => (
                format!(
                    "{} [{}, {}]",
                    signed(o.delta),
                    signed(o.low),
                    signed(o.high)
                ),
                if o.insufficient_data.is_some() {
                    "n/a†"
                } else {
                    yes(o.significant)
                },
                yes(o.sign_agrees),
                yes(o.significance_agrees),
                yes(o.paper_inside),
            ),
            None => ("not in this sweep".into(), "", "", "", ""),
        };
        let _ = writeln!(
            s,
            "{:<11} {:>5} {:>5}  {paper:>17} {:>4}  {ours:>24} {sig:>4}  {sign:>5} {signif:>6} {inside:>7}",
            cell.parameter.name(),
            cell.a,
            cell.b,
            yes(cell.paper_significant)
        );
    }
    let reasons: BTreeSet<&str> = c
        .cells
        .iter()
        .filter_map(|x| x.ours.as_ref()?.insufficient_data.as_deref())
        .collect();
    for why in reasons {
        let _ = writeln!(s, "† insufficient data, never significant: {why}");
    }
}

/// The box robot's medians beside ours, one line per parameter value, each marked ✓/✗.
fn medians_text(s: &mut String, c: &PaperComparison) {
    let _ = writeln!(
        s,
        "\n{BOX_ROBOT}'s final medians (paper, read off its box plots | ours, runs; \
         ✓ inside the paper's q1–q3, ✗ outside):"
    );
    let _ = writeln!(
        s,
        "{:<11} {:>6}  {:>21}  {:>21}  {:>21}",
        "parameter", "value", "coverage", "reliability", "precision"
    );
    let mut keys: Vec<(Parameter, String)> = Vec::new();
    for m in &c.medians {
        let k = (m.parameter, m.value.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for (p, v) in keys {
        let mut line = format!("{:<11} {v:>6}", p.name());
        for measure in BOX_MEASURES {
            let m = c
                .medians
                .iter()
                .find(|m| m.parameter == p && m.value == v && m.measure == measure);
            let text = match m {
                Some(
                    m @ MedianComparison {
                        paper,
                        ours: Some((o, n)),
                        ..
                    },
                ) => {
                    let mark = if m.inside() == Some(true) {
                        "✓"
                    } else {
                        "✗"
                    };
                    format!("{paper:.3} | {o:.3} ({n}) {mark}")
                }
                Some(MedianComparison { paper, .. }) => format!("{paper:.3} | –"),
                None => String::new(),
            };
            let _ = write!(line, "  {text:>21}");
        }
        let _ = writeln!(s, "{line}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::paper;
    use crate::stats::{AnalyzeOptions, analyze};

    /// A synthetic sweep whose σ effect follows the paper's (0.4 best, 0.05 worst) and
    /// whose resolutions and operators do not matter.
    fn runs() -> (Vec<SummaryRow>, Vec<RunSummary>) {
        runs_with_sigmas([0.05, 0.4])
    }

    fn runs_with_sigmas(sigmas: [f64; 2]) -> (Vec<SummaryRow>, Vec<RunSummary>) {
        let mut rows = Vec::new();
        let mut k = 0.0f64;
        for robot in ["robot2", "robot3"] {
            for sigma in sigmas {
                for resolution in [5u32, 7] {
                    for mutation in ["all-hard", "some-soft"] {
                        for run in 0..4u32 {
                            k += 1.0;
                            let noise = (k * 0.37).sin() * 0.01;
                            let coverage = if sigma > 0.1 { 0.4 } else { 0.2 } + noise;
                            // Equal precision: a higher coverage then dominates.
                            let precision = 4.0;
                            rows.push(SummaryRow {
                                robot: robot.into(),
                                resolution,
                                mutation: mutation.parse().unwrap(),
                                sigma,
                                run: Some(run),
                                seed: Some(1),
                                evaluations: Some(1000),
                                stop_reason: None,
                                precision,
                                coverage,
                                reliability: precision * coverage,
                                qd_score: None,
                                max_fitness: None,
                                unstable_evaluations: None,
                                wall_s: None,
                                factors: Default::default(),
                            });
                        }
                    }
                }
            }
        }
        let runs = rows
            .iter()
            .enumerate()
            .map(|(i, r)| crate::stats::summary::run_summary(r, Path::new("s"), i).unwrap())
            .collect();
        (rows, runs)
    }

    #[test]
    fn only_what_exists_is_compared_and_the_shortfall_is_named() {
        let (rows, runs) = runs();
        let options = AnalyzeOptions {
            resamples: 199,
            ..Default::default()
        };
        let analysis = analyze(&runs, &options).unwrap();
        let c = compare(&rows, &runs, &analysis, "test", &paper());
        // Of the paper's 14 cells: 5 vs 7 (resolution), some vs all, 0.4 vs 0.05.
        assert_eq!(c.cells.len(), 14);
        assert_eq!(c.compared, 3);
        let sigma = c
            .cells
            .iter()
            .find(|x| x.parameter == Parameter::Sigma && x.a == "0.4" && x.b == "0.05")
            .unwrap();
        let ours = sigma.ours.as_ref().unwrap();
        // Every 0.4 run covers more than every 0.05 run: d = +1, significant, as the
        // paper's +0.337 (significant) in sign and significance but not in size.
        assert_eq!(ours.delta, 1.0);
        assert!(ours.significant && ours.sign_agrees && ours.significance_agrees);
        assert!(!ours.paper_inside);
        let missing = c
            .cells
            .iter()
            .find(|x| x.parameter == Parameter::Resolution && x.a == "9")
            .unwrap();
        assert!(missing.ours.is_none());
        for needle in [
            "robots: 2 of the paper's 4",
            "σ values: 2 of the paper's 5",
            "runs per combination: 4–4 instead of 12",
            "evaluations per run: 1000 instead of 20000",
            "mutation operators: 2 of 4",
        ] {
            assert!(
                c.smaller.iter().any(|s| s.contains(needle)),
                "{needle}: {:?}",
                c.smaller
            );
        }
        assert!(
            c.summary_line()
                .starts_with(&format!("{}/3 cells agree", c.agreeing))
        );
        // robot3's medians: coverage at σ 0.4 is 0.4 ± 0.01 over its 16 runs.
        let m = c
            .medians
            .iter()
            .find(|m| {
                m.measure == Measure::Coverage
                    && m.parameter == Parameter::Sigma
                    && m.value == "0.4"
            })
            .unwrap();
        let (median, n) = m.ours.unwrap();
        assert_eq!(n, 16);
        assert!((median - 0.4).abs() < 0.011, "{median}");
        assert!((m.paper - 0.36).abs() < 1e-3);
        let text = render_text(&c);
        assert!(text.contains("not in this sweep"), "{text}");
        assert!(
            text.contains("cells agree in sign and significance"),
            "{text}"
        );
    }

    #[test]
    fn boxes_count_our_medians_inside_the_papers_quartiles() {
        let (rows, runs) = runs();
        let options = AnalyzeOptions {
            resamples: 99,
            ..Default::default()
        };
        let analysis = analyze(&runs, &options).unwrap();
        let c = compare(&rows, &runs, &analysis, "test", &paper());
        // By hand from reference/paper.toml: coverage 0.2 (σ 0.05) is above its box
        // [0.111, 0.166], 0.4 (σ 0.4) inside [0.296, 0.440]; precision 4.0 is below every
        // precision box (lowest q1 4.126); reliability 0.8 / 1.6 and the pooled medians
        // (coverage ≈ 0.3, reliability ≈ 1.2) fall inside theirs. So σ 0.05: 1 of 3, σ 0.4:
        // 2, resolutions 5 and 7 and both selections: 2 each; σ 0.1, 0.2, 0.8 and
        // resolution 9 (12 boxes) have no runs.
        assert_eq!(
            c.boxes_line(),
            "11/30 robot3 boxes: our median inside the paper's q1–q3 (12 without runs in this sweep)"
        );
        let precision_005 = c
            .medians
            .iter()
            .find(|m| {
                m.measure == Measure::Precision
                    && m.parameter == Parameter::Sigma
                    && m.value == "0.05"
            })
            .unwrap();
        assert_eq!(precision_005.inside(), Some(false));
        let text = render_text(&c);
        let row = text
            .lines()
            .find(|l| l.starts_with("sigma") && l.contains(" 0.05   0.139"))
            .unwrap();
        let marks: Vec<char> = row.chars().filter(|c| matches!(c, '✓' | '✗')).collect();
        assert_eq!(marks, ['✗', '✓', '✗'], "{row}");
        assert!(text.contains("11/30 robot3 boxes"), "{text}");
    }

    #[test]
    fn a_sweep_with_the_printed_sigma_001_is_compared_as_the_papers_005() {
        let options = AnalyzeOptions {
            resamples: 199,
            ..Default::default()
        };
        let (rows, runs) = runs_with_sigmas([0.01, 0.4]);
        let analysis = analyze(&runs, &options).unwrap();
        let c = compare(&rows, &runs, &analysis, "test", &paper());
        let sigma = c
            .cells
            .iter()
            .find(|x| x.parameter == Parameter::Sigma && x.a == "0.4" && x.b == "0.05")
            .unwrap();
        assert_eq!(sigma.ours.as_ref().map(|o| o.delta), Some(1.0));
        assert!(c.sigma_reading.as_deref().unwrap().contains("0.01"));
        assert!(
            !c.smaller.iter().any(|s| s.contains("missing 0.05")),
            "{:?}",
            c.smaller
        );
        assert!(render_text(&c).contains("σ: the paper's σ 0.05"));
        // With 0.05 itself present nothing is renamed.
        let (rows, with_005) = super::tests::runs();
        let analysis = analyze(&with_005, &options).unwrap();
        assert_eq!(
            compare(&rows, &with_005, &analysis, "test", &paper()).sigma_reading,
            None
        );
    }
}
