//! Statistics of docs/experiment.md, "Statistics": which parameter values give better final
//! repertoires, as stratified effect sizes (Cliff's delta per measure, the Pareto delta
//! over (precision, coverage)) with bootstrap intervals, the partial orders they imply, and
//! the tables of the paper's Table III.
//!
//! Data flows `summary.csv` ─▶ [`RunSummary`] ─▶ comparisons here (grouping, [`cliff`],
//! [`bootstrap`]) ─▶ [`order`] ─▶ [`table`] ─▶ `effects.{csv,md,tex}`. Figures are not
//! made here.
//!
//! # Grouping
//! Every comparison is stratified (runs are only compared inside one group, groups are
//! weighted equally). Groups always include the robot, plus:
//!
//! | parameter    | values compared                         | grouped by (besides robot) |
//! |--------------|-----------------------------------------|----------------------------|
//! | `resolution` | 5, 7, 9                                 | σ (as the paper)           |
//! | `sigma`      | 0.05 … 0.8                              | resolution (as the paper)  |
//! | `mutation`   | all-hard, all-soft, some-hard, some-soft| σ, resolution (as the paper) |
//! | `selection`  | all vs some (operator's first half)     | σ, resolution (as the paper) |
//! | `bounds`     | hard vs soft (operator's second half)   | σ, resolution              |
//!
//! Selection and bounds are the two halves of the operator. As in the paper's Table III
//! (its "mutation types", all vs some, footnote *mr*: grouped by mutation magnitude and
//! map resolution), the other half is pooled: all vs some compares hard and soft runs
//! alike, and hard vs soft compares all and some alike. The paper's "mutation types" is
//! our `selection`: which genes are mutated, not how parents are chosen (a sweep over
//! gaitmap's parent selection is the setting factor `map_elites.selection`).
//!
//! # Enough data
//! A comparison needs at least [`MIN_RUNS_PER_ARM`] runs of each value in every group it
//! uses (configurable: `--min-runs`, `sweep.min_runs_per_arm`). With fewer, the
//! bootstrap cannot vary the small cells (one run per arm always resamples to itself,
//! so the interval shrinks to a point and any nonzero delta would "exclude 0"); such a
//! comparison is reported as *insufficient data*, with the reason, and is never
//! significant: not in the tables, the orders, the figures or the report. As a second
//! guard, a zero-width interval at a delta other than ±1 (complete separation) is
//! insufficient data too, whatever the counts.

// The modules' documentation is for the people who maintain them, and links the private
// items it is about.
#![allow(rustdoc::private_intra_doc_links)]

pub mod bootstrap;
pub mod bounded;
pub mod cliff;
pub mod columns;
mod effects_file;
pub mod order;
mod parameter;
pub mod runs_table;
pub mod spelling;
mod stratify;
pub mod study;
pub mod table;
mod value;

use std::collections::BTreeMap;
use std::path::PathBuf;

use bootstrap::Interval;
pub use effects_file::{parse_effects, read_effects};
use order::PartialOrder;
pub use parameter::grouping_text;
pub use parameter::{Measure, Parameter};
pub use stratify::{analyze, analyze_study};
pub use table::{render_csv, render_latex, render_markdown};
pub use value::Value;
pub use value::{in_order, two_spellings};

/// Everything that can go wrong reading a summary and writing the tables. Messages are
/// one line; the underlying error, if any, is the `source`.
#[derive(Debug, thiserror::Error)]
pub enum StatsError {
    #[error("cannot read {}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot write {}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{} is not valid CSV", path.display())]
    Csv {
        path: PathBuf,
        #[source]
        source: csv::Error,
    },
    #[error("{} is not a valid {what}: {message}", path.display())]
    Invalid {
        path: PathBuf,
        what: &'static str,
        message: String,
    },
    /// A file of the caller's that could not be read, with its own message (a gaitmap
    /// sweep's logs, say).
    #[error(transparent)]
    Input(Box<dyn std::error::Error + Send + Sync>),
    #[error("{} has a header but no runs", path.display())]
    NoRuns { path: PathBuf },
    #[error("{}, line {line}: {column} `{value}` is not {expected}", path.display())]
    BadValue {
        path: PathBuf,
        line: u64,
        column: String,
        value: String,
        expected: &'static str,
    },
    #[error("{}, line {line}: the run of line {first} again ({run}); a run may be listed once", path.display())]
    DuplicateRun {
        path: PathBuf,
        line: usize,
        first: usize,
        run: String,
    },
    #[error("invalid option: {0}")]
    BadOption(String),
    /// What a table's columns are said to be does not hold together.
    #[error("{0}")]
    BadStudy(String),
    #[error("{}: {message}", path.display())]
    BadTable { path: PathBuf, message: String },
    #[error("{0}")]
    TooLarge(String),
}

/// An error and its causes on one line, each said once: a message that already quotes its
/// cause (`cannot write X: No space left on device`) is not followed by it again. What
/// the CLI prints after `gaitmap: error: `, and the Python package's exception text, so
/// the two say the same.
pub fn one_line(e: &(dyn std::error::Error + 'static)) -> String {
    let mut line = e.to_string();
    let mut source = e.source();
    while let Some(cause) = source {
        let text = cause.to_string();
        if !line.contains(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
        source = cause.source();
    }
    line
}

/// The fewest runs of each value in every group for a comparison to count (see the
/// module documentation, "Enough data").
pub const MIN_RUNS_PER_ARM: usize = 3;

/// Settings of the bootstrap (docs/experiment.md, "Statistics" defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeOptions {
    /// Bootstrap resamples B.
    pub resamples: usize,
    /// Coverage of the interval, e.g. 0.99.
    pub confidence: f64,
    /// Seed of the bootstrap; each comparison derives its own stream from it.
    pub seed: u64,
    /// Fewer runs of one value in one group make a comparison insufficient data.
    pub min_runs_per_arm: usize,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        Self {
            resamples: 9_999,
            confidence: 0.99,
            seed: 1,
            min_runs_per_arm: MIN_RUNS_PER_ARM,
        }
    }
}

/// One effect size: value `a` against value `b` of one parameter on one measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub parameter: Parameter,
    pub a: String,
    pub b: String,
    pub measure: Measure,
    /// The stratified delta of the runs themselves; > 0 means `a` tends to be better.
    pub delta: f64,
    /// Percentile interval and quartiles of the bootstrap distribution.
    pub interval: Interval,
    /// The interval excludes 0 and the data suffice (`insufficient_data` is `None`).
    pub significant: bool,
    /// Groups holding runs of both values (the others cannot contribute).
    pub groups: usize,
    /// Runs of `a` and of `b` in those groups.
    pub n_a: usize,
    pub n_b: usize,
    /// The fewest runs of one value in one of those groups (0: not known, from an
    /// `effects.csv` written before it was recorded).
    pub fewest_runs_per_arm: usize,
    /// Why this comparison cannot be significant, when the data do not suffice.
    pub insufficient_data: Option<String>,
}

/// The comparisons of one parameter on one measure: the lower triangle of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct EffectTable {
    pub parameter: Parameter,
    /// What its comparisons were grouped by.
    pub grouped_by: Vec<Parameter>,
    pub measure: Measure,
    /// Values in table order: numeric ones ascending, names alphabetically.
    pub values: Vec<String>,
    /// Row `a` = a later value, column `b` = an earlier one, as in the paper.
    pub comparisons: Vec<Comparison>,
    pub order: PartialOrder,
}

impl EffectTable {
    /// The comparison of row value `a` against column value `b`, if any.
    pub fn cell(&self, a: &str, b: &str) -> Option<&Comparison> {
        self.comparisons.iter().find(|c| c.a == a && c.b == b)
    }

    /// The distinct reasons of this table's comparisons with insufficient data, and how
    /// many comparisons each covers.
    pub fn insufficient_reasons(&self) -> Vec<(String, usize)> {
        let mut reasons: Vec<(String, usize)> = Vec::new();
        for why in self
            .comparisons
            .iter()
            .filter_map(|c| c.insufficient_data.as_ref())
        {
            match reasons.iter_mut().find(|(r, _)| r == why) {
                Some((_, n)) => *n += 1,
                None => reasons.push((why.clone(), 1)),
            }
        }
        reasons
    }

    /// What to write when the order is empty, or after it when some comparisons had
    /// too little data: `None` for a complete order with enough data everywhere.
    pub fn order_note(&self) -> Option<String> {
        let insufficient: usize = self.insufficient_reasons().iter().map(|(_, n)| n).sum();
        let total = self.comparisons.len();
        match (self.order.is_empty(), insufficient) {
            (true, 0) => Some("none (no significant difference)".into()),
            (true, n) if n == total => Some(format!(
                "none: insufficient data in every comparison ({})",
                self.insufficient_reasons()[0].0
            )),
            (true, n) => Some(format!(
                "none (no significant difference; {n} of {total} comparisons have \
                 insufficient data)"
            )),
            (false, 0) => None,
            (false, n) => Some(format!(
                "{n} of {total} comparisons have insufficient data and are left out"
            )),
        }
    }

    /// Its grouping for the tables, e.g. `robot, sigma`.
    pub fn grouping(&self) -> String {
        parameter::grouping_text(&self.grouped_by)
    }

    /// The order line beneath a table, in Unicode: the order and any note.
    pub fn order_line(&self) -> String {
        let order = self.order.render(&self.values, order::Notation::Unicode);
        match (order.is_empty(), self.order_note()) {
            (true, Some(note)) => note,
            (true, None) => "none".into(),
            (false, None) => order,
            (false, Some(note)) => format!("{order} ({note})"),
        }
    }
}

/// The result of [`analyze`]: every table, parameter by parameter within each measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub options: AnalyzeOptions,
    pub runs: usize,
    /// The objectives and which of them the Pareto delta is over (a sweep's: precision
    /// and coverage, maximised).
    pub objectives: Vec<study::Objective>,
    pub pareto: Vec<usize>,
    pub tables: Vec<EffectTable>,
    /// Parameters with a single value among the runs, as `name value` (they have no
    /// table); empty when read back from `effects.csv`.
    pub single_values: Vec<String>,
}

impl Analysis {
    pub fn comparisons(&self) -> impl Iterator<Item = &Comparison> {
        self.tables.iter().flat_map(|t| &t.comparisons)
    }

    /// The measures of the tables, in table order.
    pub fn measures(&self) -> Vec<Measure> {
        let mut measures: Vec<Measure> = Vec::new();
        for t in &self.tables {
            if !measures.contains(&t.measure) {
                measures.push(t.measure);
            }
        }
        measures
    }

    /// The objectives of the Pareto delta, by name.
    pub fn pareto_names(&self) -> Vec<&'static str> {
        self.pareto
            .iter()
            .map(|&k| self.objectives[k].measure.name())
            .collect()
    }

    pub fn table(&self, parameter: Parameter, measure: Measure) -> Option<&EffectTable> {
        self.tables
            .iter()
            .find(|t| t.parameter == parameter && t.measure == measure)
    }
}

/// Parameter values spelled as strings, in [`Value`]'s order (for values read back from a
/// table, which carries spellings only).
pub fn sort_values(values: &mut [String]) {
    values.sort_by_cached_key(|v| Value::new(v.as_str()));
}

/// The median of `values`: the middle one, or the mean of the two middle ones of an even
/// count; NaN for none (as a measure of no runs is spelled). NaNs among the values sort
/// last ([`f64::total_cmp`]).
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// The files an analysis is written as, beside the runs it analyses: the CSV, Markdown
/// and LaTeX renderings of [`render_csv`], [`render_markdown`] and [`render_latex`].
pub const OUTPUT_FILES: [&str; 3] = ["effects.csv", "effects.md", "effects.tex"];

/// The most bootstrap resamples one analysis draws.
pub const MAX_RESAMPLES: usize = 10_000_000;

/// The final state of one run of a gaitmap sweep, as far as the paper's statistics need
/// it (docs/experiment.md, "Statistics").
///
/// Parameter values are [`Value`]s: spelled as `summary.csv` spells them, ordered by
/// number.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub robot: String,
    pub resolution: Value,
    pub sigma: Value,
    /// The mutation operator's name, its selection half (which genes are mutated), a
    /// dash, its bounds half (`all-hard`, `some-soft`, …).
    pub mutation: String,
    pub precision: f64,
    pub coverage: f64,
    pub reliability: f64,
    /// Mouret & Clune's normalised measures, when they were computed.
    pub normalised: Option<Normalised>,
    /// The run's values of the sweep's setting factors, by key (none: the paper's four
    /// factors alone).
    pub factors: BTreeMap<String, Value>,
}

impl RunSummary {
    /// The selection half of the operator (`all` or `some`): its name before the dash.
    /// The paper's word for which genes are mutated, kept for its tables; not the choice
    /// of parents (a sweep's setting factor `map_elites.selection`).
    pub fn selection(&self) -> &str {
        self.mutation
            .split_once('-')
            .map_or(&self.mutation, |(s, _)| s)
    }

    /// The bounds half of the operator (`hard` or `soft`): its name after the dash.
    pub fn bounds(&self) -> &str {
        self.mutation.split_once('-').map_or("", |(_, b)| b)
    }
}

/// A run's normalised measures (Mouret & Clune 2015): the mean over its filled cells of
/// its elite's fitness over the best any run of the group found there, and the same
/// ratios summed over every cell any run of the group filled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normalised {
    pub precision: f64,
    pub reliability: f64,
}

#[cfg(test)]
mod tests {
    use super::stratify::*;
    use super::*;

    fn run(
        robot: &str,
        resolution: u32,
        sigma: &str,
        mutation: &str,
        p: f64,
        c: f64,
    ) -> RunSummary {
        RunSummary {
            robot: robot.into(),
            resolution: Value::new(resolution.to_string()),
            sigma: Value::new(sigma),
            mutation: mutation.parse().unwrap(),
            precision: p,
            coverage: c,
            reliability: p * c,
            normalised: None,
            factors: Default::default(),
        }
    }

    fn quick() -> AnalyzeOptions {
        AnalyzeOptions {
            resamples: 499,
            ..AnalyzeOptions::default()
        }
    }

    #[test]
    fn the_median_is_the_middle_value_or_the_mean_of_the_middle_two() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(vec![7.0]), 7.0);
        assert!(median(Vec::new()).is_nan());
    }

    #[test]
    fn numeric_values_are_ordered_by_number_and_keep_their_spelling() {
        let runs: Vec<RunSummary> = ["0.8", "0.05", "0.4", "0.10", "0.2"]
            .iter()
            .map(|s| run("r", 9, s, "all-hard", 1.0, 0.5))
            .chain([run("r", 5, "0.8", "some-soft", 1.0, 0.5)])
            .collect();
        let runs = study::Study::of_sweep(&runs);
        assert_eq!(
            table_values(&runs, Parameter::Sigma),
            ["0.05", "0.10", "0.2", "0.4", "0.8"]
        );
        assert_eq!(table_values(&runs, Parameter::Resolution), ["5", "9"]);
        assert_eq!(
            table_values(&runs, Parameter::Mutation),
            ["all-hard", "some-soft"]
        );
        assert_eq!(table_values(&runs, Parameter::Selection), ["all", "some"]);
        assert_eq!(table_values(&runs, Parameter::Bounds), ["hard", "soft"]);
    }

    #[test]
    fn stratification_compares_inside_groups_and_weights_them_equally() {
        // Within each σ, resolution 5 beats 7 on both objectives. Across σ the levels
        // differ by far more than that, and the arms are unbalanced (σ = 0.1 holds most
        // of the 5s, σ = 0.4 most of the 7s), so pooling all runs would favour 7.
        let mut runs = Vec::new();
        for i in 0..9 {
            let x = f64::from(i) * 0.01;
            runs.push(run("r", 5, "0.1", "all-hard", 1.0 + x, 0.1 + x));
            runs.push(run("r", 7, "0.4", "all-hard", 10.0 + x, 0.5 + x));
        }
        for i in 0..3 {
            let x = f64::from(i) * 0.01;
            runs.push(run("r", 7, "0.1", "all-hard", 0.5 + x, 0.05 + x));
            runs.push(run("r", 5, "0.4", "all-hard", 11.0 + x, 0.9 + x));
        }
        let pooled: Vec<f64> = runs
            .iter()
            .filter(|r| r.resolution == "7")
            .map(|r| r.precision)
            .collect();
        let fives: Vec<f64> = runs
            .iter()
            .filter(|r| r.resolution == "5")
            .map(|r| r.precision)
            .collect();
        assert!(
            cliff::cliffs_delta(&pooled, &fives) > 0.1,
            "the trap is set"
        );

        let analysis = analyze(&runs, &quick()).unwrap();
        for measure in Measure::ALL {
            let table = analysis.table(Parameter::Resolution, measure).unwrap();
            let c = table.cell("7", "5").unwrap();
            assert_eq!(c.delta, -1.0, "{measure:?}");
            assert_eq!((c.interval.low, c.interval.high), (-1.0, -1.0));
            assert!(c.significant);
            assert_eq!(c.insufficient_data, None);
            assert_eq!((c.groups, c.n_a, c.n_b), (2, 12, 12));
            assert_eq!(c.fewest_runs_per_arm, 3);
            let labels = table.values.clone();
            assert_eq!(
                table.order.render(&labels, order::Notation::Unicode),
                "5 ≻ 7"
            );
        }
    }

    #[test]
    fn groups_follow_the_documented_factors() {
        // A full small grid: 2 robots × 2 σ × 2 resolutions × 4 operators × 3 runs.
        let mut runs = Vec::new();
        let mut k = 0.0;
        for robot in ["r2", "r3"] {
            for sigma in ["0.1", "0.4"] {
                for resolution in [5, 7] {
                    for mutation in ["all-hard", "all-soft", "some-hard", "some-soft"] {
                        for _ in 0..3 {
                            k += 1.0;
                            let p = (k * 0.37f64).sin();
                            runs.push(run(robot, resolution, sigma, mutation, p, (k * 0.11).cos()));
                        }
                    }
                }
            }
        }
        let analysis = analyze(&runs, &quick()).unwrap();
        let get = |p: Parameter, a: &str, b: &str| {
            analysis
                .table(p, Measure::Pareto)
                .unwrap()
                .cell(a, b)
                .unwrap()
                .clone()
        };
        // (groups, runs per arm): resolution by robot × σ pools the 4 operators.
        let shape = |c: Comparison| (c.groups, c.n_a, c.n_b);
        assert_eq!(shape(get(Parameter::Resolution, "7", "5")), (4, 48, 48));
        assert_eq!(shape(get(Parameter::Sigma, "0.4", "0.1")), (4, 48, 48));
        assert_eq!(
            shape(get(Parameter::Mutation, "some-soft", "all-hard")),
            (8, 24, 24)
        );
        // Selection and bounds by robot × σ × resolution, as the paper: the other half of
        // the operator is pooled (each arm holds both of its operators' runs).
        assert_eq!(shape(get(Parameter::Selection, "some", "all")), (8, 48, 48));
        assert_eq!(shape(get(Parameter::Bounds, "soft", "hard")), (8, 48, 48));
        // One pair each for resolution, σ, selection and bounds, six for the operators.
        assert_eq!(analysis.comparisons().count(), 4 * (1 + 1 + 1 + 1 + 6));
        // The table's delta is the equally weighted mean of the groups' exact deltas.
        let c = get(Parameter::Resolution, "7", "5");
        let mut deltas = Vec::new();
        for robot in ["r2", "r3"] {
            for sigma in ["0.1", "0.4"] {
                let arm = |res: &str| -> Vec<[f64; 2]> {
                    runs.iter()
                        .filter(|r| r.robot == robot && r.sigma == sigma && r.resolution == res)
                        .map(|r| [r.precision, r.coverage])
                        .collect()
                };
                deltas.push(cliff::pareto_delta(&arm("7"), &arm("5")));
            }
        }
        assert!((c.delta - deltas.iter().sum::<f64>() / 4.0).abs() < 1e-12);
    }

    #[test]
    fn groups_missing_an_arm_are_skipped_and_a_parameter_with_one_value_has_no_table() {
        let runs = vec![
            run("r2", 5, "0.1", "all-hard", 2.0, 0.5),
            run("r2", 7, "0.1", "all-hard", 1.0, 0.4),
            run("r3", 5, "0.1", "all-hard", 2.0, 0.5), // r3 has no resolution 7
        ];
        let analysis = analyze(&runs, &quick()).unwrap();
        let c = analysis
            .table(Parameter::Resolution, Measure::Pareto)
            .unwrap()
            .cell("7", "5")
            .unwrap();
        assert_eq!((c.groups, c.n_a, c.n_b), (1, 1, 1));
        assert!(analysis.table(Parameter::Sigma, Measure::Pareto).is_none());
        assert_eq!(analysis.tables.len(), 4); // resolution only, on four measures
    }

    /// One run per value in each of three σ groups, resolution 5 always better: the
    /// bootstrap can only resample each run to itself, so the interval is the point
    /// [−1, −1] and used to be "significant".
    fn one_run_per_arm() -> Vec<RunSummary> {
        ["0.1", "0.2", "0.4"]
            .iter()
            .flat_map(|&sigma| {
                [
                    run("r", 5, sigma, "all-hard", 2.0, 0.5),
                    run("r", 7, sigma, "all-hard", 1.0, 0.4),
                ]
            })
            .collect()
    }

    #[test]
    fn one_run_per_arm_is_insufficient_data_and_never_significant() {
        let analysis = analyze(&one_run_per_arm(), &quick()).unwrap();
        assert!(!analysis.tables.is_empty());
        for t in &analysis.tables {
            assert!(t.order.is_empty(), "{:?}", t.parameter);
            for c in &t.comparisons {
                if t.parameter == Parameter::Resolution {
                    assert_eq!((c.interval.low, c.interval.high), (-1.0, -1.0));
                }
                assert!(!c.significant, "{c:?}");
                assert_eq!(c.fewest_runs_per_arm, 1);
                let why = c.insufficient_data.as_deref().unwrap();
                assert!(why.contains("fewer than 3 runs"), "{why}");
            }
            assert!(
                t.order_line().starts_with("none: insufficient data"),
                "{}",
                t.order_line()
            );
        }
        let md = render_markdown(&analysis);
        assert!(
            !md.contains("**+") && !md.contains("**-"),
            "nothing in bold: {md}"
        );
        assert!(md.contains("[-1.000, -1.000] †"), "{md}");
        assert!(
            md.contains("† insufficient data (1 of 1): fewer than 3 runs"),
            "{md}"
        );
        assert!(md.contains("Order: none: insufficient data"), "{md}");
        let tex = render_latex(&analysis);
        assert!(!tex.contains("mathbf"), "{tex}");
        assert!(tex.contains(r"-1.000^{\dagger}"), "{tex}");
        // effects.csv keeps the reason, and reading it back keeps the verdict.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("effects.csv");
        std::fs::write(&path, render_csv(&analysis)).unwrap();
        let csv = std::fs::read_to_string(&path).unwrap();
        assert!(csv.contains(",false,") && !csv.contains(",true,"), "{csv}");
        assert!(csv.contains("fewer than 3 runs"), "{csv}");
        let back = read_effects(&path, 6).unwrap();
        for t in &analysis.tables {
            let b = back.table(t.parameter, t.measure).unwrap();
            assert_eq!(b.comparisons, t.comparisons);
            assert!(b.order.is_empty());
        }
    }

    #[test]
    fn a_row_marked_insufficient_is_never_significant_when_read_back() {
        // A hand-edited or foreign effects.csv saying "true" beside a reason.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("effects.csv");
        let analysis = analyze(&one_run_per_arm(), &quick()).unwrap();
        let csv = render_csv(&analysis).replace(",false,", ",true,");
        std::fs::write(&path, csv).unwrap();
        let back = read_effects(&path, 6).unwrap();
        assert!(back.comparisons().all(|c| !c.significant));
        assert!(back.tables.iter().all(|t| t.order.is_empty()));
    }

    #[test]
    fn the_minimum_is_an_option() {
        let lenient = AnalyzeOptions {
            min_runs_per_arm: 1,
            ..quick()
        };
        let analysis = analyze(&one_run_per_arm(), &lenient).unwrap();
        // Complete separation at ±1 with enough runs by this option counts.
        let resolution = analysis
            .tables
            .iter()
            .filter(|t| t.parameter == Parameter::Resolution);
        assert!(
            resolution
                .flat_map(|t| &t.comparisons)
                .all(|c| c.significant)
        );
        let zero = AnalyzeOptions {
            min_runs_per_arm: 0,
            ..quick()
        };
        assert!(matches!(
            analyze(&one_run_per_arm(), &zero),
            Err(StatsError::BadOption(_))
        ));
    }

    #[test]
    fn a_point_interval_away_from_plus_or_minus_one_is_insufficient_data() {
        use bootstrap::Interval;
        let point = Interval {
            low: 0.5,
            high: 0.5,
            q25: 0.5,
            q75: 0.5,
        };
        let options = quick();
        assert!(insufficient_data(5, 0.5, &point, &options).is_some());
        let separated = Interval {
            low: 1.0,
            high: 1.0,
            q25: 1.0,
            q75: 1.0,
        };
        assert_eq!(insufficient_data(5, 1.0, &separated, &options), None);
        assert!(insufficient_data(2, 1.0, &separated, &options).is_some());
    }

    #[test]
    fn single_values_say_why_there_are_no_tables() {
        let runs = vec![
            run("r", 5, "0.1", "all-hard", 1.0, 0.5),
            run("r", 5, "0.1", "all-hard", 2.0, 0.4),
        ];
        let analysis = analyze(&runs, &quick()).unwrap();
        assert!(analysis.tables.is_empty());
        let md = render_markdown(&analysis);
        assert!(
            md.contains(
                "every compared parameter has a single value in these 2 runs \
                 (resolution 5, sigma 0.1, selection all, bounds hard, mutation all-hard)"
            ),
            "{md}"
        );
    }

    #[test]
    fn results_depend_on_the_seed_only() {
        let runs: Vec<RunSummary> = (0..24)
            .map(|i| {
                let x = f64::from(i);
                run(
                    "r",
                    if i % 2 == 0 { 5 } else { 7 },
                    "0.1",
                    "all-hard",
                    (x * 1.3).sin(),
                    (x * 0.7).cos(),
                )
            })
            .collect();
        let a = analyze(&runs, &quick()).unwrap();
        assert_eq!(a, analyze(&runs, &quick()).unwrap());
        let other = AnalyzeOptions { seed: 2, ..quick() };
        assert_ne!(a, analyze(&runs, &other).unwrap());
    }

    #[test]
    fn bad_options_are_rejected() {
        let runs = vec![run("r", 5, "0.1", "all-hard", 1.0, 0.5)];
        for options in [
            AnalyzeOptions {
                resamples: 0,
                ..quick()
            },
            AnalyzeOptions {
                confidence: 1.0,
                ..quick()
            },
            AnalyzeOptions {
                confidence: f64::NAN,
                ..quick()
            },
        ] {
            assert!(matches!(
                analyze(&runs, &options),
                Err(StatsError::BadOption(_))
            ));
        }
    }
}
