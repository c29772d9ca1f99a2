//! The figures of a table of runs (`gaitmap analyze --table`): box plots of every
//! objective by every factor's values, the effect-size intervals, with a table of traces
//! the mean traces of the first two objectives by each factor's values, and with `--at`
//! the Pareto deltas over the budget.

use std::path::Path;

use super::boxplots::{BoxGroup, BoxPlots, BoxSection};
use super::coverage_precision::{CoveragePrecision, CpAxes, CpGroup, CpPanel};
use super::{Figure, FigureFile, FigureKind, Planned};
use crate::report::ReportError;
use crate::report::attainment::{Point, median_attainment_surface};
use crate::report::data::SampleGrid;
use crate::stats::Analysis;
use crate::stats::budget::BudgetEffectRow;
use crate::stats::runs_traces::Traces;
use crate::stats::study::{Direction, Factor, Study};

/// What a table's report draws besides its effect tables.
pub(crate) struct TableFigures<'a> {
    pub study: &'a Study,
    pub analysis: &'a Analysis,
    pub traces: Option<&'a Traces>,
    pub budget: &'a [BudgetEffectRow],
}

/// Draws the figures of `t` into `out`.
pub(crate) fn write_table_figures(
    t: &TableFigures,
    out: &Path,
) -> Result<Vec<FigureFile>, ReportError> {
    let mut figures = vec![box_plots(t.study)];
    if let Some(traces) = t.traces {
        figures.extend(trace_figures(t.study, traces));
    }
    figures.extend(super::effect_size_figures(t.analysis));
    figures.extend(super::budget_figures(t.budget));
    super::draw_all(&figures, out)?;
    Ok(figures
        .into_iter()
        .map(|(file, figure)| super::as_drawn(file, &figure))
        .collect())
}

/// The values of `factor`'s column in table order, and the runs (indices) of each.
fn value_runs(study: &Study, factor: &Factor) -> Vec<(String, Vec<usize>)> {
    let column = study.column(factor.parameter);
    let values = crate::stats::in_order(study.runs.iter().map(|r| r.values[column].clone()));
    values
        .iter()
        .map(|v| {
            let runs = (0..study.runs.len())
                .filter(|&i| &study.runs[i].values[column] == v)
                .collect();
            (v.to_string(), runs)
        })
        .collect()
}

/// One figure: a section of boxes per factor, a panel per objective.
fn box_plots(study: &Study) -> Planned {
    let sections = study
        .factors
        .iter()
        .map(|factor| BoxSection {
            title: factor.parameter.title().to_string(),
            groups: value_runs(study, factor)
                .into_iter()
                .enumerate()
                .map(|(i, (label, runs))| BoxGroup {
                    label,
                    colour_index: i,
                    measures: (0..study.objectives.len())
                        .map(|k| runs.iter().map(|&r| study.runs[r].scores[k]).collect())
                        .collect(),
                })
                .collect(),
        })
        .collect();
    let plots = BoxPlots {
        title: format!(
            "final objectives of {} runs, grouped by factor value",
            study.runs.len()
        ),
        panels: study
            .objectives
            .iter()
            .map(|o| o.measure.name().to_string())
            .collect(),
        sections,
    };
    let file = FigureFile::planned(
        FigureKind::BoxPlots,
        "boxplots".to_string(),
        format!(
            "Box plots of the {} runs' objectives, grouped by the values of each factor \
             (boxes: quartiles and median; whiskers: 1.5 IQR; circles: outliers).",
            study.runs.len()
        ),
    );
    (file, Figure::BoxPlots(plots))
}

/// One trace figure per factor: the mean of the first two Pareto objectives (the second
/// across, the first up) of each value's runs over the evaluations. Drawn when both are
/// maximised (the shaded dominated areas assume it).
fn trace_figures(study: &Study, traces: &Traces) -> Vec<Planned> {
    let (y, x) = (study.pareto[0], study.pareto[1]);
    let maximised = |k: usize| study.objectives[k].direction == Direction::Maximise;
    if !(maximised(x) && maximised(y)) {
        return Vec::new();
    }
    let grid = SampleGrid::new(traces.last_evaluation());
    let (x_name, y_name) = (
        study.objectives[x].measure.name(),
        study.objectives[y].measure.name(),
    );
    study
        .factors
        .iter()
        .map(|factor| {
            let values = value_runs(study, factor);
            let groups = values
                .iter()
                .enumerate()
                .map(|(i, (_, runs))| {
                    let trace = mean_trace(traces, runs, &grid, (x, y));
                    let finals: Vec<Point> = runs
                        .iter()
                        .map(|&r| (study.runs[r].scores[x], study.runs[r].scores[y]))
                        .collect();
                    CpGroup {
                        colour_index: i,
                        marks: Some(grid.marks.map(|(_, k)| trace[k])),
                        trace,
                        surface: median_attainment_surface(&finals),
                        runs: runs.len(),
                    }
                })
                .collect();
            let plot = CoveragePrecision {
                parameter: factor.parameter.name().to_string(),
                axes: CpAxes {
                    x: x_name.to_string(),
                    y: y_name.to_string(),
                    isocurves: false,
                },
                values: values.into_iter().map(|(v, _)| v).collect(),
                marks: grid.marks.map(|(e, _)| e),
                panels: vec![CpPanel {
                    robot: format!("all {} runs", study.runs.len()),
                    groups,
                }],
            };
            let marks = grid.marks.map(|(e, _)| e.to_string());
            let file = FigureFile::planned(
                FigureKind::CoveragePrecision,
                format!("traces-{}", super::file_safe(factor.parameter.name())),
                format!(
                    "{y_name} against {x_name} grouped by {}: lines trace the mean of each \
                     value's runs from the table of traces (each run's last row at or before \
                     the evaluation; before its first row, its first), with marks at \
                     evaluations {} (350, 1250 and 5000 of 20 000 scaled to the last \
                     evaluation, {}); shaded: the area dominated by at least half of the \
                     value's runs at the end.",
                    factor.parameter.name(),
                    marks.join(", "),
                    grid.budget
                ),
            );
            (file, Figure::CoveragePrecision(plot))
        })
        .collect()
}

/// The mean (x, y) objectives of `runs` at every evaluation of `grid`.
fn mean_trace(
    traces: &Traces,
    runs: &[usize],
    grid: &SampleGrid,
    (x, y): (usize, usize),
) -> Vec<Point> {
    let n = runs.len().max(1) as f64;
    grid.evaluations
        .iter()
        .map(|&e| {
            let (sx, sy) = runs.iter().fold((0.0, 0.0), |(sx, sy), &r| {
                let row = traces.row_at(r, e).unwrap_or(&traces.runs[r][0]);
                (sx + row.scores[x], sy + row.scores[y])
            });
            (sx / n, sy / n)
        })
        .collect()
}
