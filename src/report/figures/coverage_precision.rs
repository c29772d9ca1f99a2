//! Coverage–precision plots of one parameter, one panel per robot (the paper's Fig.
//! "Precision and coverage"): the mean trace of each parameter value's runs over the
//! evaluations with marks at the paper's evaluations 350, 1250 and 5000 (scaled to the
//! budget), the area dominated by at least half of the value's runs at the end (shaded;
//! [`crate::report::attainment`]) and light reliability isocurves P·C = const.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::Chart;
use crate::report::attainment::{Point, dominated_polygon};
use crate::report::plot::{
    self, GREY, LABEL, LIGHT_GREY, Plot, PlotError, PlotResult, SMALL, TICK, TITLE, anchored, text,
};

/// One parameter value's runs on one robot.
#[derive(Debug, Clone)]
pub struct CpGroup {
    pub colour_index: usize,
    /// Mean (coverage, precision) over the runs at each sampled evaluation; empty when
    /// no run folder of this group was found.
    pub trace: Vec<Point>,
    /// The mean trace at the three mark evaluations.
    pub marks: Option<[Point; 3]>,
    /// Corners of the median attainment surface of the final (coverage, precision).
    pub surface: Vec<Point>,
    pub runs: usize,
}

#[derive(Debug, Clone)]
pub struct CpPanel {
    pub robot: String,
    pub groups: Vec<CpGroup>,
}

#[derive(Debug, Clone)]
pub struct CoveragePrecision {
    /// e.g. "mutation magnitude σ".
    pub parameter: String,
    /// What the axes show: the paper's coverage and precision, or a table's two Pareto
    /// objectives.
    pub axes: CpAxes,
    /// Legend labels, by colour index.
    pub values: Vec<String>,
    /// The evaluations the marks stand for.
    pub marks: [u64; 3],
    pub panels: Vec<CpPanel>,
}

/// The axes' descriptions (x, then y) and whether reliability isocurves P·C are drawn
/// (they mean something only for the paper's coverage and precision).
#[derive(Debug, Clone)]
pub struct CpAxes {
    pub x: String,
    pub y: String,
    pub isocurves: bool,
}

impl CpAxes {
    /// The paper's axes: coverage C and precision P, with reliability isocurves.
    pub fn paper() -> CpAxes {
        CpAxes {
            x: "coverage C (filled cells / r²)".into(),
            y: "precision P (mean fitness of the elites)".into(),
            isocurves: true,
        }
    }

    /// The title's words for the two axes, e.g. "Coverage and precision".
    fn title(&self) -> String {
        if self.isocurves {
            "Coverage and precision".into()
        } else {
            let mut words = format!("{} and {}", self.x, self.y);
            if let Some(first) = words.get(..1) {
                words.replace_range(..1, &first.to_uppercase());
            }
            words
        }
    }
}

const WIDTH: u32 = 1200;
const PANEL_HEIGHT: u32 = 520;
/// The header's height with a legend of one row.
const HEADER: u32 = 96;
/// The legend's first row, and the distance between two rows (px).
const LEGEND_Y: i32 = 56;
const LEGEND_ROW: i32 = 26;

impl CoveragePrecision {
    fn columns(&self) -> usize {
        self.panels.len().clamp(1, 2)
    }

    /// Where each legend entry starts, the values' and then the marks': left to right,
    /// and on a new row where an entry would cross the figure's right edge (many values
    /// would otherwise run off it).
    fn legend_positions(&self) -> Vec<(i32, i32)> {
        let values = self
            .values
            .iter()
            .map(|v| 34 + (v.chars().count() as i32 * 10).max(24) + 26);
        let marks = self
            .marks
            .iter()
            .map(|e| 10 + mark_label(*e).chars().count() as i32 * 8 + 22);
        let (mut x, mut y) = (20, LEGEND_Y);
        let mut at = Vec::new();
        for (k, width) in values.chain(marks).enumerate() {
            let is_mark = k >= self.values.len();
            if k == self.values.len() {
                x += 20;
            }
            if x + width > WIDTH as i32 - 10 && k > 0 {
                // A mark is drawn around its x: it starts a row a little further in.
                (x, y) = (if is_mark { 26 } else { 20 }, y + LEGEND_ROW);
            }
            at.push((x, y));
            x += width;
        }
        at
    }

    /// The header's height: one row of legend more than the first, for each row it takes.
    fn header_height(&self) -> u32 {
        let last = self.legend_positions().last().map_or(LEGEND_Y, |p| p.1);
        HEADER + (last - LEGEND_Y) as u32
    }
}

/// A mark's legend label.
fn mark_label(evaluation: u64) -> String {
    format!("evaluation {evaluation}")
}

/// Draws the mark shape `k` (circle, triangle, square) at the pixel `(x, y)` of `area`.
fn mark<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    k: usize,
    (x, y): (i32, i32),
    colour: RGBColor,
) -> PlotResult {
    let fill = colour.filled();
    let edge = BLACK.stroke_width(1);
    match k {
        0 => {
            area.draw(&Circle::new((x, y), 5, fill))?;
            area.draw(&Circle::new((x, y), 5, edge))?;
        }
        1 => {
            // Triangles are always filled: the edge is a larger black one beneath.
            area.draw(&TriangleMarker::new((x, y - 1), 9, BLACK.filled()))?;
            area.draw(&TriangleMarker::new((x, y), 6, fill))?;
        }
        _ => {
            let corners = [(x - 5, y - 5), (x + 5, y + 5)];
            area.draw(&Rectangle::new(corners, fill))?;
            area.draw(&Rectangle::new(corners, edge))?;
        }
    }
    Ok(())
}

impl Plot for CoveragePrecision {
    fn size(&self) -> (u32, u32) {
        let rows = self.panels.len().div_ceil(self.columns()).max(1) as u32;
        (WIDTH, self.header_height() + rows * PANEL_HEIGHT)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult {
        let (header, body) = root.split_vertically(self.header_height());
        header.draw(&Text::new(
            format!("{} by {}", self.axes.title(), self.parameter),
            (20, 12),
            text(TITLE),
        ))?;
        // Legend: one swatch per value, then the marks, then the shading.
        let at = self.legend_positions();
        for (i, v) in self.values.iter().enumerate() {
            let (x, y) = at[i];
            let colour = plot::value_colour(i);
            header.draw(&PathElement::new(
                vec![(x, y), (x + 28, y)],
                colour.stroke_width(3),
            ))?;
            header.draw(&Rectangle::new(
                [(x + 6, y - 7), (x + 22, y + 7)],
                colour.mix(0.25).filled(),
            ))?;
            header.draw(&Text::new(
                v.clone(),
                (x + 34, y),
                anchored(text(LABEL), HPos::Left, VPos::Center),
            ))?;
        }
        for (k, e) in self.marks.iter().enumerate() {
            let (x, y) = at[self.values.len() + k];
            mark(&header, k, (x, y), RGBColor(255, 255, 255))?;
            header.draw(&Text::new(
                mark_label(*e),
                (x + 10, y),
                anchored(text(TICK), HPos::Left, VPos::Center),
            ))?;
        }
        let note_y = at.last().map_or(LEGEND_Y, |p| p.1) + LEGEND_ROW;
        let note = if self.axes.isocurves {
            "lines: mean of the runs; shaded: dominated by at least half of the runs at the \
             end; grey: reliability G = P·C"
        } else {
            "lines: mean of the runs; shaded: dominated by at least half of the runs at the end"
        };
        header.draw(&Text::new(
            note,
            (20, note_y),
            anchored(text(SMALL).color(&GREY), HPos::Left, VPos::Center),
        ))?;

        let columns = self.columns();
        let rows = self.panels.len().div_ceil(columns).max(1);
        for (panel, area) in self.panels.iter().zip(body.split_evenly((rows, columns))) {
            draw_panel(panel, &self.axes, &area)?;
        }
        Ok(())
    }
}

/// One robot's panel: axes, isocurves, dominated areas, then mean traces, then marks.
fn draw_panel<DB: DrawingBackend>(
    panel: &CpPanel,
    axes: &CpAxes,
    area: &DrawingArea<DB, Shift>,
) -> PlotResult {
    let (mut chart, (c_max, p_max)) = panel_axes(panel, axes, area)?;
    if axes.isocurves {
        draw_isocurves(&mut chart, c_max, p_max)?;
    }
    for g in &panel.groups {
        draw_dominated_area(&mut chart, g)?;
    }
    for g in &panel.groups {
        let colour = plot::value_colour(g.colour_index);
        if g.trace.len() > 1 {
            chart.draw_series(std::iter::once(PathElement::new(
                g.trace.clone(),
                colour.stroke_width(2),
            )))?;
        }
    }
    let (ax, ay) = area.get_base_pixel();
    for g in &panel.groups {
        if let Some(marks) = g.marks {
            for (k, m) in marks.iter().enumerate() {
                let (x, y) = chart.backend_coord(m);
                mark(
                    area,
                    k,
                    (x - ax, y - ay),
                    plot::value_colour(g.colour_index),
                )?;
            }
        }
    }
    Ok(())
}

/// The panel's chart from 0 to a little beyond every point, and those ends (coverage, precision).
fn panel_axes<'a, DB: DrawingBackend>(
    panel: &CpPanel,
    axes: &CpAxes,
    area: &'a DrawingArea<DB, Shift>,
) -> Result<(Chart<'a, DB>, (f64, f64)), PlotError> {
    let points = panel
        .groups
        .iter()
        .flat_map(|g| g.trace.iter().chain(&g.surface));
    let (cx, px) = points.fold((0.0f64, 0.0f64), |(cx, px), &(c, p)| (cx.max(c), px.max(p)));
    // Coverage ends at 1; another objective wherever its points end.
    let c_end = if axes.isocurves { 1.0 } else { f64::INFINITY };
    let c_max = if cx > 0.0 {
        (cx * 1.08).min(c_end)
    } else {
        1.0
    };
    let p_max = if px > 0.0 { px * 1.08 } else { 1.0 };
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.robot, text(LABEL + 2.0))
        .margin(12)
        .margin_right(24)
        .x_label_area_size(52)
        .y_label_area_size(72)
        .build_cartesian_2d(0.0..c_max, 0.0..p_max)?;
    chart
        .configure_mesh()
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| plot::tick(*v))
        .y_label_formatter(&|v| plot::tick(*v))
        .x_desc(axes.x.as_str())
        .y_desc(axes.y.as_str())
        .label_style(text(TICK))
        .axis_desc_style(text(LABEL))
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(240, 240, 240))
        .draw()?;
    Ok((chart, (c_max, p_max)))
}

/// Reliability isocurves G = P·C at nice levels, each labelled at the right edge.
fn draw_isocurves<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    c_max: f64,
    p_max: f64,
) -> PlotResult {
    let g_max = c_max * p_max;
    let g_step = plot::nice_step(g_max, 6);
    let mut level = g_step;
    while level < g_max * 0.999 {
        let c0 = level / p_max;
        let curve: Vec<(f64, f64)> = (0..=80)
            .map(|i| c0 * (c_max / c0).powf(f64::from(i) / 80.0))
            .map(|c| (c, level / c))
            .collect();
        chart.draw_series(std::iter::once(PathElement::new(
            curve,
            LIGHT_GREY.stroke_width(1),
        )))?;
        let at_edge = level / c_max;
        if at_edge > p_max * 0.04 {
            chart.draw_series(std::iter::once(Text::new(
                format!("G = {}", plot::tick(level)),
                (c_max * 0.99, at_edge),
                anchored(text(SMALL).color(&GREY), HPos::Right, VPos::Bottom),
            )))?;
        }
        level += g_step;
    }
    Ok(())
}

/// The area a group's median attainment surface dominates, shaded, with its staircase.
fn draw_dominated_area<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, g: &CpGroup) -> PlotResult {
    let colour = plot::value_colour(g.colour_index);
    let polygon = dominated_polygon(&g.surface, (0.0, 0.0));
    if !polygon.is_empty() {
        chart.draw_series(std::iter::once(Polygon::new(
            polygon.clone(),
            colour.mix(0.10).filled(),
        )))?;
        // The staircase itself, without the axes' edges.
        let stairs = polygon[1..polygon.len() - 1].to_vec();
        chart.draw_series(std::iter::once(PathElement::new(
            stairs,
            colour.mix(0.85).stroke_width(1),
        )))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(values: &[&str]) -> CoveragePrecision {
        CoveragePrecision {
            parameter: "operator".into(),
            axes: CpAxes::paper(),
            values: values.iter().map(ToString::to_string).collect(),
            marks: [88, 313, 1250],
            panels: Vec::new(),
        }
    }

    /// Five short values and the three marks fit on one row, as they always did; six
    /// longer ones (the emitters' study) take a second row, and the header grows by it,
    /// with every entry inside the figure.
    #[test]
    fn a_legend_too_wide_for_one_row_takes_another() {
        let five = figure(&["0.05", "0.1", "0.2", "0.4", "0.8"]);
        let rows = |f: &CoveragePrecision| {
            let mut ys: Vec<i32> = f.legend_positions().iter().map(|p| p.1).collect();
            ys.dedup();
            ys.len()
        };
        assert_eq!(rows(&five), 1);
        assert_eq!(five.header_height(), HEADER);
        let six = figure(&[
            "cma-me",
            "self-adaptive",
            "sigma-bandit",
            "sigma-mixture",
            "σ 0.05",
            "σ 0.4",
        ]);
        assert_eq!(rows(&six), 2);
        assert_eq!(six.header_height(), HEADER + LEGEND_ROW as u32);
        let at = six.legend_positions();
        // The last mark (its label is 15 characters) still ends inside the figure.
        let (x, _) = at[at.len() - 1];
        assert!(x + 10 + 15 * 8 <= WIDTH as i32, "{at:?}");
        let many: Vec<String> = (0..40).map(|i| format!("value {i:02}")).collect();
        let refs: Vec<&str> = many.iter().map(String::as_str).collect();
        let wide = figure(&refs);
        assert!(rows(&wide) > 4);
        for (x, _) in wide.legend_positions() {
            assert!((20..WIDTH as i32 - 100).contains(&x), "{x}");
        }
    }
}
