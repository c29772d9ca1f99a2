//! The comparisons of SPEC §7: for each parameter with at least two values, every pair of
//! values on every measure, compared inside the parameter's groups ([`Parameter::grouping`])
//! with equal group weights, and a stratified bootstrap interval for each. Reads nothing
//! and writes nothing.

use std::collections::BTreeMap;

use rayon::prelude::*;

use super::bootstrap::{GroupArms, mix, percentile_interval, stratified_bootstrap};
use super::order::{PartialOrder, Significance};
use super::{
    Analysis, AnalyzeOptions, Comparison, EffectTable, Measure, Parameter, RunSummary, StatsError,
    Value, cliff,
};

/// All comparisons of SPEC §7 on `runs`: every pair of values of every parameter (with at
/// least two values), every measure, stratified and bootstrapped.
pub fn analyze(runs: &[RunSummary], options: &AnalyzeOptions) -> Result<Analysis, StatsError> {
    check_options(options)?;
    let layouts = layouts(runs)?;
    // Every pair, row a = the later value, column b = the earlier one.
    let pairs: Vec<Pair> = layouts
        .iter()
        .flat_map(|(parameter, values, cells)| {
            (0..values.len()).flat_map(move |i| {
                (i + 1..values.len()).map(move |j| (*parameter, j, i, values, cells))
            })
        })
        .collect();

    // Mouret & Clune's measures join the paper's when every run has them.
    let measures: Vec<Measure> = if !runs.is_empty() && runs.iter().all(|r| r.normalised.is_some())
    {
        Measure::EVERY.to_vec()
    } else {
        Measure::ALL.to_vec()
    };
    let results: Vec<Option<Vec<Comparison>>> = pairs
        .par_iter()
        .map(|&(parameter, a, b, values, cells)| {
            compare(
                runs,
                parameter,
                (&values[a], a),
                (&values[b], b),
                cells,
                &measures,
                options,
            )
        })
        .collect();

    let tables = effect_tables(&measures, &layouts, &pairs, &results);
    let single_values = layouts
        .iter()
        .filter(|(_, values, _)| values.len() == 1)
        .map(|(parameter, values, _)| format!("{} {}", parameter.name(), values[0]))
        .collect();
    Ok(Analysis {
        options: options.clone(),
        runs: runs.len(),
        tables,
        single_values,
    })
}

/// The options' own limits: at least one resample and one run per arm, a confidence
/// strictly inside (0, 1).
fn check_options(options: &AnalyzeOptions) -> Result<(), StatsError> {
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
    if options.min_runs_per_arm == 0 {
        return Err(StatsError::BadOption(
            "--min-runs must be at least 1".into(),
        ));
    }
    Ok(())
}

/// A parameter, its values in table order, and its group × value cells.
type Layout = (Parameter, Vec<String>, Cells);

/// Every parameter's layout, refused when a parameter has more values than a table
/// compares or the comparisons would pair more runs than one analysis makes.
fn layouts(runs: &[RunSummary]) -> Result<Vec<Layout>, StatsError> {
    // Per parameter: its values in table order and its group × value cells.
    let layouts: Vec<Layout> = Parameter::ALL
        .into_iter()
        .map(|parameter| {
            let values = table_values(runs, parameter);
            if values.len() > MAX_VALUES {
                return Err(StatsError::TooLarge(format!(
                    "{} values of {} in the runs, more than the {MAX_VALUES} a table compares",
                    values.len(),
                    parameter.name()
                )));
            }
            let cells = cells(runs, parameter, &values);
            Ok((parameter, values, cells))
        })
        .collect::<Result<_, _>>()?;
    let pairings: u128 = layouts
        .iter()
        .map(|(_, _, cells)| run_pairings(cells))
        .sum();
    if pairings > MAX_RUN_PAIRINGS {
        return Err(StatsError::TooLarge(format!(
            "the comparisons would pair {pairings} runs' measures, more than the {MAX_RUN_PAIRINGS} \
             one analysis makes (the paper's sweep: 535 680); analyze fewer runs per cell, or \
             each robot's rows apart"
        )));
    }
    Ok(layouts)
}

/// One comparison to make: the parameter, the indices of values a and b, and the
/// parameter's values and cells.
type Pair<'a> = (Parameter, usize, usize, &'a Vec<String>, &'a Cells);

/// The tables, measure by measure and parameter by parameter, from the comparisons'
/// `results` (in the order of `pairs`), each with the partial order they imply.
fn effect_tables(
    measures: &[Measure],
    layouts: &[Layout],
    pairs: &[Pair],
    results: &[Option<Vec<Comparison>>],
) -> Vec<EffectTable> {
    let mut tables = Vec::new();
    for &measure in measures {
        for (parameter, values, _) in layouts {
            if values.len() < 2 {
                continue;
            }
            let comparisons: Vec<Comparison> = pairs
                .iter()
                .zip(results)
                .filter(|((p, ..), _)| p == parameter)
                .filter_map(|(_, r)| r.as_ref())
                .map(|r| r[measures.iter().position(|&m| m == measure).unwrap()].clone())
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
    tables
}

/// The most values one parameter may have: a table compares every pair of them.
pub(crate) const MAX_VALUES: usize = 64;

/// The most pairs of runs all comparisons may make together. Each pair is a dominance
/// sign of the Pareto delta (4 bytes, held while its comparison is computed), recomputed
/// for each of the `resamples`: the paper's sweep makes 535 680 pairs (2.7 s of analysis
/// on two 2 GHz cores), this bound is about 190 times that (at most 400 MB, some minutes).
/// A summary.csv of 1.6 M rows, legal by its size, took 24 GB before the bound.
pub(crate) const MAX_RUN_PAIRINGS: u128 = 100_000_000;

/// Pairs of runs that one parameter's comparisons hold: in every group, each run of a
/// value with each run of every other value.
fn run_pairings(cells: &Cells) -> u128 {
    cells
        .values()
        .map(|by_value| {
            let sizes = by_value.values().map(|runs| runs.len() as u128);
            let (sum, squares) = sizes.fold((0, 0), |(s, q), n| (s + n, q + n * n));
            (sum * sum - squares) / 2
        })
        .sum()
}

/// Runs of each (group, value index) cell: group key = robot and the `grouped_by` values.
type Cells = BTreeMap<Vec<Value>, BTreeMap<usize, Vec<usize>>>;

pub(super) fn cells(runs: &[RunSummary], parameter: Parameter, values: &[String]) -> Cells {
    let mut cells = Cells::new();
    for (i, run) in runs.iter().enumerate() {
        let key = std::iter::once(Value::new(run.robot.as_str()))
            .chain(parameter.grouped_by().iter().map(|g| g.value(run)))
            .collect();
        let value = parameter.value(run);
        let value = values
            .iter()
            .position(|v| value == *v)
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

/// Distinct values of `parameter` in table order ([`Value`]'s order), spelled.
pub(super) fn table_values(runs: &[RunSummary], parameter: Parameter) -> Vec<String> {
    super::in_order(runs.iter().map(|run| parameter.value(run)))
        .into_iter()
        .map(|v| v.text().to_string())
        .collect()
}

/// Value `a` against value `b` on each of `measures`; `None` when no group holds both.
pub(super) fn compare(
    runs: &[RunSummary],
    parameter: Parameter,
    (a, ia): (&str, usize),
    (b, ib): (&str, usize),
    cells: &Cells,
    measures: &[Measure],
    options: &AnalyzeOptions,
) -> Option<Vec<Comparison>> {
    let mut groups = Vec::new();
    let mut point = vec![Vec::new(); measures.len()];
    let (mut n_a, mut n_b) = (0, 0);
    let mut fewest = usize::MAX;
    for arms in cells.values() {
        let (Some(runs_a), Some(runs_b)) = (arms.get(&ia), arms.get(&ib)) else {
            continue;
        };
        let (ra, rb): (Vec<&RunSummary>, Vec<&RunSummary>) = (
            runs_a.iter().map(|&i| &runs[i]).collect(),
            runs_b.iter().map(|&i| &runs[i]).collect(),
        );
        let mut group = GroupArms::new(ra.len(), rb.len());
        for (k, &measure) in measures.iter().enumerate() {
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
        fewest = fewest.min(ra.len()).min(rb.len());
        groups.push(group);
    }
    if groups.is_empty() {
        return None;
    }
    let seed = mix(options.seed, comparison_id(parameter, a, b));
    let distributions = stratified_bootstrap(&groups, options.resamples, seed);
    Some(
        (0..measures.len())
            .map(|k| {
                let interval = percentile_interval(&distributions[k], options.confidence);
                let delta = cliff::stratified_mean(&point[k]);
                let insufficient_data = insufficient_data(fewest, delta, &interval, options);
                Comparison {
                    parameter,
                    a: a.to_string(),
                    b: b.to_string(),
                    measure: measures[k],
                    delta,
                    interval,
                    significant: insufficient_data.is_none() && interval.excludes_zero(),
                    groups: groups.len(),
                    n_a,
                    n_b,
                    fewest_runs_per_arm: fewest,
                    insufficient_data,
                }
            })
            .collect(),
    )
}

/// Why a comparison whose smallest group arm holds `fewest` runs cannot be significant
/// (the rule of the module documentation of [`crate::stats`], "Enough data"), if it
/// cannot.
pub(super) fn insufficient_data(
    fewest: usize,
    delta: f64,
    interval: &super::bootstrap::Interval,
    options: &AnalyzeOptions,
) -> Option<String> {
    if fewest < options.min_runs_per_arm {
        return Some(format!(
            "fewer than {} runs of a value in a group (fewest: {fewest})",
            options.min_runs_per_arm
        ));
    }
    // Complete separation (every resample at ±1) is a real point interval; any other
    // point interval away from 0 means the resamples could not vary.
    if interval.low == interval.high && interval.excludes_zero() && delta.abs() < 1.0 {
        return Some(format!(
            "zero-width bootstrap interval at {delta:+.3}: the resamples cannot vary"
        ));
    }
    None
}

/// A stable 64-bit name of a comparison (FNV-1a), so its bootstrap stream depends only on
/// the seed and what is compared, not on which other values are in the file.
pub(super) fn comparison_id(parameter: Parameter, a: &str, b: &str) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in [parameter.name(), a, b].join("\u{1f}").bytes() {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}
