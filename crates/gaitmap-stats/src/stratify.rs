//! The comparisons of docs/experiment.md, "Statistics": for each parameter with at least
//! two values, every pair of values on every measure, compared inside the parameter's
//! groups ([`Parameter::grouping`]) with equal group weights, and a stratified bootstrap
//! interval for each. Reads nothing and writes nothing.

use std::collections::BTreeMap;

use rayon::prelude::*;

use super::bootstrap::{GroupArms, mix, percentile_interval, stratified_bootstrap};
use super::order::{PartialOrder, Significance};
use super::study::{Factor, Study, StudyRun};
use super::{
    Analysis, AnalyzeOptions, Comparison, EffectTable, Measure, Parameter, RunSummary, StatsError,
    Value, cliff,
};

/// All comparisons of docs/experiment.md, "Statistics" on a sweep's `runs`: the paper's
/// study of them ([`Study::of_sweep`]).
pub fn analyze(runs: &[RunSummary], options: &AnalyzeOptions) -> Result<Analysis, StatsError> {
    analyze_study(&Study::of_sweep(runs), options)
}

/// All comparisons of `study`: every pair of values of every factor (with at least two
/// values), on every measure, stratified and bootstrapped.
pub fn analyze_study(study: &Study, options: &AnalyzeOptions) -> Result<Analysis, StatsError> {
    check_options(options)?;
    let layouts = layouts(study)?;
    // Every pair, row a = the later value, column b = the earlier one.
    let pairs: Vec<Pair> = layouts
        .iter()
        .enumerate()
        .flat_map(|(f, (values, cells))| {
            (0..values.len())
                .flat_map(move |i| (i + 1..values.len()).map(move |j| (f, j, i, values, cells)))
        })
        .collect();
    let measures = study.measures();
    let results: Vec<Option<Vec<Comparison>>> = pairs
        .par_iter()
        .map(|&(f, a, b, values, cells)| {
            compare(
                study,
                &study.factors[f],
                (&values[a], a),
                (&values[b], b),
                cells,
                options,
            )
        })
        .collect();

    let tables = effect_tables(study, &measures, &layouts, &pairs, &results);
    let single_values = study
        .factors
        .iter()
        .zip(&layouts)
        .filter(|(_, (values, _))| values.len() == 1)
        .map(|(factor, (values, _))| format!("{} {}", factor.parameter.name(), values[0]))
        .collect();
    Ok(Analysis {
        options: options.clone(),
        runs: study.runs.len(),
        objectives: study.objectives.clone(),
        pareto: study.pareto.clone(),
        tables,
        single_values,
    })
}

/// The options' own limits: at least one resample and one run per arm, a confidence
/// strictly inside (0, 1).
fn check_options(options: &AnalyzeOptions) -> Result<(), StatsError> {
    let most = crate::MAX_RESAMPLES;
    if options.resamples == 0 || options.resamples > most {
        return Err(StatsError::BadOption(format!(
            "--resamples must be from 1 to {most}, not {}",
            options.resamples
        )));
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

/// A factor's values in table order, and its group × value cells (one per factor, in
/// the study's order).
type Layout = (Vec<String>, Cells);

/// Every factor's layout, refused when a factor has more values than a table compares or
/// the comparisons would pair more runs than one analysis makes.
fn layouts(study: &Study) -> Result<Vec<Layout>, StatsError> {
    let layouts: Vec<Layout> = study
        .factors
        .iter()
        .map(|factor| {
            let values = table_values(study, factor.parameter);
            if values.len() > MAX_VALUES {
                return Err(StatsError::TooLarge(format!(
                    "{} values of {} in the runs, more than the {MAX_VALUES} a table compares",
                    values.len(),
                    factor.parameter.name()
                )));
            }
            let cells = cells(study, factor, &values);
            Ok((values, cells))
        })
        .collect::<Result<_, _>>()?;
    let pairings: u128 = layouts.iter().map(|(_, cells)| run_pairings(cells)).sum();
    if pairings > MAX_RUN_PAIRINGS {
        return Err(StatsError::TooLarge(format!(
            "the comparisons would pair {pairings} runs' measures, more than the {MAX_RUN_PAIRINGS} \
             one analysis makes (the paper's sweep: 535 680); analyze fewer runs per cell, or \
             each robot's rows apart"
        )));
    }
    Ok(layouts)
}

/// One comparison to make: the factor's index, the indices of values a and b, and the
/// factor's values and cells.
type Pair<'a> = (usize, usize, usize, &'a Vec<String>, &'a Cells);

/// The tables, measure by measure and parameter by parameter, from the comparisons'
/// `results` (in the order of `pairs`), each with the partial order they imply.
fn effect_tables(
    study: &Study,
    measures: &[Measure],
    layouts: &[Layout],
    pairs: &[Pair],
    results: &[Option<Vec<Comparison>>],
) -> Vec<EffectTable> {
    let mut tables = Vec::new();
    for (k, &measure) in measures.iter().enumerate() {
        for (f, (factor, (values, _))) in study.factors.iter().zip(layouts).enumerate() {
            if values.len() < 2 {
                continue;
            }
            let comparisons: Vec<Comparison> = pairs
                .iter()
                .zip(results)
                .filter(|((pf, ..), _)| *pf == f)
                .filter_map(|(_, r)| r.as_ref())
                .map(|r| r[k].clone())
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
                parameter: factor.parameter,
                grouped_by: factor.grouped_by.clone(),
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
pub const MAX_VALUES: usize = 64;

/// The most pairs of runs all comparisons may make together. Each pair is a dominance
/// sign of the Pareto delta (4 bytes, held while its comparison is computed), recomputed
/// for each of the `resamples`: the paper's sweep makes 535 680 pairs (2.7 s of analysis
/// on two 2 GHz cores), this bound is about 190 times that (at most 400 MB, some minutes).
/// A summary.csv of 1.6 M rows, legal by its size, took 24 GB before the bound.
pub const MAX_RUN_PAIRINGS: u128 = 100_000_000;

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

/// Runs of each (group, value index) cell: group key = the values of the factor's
/// grouping columns.
type Cells = BTreeMap<Vec<Value>, BTreeMap<usize, Vec<usize>>>;

pub fn cells(study: &Study, factor: &Factor, values: &[String]) -> Cells {
    let column = study.column(factor.parameter);
    let grouping: Vec<usize> = factor.grouped_by.iter().map(|&g| study.column(g)).collect();
    let mut cells = Cells::new();
    for (i, run) in study.runs.iter().enumerate() {
        let key = grouping.iter().map(|&g| run.values[g].clone()).collect();
        let value = &run.values[column];
        let value = values
            .iter()
            .position(|v| value == v)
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
pub fn table_values(study: &Study, parameter: Parameter) -> Vec<String> {
    let column = study.column(parameter);
    super::in_order(study.runs.iter().map(|run| run.values[column].clone()))
        .into_iter()
        .map(|v| v.text().to_string())
        .collect()
}

/// Value `a` against value `b` of `factor` on each of the study's measures; `None` when
/// no group holds both.
pub fn compare(
    study: &Study,
    factor: &Factor,
    (a, ia): (&str, usize),
    (b, ib): (&str, usize),
    cells: &Cells,
    options: &AnalyzeOptions,
) -> Option<Vec<Comparison>> {
    let measures = study.measures();
    let mut groups = Vec::new();
    let mut point = vec![Vec::new(); measures.len()];
    let (mut n_a, mut n_b) = (0, 0);
    let mut fewest = usize::MAX;
    for arms in cells.values() {
        let (Some(runs_a), Some(runs_b)) = (arms.get(&ia), arms.get(&ib)) else {
            continue;
        };
        let (ra, rb): (Vec<&StudyRun>, Vec<&StudyRun>) = (
            runs_a.iter().map(|&i| &study.runs[i]).collect(),
            runs_b.iter().map(|&i| &study.runs[i]).collect(),
        );
        let mut group = GroupArms::new(ra.len(), rb.len());
        // Every objective oriented so that larger is better.
        let score = |r: &StudyRun, k: usize| study.objectives[k].direction.oriented(r.scores[k]);
        let vectors = |rs: &[&StudyRun]| -> Vec<Vec<f64>> {
            rs.iter()
                .map(|r| study.pareto.iter().map(|&k| score(r, k)).collect())
                .collect()
        };
        let (va, vb) = (vectors(&ra), vectors(&rb));
        group.add_pareto_delta(&va, &vb);
        point[0].push(cliff::pareto_delta(&va, &vb));
        for k in 0..study.objectives.len() {
            let scores = |rs: &[&StudyRun]| rs.iter().map(|r| score(r, k)).collect::<Vec<_>>();
            let (sa, sb) = (scores(&ra), scores(&rb));
            group.add_cliffs_delta(&sa, &sb);
            point[k + 1].push(cliff::cliffs_delta(&sa, &sb));
        }
        n_a += ra.len();
        n_b += rb.len();
        fewest = fewest.min(ra.len()).min(rb.len());
        groups.push(group);
    }
    if groups.is_empty() {
        return None;
    }
    let seed = mix(options.seed, comparison_id(factor.parameter, a, b));
    let distributions = stratified_bootstrap(&groups, options.resamples, seed);
    Some(
        (0..measures.len())
            .map(|k| {
                let interval = percentile_interval(&distributions[k], options.confidence);
                let delta = cliff::stratified_mean(&point[k]);
                let insufficient_data = insufficient_data(fewest, delta, &interval, options);
                Comparison {
                    parameter: factor.parameter,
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
pub fn insufficient_data(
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
pub fn comparison_id(parameter: Parameter, a: &str, b: &str) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in [parameter.name(), a, b].join("\u{1f}").bytes() {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}
