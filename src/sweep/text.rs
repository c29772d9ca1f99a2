//! The sweep's text for people: the summary printed at the end and the `--dry-run`
//! listing with its projected cost. Pure functions of results; the command prints them.

use std::collections::BTreeMap;
use std::path::Path;

use super::cost::{duration, projection, steps_per_s};
use super::{SweepError, SweepReport, plan, run_dir};
use crate::config::Config;
use crate::logs::{self, Completion, Done};
use crate::stats::{Parameter, Value};

/// The summary printed at the end of a sweep: mean final measures per parameter value and
/// the partial orders the analysis found.
pub fn summary_text(report: &SweepReport, out: &Path) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "sweep: {} runs finished ({} made now, {} already done) in {:.1} s; {}",
        report.finished.len(),
        report.made,
        report.skipped,
        report.wall_s,
        out.join(logs::SUMMARY_FILE).display()
    );
    let mut parameters: Vec<Parameter> = vec![
        Parameter::Robot,
        Parameter::Resolution,
        Parameter::Sigma,
        Parameter::Mutation,
    ];
    // The setting factors, by key.
    let keys: std::collections::BTreeSet<&String> = report
        .finished
        .iter()
        .flat_map(|d| d.run.factors.keys())
        .collect();
    parameters.extend(keys.into_iter().map(|k| Parameter::named(k)));
    // The first column as wide as the longest name (a setting factor's key can be long).
    let width = parameters
        .iter()
        .map(|p| p.name().chars().count())
        .max()
        .unwrap_or(0)
        .max(11);
    let _ = writeln!(
        s,
        "\n{:<width$} {:<10} {:>5} {:>10} {:>10} {:>12} {:>12}",
        "parameter", "value", "runs", "precision", "coverage", "reliability", "max_fitness"
    );
    for parameter in parameters {
        let mut groups: BTreeMap<Value, Vec<&Done>> = BTreeMap::new();
        for d in &report.finished {
            groups.entry(d.run.value_of(parameter)).or_default().push(d);
        }
        let name = parameter.name();
        for (value, runs) in groups {
            let mean =
                |f: fn(&Done) -> f64| runs.iter().map(|d| f(d)).sum::<f64>() / runs.len() as f64;
            let _ = writeln!(
                s,
                "{name:<width$} {value:<10} {:>5} {:>10.4} {:>10.4} {:>12.4} {:>12.4}",
                runs.len(),
                mean(|d| d.precision),
                mean(|d| d.coverage),
                mean(|d| d.reliability),
                mean(|d| d.max_fitness),
            );
        }
    }
    if let Some(a) = &report.analysis {
        orders(&mut s, a, out);
    }
    s
}

/// The summary's last part: the partial order of each table, one line each.
fn orders(s: &mut String, a: &crate::stats::Analysis, out: &Path) {
    use std::fmt::Write;
    let _ = writeln!(
        s,
        "\nOrders from significant effects ({} % intervals, B = {}); full tables in {}:",
        a.options.confidence * 100.0,
        a.options.resamples,
        out.join("effects.md").display()
    );
    let width = a
        .tables
        .iter()
        .map(|t| label(t.parameter).chars().count())
        .max()
        .unwrap_or(0)
        .max(11);
    for t in &a.tables {
        let order = t.order_line();
        let _ = writeln!(
            s,
            "  {:<12} {:<width$} {order}",
            t.measure.name(),
            label(t.parameter)
        );
    }
}

/// A parameter as the summary's orders name it: the paper's `selection` says that it is
/// which genes are mutated, so that it is not read as a setting factor such as
/// `map_elites.selection` (which parents are drawn).
fn label(parameter: Parameter) -> String {
    match parameter {
        Parameter::Selection => format!("{} (genes mutated)", parameter.name()),
        p => p.name().to_string(),
    }
}

/// The `--dry-run` listing: every run with its seed and folder, and the projection.
pub fn dry_run_text(config: &Config, out: &Path) -> Result<String, SweepError> {
    use std::fmt::Write;
    config.validate()?;
    let runs = plan(config);
    let settings = super::run_settings(config, &runs);
    let p = projection(config, &runs, &settings)?;
    let mut s = String::new();
    let _ = writeln!(s, "{:<40} {:>20}  status", "run", "seed");
    let mut finished = 0;
    for (spec, settings) in runs.iter().zip(&settings) {
        let status = match Done::read_valid(&run_dir(out, spec), spec, settings) {
            Completion::Finished(_) => {
                finished += 1;
                "finished".to_string()
            }
            Completion::Unfinished => "to do".to_string(),
            Completion::Damaged(why) => format!("DAMAGED, to redo: {why}"),
            Completion::OtherSettings => "CONFLICT: other settings".to_string(),
            Completion::Newer(e) => format!("NEWER FORMAT: {e}"),
        };
        let _ = writeln!(s, "{:<40} {:>20}  {status}", spec.name(), spec.seed);
    }
    let rate: Vec<String> = config
        .sweep
        .robots
        .iter()
        .map(|r| format!("{r} {:.0}", steps_per_s(r)))
        .collect();
    let cores = crate::provenance::cores();
    // A setting factor over the budget gives the runs budgets of their own.
    let base = config.map_elites.evaluations;
    let per_run = if p.evaluations == u128::from(base) * p.runs as u128 {
        format!(" × {base} evaluations")
    } else {
        " (budgets differ by setting factor)".to_string()
    };
    let _ = writeln!(
        s,
        "\n{} runs ({} finished){} = {} evaluations, {} physics steps;\n\
         projected {:.2} core-hours ({} wall on {cores} free cores, {} on 8, {} on 64) at the \
         measured single-core rates in steps/s ({}; release build on the 2-core \
         development machine, see sweep::MEASURED_STEPS_PER_S{}).\n\
         Output: {}",
        p.runs,
        finished,
        per_run,
        p.evaluations,
        p.physics_steps,
        p.core_hours,
        duration(p.core_hours * 3600.0 / cores as f64),
        duration(p.core_hours * 3600.0 / 8.0),
        duration(p.core_hours * 3600.0 / 64.0),
        rate.join(", "),
        if gaitmap_mujoco::engine::MODERN {
            " × SECOND_ENGINE_SPEEDUP for MuJoCo >= 3"
        } else {
            ""
        },
        out.display()
    );
    let _ = writeln!(s, "{}", open_readings(config));
    Ok(s)
}

/// The readings of the paper's two unstated points that the runs use
/// (docs/experiment.md): each setting's value, or the values a factor sweeps.
fn open_readings(config: &Config) -> String {
    let value = |key: &str, default: String| match config.sweep.factors.get(key) {
        Some(values) => {
            let spelled: Vec<String> = values
                .iter()
                .map(|v| crate::config::factors::spell(v).unwrap_or_else(|_| v.to_string()))
                .collect();
            format!("{key} swept over {}", spelled.join(", "))
        }
        None => format!("{key} = {default}"),
    };
    format!(
        "Readings the paper leaves open: {}; {}.",
        value("map_elites.some_k", config.map_elites.some_k.to_string()),
        value(
            "controller.phase_unit",
            config.controller.phase_unit.to_string()
        )
    )
}
