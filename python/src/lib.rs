//! The native half of the Python package `gaitmap_stats`: the crate `gaitmap-stats` called
//! in-process. The Python half (`gaitmap_stats/__init__.py`) turns data frames and rows
//! into CSV text and the effects back into rows, so a table goes through exactly the code
//! `gaitmap analyze --table` runs, with its messages.
//!
//! Every error of the statistics is a `ValueError` carrying the CLI's one-line message. A
//! panic is caught at the boundary and raised as a `RuntimeError`: it never unwinds into
//! Python.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use gaitmap_stats::runs_table::{StudySpec, parse_table};
use gaitmap_stats::{AnalyzeOptions, EffectTable, Measure, Parameter, StatsError, cliff};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// `f()`, with a statistics error as a `ValueError` and a panic as a `RuntimeError`.
fn guarded<T>(f: impl FnOnce() -> Result<T, String>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(message)) => Err(PyValueError::new_err(message)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("no message");
            Err(PyRuntimeError::new_err(format!(
                "gaitmap_stats: internal error ({what}); please report it"
            )))
        }
    }
}

/// The one-line message of `e`, as the CLI prints it after `gaitmap: error: `.
fn message(e: &StatsError) -> String {
    gaitmap_stats::one_line(e)
}

/// The effects of the table `table` (CSV text, one row per run) as `effects.csv` holds
/// them, for `objectives` (`name:max` / `name:min`) and `factors` (`name` or
/// `name:g1+g2`); `source` names the table in errors.
#[pyfunction]
#[pyo3(signature = (table, objectives, factors, resamples, confidence, seed, min_runs, source))]
#[allow(clippy::too_many_arguments)]
fn effects_csv(
    table: &str,
    objectives: Vec<String>,
    factors: Vec<String>,
    resamples: usize,
    confidence: f64,
    seed: u64,
    min_runs: usize,
    source: &str,
) -> PyResult<String> {
    guarded(|| {
        let spec = StudySpec::parse(&objectives, &factors).map_err(|e| message(&e))?;
        let study =
            parse_table(table.as_bytes(), Path::new(source), &spec).map_err(|e| message(&e))?;
        let options = AnalyzeOptions {
            resamples,
            confidence,
            seed,
            min_runs_per_arm: min_runs,
        };
        let analysis = gaitmap_stats::analyze_study(&study, &options).map_err(|e| message(&e))?;
        Ok(gaitmap_stats::render_csv(&analysis))
    })
}

/// A sample of finite numbers, or why not.
fn finite_sample(name: &str, values: &[f64]) -> Result<(), String> {
    if values.is_empty() {
        return Err(format!(
            "{name} is empty: Cliff's delta needs a value in each sample"
        ));
    }
    match values.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(format!("{name}[{i}] is {}, not a finite number", values[i])),
        None => Ok(()),
    }
}

/// Cliff's delta δ_ab = P(a > b) − P(a < b) over all pairs of `a` and `b`.
#[pyfunction]
fn cliff_delta(a: Vec<f64>, b: Vec<f64>) -> PyResult<f64> {
    guarded(|| {
        finite_sample("a", &a)?;
        finite_sample("b", &b)?;
        Ok(cliff::cliffs_delta(&a, &b))
    })
}

/// The Pareto delta d_ab = P(a ≻ b) − P(a ≺ b) over all pairs of points, every objective
/// maximised.
#[pyfunction]
fn pareto_delta(a_points: Vec<Vec<f64>>, b_points: Vec<Vec<f64>>) -> PyResult<f64> {
    guarded(|| {
        let dims = a_points.first().or(b_points.first()).map_or(0, Vec::len);
        if a_points.is_empty() || b_points.is_empty() {
            return Err(
                "a sample of points is empty: the Pareto delta needs a point in each".into(),
            );
        }
        if dims < 2 {
            return Err(format!(
                "points of {dims} objective(s): the Pareto delta needs at least two (Cliff's delta is for one)"
            ));
        }
        for (name, points) in [("a_points", &a_points), ("b_points", &b_points)] {
            for (i, p) in points.iter().enumerate() {
                if p.len() != dims {
                    return Err(format!(
                        "{name}[{i}] has {} objectives, the first point {dims}",
                        p.len()
                    ));
                }
                if let Some(x) = p.iter().find(|x| !x.is_finite()) {
                    return Err(format!("{name}[{i}] holds {x}, not a finite number"));
                }
            }
        }
        Ok(cliff::pareto_delta(&a_points, &b_points))
    })
}

/// The partial order of `factor`'s values on `measure` that the significant comparisons
/// of `effects` (CSV text as `effects_csv` makes it) imply, in Unicode (`5 ≻ 7 ≻ 9`), and
/// the note when there is none or data were insufficient, as the tables print it.
#[pyfunction]
fn partial_order(effects: &str, factor: &str, measure: &str) -> PyResult<String> {
    guarded(|| Ok(one_table(effects, factor, measure)?.order_line()))
}

/// The partial order's rendering in LaTeX, as the `.tex` table prints it (without `$`).
#[pyfunction]
fn partial_order_latex(effects: &str, factor: &str, measure: &str) -> PyResult<String> {
    guarded(|| {
        Ok(gaitmap_stats::table::latex_order(&one_table(
            effects, factor, measure,
        )?))
    })
}

/// The one table of `factor` on `measure` in `effects` (CSV text), or why there is none:
/// no such comparison, or several (one per grouping), which no single order describes.
fn one_table(effects: &str, factor: &str, measure: &str) -> Result<EffectTable, String> {
    let analysis = gaitmap_stats::parse_effects(effects.as_bytes(), Path::new("effects"), 0)
        .map_err(|e| message(&e))?;
    let (parameter, measure) = (Parameter::named(factor), Measure::named(measure));
    let mut tables: Vec<EffectTable> = analysis
        .tables
        .iter()
        .filter(|t| t.parameter == parameter && t.measure == measure)
        .cloned()
        .collect();
    match tables.len() {
        1 => Ok(tables.remove(0)),
        0 => Err(format!(
            "the effects have no comparison of factor `{factor}` on `{}` (factors: {})",
            measure.name(),
            distinct(analysis.tables.iter().map(|t| t.parameter.name()))
        )),
        n => Err(format!(
            "factor `{factor}` has {n} tables on `{}` (several groupings); pick the rows of one",
            measure.name()
        )),
    }
}

fn distinct<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if !seen.contains(&n) {
            seen.push(n);
        }
    }
    seen.join(", ")
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(effects_csv, m)?)?;
    m.add_function(wrap_pyfunction!(cliff_delta, m)?)?;
    m.add_function(wrap_pyfunction!(pareto_delta, m)?)?;
    m.add_function(wrap_pyfunction!(partial_order, m)?)?;
    m.add_function(wrap_pyfunction!(partial_order_latex, m)?)?;
    m.add("DEFAULT_RESAMPLES", AnalyzeOptions::default().resamples)?;
    m.add("DEFAULT_CONFIDENCE", AnalyzeOptions::default().confidence)?;
    m.add("DEFAULT_SEED", AnalyzeOptions::default().seed)?;
    m.add(
        "DEFAULT_MIN_RUNS",
        AnalyzeOptions::default().min_runs_per_arm,
    )?;
    Ok(())
}
