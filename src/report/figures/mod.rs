//! The report's figures (docs/experiment.md, "Figures"): which ones there are, and how the
//! sweep's data becomes each figure's plain data. Each drawing submodule draws one kind of
//! figure from that data and knows nothing about files or runs; `of_table` makes the
//! figures of a table of runs from another tool (`gaitmap analyze --table`).
//!
//! Colours follow a parameter's values in table order (numbers ascending, names
//! alphabetically), the same in every figure.

pub mod boxplots;
pub mod budget;
pub mod coverage_precision;
pub mod effects;
pub mod heatmap;
mod of_table;

pub(crate) use of_table::{TableFigures, write_table_figures};

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::types::RangedCoordf64;
use rayon::prelude::*;

use super::ReportError;
use super::attainment::{Point, median_attainment_surface};
use super::data::{self, RunFolder, SweepData};
use super::plot::{self, Plot};
use crate::stats::budget::BudgetEffectRow;
use crate::stats::{Analysis, Measure, Parameter, RunSummary, Value};
use boxplots::{BoxGroup, BoxPlots, BoxSection};
use budget::{BudgetEffects, BudgetLine, BudgetPoint};
use coverage_precision::{CoveragePrecision, CpAxes, CpGroup, CpPanel};
use effects::{EffectIntervals, IntervalLine, IntervalRow, IntervalSection};
use heatmap::ArchiveHeatMap;

/// What a figure shows, for the page's sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum FigureKind {
    BoxPlots,
    CoveragePrecision,
    EffectSizes,
    Archive,
    /// Pareto deltas over the budget (from `effects-at.csv`).
    Budget,
}

/// A figure written as `stem.svg` and `stem.png`.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureFile {
    pub kind: FigureKind,
    pub stem: String,
    /// Alt text and caption.
    pub caption: String,
    /// Width and height in pixels (of the PNG; the SVG's user units).
    pub size: (u32, u32),
    /// For a final map: the robot and where its r × r grid lies in the picture, as
    /// fractions of the width and height (left, top, right, bottom).
    pub map: Option<MapGeometry>,
}

/// Where a heat map's grid is, for laying clickable cells over the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct MapGeometry {
    pub robot: String,
    pub resolution: usize,
    pub grid: [f64; 4],
}

impl FigureFile {
    /// A figure's file before it is drawn: its size and map are known only after.
    fn planned(kind: FigureKind, stem: String, caption: String) -> FigureFile {
        FigureFile {
            kind,
            stem,
            caption,
            size: (0, 0),
            map: None,
        }
    }
    pub fn svg(&self) -> String {
        format!("{}.svg", self.stem)
    }
    pub fn png(&self) -> String {
        format!("{}.png", self.stem)
    }
}

/// A chart with numbers on both axes, as the figures draw them.
pub(crate) type Chart<'a, DB> = plotters::chart::ChartContext<
    'a,
    DB,
    plotters::coord::cartesian::Cartesian2d<RangedCoordf64, RangedCoordf64>,
>;

/// The parameters of the box plots, in the paper's order, and of the coverage–precision
/// plots.
const BOX_PARAMETERS: [Parameter; 3] =
    [Parameter::Sigma, Parameter::Resolution, Parameter::Mutation];
const CP_PARAMETERS: [Parameter; 3] =
    [Parameter::Resolution, Parameter::Sigma, Parameter::Mutation];

/// The sweep's setting factors (`[sweep.factors]`), by key: they follow the paper's
/// parameters in the box plots and have coverage–precision plots of their own.
fn setting_factors(runs: &[RunSummary]) -> Vec<Parameter> {
    runs.iter()
        .flat_map(|r| r.factors.keys())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .map(|k| Parameter::named(k))
        .collect()
}

/// The parameter as the figures name it.
pub(crate) fn parameter_label(p: Parameter) -> &'static str {
    match p {
        Parameter::Resolution => "map resolution r",
        Parameter::Sigma => "mutation magnitude σ",
        Parameter::Mutation => "mutation operator",
        Parameter::Selection => "mutation selection",
        Parameter::Bounds => "mutation bounds",
        p => p.title(),
    }
}

/// One figure to draw.
enum Figure {
    BoxPlots(BoxPlots),
    CoveragePrecision(CoveragePrecision),
    EffectSizes(EffectIntervals),
    Archive(ArchiveHeatMap),
    Budget(BudgetEffects),
}

impl Figure {
    fn size(&self) -> (u32, u32) {
        match self {
            Figure::BoxPlots(p) => p.size(),
            Figure::CoveragePrecision(p) => p.size(),
            Figure::EffectSizes(p) => p.size(),
            Figure::Archive(p) => p.size(),
            Figure::Budget(p) => p.size(),
        }
    }
}

/// A figure's file and what it draws, before it is drawn.
type Planned = (FigureFile, Figure);

/// Builds and writes every figure into `out`; returns them in page order.
pub(crate) fn write_figures(
    data: &SweepData,
    analysis: &Analysis,
    budget: &[BudgetEffectRow],
    out: &Path,
) -> Result<Vec<FigureFile>, ReportError> {
    let robots = robots(&data.runs);
    let values: BTreeMap<Parameter, Vec<Value>> = BOX_PARAMETERS
        .into_iter()
        .chain(CP_PARAMETERS)
        .chain(setting_factors(&data.runs))
        .map(|p| (p, values_in_order(&data.runs, p)))
        .collect();
    let mut figures = box_plot_figures(data, &robots, &values);
    figures.extend(coverage_precision_figures(data, &robots, &values));
    figures.extend(effect_size_figures(analysis));
    figures.extend(budget_figures(budget));
    figures.extend(archive_figures(data, &robots)?);
    draw_all(&figures, out)?;
    Ok(figures
        .into_iter()
        .map(|(file, figure)| as_drawn(file, &figure))
        .collect())
}

/// One box-plot figure per robot.
fn box_plot_figures(
    data: &SweepData,
    robots: &[String],
    values: &BTreeMap<Parameter, Vec<Value>>,
) -> Vec<Planned> {
    robots
        .iter()
        .map(|robot| {
            let (plots, runs) = box_plots(data, robot, values);
            let file = FigureFile::planned(
                FigureKind::BoxPlots,
                format!("boxplots-{}", file_safe(robot)),
                format!(
                    "Box plots of the final coverage, reliability and precision of {robot}'s \
                     {} runs, grouped by σ, map resolution and mutation operator (boxes: \
                     quartiles and median; whiskers: 1.5 IQR; circles: outliers).",
                    runs
                ),
            );
            (file, Figure::BoxPlots(plots))
        })
        .collect()
}

/// One coverage–precision figure per parameter of [`CP_PARAMETERS`] and per setting factor.
fn coverage_precision_figures(
    data: &SweepData,
    robots: &[String],
    values: &BTreeMap<Parameter, Vec<Value>>,
) -> Vec<Planned> {
    let marks = data.grid.marks.map(|(e, _)| e);
    CP_PARAMETERS
        .into_iter()
        .chain(setting_factors(&data.runs))
        .map(|parameter| {
            let plot = coverage_precision(data, parameter, robots, &values[&parameter]);
            let file = FigureFile::planned(
                FigureKind::CoveragePrecision,
                format!("coverage-precision-{}", file_safe(parameter.name())),
                format!(
                    "Coverage and precision grouped by {}, one panel per robot. Lines trace \
                     the mean of each group as the evaluations go on, with marks at \
                     evaluations {}, {} and {} (the paper's 350, 1250 and 5000 of 20 000, \
                     scaled to the budget of {}); shaded: the area dominated by at least half \
                     of the group's runs after the last evaluation; grey: reliability \
                     isocurves.",
                    parameter_label(parameter),
                    marks[0],
                    marks[1],
                    marks[2],
                    data.grid.budget
                ),
            );
            (file, Figure::CoveragePrecision(plot))
        })
        .collect()
}

/// One effect-size interval figure per measure the analysis has tables for.
fn effect_size_figures(analysis: &Analysis) -> Vec<Planned> {
    analysis
        .measures()
        .into_iter()
        .filter_map(|measure| {
            let plot = effect_intervals(analysis, measure)?;
            let file = FigureFile::planned(
                FigureKind::EffectSizes,
                format!("effects-{}", file_safe(measure.name())),
                format!(
                    "Graphical representation of the effect sizes ({}). Each row is a \
                     column b of the tables; colour and label give a. Thin lines: {} % \
                     bootstrap interval; thick lines: the central 50 %; a thin line that \
                     misses the zero line marks a significant difference; grey lines \
                     labelled \"insufficient data\" have too few runs to count.",
                    plot.measure,
                    (plot.confidence * 1000.0).round() / 10.0
                ),
            );
            Some((file, Figure::EffectSizes(plot)))
        })
        .collect()
}

/// One figure of Pareto deltas over the budget per parameter in `effects-at.csv`.
fn budget_figures(budget: &[BudgetEffectRow]) -> Vec<Planned> {
    budget_effects(budget)
        .into_iter()
        .map(|(parameter, plot)| {
            let file = FigureFile::planned(
                FigureKind::Budget,
                format!("budget-{}", file_safe(parameter.name())),
                format!(
                    "{}: each pair's Pareto delta d_ab and its {} % interval after {} \
                     evaluations (effects-at.csv, gaitmap analyze --at). Filled: \
                     significant; hollow: not; grey: insufficient data.",
                    plot.parameter,
                    (plot.confidence * 1000.0).round() / 10.0,
                    plot.marks.join(", ")
                ),
            );
            (file, Figure::Budget(plot))
        })
        .collect()
}

/// The final map of each robot's best run (robots without one have none).
fn archive_figures(data: &SweepData, robots: &[String]) -> Result<Vec<Planned>, ReportError> {
    let mut figures = Vec::new();
    for robot in robots {
        let Some(best) = best_run(&data.folders, robot) else {
            continue;
        };
        let cells = data::read_archive(best)?;
        let l = &best.last;
        let name = best
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let file = FigureFile::planned(
            FigureKind::Archive,
            format!("archive-{}", file_safe(robot)),
            format!(
                "Final map of {robot}'s best run (highest final reliability, then \
                 QD-score): {}, runs/{name}. Colour: the elite's fitness; grey: empty cell.",
                data::describe(best.spec())
            ),
        );
        let map = ArchiveHeatMap {
            robot: robot.clone(),
            title: format!("{robot}: final map of the best run"),
            subtitle: format!(
                "{}; G = {:.3}, C = {:.3}, P = {:.3}, QD-score {:.2} after {} evaluations",
                data::describe(best.spec()),
                l.measures.reliability,
                l.measures.coverage,
                l.measures.precision,
                l.measures.qd_score,
                l.evaluations
            ),
            resolution: best.spec().resolution as usize,
            turn_rate_extent: best.meta.settings.map_elites.turn_rate_extent,
            forward_speed_extent: best.meta.settings.map_elites.forward_speed_extent,
            cells,
            grid_pixels: OnceLock::new(),
        };
        figures.push((file, Figure::Archive(map)));
    }
    Ok(figures)
}

/// Draws every figure into `out` as SVG and PNG, in parallel.
fn draw_all(figures: &[Planned], out: &Path) -> Result<(), ReportError> {
    figures
        .par_iter()
        .map(|(file, figure)| match figure {
            Figure::BoxPlots(p) => plot::render(p, out, &file.stem),
            Figure::CoveragePrecision(p) => plot::render(p, out, &file.stem),
            Figure::EffectSizes(p) => plot::render(p, out, &file.stem),
            Figure::Archive(p) => plot::render(p, out, &file.stem),
            Figure::Budget(p) => plot::render(p, out, &file.stem),
        })
        .collect::<Result<Vec<()>, ReportError>>()?;
    Ok(())
}

/// A drawn figure's file with its size and, for a final map, where its grid lies.
fn as_drawn(file: FigureFile, figure: &Figure) -> FigureFile {
    let (w, h) = figure.size();
    let map = match figure {
        Figure::Archive(p) => p.grid_pixels.get().map(|&[l, t, r, b]| MapGeometry {
            robot: p.robot.clone(),
            resolution: p.resolution,
            grid: [
                f64::from(l) / f64::from(w),
                f64::from(t) / f64::from(h),
                f64::from(r) / f64::from(w),
                f64::from(b) / f64::from(h),
            ],
        }),
        _ => None,
    };
    FigureFile {
        size: (w, h),
        map,
        ..file
    }
}

/// Robot names in file order of first appearance, sorted.
pub fn robots(runs: &[RunSummary]) -> Vec<String> {
    runs.iter()
        .map(|r| r.robot.clone())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect()
}

/// Distinct values of `parameter` in table order: numbers ascending, names alphabetically
/// (as [`crate::stats`] orders its tables).
pub(crate) fn values_in_order(runs: &[RunSummary], parameter: Parameter) -> Vec<Value> {
    crate::stats::in_order(runs.iter().map(|r| parameter.value(r)))
}

/// A name usable in a file name, one per name: letters, digits, `-` and `_` kept, every
/// other character `_`, and, when that changed the name, a short hash of the name after
/// it, so that two names never share a file (`eval/return` and `eval_return`) and no
/// name reaches outside the report's folder (`../x`).
fn file_safe(s: &str) -> String {
    let safe: String = s
        .chars()
        .take(64)
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe == s {
        return safe;
    }
    let hash = blake3::hash(s.as_bytes()).to_hex();
    format!("{safe}-{}", &hash.as_str()[..8])
}

/// One robot's box plots, and how many runs they show.
fn box_plots(
    data: &SweepData,
    robot: &str,
    values: &BTreeMap<Parameter, Vec<Value>>,
) -> (BoxPlots, usize) {
    let runs: Vec<&RunSummary> = data.runs.iter().filter(|r| r.robot == robot).collect();
    let sections = BOX_PARAMETERS
        .into_iter()
        .chain(setting_factors(&data.runs))
        .map(|p| BoxSection {
            title: parameter_label(p).to_string(),
            groups: values[&p]
                .iter()
                .enumerate()
                .filter_map(|(i, v)| {
                    let group: Vec<&&RunSummary> =
                        runs.iter().filter(|r| p.value(r) == *v).collect();
                    (!group.is_empty()).then(|| BoxGroup {
                        label: v.to_string(),
                        colour_index: i,
                        measures: vec![
                            group.iter().map(|r| r.coverage).collect(),
                            group.iter().map(|r| r.reliability).collect(),
                            group.iter().map(|r| r.precision).collect(),
                        ],
                    })
                })
                .collect(),
        })
        .collect();
    let plots = BoxPlots {
        title: format!(
            "{robot}: final measures of {} runs, grouped by parameter value",
            runs.len()
        ),
        panels: boxplots::SWEEP_PANELS.map(String::from).to_vec(),
        sections,
    };
    (plots, runs.len())
}

fn coverage_precision(
    data: &SweepData,
    parameter: Parameter,
    robots: &[String],
    values: &[Value],
) -> CoveragePrecision {
    let panels = robots
        .iter()
        .map(|robot| CpPanel {
            robot: robot.clone(),
            groups: values
                .iter()
                .enumerate()
                .filter_map(|(i, v)| {
                    let finals: Vec<Point> = data
                        .runs
                        .iter()
                        .filter(|r| &r.robot == robot && parameter.value(r) == *v)
                        .map(|r| (r.coverage, r.precision))
                        .collect();
                    if finals.is_empty() {
                        return None;
                    }
                    let folders: Vec<&RunFolder> = data
                        .folders
                        .iter()
                        .filter(|f| &f.spec().robot == robot && f.spec().value_of(parameter) == *v)
                        .collect();
                    let trace = mean_trace(&folders);
                    let marks =
                        (!trace.is_empty()).then(|| data.grid.marks.map(|(_, index)| trace[index]));
                    Some(CpGroup {
                        colour_index: i,
                        trace,
                        marks,
                        surface: median_attainment_surface(&finals),
                        runs: finals.len(),
                    })
                })
                .collect(),
        })
        .collect();
    CoveragePrecision {
        parameter: parameter_label(parameter).to_string(),
        axes: CpAxes::paper(),
        values: values.iter().map(ToString::to_string).collect(),
        marks: data.grid.marks.map(|(e, _)| e),
        panels,
    }
}

/// The mean (coverage, precision) of `folders` at every sampled evaluation.
fn mean_trace(folders: &[&RunFolder]) -> Vec<Point> {
    let Some(first) = folders.first() else {
        return Vec::new();
    };
    let n = folders.len() as f64;
    (0..first.trace.coverage.len())
        .map(|k| {
            let (c, p) = folders.iter().fold((0.0, 0.0), |(c, p), f| {
                (c + f.trace.coverage[k], p + f.trace.precision[k])
            });
            (c / n, p / n)
        })
        .collect()
}

/// The run of `robot` with the highest final reliability, then QD-score, that left an
/// archive.csv.
pub(crate) fn best_run<'a>(folders: &'a [RunFolder], robot: &str) -> Option<&'a RunFolder> {
    folders
        .iter()
        .filter(|f| f.spec().robot == robot && f.path.join(crate::logs::ARCHIVE_FILE).is_file())
        .max_by(|a, b| {
            let (a_last, b_last) = (&a.last.measures, &b.last.measures);
            a_last
                .reliability
                .total_cmp(&b_last.reliability)
                .then(a_last.qd_score.total_cmp(&b_last.qd_score))
                // Ties: the first folder in path order.
                .then(b.path.cmp(&a.path))
        })
}

/// The interval plot of one measure, or None when the analysis has no table for it.
fn effect_intervals(analysis: &Analysis, measure: Measure) -> Option<EffectIntervals> {
    let sections: Vec<IntervalSection> = analysis
        .tables
        .iter()
        .filter(|t| t.measure == measure && t.values.len() > 1)
        .map(|t| IntervalSection {
            title: format!("{} (grouped by {})", t.parameter.title(), t.grouping()),
            rows: t.values[..t.values.len() - 1]
                .iter()
                .filter_map(|b| {
                    let lines: Vec<IntervalLine> = t
                        .values
                        .iter()
                        .enumerate()
                        .filter_map(|(i, a)| {
                            let c = t.cell(a, b)?;
                            Some(IntervalLine {
                                a: a.clone(),
                                colour_index: i,
                                delta: c.delta,
                                low: c.interval.low,
                                high: c.interval.high,
                                q25: c.interval.q25,
                                q75: c.interval.q75,
                                significant: c.significant,
                                insufficient_data: c.insufficient_data.is_some(),
                            })
                        })
                        .collect();
                    (!lines.is_empty()).then(|| IntervalRow {
                        b: b.clone(),
                        lines,
                    })
                })
                .collect(),
        })
        .filter(|s: &IntervalSection| !s.rows.is_empty())
        .collect();
    if sections.is_empty() {
        return None;
    }
    let (name, symbol) = match measure {
        Measure::Pareto => (
            "Pareto delta d_ab over (precision, coverage)".to_string(),
            "Pareto delta d_ab".to_string(),
        ),
        m @ (Measure::NormalisedPrecision | Measure::GlobalReliability) => (
            format!("Cliff's delta δ_ab on {} (Mouret & Clune 2015)", m.name()),
            format!("Cliff's delta δ_ab ({})", m.name()),
        ),
        m => (
            format!("Cliff's delta δ_ab on {}", m.name()),
            format!("Cliff's delta δ_ab ({})", m.name()),
        ),
    };
    Some(EffectIntervals {
        measure: name,
        symbol,
        confidence: analysis.options.confidence,
        sections,
    })
}

/// One figure per parameter from the Pareto rows of `effects-at.csv`: each pair's delta at
/// each mark, the marks in the file's order.
fn budget_effects(rows: &[BudgetEffectRow]) -> Vec<(Parameter, BudgetEffects)> {
    let pareto: Vec<&BudgetEffectRow> = rows
        .iter()
        .filter(|r| r.measure == Measure::Pareto)
        .collect();
    let mut marks: Vec<String> = Vec::new();
    for r in &pareto {
        if !marks.contains(&r.at) {
            marks.push(r.at.clone());
        }
    }
    // The factors in the file's order (a sweep's is the paper's).
    let mut parameters: Vec<Parameter> = Vec::new();
    for r in &pareto {
        if !parameters.contains(&r.parameter) {
            parameters.push(r.parameter);
        }
    }
    parameters
        .into_iter()
        .filter_map(|parameter| {
            let mut pairs: Vec<(String, String)> = Vec::new();
            for r in pareto.iter().filter(|r| r.parameter == parameter) {
                if !pairs.contains(&(r.a.clone(), r.b.clone())) {
                    pairs.push((r.a.clone(), r.b.clone()));
                }
            }
            if pairs.is_empty() {
                return None;
            }
            let lines = pairs
                .iter()
                .map(|(a, b)| BudgetLine {
                    label: format!("{a} vs {b}"),
                    points: marks
                        .iter()
                        .map(|m| {
                            pareto
                                .iter()
                                .find(|r| {
                                    r.parameter == parameter && &r.a == a && &r.b == b && &r.at == m
                                })
                                .map(|r| BudgetPoint {
                                    delta: r.delta,
                                    low: r.ci_low,
                                    high: r.ci_high,
                                    significant: r.significant,
                                    insufficient_data: r.insufficient_data.is_some(),
                                })
                        })
                        .collect(),
                })
                .collect();
            let confidence = pareto.first().map_or(0.99, |r| r.confidence);
            Some((
                parameter,
                BudgetEffects {
                    parameter: parameter.title().to_string(),
                    grouping: format!(
                        "grouped by {}",
                        crate::stats::grouping_text(parameter.paper_grouping())
                    ),
                    marks: marks.clone(),
                    confidence,
                    lines,
                },
            ))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_in_table_order() {
        let mut v: Vec<String> = ["0.8", "0.05", "some-soft", "0.4", "all-hard", "0.10"]
            .iter()
            .map(std::string::ToString::to_string)
            .collect();
        crate::stats::sort_values(&mut v);
        assert_eq!(v, ["0.05", "0.10", "0.4", "0.8", "all-hard", "some-soft"]);
        assert!(file_safe("robot 2/x").starts_with("robot_2_x-"));
        assert_eq!(file_safe("robot2"), "robot2");
        assert_ne!(file_safe("eval/return"), file_safe("eval_return"));
        assert!(!file_safe("../../x").contains('/') && !file_safe("../x").contains(".."));
    }
}
