//! Box plots of final measures grouped by parameter value, one panel per measure, the
//! parameters side by side and separated by vertical lines (the paper's Fig. "Box plots":
//! one robot's coverage, reliability and precision; for a table of runs, its objectives).

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::Chart;
use crate::report::plot::{self, GREY, LABEL, Plot, PlotResult, TICK, TITLE, anchored, text};

/// The runs of one parameter value: its label, colour and final measures.
#[derive(Debug, Clone)]
pub struct BoxGroup {
    pub label: String,
    pub colour_index: usize,
    /// Each run's final measures, one list per panel ([`BoxPlots::panels`]).
    pub measures: Vec<Vec<f64>>,
}

/// The groups of one parameter, e.g. the five σ.
#[derive(Debug, Clone)]
pub struct BoxSection {
    pub title: String,
    pub groups: Vec<BoxGroup>,
}

#[derive(Debug, Clone)]
pub struct BoxPlots {
    /// The title above the panels.
    pub title: String,
    /// The panels' axis names, in the order of [`BoxGroup::measures`].
    pub panels: Vec<String>,
    pub sections: Vec<BoxSection>,
}

/// A sweep's panels: the paper's three measures.
pub(crate) const SWEEP_PANELS: [&str; 3] = ["coverage C", "reliability G = P·C", "precision P"];

/// Tukey's box: quartiles (linear interpolation between order statistics), whiskers to
/// the furthest runs within 1.5 IQR, the rest outliers.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tukey {
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub low_whisker: f64,
    pub high_whisker: f64,
    pub outliers: Vec<f64>,
}

impl Tukey {
    pub fn of(values: &[f64]) -> Option<Tukey> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let quantile = |q: f64| {
            let h = (v.len() - 1) as f64 * q;
            let (i, f) = (h.floor() as usize, h - h.floor());
            if i + 1 < v.len() {
                v[i] + (v[i + 1] - v[i]) * f
            } else {
                v[i]
            }
        };
        let (q1, median, q3) = (quantile(0.25), quantile(0.5), quantile(0.75));
        let reach = 1.5 * (q3 - q1);
        let inside = |x: &&f64| **x >= q1 - reach && **x <= q3 + reach;
        let low_whisker = *v.iter().find(inside).unwrap_or(&q1);
        let high_whisker = *v.iter().rev().find(inside).unwrap_or(&q3);
        let outliers = v.iter().copied().filter(|x| !inside(&x)).collect();
        Some(Tukey {
            q1,
            median,
            q3,
            low_whisker,
            high_whisker,
            outliers,
        })
    }
}

const WIDTH: u32 = 1200;
const PANEL_HEIGHT: u32 = 330;
const HEADER: u32 = 50;

/// Where a group's box stands: its section, its group in the section, and its x.
type Slot = (usize, usize, f64);

impl BoxPlots {
    /// Each group's slot (sections apart by one empty slot) and the x just past the last.
    fn slots(&self) -> (Vec<Slot>, f64) {
        let mut slots = Vec::new();
        let mut x = 0.0f64;
        for (s, section) in self.sections.iter().enumerate() {
            if s > 0 {
                x += 1.0;
            }
            for g in 0..section.groups.len() {
                slots.push((s, g, x));
                x += 1.0;
            }
        }
        (slots, x)
    }

    /// The panel of measure `m`: axes, separators, a labelled box per group, parameter names.
    fn draw_panel<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        panel: &DrawingArea<DB, Shift>,
        m: usize,
        slots: &[Slot],
        x_range: Range<f64>,
    ) -> PlotResult {
        let all = self
            .sections
            .iter()
            .flat_map(|s| &s.groups)
            .flat_map(|g| g.measures[m].iter().copied());
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        let (y0, y1) = plot::padded(lo, hi, 0.06);
        let mut chart = ChartBuilder::on(panel)
            .margin_left(15)
            .margin_right(25)
            .margin_top(10)
            .x_label_area_size(62)
            .y_label_area_size(80)
            .build_cartesian_2d(x_range, y0..y1)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_labels(6)
            .y_label_formatter(&|v| plot::tick(*v))
            .y_desc(&self.panels[m])
            .label_style(text(TICK))
            .axis_desc_style(text(LABEL))
            .light_line_style(WHITE)
            .bold_line_style(RGBColor(235, 235, 235))
            .draw()?;
        draw_separators(&mut chart, slots, (y0, y1))?;
        for &(s, g, x) in slots {
            let group = &self.sections[s].groups[g];
            if let Some(t) = Tukey::of(&group.measures[m]) {
                draw_box(&mut chart, &t, x, plot::value_colour(group.colour_index))?;
            }
            // Value labels beneath the axis, on the root's pixel grid.
            let (px, py) = chart.backend_coord(&(x, y0));
            root.draw(&Text::new(
                group.label.clone(),
                (px, py + 8),
                anchored(text(TICK), HPos::Center, VPos::Top),
            ))?;
        }
        self.draw_parameter_names(root, &chart, slots, y0)
    }

    /// Each parameter's name beneath the middle of its values.
    fn draw_parameter_names<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        chart: &Chart<'_, DB>,
        slots: &[Slot],
        y0: f64,
    ) -> PlotResult {
        for (s, section) in self.sections.iter().enumerate() {
            let xs: Vec<f64> = slots.iter().filter(|t| t.0 == s).map(|t| t.2).collect();
            let (Some(first), Some(last)) = (xs.first(), xs.last()) else {
                continue;
            };
            let (px, py) = chart.backend_coord(&((first + last) / 2.0, y0));
            root.draw(&Text::new(
                section.title.clone(),
                (px, py + 32),
                anchored(text(LABEL).color(&GREY), HPos::Center, VPos::Top),
            ))?;
        }
        Ok(())
    }
}

/// Grey vertical lines between the slots of two parameters, from `y0` to `y1`.
fn draw_separators<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    slots: &[Slot],
    (y0, y1): (f64, f64),
) -> PlotResult {
    for w in slots.windows(2) {
        if w[0].0 != w[1].0 {
            let sx = (w[0].2 + w[1].2) / 2.0;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(sx, y0), (sx, y1)],
                GREY.stroke_width(1),
            )))?;
        }
    }
    Ok(())
}

/// One Tukey box at `x`: whiskers with caps, the box in `colour`, median, outliers.
fn draw_box<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    t: &Tukey,
    x: f64,
    colour: RGBColor,
) -> PlotResult {
    let line = BLACK.mix(0.8).stroke_width(1);
    let half = 0.32;
    chart.draw_series([
        PathElement::new(vec![(x, t.q3), (x, t.high_whisker)], line),
        PathElement::new(vec![(x, t.q1), (x, t.low_whisker)], line),
        PathElement::new(
            vec![(x - 0.12, t.high_whisker), (x + 0.12, t.high_whisker)],
            line,
        ),
        PathElement::new(
            vec![(x - 0.12, t.low_whisker), (x + 0.12, t.low_whisker)],
            line,
        ),
    ])?;
    chart.draw_series([
        Rectangle::new(
            [(x - half, t.q1), (x + half, t.q3)],
            colour.mix(0.6).filled(),
        ),
        Rectangle::new([(x - half, t.q1), (x + half, t.q3)], line),
    ])?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x - half, t.median), (x + half, t.median)],
        BLACK.stroke_width(3),
    )))?;
    chart.draw_series(
        t.outliers
            .iter()
            .map(|&o| Circle::new((x, o), 3, BLACK.mix(0.7).stroke_width(1))),
    )?;
    Ok(())
}

impl Plot for BoxPlots {
    fn size(&self) -> (u32, u32) {
        (WIDTH, HEADER + self.panels.len() as u32 * PANEL_HEIGHT)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult {
        let (header, body) = root.split_vertically(HEADER);
        header.draw(&Text::new(self.title.clone(), (20, 16), text(TITLE)))?;
        let (slots, end) = self.slots();
        let x_range = -0.7..(end - 0.3).max(0.7);
        for (m, panel) in body.split_evenly((self.panels.len(), 1)).iter().enumerate() {
            self.draw_panel(root, panel, m, &slots, x_range.clone())?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tukey_box_of_a_hand_worked_sample() {
        // 1..=9 and an outlier at 30: quartiles 3.25, 5.5, 7.75 (linear interpolation),
        // IQR 4.5, fences −3.5 and 14.5.
        let mut v: Vec<f64> = (1..=9).map(f64::from).collect();
        v.push(30.0);
        let t = Tukey::of(&v).unwrap();
        assert_eq!((t.q1, t.median, t.q3), (3.25, 5.5, 7.75));
        assert_eq!((t.low_whisker, t.high_whisker), (1.0, 9.0));
        assert_eq!(t.outliers, [30.0]);
        assert!(Tukey::of(&[]).is_none());
        let one = Tukey::of(&[2.0]).unwrap();
        assert_eq!(
            (one.q1, one.median, one.q3, one.high_whisker),
            (2.0, 2.0, 2.0, 2.0)
        );
    }
}
