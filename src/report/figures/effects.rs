//! The effect-size interval plot (the paper's Fig. "Graphical representation"): one row
//! per column b of each effect-size table, one coloured line per row value a; the thin
//! line is the confidence interval of the delta, the thick one the central 50 % of the
//! bootstrap distribution, the tick the delta itself. A thin line that misses the zero
//! line is a significant difference, unless the comparison has insufficient data: then
//! its lines are grey and its label says so.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::Chart;
use crate::report::plot::{
    self, GREY, LABEL, Plot, PlotError, PlotResult, SMALL, TICK, TITLE, anchored, text,
};

/// δ_ab (or d_ab) of one pair with its intervals.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct IntervalLine {
    pub a: String,
    pub colour_index: usize,
    pub delta: f64,
    pub low: f64,
    pub high: f64,
    pub q25: f64,
    pub q75: f64,
    pub significant: bool,
    /// Too few runs to be significant (drawn grey, labelled).
    pub insufficient_data: bool,
}

/// The comparisons against one column value b.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct IntervalRow {
    pub b: String,
    pub lines: Vec<IntervalLine>,
}

/// One table: a parameter on one measure.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct IntervalSection {
    pub title: String,
    pub rows: Vec<IntervalRow>,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct EffectIntervals {
    /// e.g. "Pareto delta d_ab over (precision, coverage)".
    pub measure: String,
    /// e.g. "d_ab".
    pub symbol: String,
    /// Coverage of the thin intervals, e.g. 0.99.
    pub confidence: f64,
    pub sections: Vec<IntervalSection>,
}

const WIDTH: u32 = 1100;
const HEADER: u32 = 64;
const FOOTER: u32 = 66;
const LINE: f64 = 1.0;
const ROW_GAP: f64 = 0.7;
const SECTION_GAP: f64 = 1.6;
const UNIT_PX: f64 = 19.0;
const LABELS: u32 = 250;

impl EffectIntervals {
    /// Vertical layout in line units: (y of each line per section/row, section title y,
    /// total height).
    fn layout(&self) -> (Vec<Vec<Vec<f64>>>, Vec<f64>, f64) {
        let mut y = 0.0;
        let mut lines = Vec::new();
        let mut titles = Vec::new();
        for section in &self.sections {
            y += SECTION_GAP;
            titles.push(y - 0.55);
            let mut rows = Vec::new();
            for row in &section.rows {
                let ys: Vec<f64> = (0..row.lines.len())
                    .map(|i| y + LINE * (i as f64 + 0.5))
                    .collect();
                y += LINE * row.lines.len() as f64 + ROW_GAP;
                rows.push(ys);
            }
            lines.push(rows);
        }
        (lines, titles, y + 0.2)
    }
}

impl EffectIntervals {
    /// The title and, beneath it, how to read the lines.
    fn draw_header<DB: DrawingBackend>(&self, header: &DrawingArea<DB, Shift>) -> PlotResult {
        header.draw(&Text::new(
            format!("Effect sizes: {}", self.measure),
            (20, 10),
            text(TITLE),
        ))?;
        header.draw(&Text::new(
            format!(
                "row: b; colour and label: a; thin: {} % interval, thick: central 50 %, tick: \
                 {}; * the interval excludes 0; > 0 means a tends to be better",
                (self.confidence * 1000.0).round() / 10.0,
                self.symbol
            ),
            (20, 44),
            anchored(text(SMALL).color(&GREY), HPos::Left, VPos::Center),
        ))?;
        Ok(())
    }

    /// The deltas' axis range: every interval and 0, with a margin, within [−1.05, 1.05].
    fn delta_range(&self) -> (f64, f64) {
        let all = self
            .sections
            .iter()
            .flat_map(|s| &s.rows)
            .flat_map(|r| &r.lines);
        let (lo, hi) = all.fold((0.0f64, 0.0f64), |(lo, hi), l| {
            (lo.min(l.low).min(l.delta), hi.max(l.high).max(l.delta))
        });
        let (x0, x1) = plot::padded(lo, hi, 0.12);
        (x0.max(-1.05), x1.min(1.05))
    }

    /// The chart over `body` (deltas across, line units down to `total`) with the zero line.
    fn axes<'a, DB: DrawingBackend>(
        &self,
        body: &'a DrawingArea<DB, Shift>,
        (x0, x1): (f64, f64),
        total: f64,
    ) -> Result<Chart<'a, DB>, PlotError> {
        let mut chart = ChartBuilder::on(body)
            .margin_right(120)
            .margin_top(0)
            .x_label_area_size(FOOTER)
            .y_label_area_size(LABELS)
            .build_cartesian_2d(x0..x1, total..0.0)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_labels(10)
            .x_label_formatter(&|v| plot::tick(*v))
            .x_desc(self.symbol.clone())
            .label_style(text(TICK))
            .axis_desc_style(text(LABEL))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(238, 238, 238))
            .draw()?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (0.0, total)],
            BLACK.stroke_width(1),
        )))?;
        Ok(chart)
    }
}

/// One row (column value b): its label, a faint band behind its lines, and the lines.
fn draw_row<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'_, DB>,
    row: &IntervalRow,
    ys: &[f64],
    left: i32,
    (x0, x1): (f64, f64),
) -> PlotResult {
    let (first, last) = (ys[0], ys[ys.len() - 1]);
    let (_, py) = chart.backend_coord(&(x0, (first + last) / 2.0));
    root.draw(&Text::new(
        format!("b = {}", row.b),
        (left - 12, py),
        anchored(text(TICK), HPos::Right, VPos::Center),
    ))?;
    // A faint band behind each row keeps its lines together.
    chart.draw_series(std::iter::once(Rectangle::new(
        [(x0, first - 0.5 * LINE), (x1, last + 0.5 * LINE)],
        RGBColor(246, 246, 246).filled(),
    )))?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, first - 0.5 * LINE), (0.0, last + 0.5 * LINE)],
        BLACK.stroke_width(1),
    )))?;
    for (line, &y) in row.lines.iter().zip(ys) {
        draw_line(root, chart, line, y)?;
    }
    Ok(())
}

/// One pair's line at height `y`: interval, central half, the delta's tick and its label.
fn draw_line<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'_, DB>,
    line: &IntervalLine,
    y: f64,
) -> PlotResult {
    let colour = if line.insufficient_data {
        GREY
    } else {
        plot::value_colour(line.colour_index)
    };
    chart.draw_series([
        PathElement::new(vec![(line.low, y), (line.high, y)], colour.stroke_width(2)),
        PathElement::new(vec![(line.q25, y), (line.q75, y)], colour.stroke_width(8)),
    ])?;
    let (dx, dy) = chart.backend_coord(&(line.delta, y));
    root.draw(&PathElement::new(
        vec![(dx, dy - 6), (dx, dy + 6)],
        BLACK.stroke_width(2),
    ))?;
    let (hx, _) = chart.backend_coord(&(line.high, y));
    let label = if line.insufficient_data {
        format!("a = {} (insufficient data)", line.a)
    } else if line.significant {
        format!("a = {} *", line.a)
    } else {
        format!("a = {}", line.a)
    };
    root.draw(&Text::new(
        label,
        (hx + 6, dy),
        anchored(text(SMALL).color(&colour), HPos::Left, VPos::Center),
    ))?;
    Ok(())
}

impl Plot for EffectIntervals {
    fn size(&self) -> (u32, u32) {
        let (_, _, total) = self.layout();
        (WIDTH, HEADER + FOOTER + (total * UNIT_PX).ceil() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult {
        let (header, body) = root.split_vertically(HEADER);
        self.draw_header(&header)?;
        let (ys, titles, total) = self.layout();
        let (x0, x1) = self.delta_range();
        let mut chart = self.axes(&body, (x0, x1), total)?;
        let left = chart.backend_coord(&(x0, 0.0)).0;
        for ((section, rows), &title_y) in self.sections.iter().zip(&ys).zip(&titles) {
            let (_, py) = chart.backend_coord(&(x0, title_y));
            root.draw(&Text::new(
                section.title.clone(),
                (16, py),
                anchored(text(LABEL), HPos::Left, VPos::Center),
            ))?;
            for (row, lines) in section.rows.iter().zip(rows) {
                draw_row(root, &mut chart, row, lines, left, (x0, x1))?;
            }
        }
        Ok(())
    }
}
