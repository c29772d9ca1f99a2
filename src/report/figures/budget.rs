//! Effects over the budget, one figure per parameter: each pair's Pareto delta d_ab (dot)
//! and its interval (bar) after each evaluation mark of `effects-at.csv`, joined across the
//! marks; a filled dot is significant, a hollow one is not, a grey one has insufficient
//! data. Where a verdict changes between two marks is said in the page's text.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::Chart;
use crate::report::plot::{
    self, GREY, LABEL, Plot, PlotError, PlotResult, SMALL, TICK, TITLE, anchored, text,
};

/// One pair's delta at one mark.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BudgetPoint {
    pub delta: f64,
    pub low: f64,
    pub high: f64,
    pub significant: bool,
    pub insufficient_data: bool,
}

/// One pair a vs b over the marks (None where it has no comparison at a mark).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BudgetLine {
    /// e.g. "0.4 vs 0.1".
    pub label: String,
    pub points: Vec<Option<BudgetPoint>>,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BudgetEffects {
    /// e.g. "Mutation magnitudes σ".
    pub parameter: String,
    /// e.g. "grouped by robot, resolution".
    pub grouping: String,
    /// The marks' labels in order, e.g. "350", "final".
    pub marks: Vec<String>,
    pub confidence: f64,
    pub lines: Vec<BudgetLine>,
}

const WIDTH: u32 = 1000;
const HEIGHT: u32 = 520;
const HEADER: u32 = 70;
const LEGEND: u32 = 230;

impl BudgetEffects {
    /// The title and, beneath it, how to read the dots and bars.
    fn draw_header<DB: DrawingBackend>(&self, header: &DrawingArea<DB, Shift>) -> PlotResult {
        header.draw(&Text::new(
            format!("{}: Pareto delta d_ab over the budget", self.parameter),
            (20, 20),
            anchored(text(TITLE), HPos::Left, VPos::Center),
        ))?;
        header.draw(&Text::new(
            format!(
                "{}; dot: d_ab after that many evaluations, bar: {} % interval; filled: \
                 significant, hollow: not, grey: insufficient data; > 0: a tends to be better",
                self.grouping,
                (self.confidence * 1000.0).round() / 10.0
            ),
            (20, 48),
            anchored(text(SMALL).color(&GREY), HPos::Left, VPos::Center),
        ))?;
        Ok(())
    }

    /// The chart over `area` (marks across to `x1`, deltas up, showing 0) with the zero line.
    fn axes<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x1: f64,
    ) -> Result<Chart<'a, DB>, PlotError> {
        let (lo, hi) = self
            .lines
            .iter()
            .flat_map(|l| l.points.iter().flatten())
            .fold((0.0f64, 0.0f64), |(lo, hi), p| {
                (lo.min(p.low), hi.max(p.high))
            });
        let (y0, y1) = plot::padded(lo, hi, 0.1);
        let (y0, y1) = (y0.max(-1.05), y1.min(1.05));
        let mut chart = ChartBuilder::on(area)
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(-0.5..x1, y0..y1)?;
        let marks = self.marks.clone();
        chart
            .configure_mesh()
            .x_labels(self.marks.len().max(1))
            .x_label_formatter(&|x| {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 {
                    marks.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .y_label_formatter(&|v| plot::tick(*v))
            .x_desc("evaluations")
            .y_desc("d_ab")
            .label_style(text(TICK))
            .axis_desc_style(text(LABEL))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(238, 238, 238))
            .draw()?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(-0.5, 0.0), (x1, 0.0)],
            BLACK.stroke_width(1),
        )))?;
        Ok(chart)
    }
}

/// Pair `i` of `k`: its line, each mark's bar and dot (shifted beside the others'), its legend row.
fn draw_pair<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    legend: &DrawingArea<DB, Shift>,
    (i, k): (usize, f64),
    line: &BudgetLine,
) -> PlotResult {
    let colour = plot::value_colour(i);
    // Pairs side by side around each mark, so their bars do not hide each other.
    let offset = (i as f64 - (k - 1.0) / 2.0) * (0.5 / k);
    let path: Vec<(f64, f64)> = line
        .points
        .iter()
        .enumerate()
        .filter_map(|(m, p)| p.as_ref().map(|p| (m as f64 + offset, p.delta)))
        .collect();
    chart.draw_series(std::iter::once(PathElement::new(
        path,
        colour.stroke_width(1),
    )))?;
    for (m, p) in line.points.iter().enumerate() {
        let Some(p) = p else { continue };
        let x = m as f64 + offset;
        let c = if p.insufficient_data { GREY } else { colour };
        chart.draw_series([PathElement::new(
            vec![(x, p.low), (x, p.high)],
            c.stroke_width(2),
        )])?;
        let style = if p.significant {
            c.filled()
        } else {
            c.stroke_width(2)
        };
        chart.draw_series(std::iter::once(Circle::new((x, p.delta), 5, style)))?;
    }
    legend.draw(&PathElement::new(
        vec![(10, 30 + 22 * i as i32), (34, 30 + 22 * i as i32)],
        colour.stroke_width(3),
    ))?;
    legend.draw(&Text::new(
        line.label.clone(),
        (42, 30 + 22 * i as i32),
        anchored(text(TICK), HPos::Left, VPos::Center),
    ))?;
    Ok(())
}

impl Plot for BudgetEffects {
    fn size(&self) -> (u32, u32) {
        // Tall enough for one legend row per pair.
        let legend = 22 * self.lines.len() as u32 + HEADER + 40;
        (WIDTH, HEIGHT.max(legend))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult {
        let (header, body) = root.split_vertically(HEADER);
        self.draw_header(&header)?;
        let (plot_area, legend) = body.split_horizontally(WIDTH - LEGEND);
        let x1 = self.marks.len().max(1) as f64 - 0.5;
        let mut chart = self.axes(&plot_area, x1)?;
        let k = self.lines.len().max(1) as f64;
        for (i, line) in self.lines.iter().enumerate() {
            draw_pair(&mut chart, &legend, (i, k), line)?;
        }
        Ok(())
    }
}
