//! Figures drawn by lvs itself (plotters), each written as SVG and PNG from the same
//! drawing code: a flight's ([`flight`]), a sweep's and a Monte Carlo's ([`study`]).
//!
//! Every figure reads the files a command wrote (`trajectory.csv`, `summary.json`,
//! `sweep.csv`, `mc.csv`), so `lvs plot DIR` draws what `--plot` draws. Axis labels carry
//! units; stages differ by marker shape and grey level as well as by colour, so the
//! figures read in greyscale; the PNGs use the DejaVu Sans font compiled in, so the same
//! data give the same bytes on any machine.

pub mod flight;
pub mod impacts;
pub mod map;
pub mod study;

use crate::output::write_atomically;
use anyhow::{Context, Result};
use plotters::chart::SeriesAnno;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// Result of drawing (plotters' errors as text).
pub type Drawn = Result<(), String>;

/// A figure: its file stem, size in pixels, and how it is drawn on any backend.
pub trait Figure {
    /// File name without extension (`altitude` → `altitude.svg`, `altitude.png`).
    fn stem(&self) -> &str;
    /// Width and height, pixels.
    fn size(&self) -> (u32, u32) {
        (900, 600)
    }
    /// Draws the figure on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn;
}

/// Plotters' error as text.
pub fn text<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Registers the compiled-in font as plotters' `sans-serif` (once); every drawing, SVG
/// included, needs it for the text metrics.
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font, shipped by the dejavu crate.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Writes `figure` as `DIR/STEM.svg` and `DIR/STEM.png`; returns both paths.
pub fn write_figure(dir: &Path, figure: &impl Figure) -> Result<[PathBuf; 2]> {
    register_font();
    let (w, h) = figure.size();
    let name = figure.stem();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present().map_err(text))
            .map_err(|e| anyhow::anyhow!("drawing {name}.svg: {e}"))?;
    }
    let mut rgb = vec![0_u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        figure
            .draw(&root)
            .and_then(|()| root.present().map_err(text))
            .map_err(|e| anyhow::anyhow!("drawing {name}.png: {e}"))?;
    }
    let svg_path = dir.join(format!("{name}.svg"));
    let png_path = dir.join(format!("{name}.png"));
    write_atomically(&svg_path, |out| out.write_all(svg.as_bytes()))?;
    write_atomically(&png_path, |out| {
        let mut encoder = png::Encoder::new(out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Best);
        let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
        writer
            .write_image_data(&rgb)
            .map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    })
    .with_context(|| format!("writing {}", png_path.display()))?;
    Ok([svg_path, png_path])
}

/// Line colours of series `k`: black, blue, vermilion, grey — distinct in greyscale too.
pub fn colour(k: usize) -> RGBColor {
    const COLOURS: [RGBColor; 4] = [
        RGBColor(0, 0, 0),
        RGBColor(0, 90, 160),
        RGBColor(213, 94, 0),
        RGBColor(130, 130, 130),
    ];
    COLOURS[k % COLOURS.len()]
}

/// Draws the markers of series `k` (circle, triangle, square, cross) at `points`.
pub fn draw_markers<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    k: usize,
    points: &[(f64, f64)],
) -> Drawn {
    let c = colour(k);
    let fill = ShapeStyle::from(&c).filled();
    let at = points.iter().copied();
    match k % 4 {
        0 => chart
            .draw_series(at.map(|p| Circle::new(p, 4, fill)))
            .map(|_| ()),
        1 => chart
            .draw_series(at.map(|p| TriangleMarker::new(p, 5, fill)))
            .map(|_| ()),
        2 => chart
            .draw_series(at.map(|p| EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], fill)))
            .map(|_| ()),
        _ => chart
            .draw_series(at.map(|p| Cross::new(p, 4, c.stroke_width(2))))
            .map(|_| ()),
    }
    .map_err(text)
}

/// Labels series `k` in the legend: a short line with its marker.
pub fn add_legend<'a, DB: DrawingBackend + 'a>(
    series: &mut SeriesAnno<'a, DB>,
    k: usize,
    label: String,
) {
    let c = colour(k);
    let fill = ShapeStyle::from(&c).filled();
    let line = move |p: (i32, i32)| {
        EmptyElement::at(p) + PathElement::new(vec![(0, 0), (20, 0)], c.stroke_width(2))
    };
    let series = series.label(label);
    match k % 4 {
        0 => series.legend(move |p| line(p) + Circle::new((10, 0), 4, fill)),
        1 => series.legend(move |p| line(p) + TriangleMarker::new((10, 0), 5, fill)),
        2 => series.legend(move |p| line(p) + Rectangle::new([(6, -4), (14, 4)], fill)),
        _ => series.legend(move |p| line(p) + Cross::new((10, 0), 4, c.stroke_width(2))),
    };
}

/// Draws the legend of `chart`'s labelled series at `position`.
pub fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    position: SeriesLabelPosition,
) -> Drawn {
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(position)
        .draw()
        .map_err(text)
}

/// The smallest and largest finite values, widened by 5 % (and to a span of at least
/// `min_span`), for an axis.
pub fn padded_range(values: impl Iterator<Item = f64>, min_span: f64) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let span = (hi - lo).max(min_span);
    let mid = 0.5 * (lo + hi);
    (mid - 0.55 * span)..(mid + 0.55 * span)
}
