//! The final map of one run as a heat map: turn rate × forward speed, one square per cell
//! of the r × r grid, coloured by the elite's fitness, empty cells grey, with a colour bar.
//! Drawing records where the grid lies in the picture ([`ArchiveHeatMap::grid_pixels`]),
//! so the page can lay clickable cells over it.

use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use crate::report::data::ArchiveCell;
use crate::report::plot::{
    self, EMPTY_CELL, GREY, LABEL, Plot, PlotResult, SMALL, TICK, TITLE, anchored, text,
};

#[derive(Debug, Clone)]
pub(crate) struct ArchiveHeatMap {
    pub robot: String,
    pub title: String,
    pub subtitle: String,
    pub resolution: usize,
    pub turn_rate_extent: [f64; 2],
    pub forward_speed_extent: [f64; 2],
    pub cells: Vec<ArchiveCell>,
    /// The grid's pixel rectangle (left, top, right, bottom), set when drawn.
    pub grid_pixels: OnceLock<[i32; 4]>,
}

const WIDTH: u32 = 820;
const HEIGHT: u32 = 700;
const HEADER: u32 = 70;
const BAR: u32 = 130;

impl ArchiveHeatMap {
    /// Top of the colour scale: the best elite, or 1 for a map without fitness.
    fn fitness_max(&self) -> f64 {
        let max = self.cells.iter().map(|c| c.fitness).fold(0.0, f64::max);
        if max > 0.0 { max } else { 1.0 }
    }
}

impl ArchiveHeatMap {
    /// The map: a square per cell coloured by fitness up to `top`; records `grid_pixels`.
    fn draw_map<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, top: f64) -> PlotResult {
        let [t0, t1] = self.turn_rate_extent;
        let [f0, f1] = self.forward_speed_extent;
        let r = self.resolution.max(1);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(56)
            .y_label_area_size(76)
            .build_cartesian_2d(t0..t1, f0..f1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(7)
            .y_labels(7)
            .x_label_formatter(&|v| plot::tick(*v))
            .y_label_formatter(&|v| plot::tick(*v))
            .x_desc("turn rate b_T (rad/s)")
            .y_desc("forward speed b_F (m/s)")
            .label_style(text(TICK))
            .axis_desc_style(text(LABEL))
            .draw()?;
        let (left, grid_top) = chart.backend_coord(&(t0, f1));
        let (right, bottom) = chart.backend_coord(&(t1, f0));
        let _ = self.grid_pixels.set([left, grid_top, right, bottom]);
        let (dt, df) = ((t1 - t0) / r as f64, (f1 - f0) / r as f64);
        let corner = |i: usize, j: usize| (t0 + i as f64 * dt, f0 + j as f64 * df);
        let mut filled = vec![None; r * r];
        for c in &self.cells {
            if c.turn_index < r && c.forward_index < r {
                filled[c.turn_index * r + c.forward_index] = Some(c.fitness);
            }
        }
        for i in 0..r {
            for j in 0..r {
                let colour = match filled[i * r + j] {
                    Some(f) => plot::viridis(f / top),
                    None => EMPTY_CELL,
                };
                let (a, b) = (corner(i, j), corner(i + 1, j + 1));
                chart.draw_series([
                    Rectangle::new([a, b], colour.filled()),
                    Rectangle::new([a, b], WHITE.stroke_width(2)),
                ])?;
            }
        }
        Ok(())
    }
}

/// The colour bar from 0 to `top`, with its name and the empty cells' grey beneath it.
fn draw_colour_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    top: f64,
) -> PlotResult {
    let mut bar = ChartBuilder::on(area)
        .margin_top(12)
        .margin_right(10)
        .x_label_area_size(56)
        .right_y_label_area_size(58)
        .build_cartesian_2d(0.0..1.0, 0.0..top)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .x_labels(0)
        .y_labels(7)
        .y_label_formatter(&|v| plot::tick(*v))
        .label_style(text(TICK))
        .draw()?;
    let n = 120;
    bar.draw_series((0..n).map(|k| {
        let (a, b) = (
            top * f64::from(k) / f64::from(n),
            top * f64::from(k + 1) / f64::from(n),
        );
        Rectangle::new(
            [(0.25, a), (1.0, b)],
            plot::viridis((a + b) / 2.0 / top).filled(),
        )
    }))?;
    let (bx, by) = bar.backend_coord(&(0.25, 0.0));
    root.draw(&Text::new(
        "fitness f",
        (bx, by + 10),
        anchored(text(TICK), HPos::Left, VPos::Top),
    ))?;
    root.draw(&Rectangle::new(
        [(bx, by + 32), (bx + 14, by + 46)],
        EMPTY_CELL.filled(),
    ))?;
    root.draw(&Text::new(
        "empty",
        (bx + 20, by + 39),
        anchored(text(SMALL), HPos::Left, VPos::Center),
    ))?;
    Ok(())
}

impl Plot for ArchiveHeatMap {
    fn size(&self) -> (u32, u32) {
        (WIDTH, HEIGHT)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult {
        let (header, body) = root.split_vertically(HEADER);
        header.draw(&Text::new(self.title.clone(), (20, 10), text(TITLE)))?;
        header.draw(&Text::new(
            self.subtitle.clone(),
            (20, 48),
            anchored(text(SMALL).color(&GREY), HPos::Left, VPos::Center),
        ))?;
        let (map_area, bar_area) = body.split_horizontally(WIDTH - BAR);
        let top = self.fitness_max();
        self.draw_map(&map_area, top)?;
        draw_colour_bar(root, &bar_area, top)
    }
}
