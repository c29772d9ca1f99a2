//! Statistics of SPEC §7: which parameter values give better final repertoires, as
//! stratified effect sizes (Cliff's delta per measure, the Pareto delta over (precision,
//! coverage)) with bootstrap intervals, the partial orders they imply, and the tables of
//! the paper's Table III.
//!
//! Data flows `summary.csv` ─▶ [`summary`] ─▶ comparisons here (grouping, [`cliff`],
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
//! | `selection`  | all vs some (operator name prefix)      | σ, resolution, bounds      |
//! | `bounds`     | hard vs soft (operator name suffix)     | σ, resolution, selection   |
//!
//! Selection and bounds are the two halves of the operator, so each is compared between
//! runs that differ in nothing else: the other half is part of the group, like σ and
//! resolution for the whole operator. The paper's "mutation types" column (all vs some,
//! grouped by σ and resolution) is our `selection`.

pub mod bootstrap;
pub mod cliff;
pub mod order;
pub mod summary;
pub mod table;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use bootstrap::{GroupArms, Interval, mix, percentile_interval, stratified_bootstrap};
use order::{PartialOrder, Significance};
pub use summary::{RunSummary, read_summary};
pub use table::{render_csv, render_latex, render_markdown};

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
    #[error(transparent)]
    Log(#[from] crate::logs::LogError),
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
    #[error("invalid option: {0}")]
    BadOption(String),
}

/// A parameter of the sweep whose values are compared (SPEC §6, §7). Deserialized by its
/// [`Parameter::name`], as `reference/paper.toml` names it.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Parameter {
    Resolution,
    Sigma,
    Selection,
    Bounds,
    Mutation,
}

impl Parameter {
    /// In the order of the tables.
    pub const ALL: [Parameter; 5] = [
        Parameter::Resolution,
        Parameter::Sigma,
        Parameter::Selection,
        Parameter::Bounds,
        Parameter::Mutation,
    ];

    /// The name in effects.csv (and the column of summary.csv it comes from).
    pub fn name(self) -> &'static str {
        match self {
            Parameter::Resolution => "resolution",
            Parameter::Sigma => "sigma",
            Parameter::Selection => "selection",
            Parameter::Bounds => "bounds",
            Parameter::Mutation => "mutation",
        }
    }

    /// The heading of its table, in the paper's words where it has them.
    pub fn title(self) -> &'static str {
        match self {
            Parameter::Resolution => "Map resolutions",
            Parameter::Sigma => "Mutation magnitudes σ",
            Parameter::Selection => "Mutation types: selection",
            Parameter::Bounds => "Mutation types: bounds",
            Parameter::Mutation => "Mutation operators",
        }
    }

    /// What the runs are grouped by besides the robot (see the module documentation).
    pub fn grouped_by(self) -> &'static [Parameter] {
        match self {
            Parameter::Resolution => &[Parameter::Sigma],
            Parameter::Sigma => &[Parameter::Resolution],
            Parameter::Selection => &[Parameter::Sigma, Parameter::Resolution, Parameter::Bounds],
            Parameter::Bounds => &[
                Parameter::Sigma,
                Parameter::Resolution,
                Parameter::Selection,
            ],
            Parameter::Mutation => &[Parameter::Sigma, Parameter::Resolution],
        }
    }

    /// The group description for the tables, e.g. `robot, sigma`.
    pub fn grouping(self) -> String {
        std::iter::once("robot")
            .chain(self.grouped_by().iter().map(|p| p.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// This parameter's value in `run`, as written in summary.csv.
    pub fn value(self, run: &RunSummary) -> &str {
        match self {
            Parameter::Resolution => &run.resolution,
            Parameter::Sigma => &run.sigma,
            Parameter::Selection => run.selection(),
            Parameter::Bounds => run.bounds(),
            Parameter::Mutation => run.mutation.name(),
        }
    }

    /// The numeric value that orders the table, for numeric parameters.
    fn number(self, run: &RunSummary) -> Option<f64> {
        match self {
            Parameter::Resolution => Some(f64::from(run.resolution_cells)),
            Parameter::Sigma => Some(run.sigma_value),
            _ => None,
        }
    }
}

/// What a comparison measures. Deserialized by its [`Measure::name`].
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum Measure {
    /// Pareto delta d_ab over (precision, coverage), the paper's Table III.
    Pareto,
    /// Cliff's delta δ_ab on one final measure (SPEC §5).
    Precision,
    Coverage,
    Reliability,
}

impl Measure {
    /// In the order of the tables; also the order of the bootstrap kernels.
    pub const ALL: [Measure; 4] = [
        Measure::Pareto,
        Measure::Precision,
        Measure::Coverage,
        Measure::Reliability,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Measure::Pareto => "pareto",
            Measure::Precision => "precision",
            Measure::Coverage => "coverage",
            Measure::Reliability => "reliability",
        }
    }

    fn scalar(self, run: &RunSummary) -> f64 {
        match self {
            Measure::Pareto => unreachable!("the Pareto delta is over a vector"),
            Measure::Precision => run.precision,
            Measure::Coverage => run.coverage,
            Measure::Reliability => run.reliability,
        }
    }
}

/// Settings of the bootstrap (SPEC §7 defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeOptions {
    /// Bootstrap resamples B.
    pub resamples: usize,
    /// Coverage of the interval, e.g. 0.99.
    pub confidence: f64,
    /// Seed of the bootstrap; each comparison derives its own stream from it.
    pub seed: u64,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        Self {
            resamples: 9_999,
            confidence: 0.99,
            seed: 1,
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
    /// The interval excludes 0.
    pub significant: bool,
    /// Groups holding runs of both values (the others cannot contribute).
    pub groups: usize,
    /// Runs of `a` and of `b` in those groups.
    pub n_a: usize,
    pub n_b: usize,
}

/// The comparisons of one parameter on one measure: the lower triangle of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct EffectTable {
    pub parameter: Parameter,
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
}

/// The result of [`analyze`]: every table, parameter by parameter within each measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    pub options: AnalyzeOptions,
    pub runs: usize,
    pub tables: Vec<EffectTable>,
}

impl Analysis {
    pub fn comparisons(&self) -> impl Iterator<Item = &Comparison> {
        self.tables.iter().flat_map(|t| &t.comparisons)
    }

    pub fn table(&self, parameter: Parameter, measure: Measure) -> Option<&EffectTable> {
        self.tables
            .iter()
            .find(|t| t.parameter == parameter && t.measure == measure)
    }
}

/// The outputs [`analyze_dir`] writes next to `summary.csv`.
pub const OUTPUT_FILES: [&str; 3] = ["effects.csv", "effects.md", "effects.tex"];

/// Reads `dir/summary.csv`, analyses it and writes `dir/effects.csv`, `dir/effects.md` and
/// `dir/effects.tex`, each atomically (temporary file, then rename). The sweep calls this
/// at its end; `gaitmap analyze` is a thin wrapper.
pub fn analyze_dir(dir: &Path, options: &AnalyzeOptions) -> Result<Analysis, StatsError> {
    let runs = read_summary(&dir.join(crate::logs::SUMMARY_FILE))?;
    let analysis = analyze(&runs, options)?;
    let csv = render_csv(&analysis);
    let outputs = [csv, render_markdown(&analysis), render_latex(&analysis)];
    for (name, text) in OUTPUT_FILES.iter().zip(&outputs) {
        write_atomically(&dir.join(name), text.as_bytes())?;
    }
    Ok(analysis)
}

fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), StatsError> {
    crate::fsutil::write_atomically(path, bytes).map_err(|source| StatsError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// All comparisons of SPEC §7 on `runs`: every pair of values of every parameter (with at
/// least two values), every measure, stratified and bootstrapped.
pub fn analyze(runs: &[RunSummary], options: &AnalyzeOptions) -> Result<Analysis, StatsError> {
    if options.resamples == 0 {
        return Err(StatsError::BadOption(
            "--resamples must be at least 1".into(),
        ));
    }
    if !(options.confidence > 0.0 && options.confidence < 1.0) {
        return Err(StatsError::BadOption(format!(
            "--confidence must be strictly between 0 and 1, not {}",
            options.confidence
        )));
    }

    // Per parameter: its values in table order and its group × value cells.
    let layouts: Vec<(Parameter, Vec<String>, Cells)> = Parameter::ALL
        .into_iter()
        .map(|parameter| {
            let values = table_values(runs, parameter);
            let cells = cells(runs, parameter, &values);
            (parameter, values, cells)
        })
        .collect();
    // Every pair, row a = the later value, column b = the earlier one.
    let pairs: Vec<_> = layouts
        .iter()
        .flat_map(|(parameter, values, cells)| {
            (0..values.len()).flat_map(move |i| {
                (i + 1..values.len()).map(move |j| (*parameter, j, i, values, cells))
            })
        })
        .collect();

    let results: Vec<Option<[Comparison; 4]>> = pairs
        .par_iter()
        .map(|&(parameter, a, b, values, cells)| {
            compare(
                runs,
                parameter,
                (&values[a], a),
                (&values[b], b),
                cells,
                options,
            )
        })
        .collect();

    let mut tables = Vec::new();
    for measure in Measure::ALL {
        for (parameter, values, _) in &layouts {
            if values.len() < 2 {
                continue;
            }
            let comparisons: Vec<Comparison> = pairs
                .iter()
                .zip(&results)
                .filter(|((p, ..), _)| p == parameter)
                .filter_map(|(_, r)| r.as_ref())
                .map(|r| r[Measure::ALL.iter().position(|&m| m == measure).unwrap()].clone())
                .collect();
            let mut significance = Significance::new(values.len());
            let index = |v: &str| values.iter().position(|x| x == v).expect("a table value");
            for c in comparisons.iter().filter(|c| c.significant) {
                let (a, b) = (index(&c.a), index(&c.b));
                if c.interval.low > 0.0 {
                    significance.set_better(a, b);
                } else {
                    significance.set_better(b, a);
                }
            }
            tables.push(EffectTable {
                parameter: *parameter,
                measure,
                values: values.clone(),
                comparisons,
                order: PartialOrder::from_significance(&significance),
            });
        }
    }
    Ok(Analysis {
        options: options.clone(),
        runs: runs.len(),
        tables,
    })
}

/// Runs of each (group, value index) cell: group key = robot and the `grouped_by` values.
type Cells = BTreeMap<Vec<String>, BTreeMap<usize, Vec<usize>>>;

fn cells(runs: &[RunSummary], parameter: Parameter, values: &[String]) -> Cells {
    let mut cells = Cells::new();
    for (i, run) in runs.iter().enumerate() {
        let key = std::iter::once(run.robot.clone())
            .chain(
                parameter
                    .grouped_by()
                    .iter()
                    .map(|g| g.value(run).to_string()),
            )
            .collect();
        let value = values
            .iter()
            .position(|v| v == parameter.value(run))
            .expect("values come from the runs");
        cells
            .entry(key)
            .or_default()
            .entry(value)
            .or_default()
            .push(i);
    }
    cells
}

/// Distinct values of `parameter` in table order: numeric parameters by number (then by
/// spelling), names alphabetically.
fn table_values(runs: &[RunSummary], parameter: Parameter) -> Vec<String> {
    let mut values: BTreeMap<&str, Option<f64>> = BTreeMap::new();
    for run in runs {
        values.insert(parameter.value(run), parameter.number(run));
    }
    let mut values: Vec<(&str, Option<f64>)> = values.into_iter().collect();
    values.sort_by(|(sa, na), (sb, nb)| match (na, nb) {
        (Some(x), Some(y)) => x.total_cmp(y).then_with(|| sa.cmp(sb)),
        _ => sa.cmp(sb),
    });
    values.into_iter().map(|(s, _)| s.to_string()).collect()
}

/// Value `a` against value `b` on every measure; `None` when no group holds both.
fn compare(
    runs: &[RunSummary],
    parameter: Parameter,
    (a, ia): (&str, usize),
    (b, ib): (&str, usize),
    cells: &Cells,
    options: &AnalyzeOptions,
) -> Option<[Comparison; 4]> {
    let mut groups = Vec::new();
    let mut point = [const { Vec::new() }; 4];
    let (mut n_a, mut n_b) = (0, 0);
    for arms in cells.values() {
        let (Some(runs_a), Some(runs_b)) = (arms.get(&ia), arms.get(&ib)) else {
            continue;
        };
        let (ra, rb): (Vec<&RunSummary>, Vec<&RunSummary>) = (
            runs_a.iter().map(|&i| &runs[i]).collect(),
            runs_b.iter().map(|&i| &runs[i]).collect(),
        );
        let mut group = GroupArms::new(ra.len(), rb.len());
        for (k, measure) in Measure::ALL.into_iter().enumerate() {
            let delta = if measure == Measure::Pareto {
                let objectives = |rs: &[&RunSummary]| {
                    rs.iter()
                        .map(|r| [r.precision, r.coverage])
                        .collect::<Vec<_>>()
                };
                let (va, vb) = (objectives(&ra), objectives(&rb));
                group.add_pareto_delta(&va, &vb);
                cliff::pareto_delta(&va, &vb)
            } else {
                let values =
                    |rs: &[&RunSummary]| rs.iter().map(|r| measure.scalar(r)).collect::<Vec<_>>();
                let (va, vb) = (values(&ra), values(&rb));
                group.add_cliffs_delta(&va, &vb);
                cliff::cliffs_delta(&va, &vb)
            };
            point[k].push(delta);
        }
        n_a += ra.len();
        n_b += rb.len();
        groups.push(group);
    }
    if groups.is_empty() {
        return None;
    }
    let seed = mix(options.seed, comparison_id(parameter, a, b));
    let distributions = stratified_bootstrap(&groups, options.resamples, seed);
    Some(std::array::from_fn(|k| {
        let interval = percentile_interval(&distributions[k], options.confidence);
        Comparison {
            parameter,
            a: a.to_string(),
            b: b.to_string(),
            measure: Measure::ALL[k],
            delta: cliff::stratified_mean(&point[k]),
            interval,
            significant: interval.excludes_zero(),
            groups: groups.len(),
            n_a,
            n_b,
        }
    }))
}

/// A stable 64-bit name of a comparison (FNV-1a), so its bootstrap stream depends only on
/// the seed and what is compared, not on which other values are in the file.
fn comparison_id(parameter: Parameter, a: &str, b: &str) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in [parameter.name(), a, b].join("\u{1f}").bytes() {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

#[cfg(test)]
mod tests {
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
            resolution: resolution.to_string(),
            resolution_cells: resolution,
            sigma: sigma.into(),
            sigma_value: sigma.parse().unwrap(),
            mutation: mutation.parse().unwrap(),
            precision: p,
            coverage: c,
            reliability: p * c,
        }
    }

    fn quick() -> AnalyzeOptions {
        AnalyzeOptions {
            resamples: 499,
            ..AnalyzeOptions::default()
        }
    }

    #[test]
    fn numeric_values_are_ordered_by_number_and_keep_their_spelling() {
        let runs: Vec<RunSummary> = ["0.8", "0.05", "0.4", "0.10", "0.2"]
            .iter()
            .map(|s| run("r", 9, s, "all-hard", 1.0, 0.5))
            .chain([run("r", 5, "0.8", "some-soft", 1.0, 0.5)])
            .collect();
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
        }
        runs.push(run("r", 7, "0.1", "all-hard", 0.5, 0.05));
        runs.push(run("r", 5, "0.4", "all-hard", 11.0, 0.9));
        for i in 0..9 {
            let x = f64::from(i) * 0.01;
            runs.push(run("r", 7, "0.4", "all-hard", 10.0 + x, 0.5 + x));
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
            cliff::cliffs_delta(&pooled, &fives) > 0.5,
            "the trap is set"
        );

        let analysis = analyze(&runs, &quick()).unwrap();
        for measure in Measure::ALL {
            let table = analysis.table(Parameter::Resolution, measure).unwrap();
            let c = table.cell("7", "5").unwrap();
            assert_eq!(c.delta, -1.0, "{measure:?}");
            assert_eq!((c.interval.low, c.interval.high), (-1.0, -1.0));
            assert!(c.significant);
            assert_eq!((c.groups, c.n_a, c.n_b), (2, 10, 10));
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
        // Selection and bounds: the other half of the operator is part of the group.
        assert_eq!(
            shape(get(Parameter::Selection, "some", "all")),
            (16, 48, 48)
        );
        assert_eq!(shape(get(Parameter::Bounds, "soft", "hard")), (16, 48, 48));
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

    #[test]
    fn analyze_dir_writes_all_outputs_and_leaves_no_temporary_files() {
        let dir = tempfile::tempdir().unwrap();
        let mut text =
            String::from("robot,resolution,mutation,sigma,precision,coverage,reliability\n");
        for i in 0..6 {
            text.push_str(&format!(
                "r,5,all-hard,0.1,{},0.5,0.5\nr,7,all-hard,0.1,0.{i},0.4,0.1\n",
                2 + i
            ));
        }
        std::fs::write(dir.path().join("summary.csv"), text).unwrap();
        let analysis = analyze_dir(dir.path(), &quick()).unwrap();
        assert_eq!(analysis.runs, 12);
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            ["effects.csv", "effects.md", "effects.tex", "summary.csv"]
        );
        let md = std::fs::read_to_string(dir.path().join("effects.md")).unwrap();
        assert_eq!(md, render_markdown(&analysis));
    }
}
