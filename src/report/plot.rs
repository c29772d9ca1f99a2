//! What every figure shares: the bundled font, colours, text sizes, and rendering one
//! drawing to both SVG and PNG. The figures themselves are in [`super::figures`].
//!
//! Text is laid out with DejaVu Sans, compiled in from `assets/fonts/` and registered with
//! plotters' `ab_glyph` renderer, so no system font library is involved; the SVG files
//! name the family `sans-serif` and viewers substitute their own.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::ReportError;
use crate::fsutil::write_atomically;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font as `sans-serif` (once per process).
pub(crate) fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        // Other styles fall back to this one.
        let registered = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
        assert!(
            registered.is_ok(),
            "the bundled DejaVu Sans is a valid TrueType font"
        );
    });
}

/// A drawing failed; the message is plotters' own.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct PlotError(pub String);

impl PlotError {
    pub fn other<E: std::fmt::Display>(e: E) -> PlotError {
        PlotError(e.to_string())
    }
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> PlotError {
        PlotError(e.to_string())
    }
}

pub(crate) type PlotResult = Result<(), PlotError>;

/// A figure that can draw itself on any plotters backend.
pub trait Plot {
    /// Size in pixels (also the SVG's size in user units).
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> PlotResult;
}

/// Draws `plot` into `dir/stem.svg` and `dir/stem.png`, each written atomically.
pub fn render<P: Plot>(plot: &P, dir: &Path, stem: &str) -> Result<(), ReportError> {
    register_font();
    let (w, h) = plot.size();
    let failed = |e: PlotError| ReportError::Plot {
        figure: stem.to_string(),
        message: e.0,
    };

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::from).map_err(failed)?;
        plot.draw(&root).map_err(failed)?;
        root.present().map_err(PlotError::from).map_err(failed)?;
    }
    write(&dir.join(format!("{stem}.svg")), svg.as_bytes())?;

    let mut pixels = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::from).map_err(failed)?;
        plot.draw(&root).map_err(failed)?;
        root.present().map_err(PlotError::from).map_err(failed)?;
    }
    let png = encode_png(&pixels, w, h).map_err(|e| failed(PlotError::other(e)))?;
    write(&dir.join(format!("{stem}.png")), &png)
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    write_atomically(path, bytes).map_err(|source| ReportError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// RGB pixels as a PNG file.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::High);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Colours of parameter values, in table order: the Okabe–Ito palette (distinguishable
/// with the common colour-vision deficiencies), darkest first.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(160, 140, 0),
];

/// The colour of the `i`-th value of a parameter.
pub(crate) fn value_colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

pub(crate) const GREY: RGBColor = RGBColor(120, 120, 120);
pub(crate) const LIGHT_GREY: RGBColor = RGBColor(205, 205, 205);
pub(crate) const EMPTY_CELL: RGBColor = RGBColor(232, 232, 232);

/// Font sizes in pixels.
pub(crate) const TITLE: f64 = 22.0;
pub(crate) const LABEL: f64 = 17.0;
pub(crate) const TICK: f64 = 14.0;
pub(crate) const SMALL: f64 = 12.5;

pub fn text(size: f64) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

/// `style` anchored at (h, v).
pub(crate) fn anchored(style: TextStyle<'_>, h: HPos, v: VPos) -> TextStyle<'_> {
    style.pos(Pos::new(h, v))
}

/// The viridis colour map (matplotlib's, sampled at nine stops), for fitness in [0, 1].
pub(crate) fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A "nice" step (1, 2 or 5 × 10^k) for about `count` ticks over `span`.
pub(crate) fn nice_step(span: f64, count: usize) -> f64 {
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let raw = span / count.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let fraction = raw / magnitude;
    let nice = if fraction <= 1.0 {
        1.0
    } else if fraction <= 2.0 {
        2.0
    } else if fraction <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * magnitude
}

/// A number for a tick label: at most four decimals, trailing zeros dropped, a real
/// minus sign, no "−0". Plotters chooses the tick positions, so the label cannot assume a
/// step.
pub(crate) fn tick(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".to_string()
    } else {
        s.replace('-', "−")
    }
}

/// The largest magnitude an axis shows: beyond it an axis has no useful ticks, and a
/// span of ±1e308 overflowed to infinity, on which the plotting looped for ever.
pub(crate) const MAX_AXIS: f64 = 1e15;

/// `[lo, hi]` padded by `pad` of its span, or a unit span around a single value; always
/// finite, within ±[`MAX_AXIS`] (points beyond are drawn off the chart).
pub(crate) fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.clamp(-MAX_AXIS, MAX_AXIS), hi.clamp(-MAX_AXIS, MAX_AXIS));
    if hi - lo < 1e-12 {
        let half = if lo.abs() > 1e-12 {
            lo.abs() * 0.1
        } else {
            0.5
        };
        return (lo - half, hi + half);
    }
    let d = (hi - lo) * pad;
    (lo - d, hi + d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_and_labels() {
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(7.0, 5), 2.0);
        assert_eq!(nice_step(0.03, 5), 0.01);
        assert_eq!(nice_step(0.02, 5), 0.005);
        assert_eq!(tick(0.2), "0.2");
        assert_eq!(tick(-0.0), "0");
        assert_eq!(tick(-0.00001), "0");
        assert_eq!(tick(-0.5), "−0.5");
        assert_eq!(tick(12.0), "12");
        assert_eq!(tick(0.30000000000000004), "0.3");
        assert_eq!(tick(2.5), "2.5");
    }

    #[test]
    fn viridis_ends() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }

    #[test]
    fn padding() {
        assert_eq!(padded(0.0, 1.0, 0.1), (-0.1, 1.1));
        assert_eq!(padded(2.0, 2.0, 0.1), (1.8, 2.2));
        assert_eq!(padded(0.0, 0.0, 0.1), (-0.5, 0.5));
        let (a, b) = padded(-1e308, 1e308, 0.1);
        assert!(a.is_finite() && b.is_finite() && a < b && b <= 1.2 * MAX_AXIS);
    }
}
