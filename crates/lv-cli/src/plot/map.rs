//! Maps: the land drawn under a figure in longitude and latitude, from Natural Earth's
//! 1:110m coastline (public domain, naturalearthdata.com), reduced by
//! `scripts/make_coastline.py` to `data/coastline_110m.txt` (127 land outlines and one
//! enclosed sea, 5,165 points, 78 kB) and compiled in.
//!
//! A map's axes are scaled so that a kilometre is as long east as north at the middle
//! latitude (an equirectangular projection about it), and the land outlines are clipped to
//! the map's box before they are drawn (Sutherland–Hodgman against the four edges), so
//! that no fill spills over the axes.

use super::{text, Drawn};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;
use std::sync::OnceLock;

/// The coastline file, compiled in.
const COASTLINE: &str = include_str!("../../data/coastline_110m.txt");

/// Fill colour of the land.
pub const LAND: RGBColor = RGBColor(236, 232, 220);
/// Fill colour of a sea the land encloses (the figure's background).
pub const SEA: RGBColor = WHITE;
/// The coastline's colour.
pub const COAST_LINE: RGBColor = RGBColor(150, 140, 120);

/// One closed shore of the coastline file.
#[derive(Debug, Clone, PartialEq)]
pub struct Shore {
    /// Whether it encloses land (an outer shore) or a sea inside the land (the Caspian).
    pub land: bool,
    /// Its points, (longitude, latitude), deg, the first repeated at the end.
    pub ring: Vec<(f64, f64)>,
}

/// The shores, land outlines first where a sea lies inside them.
pub fn shores() -> &'static [Shore] {
    static SHORES: OnceLock<Vec<Shore>> = OnceLock::new();
    SHORES.get_or_init(|| {
        COASTLINE
            .lines()
            .filter(|l| !l.starts_with('#'))
            .filter_map(|l| {
                let (kind, points) = l.split_once(':')?;
                let ring = points
                    .split(';')
                    .filter_map(|p| {
                        let (x, y) = p.trim().split_once(' ')?;
                        Some((x.parse().ok()?, y.parse().ok()?))
                    })
                    .collect();
                Some(Shore {
                    land: kind == "land",
                    ring,
                })
            })
            .collect()
    })
}

/// The longitude and latitude ranges of a map of `points` (lon, lat, deg) on a plotting
/// area of `width_px` × `height_px`: the points' extent padded by 5 % and by at least
/// `min_span_deg`, then widened along one axis so that both axes have the same kilometres
/// per pixel at the middle latitude.
pub fn map_ranges(
    points: impl Iterator<Item = (f64, f64)>,
    min_span_deg: f64,
    (width_px, height_px): (f64, f64),
) -> (Range<f64>, Range<f64>) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !x0.is_finite() {
        return (-180.0..180.0, -90.0..90.0);
    }
    let (mx, my) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let cos_lat = my.to_radians().cos().max(0.05);
    // Spans in degrees of latitude (a degree of longitude is cos φ of one of latitude).
    let span_x = (1.1 * (x1 - x0)).max(min_span_deg) * cos_lat;
    let span_y = (1.1 * (y1 - y0)).max(min_span_deg);
    let per_px = (span_x / width_px).max(span_y / height_px);
    let (hx, hy) = (0.5 * per_px * width_px / cos_lat, 0.5 * per_px * height_px);
    let lat = ((my - hy).max(-90.0))..((my + hy).min(90.0));
    ((mx - hx)..(mx + hx), lat)
}

/// `ring` clipped to the box `x` × `y` (Sutherland–Hodgman): the part of the polygon
/// inside, as one ring (empty when none is).
pub fn clip_ring(ring: &[(f64, f64)], x: &Range<f64>, y: &Range<f64>) -> Vec<(f64, f64)> {
    type Inside = fn(&(f64, f64), f64) -> bool;
    let edges: [(Inside, f64, bool); 4] = [
        (|p, v| p.0 >= v, x.start, true),
        (|p, v| p.0 <= v, x.end, true),
        (|p, v| p.1 >= v, y.start, false),
        (|p, v| p.1 <= v, y.end, false),
    ];
    let mut out: Vec<(f64, f64)> = ring.to_vec();
    for (inside, v, vertical) in edges {
        let input = std::mem::take(&mut out);
        let Some(&last) = input.last() else { break };
        let cross = |a: (f64, f64), b: (f64, f64)| {
            if vertical {
                let t = (v - a.0) / (b.0 - a.0);
                (v, a.1 + t * (b.1 - a.1))
            } else {
                let t = (v - a.1) / (b.1 - a.1);
                (a.0 + t * (b.0 - a.0), v)
            }
        };
        let mut prev = last;
        for &p in &input {
            match (inside(&p, v), inside(&prev, v)) {
                (true, true) => out.push(p),
                (true, false) => {
                    out.push(cross(prev, p));
                    out.push(p);
                }
                (false, true) => out.push(cross(prev, p)),
                (false, false) => {}
            }
            prev = p;
        }
    }
    out
}

/// Draws the land inside `chart`'s box (clipped, filled, with its coastline), the seas it
/// encloses over it.
pub fn draw_land<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> Drawn {
    let (x, y) = (chart.x_range(), chart.y_range());
    let (land, seas): (Vec<&Shore>, Vec<&Shore>) = shores().iter().partition(|s| s.land);
    for shore in land.into_iter().chain(seas) {
        let clipped = clip_ring(&shore.ring, &x, &y);
        if clipped.len() < 3 {
            continue;
        }
        let fill = if shore.land { LAND } else { SEA };
        chart
            .draw_series([Polygon::new(clipped.clone(), fill.filled())])
            .map_err(text)?;
        let mut closed = clipped;
        closed.push(closed[0]);
        chart
            .draw_series([PathElement::new(closed, COAST_LINE.stroke_width(1))])
            .map_err(text)?;
    }
    Ok(())
}

/// Draws a map's background: the land, then the longitude and latitude grid and labels
/// (`label_px` high, at most `x_labels` longitude labels).
pub fn draw_map_background<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    label_px: u32,
    x_labels: usize,
) -> Drawn {
    draw_land(chart)?;
    chart
        .configure_mesh()
        .x_desc("longitude (deg)")
        .y_desc("latitude (deg)")
        .label_style(("sans-serif", label_px))
        .x_labels(x_labels)
        .bold_line_style(RGBColor(225, 225, 225).mix(0.6))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ring_is_clipped_to_the_box() {
        let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        let clipped = clip_ring(&square, &(0.0..2.0), &(0.0..2.0));
        let area = |r: &[(f64, f64)]| {
            0.5 * (0..r.len())
                .map(|i| {
                    let (a, b) = (r[i], r[(i + 1) % r.len()]);
                    a.0 * b.1 - b.0 * a.1
                })
                .sum::<f64>()
        };
        assert!((area(&clipped) - 1.0).abs() < 1e-12, "{clipped:?}");
        assert!(clip_ring(&square, &(5.0..6.0), &(5.0..6.0)).is_empty());
        assert_eq!(area(&clip_ring(&square, &(-9.0..9.0), &(-9.0..9.0))), 4.0);
    }

    #[test]
    fn the_coastline_is_natural_earths_outline_of_the_land() {
        let shores = shores();
        assert_eq!(shores.len(), 128);
        assert_eq!(shores.iter().filter(|s| !s.land).count(), 1, "the Caspian");
        let rings = || shores.iter().map(|s| &s.ring);
        assert_eq!(rings().map(Vec::len).sum::<usize>(), 5165);
        assert!(rings().all(|r| r.len() >= 4 && r[0] == r[r.len() - 1]));
        assert!(rings()
            .flatten()
            .all(|(x, y)| (-180.0..=180.0).contains(x) && (-90.0..=90.0).contains(y)));
    }

    #[test]
    fn a_map_has_as_many_kilometres_per_pixel_east_as_north() {
        let (x, y) = map_ranges(
            [(-121.0, 34.0), (-131.0, -4.0)].into_iter(),
            1.0,
            (800.0, 500.0),
        );
        let mid = 0.5 * (y.start + y.end);
        let east_per_px = (x.end - x.start) * mid.to_radians().cos() / 800.0;
        let north_per_px = (y.end - y.start) / 500.0;
        assert!((east_per_px - north_per_px).abs() < 1e-12 * north_per_px);
        assert!(x.start < -131.0 && x.end > -121.0 && y.start < -4.0 && y.end > 34.0);
    }
}
