//! The Monte Carlo's impact dispersions (`lvs mc --impacts`): one map per dropped body with
//! every sample's impact point, the nominal's, the mean, the 3σ covariance ellipse and the
//! 97 % containment region, on the coastline.

use super::{draw_legend, text, Drawn, Figure};
use crate::output::impact_dispersion::{bodies_of, BodyDispersion};
use crate::output::StudyTable;
use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// One body's impact points: (longitude, latitude), deg.
pub struct BodyPoints {
    /// The body.
    pub body: String,
    /// The nominal's impact point, when it came down.
    pub nominal: Option<(f64, f64)>,
    /// The samples' impact points.
    pub samples: Vec<(f64, f64)>,
}

/// Every body's impact points of `mc.csv`.
pub fn read_points(path: &Path) -> Result<Vec<BodyPoints>> {
    let t = StudyTable::read(path)?;
    let sample = t.numbers("sample")?;
    bodies_of(t.headers())
        .into_iter()
        .map(|body| {
            let column = |f: &str| lv_sens::record::impact_column(&body, f);
            let status = t.texts(&column("status"))?;
            let lat = t.numbers(&column("lat_deg"))?;
            let lon = t.numbers(&column("lon_deg"))?;
            let point = |i: usize| match (status[i], lon[i], lat[i]) {
                ("impact", Some(x), Some(y)) => Some((x, y)),
                _ => None,
            };
            let samples = (0..sample.len())
                .filter(|&i| sample[i] != Some(0.0))
                .filter_map(point)
                .collect();
            let nominal = (0..sample.len())
                .find(|&i| sample[i] == Some(0.0))
                .and_then(point);
            Ok(BodyPoints {
                body,
                nominal,
                samples,
            })
        })
        .collect()
}

/// The impact maps, two across.
pub struct ImpactMaps<'a> {
    /// The points per body.
    pub points: &'a [BodyPoints],
    /// The dispersions of `mc_summary.json`, by body.
    pub dispersions: &'a BTreeMap<String, BodyDispersion>,
}

/// The corner of the box `x` × `y` with the fewest of `points` near it (the legend's place).
fn emptiest_corner(
    points: &[(f64, f64)],
    x: &std::ops::Range<f64>,
    y: &std::ops::Range<f64>,
) -> SeriesLabelPosition {
    let (mx, my) = (0.5 * (x.start + x.end), 0.5 * (y.start + y.end));
    let count = |right: bool, up: bool| {
        points
            .iter()
            .filter(|(px, py)| (*px > mx) == right && (*py > my) == up)
            .count()
    };
    [
        (count(true, true), SeriesLabelPosition::UpperRight),
        (count(false, true), SeriesLabelPosition::UpperLeft),
        (count(true, false), SeriesLabelPosition::LowerRight),
        (count(false, false), SeriesLabelPosition::LowerLeft),
    ]
    .into_iter()
    .min_by_key(|(n, _)| *n)
    .map_or(SeriesLabelPosition::UpperRight, |(_, p)| p)
}

/// Panel size, pixels.
const PANEL: (u32, u32) = (560, 460);
const MARGIN: u32 = 10;
const X_LABELS: u32 = 40;
const Y_LABELS: u32 = 64;
const CAPTION: u32 = 30;

/// The samples' colour (light, so that the ellipses over them show).
const SAMPLE: RGBColor = RGBColor(150, 150, 150);

/// Colours of the ellipses: the 3σ and the 97 % region (drawn one pixel wide: a wider line
/// turns the ends of a thin ellipse into spikes).
const SIGMA_3: RGBColor = RGBColor(0, 90, 160);
const CONTAIN_97: RGBColor = RGBColor(213, 94, 0);

impl Figure for ImpactMaps<'_> {
    fn stem(&self) -> &str {
        "mc_impacts"
    }

    fn size(&self) -> (u32, u32) {
        let rows = self.points.len().div_ceil(2).max(1) as u32;
        (2 * PANEL.0, rows * PANEL.1 + 36)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        root.fill(&WHITE).map_err(text)?;
        let root = root
            .titled(
                "Monte Carlo impact points of the dropped bodies: 3σ ellipse and 97 % containment region",
                ("sans-serif", 18),
            )
            .map_err(text)?;
        let rows = self.points.len().div_ceil(2).max(1);
        let panels = root.split_evenly((rows, 2));
        for (b, area) in self.points.iter().zip(&panels) {
            self.panel(b, area)?;
        }
        Ok(())
    }
}

impl ImpactMaps<'_> {
    fn panel<DB: DrawingBackend>(&self, b: &BodyPoints, area: &DrawingArea<DB, Shift>) -> Drawn {
        let d = self.dispersions.get(&b.body);
        let outline = |name: &str| -> Vec<(f64, f64)> {
            d.and_then(|d| d.ellipses.get(name))
                .map(|e| {
                    e.outline_lat_lon_deg
                        .iter()
                        .map(|[la, lo]| (*lo, *la))
                        .collect()
                })
                .unwrap_or_default()
        };
        let (sigma3, contain97) = (outline("sigma_3"), outline("containment_97"));
        let everything = b
            .samples
            .iter()
            .chain(&sigma3)
            .chain(&contain97)
            .chain(b.nominal.iter())
            .copied();
        let plot = (
            f64::from(PANEL.0 - 2 * MARGIN - Y_LABELS),
            f64::from(PANEL.1 - 2 * MARGIN - X_LABELS - CAPTION),
        );
        let (x, y) = super::map::map_ranges(everything, 0.05, plot);
        let count = d.map_or(b.samples.len(), |d| d.impacts);
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{} ({count} impacts)", b.body), ("sans-serif", 16))
            .margin(MARGIN)
            .x_label_area_size(X_LABELS)
            .y_label_area_size(Y_LABELS)
            .build_cartesian_2d(x, y)
            .map_err(text)?;
        super::map::draw_map_background(&mut chart, 13, 6)?;
        chart
            .draw_series(
                b.samples
                    .iter()
                    .map(|p| Circle::new(*p, 2, SAMPLE.filled())),
            )
            .map_err(text)?
            .label("sample")
            .legend(|(x, y)| Circle::new((x + 10, y), 2, SAMPLE.filled()));
        for (ring, colour, label) in [
            (sigma3, SIGMA_3, "3σ ellipse"),
            (contain97, CONTAIN_97, "97 % of the samples"),
        ] {
            if ring.is_empty() {
                continue;
            }
            chart
                .draw_series(LineSeries::new(ring, colour.stroke_width(1)))
                .map_err(text)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        if let Some(p) = b.nominal {
            chart
                .draw_series([EmptyElement::at(p) + Circle::new((0, 0), 6, BLACK.stroke_width(2))])
                .map_err(text)?
                .label("nominal")
                .legend(|(x, y)| Circle::new((x + 10, y), 6, BLACK.stroke_width(2)));
        }
        if let Some([lat, lon]) = d.and_then(|d| d.mean_lat_lon_deg) {
            chart
                .draw_series([Cross::new(
                    (lon, lat),
                    6,
                    RGBColor(170, 0, 0).stroke_width(2),
                )])
                .map_err(text)?
                .label("mean")
                .legend(|(x, y)| Cross::new((x + 10, y), 6, RGBColor(170, 0, 0).stroke_width(2)));
        }
        let corner = emptiest_corner(&b.samples, &chart.x_range(), &chart.y_range());
        draw_legend(&mut chart, corner)
    }
}
