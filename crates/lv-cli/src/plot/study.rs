//! A study's figures: for a sweep (`sweep.csv`) the paper's Fig. 5 (insertion-altitude
//! change against each parameter's change, one panel each, the injection accuracy band
//! shaded) and a tornado chart; for a Monte Carlo (`mc.csv`) histograms of insertion
//! altitude, velocity and inclination with the accuracy limits, and perigee against
//! apogee.

use super::{colour, draw_legend, padded_range, text, Drawn, Figure};
use crate::output::StudyTable;
use anyhow::Result;
use lv_core::mission::Target;
use lv_core::model::short_number;
use lv_core::params::{field_unit, Parameter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One parameter's cases of a sweep: (change, insertion-altitude change in km) sorted by
/// change; cases without insertion left out.
pub struct SweepCurve {
    /// Parameter name or key path.
    pub param: String,
    /// Unit of the change.
    pub unit: String,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

impl SweepCurve {
    /// The lowest and highest insertion-altitude change, km, the nominal's zero included.
    pub fn altitude_range(&self) -> (f64, f64) {
        self.points
            .iter()
            .fold((0.0_f64, 0.0_f64), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)))
    }
}

/// The curves of `sweep.csv`, in the file's order of parameters.
pub fn sweep_curves(path: &Path) -> Result<Vec<SweepCurve>> {
    let t = StudyTable::read(path)?;
    let (param, delta, d_alt) = (
        t.texts("param")?,
        t.numbers("delta")?,
        t.numbers("d_alt_geodetic_m")?,
    );
    let mut curves: Vec<SweepCurve> = Vec::new();
    for k in 0..param.len() {
        if param[k] == "nominal" {
            continue;
        }
        let curve = match curves.iter_mut().position(|c| c.param == param[k]) {
            Some(i) => &mut curves[i],
            None => {
                let unit = match Parameter::parse(param[k]) {
                    Ok(Parameter::Named(n)) => n.unit().to_string(),
                    _ => field_unit(param[k]).to_string(),
                };
                curves.push(SweepCurve {
                    param: param[k].to_string(),
                    unit,
                    points: Vec::new(),
                });
                curves.last_mut().expect("just pushed")
            }
        };
        if let (Some(x), Some(y)) = (delta[k], d_alt[k]) {
            curve.points.push((x, y / 1e3));
        }
    }
    for c in &mut curves {
        c.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    Ok(curves)
}

/// Fig. 5: one panel per parameter.
pub struct SweepPanels<'a> {
    /// The curves.
    pub curves: &'a [SweepCurve],
    /// The altitude accuracy limit, km (the shaded band), when the mission has a target.
    pub band_km: Option<f64>,
}

impl SweepPanels<'_> {
    fn grid(&self) -> (usize, usize) {
        let n = self.curves.len().max(1);
        let cols = if n > 6 { 4 } else { n.min(3) };
        (n.div_ceil(cols), cols)
    }
}

impl Figure for SweepPanels<'_> {
    fn stem(&self) -> &str {
        "sweep_altitude"
    }

    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        (320 * cols as u32, 60 + 280 * rows as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        root.fill(&WHITE).map_err(text)?;
        let title = match self.band_km {
            Some(b) => format!(
                "Insertion-altitude change per parameter (paper Fig. 5); grey: within ±{b:.1} km"
            ),
            None => "Insertion-altitude change per parameter (paper Fig. 5)".to_string(),
        };
        let root = root.titled(&title, ("sans-serif", 20)).map_err(text)?;
        let areas = root.split_evenly(self.grid());
        for (area, curve) in areas.iter().zip(self.curves) {
            let x_range = padded_range(curve.points.iter().map(|p| p.0), 1e-9);
            let band = self.band_km.unwrap_or(0.0);
            let y_range = padded_range(curve.points.iter().map(|p| p.1).chain([-band, band]), 1e-6);
            let mut chart = ChartBuilder::on(area)
                .caption(&curve.param, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(58)
                .build_cartesian_2d(x_range.clone(), y_range)
                .map_err(text)?;
            chart
                .configure_mesh()
                .x_desc(format!("change ({})", curve.unit))
                .y_desc("Δ altitude (km)")
                .label_style(("sans-serif", 12))
                .x_labels(5)
                .y_labels(5)
                .bold_line_style(RGBColor(225, 225, 225))
                .light_line_style(TRANSPARENT)
                .draw()
                .map_err(text)?;
            if let Some(b) = self.band_km {
                chart
                    .draw_series([Rectangle::new(
                        [(x_range.start, -b), (x_range.end, b)],
                        RGBColor(215, 215, 215).filled(),
                    )])
                    .map_err(text)?;
            }
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    BLACK.stroke_width(2),
                ))
                .map_err(text)?;
            chart
                .draw_series(
                    curve
                        .points
                        .iter()
                        .map(|p| Circle::new(*p, 3, BLACK.filled())),
                )
                .map_err(text)?;
        }
        Ok(())
    }
}

/// The tornado chart: each parameter's range of insertion-altitude change over its
/// sweep, the widest on top.
pub struct Tornado<'a> {
    /// The curves.
    pub curves: &'a [SweepCurve],
}

impl Tornado<'_> {
    /// (parameter, lowest, highest change in km), widest first.
    pub fn bars(&self) -> Vec<(String, f64, f64)> {
        let mut bars: Vec<(String, f64, f64)> = self
            .curves
            .iter()
            .filter(|c| !c.points.is_empty())
            .map(|c| {
                let (lo, hi) = c.altitude_range();
                (c.param.clone(), lo, hi)
            })
            .collect();
        bars.sort_by(|a, b| (b.2 - b.1).total_cmp(&(a.2 - a.1)));
        bars
    }
}

impl Figure for Tornado<'_> {
    fn stem(&self) -> &str {
        "sweep_tornado"
    }

    fn size(&self) -> (u32, u32) {
        (900, 140 + 36 * self.curves.len() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        root.fill(&WHITE).map_err(text)?;
        let bars = self.bars();
        let n = bars.len().max(1) as i32;
        let x_range = padded_range(bars.iter().flat_map(|b| [b.1, b.2]), 1e-6);
        let names: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Range of insertion-altitude change over each parameter's sweep",
                ("sans-serif", 18),
            )
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(150)
            .build_cartesian_2d(x_range, (0..n - 1).into_segmented())
            .map_err(text)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc("Δ altitude (km)")
            .y_labels(n as usize)
            .y_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) => names
                    .get((n - 1 - *i) as usize)
                    .cloned()
                    .unwrap_or_default(),
                _ => String::new(),
            })
            .label_style(("sans-serif", 14))
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(text)?;
        chart
            .draw_series(bars.iter().enumerate().map(|(k, (_, lo, hi))| {
                let row = n - 1 - k as i32;
                Rectangle::new(
                    [
                        (*lo, SegmentValue::Exact(row)),
                        (*hi, SegmentValue::Exact(row + 1)),
                    ],
                    colour(1).mix(0.8).filled(),
                )
            }))
            .map_err(text)?;
        // White outlines part the bars; a line marks no change.
        chart
            .draw_series(bars.iter().enumerate().map(|(k, (_, lo, hi))| {
                let row = n - 1 - k as i32;
                Rectangle::new(
                    [
                        (*lo, SegmentValue::Exact(row)),
                        (*hi, SegmentValue::Exact(row + 1)),
                    ],
                    WHITE.stroke_width(4),
                )
            }))
            .map_err(text)?;
        chart
            .draw_series(LineSeries::new(
                [(0.0, SegmentValue::Exact(0)), (0.0, SegmentValue::Exact(n))],
                BLACK.stroke_width(1),
            ))
            .map_err(text)?;
        Ok(())
    }
}

/// Writes the sweep figures of `DIR/sweep.csv` into `DIR`.
pub fn write_sweep(dir: &Path, target: Option<&Target>) -> Result<Vec<PathBuf>> {
    let curves = sweep_curves(&dir.join("sweep.csv"))?;
    let mut written = Vec::new();
    written.extend(super::write_figure(
        dir,
        &SweepPanels {
            curves: &curves,
            band_km: target.map(|t| t.altitude_tolerance_m / 1e3),
        },
    )?);
    written.extend(super::write_figure(dir, &Tornado { curves: &curves })?);
    Ok(written)
}

/// The Monte Carlo samples (sample 0, the nominal, left out) that reached insertion.
pub struct Samples {
    /// Mean orbit altitude (semi-major axis less the equatorial radius), km.
    pub mean_alt_km: Vec<f64>,
    /// Inertial speed, m/s.
    pub v_mps: Vec<f64>,
    /// Inclination, deg.
    pub incl_deg: Vec<f64>,
    /// Perigee altitude, km.
    pub perigee_km: Vec<f64>,
    /// Apogee altitude, km.
    pub apogee_km: Vec<f64>,
}

impl Samples {
    /// Reads `mc.csv`.
    pub fn read(path: &Path) -> Result<Self> {
        let t = StudyTable::read(path)?;
        let sample = t.numbers("sample")?;
        let [alt, v, incl, perigee, apogee] = [
            "mean_alt_m",
            "v_inertial_mps",
            "inclination_deg",
            "perigee_alt_m",
            "apogee_alt_m",
        ]
        .map(|c| t.numbers(c));
        let (alt, v, incl, perigee, apogee) = (alt?, v?, incl?, perigee?, apogee?);
        let keep: Vec<usize> = (0..sample.len())
            .filter(|&i| sample[i] != Some(0.0) && alt[i].is_some())
            .collect();
        let pick = |c: &[Option<f64>], per_unit: f64| {
            keep.iter()
                .map(|&i| c[i].unwrap_or(f64::NAN) / per_unit)
                .collect()
        };
        Ok(Self {
            mean_alt_km: pick(&alt, 1e3),
            v_mps: pick(&v, 1.0),
            incl_deg: pick(&incl, 1.0),
            perigee_km: pick(&perigee, 1e3),
            apogee_km: pick(&apogee, 1e3),
        })
    }
}

/// Equal bins of `values`: (lower edge, upper edge, count).
pub fn histogram(values: &[f64], bins: usize) -> Vec<(f64, f64, usize)> {
    let r = padded_range(values.iter().copied(), 1e-9);
    let width = (r.end - r.start) / bins as f64;
    let mut counts = vec![0_usize; bins];
    for v in values.iter().filter(|v| v.is_finite()) {
        let k = (((v - r.start) / width) as usize).min(bins - 1);
        counts[k] += 1;
    }
    counts
        .into_iter()
        .enumerate()
        .map(|(k, c)| {
            let lo = r.start + k as f64 * width;
            (lo, lo + width, c)
        })
        .collect()
}

/// One histogram: the values, the axis label, and the target value with its accuracy
/// limit (none for the velocity).
type HistogramPanel<'a> = (&'a [f64], &'static str, Option<(f64, Option<f64>)>);

/// Histograms of altitude, velocity and inclination, limits marked.
pub struct McHistograms<'a> {
    /// The samples.
    pub samples: &'a Samples,
    /// The target and its accuracy limits.
    pub target: Option<&'a Target>,
}

impl Figure for McHistograms<'_> {
    fn stem(&self) -> &str {
        "mc_histograms"
    }

    fn size(&self) -> (u32, u32) {
        (1350, 480)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        root.fill(&WHITE).map_err(text)?;
        let root = root
            .titled(
                &format!(
                    "Monte Carlo: {} samples at insertion; dashed: target, solid: accuracy limits",
                    self.samples.mean_alt_km.len()
                ),
                ("sans-serif", 18),
            )
            .map_err(text)?;
        let areas = root.split_evenly((1, 3));
        let t = self.target;
        let panels: [HistogramPanel; 3] = [
            (
                &self.samples.mean_alt_km,
                "mean orbit altitude, above R_eq (km)",
                t.map(|t| (t.mean_altitude_m / 1e3, Some(t.altitude_tolerance_m / 1e3))),
            ),
            (
                &self.samples.v_mps,
                "inertial velocity (m/s)",
                t.map(|t| (t.velocity_mps, None)),
            ),
            (
                &self.samples.incl_deg,
                "inclination (deg)",
                t.map(|t| {
                    (
                        t.inclination_rad.to_degrees(),
                        Some(t.inclination_tolerance_rad.to_degrees()),
                    )
                }),
            ),
        ];
        for (area, (values, label, limits)) in areas.iter().zip(panels) {
            let bins = histogram(values, 30);
            let top = bins.iter().map(|b| b.2).max().unwrap_or(1).max(1) as f64 * 1.1;
            let x_range = padded_range(bins.iter().flat_map(|b| [b.0, b.1]), 1e-9);
            // Limits outside the samples' range are named, not drawn: drawing them would
            // squeeze the distribution into a spike.
            let outside: Vec<String> = limits
                .and_then(|(value, tolerance)| tolerance.map(|d| (value, d)))
                .filter(|(value, d)| {
                    !(x_range.contains(&(value - d)) || x_range.contains(&(value + d)))
                })
                .map(|(_, d)| vec![format!("limits ±{} beyond the range", short_number(d))])
                .unwrap_or_default();
            let mut chart = ChartBuilder::on(area)
                .caption(outside.join(""), ("sans-serif", 14))
                .margin(10)
                .x_label_area_size(44)
                .y_label_area_size(56)
                .build_cartesian_2d(x_range.clone(), 0.0..top)
                .map_err(text)?;
            chart
                .configure_mesh()
                .x_desc(label)
                .y_desc("samples")
                .y_label_formatter(&|v| format!("{v:.0}"))
                .x_labels(5)
                .label_style(("sans-serif", 13))
                .bold_line_style(RGBColor(225, 225, 225))
                .light_line_style(TRANSPARENT)
                .draw()
                .map_err(text)?;
            chart
                .draw_series(bins.iter().map(|(lo, hi, c)| {
                    Rectangle::new(
                        [(*lo, 0.0), (*hi, *c as f64)],
                        RGBColor(150, 150, 150).filled(),
                    )
                }))
                .map_err(text)?;
            if let Some((value, tolerance)) = limits {
                let vertical = |x: f64| [(x, 0.0), (x, top)];
                if x_range.contains(&value) {
                    chart
                        .draw_series(DashedLineSeries::new(
                            vertical(value),
                            6,
                            4,
                            BLACK.stroke_width(2),
                        ))
                        .map_err(text)?;
                }
                for x in tolerance.into_iter().flat_map(|d| [value - d, value + d]) {
                    if x_range.contains(&x) {
                        chart
                            .draw_series(LineSeries::new(vertical(x), BLACK.stroke_width(2)))
                            .map_err(text)?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// Perigee against apogee altitude of every sample.
pub struct PerigeeApogee<'a> {
    /// The samples.
    pub samples: &'a Samples,
}

impl Figure for PerigeeApogee<'_> {
    fn stem(&self) -> &str {
        "mc_perigee_apogee"
    }

    fn size(&self) -> (u32, u32) {
        (800, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        root.fill(&WHITE).map_err(text)?;
        let s = self.samples;
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Monte Carlo: perigee against apogee altitude (above the equatorial radius)",
                ("sans-serif", 17),
            )
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(
                padded_range(s.apogee_km.iter().copied(), 1e-6),
                padded_range(s.perigee_km.iter().copied(), 1e-6),
            )
            .map_err(text)?;
        chart
            .configure_mesh()
            .x_desc("apogee altitude (km)")
            .y_desc("perigee altitude (km)")
            .label_style(("sans-serif", 14))
            .bold_line_style(RGBColor(225, 225, 225))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(text)?;
        // Circular orbits lie on the diagonal.
        let (x, y) = (chart.x_range(), chart.y_range());
        let (lo, hi) = (x.start.max(y.start), x.end.min(y.end));
        if lo < hi {
            chart
                .draw_series(DashedLineSeries::new(
                    [(lo, lo), (hi, hi)],
                    6,
                    4,
                    RGBColor(120, 120, 120).stroke_width(1),
                ))
                .map_err(text)?
                .label("circular (perigee = apogee)")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(120, 120, 120))
                });
        }
        chart
            .draw_series(
                s.apogee_km
                    .iter()
                    .zip(&s.perigee_km)
                    .map(|(a, p)| Circle::new((*a, *p), 3, BLACK.filled())),
            )
            .map_err(text)?
            .label("sample")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLACK.filled()));
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    }
}

/// Writes the Monte Carlo figures of `DIR/mc.csv` into `DIR`.
pub fn write_mc(dir: &Path, target: Option<&Target>) -> Result<Vec<PathBuf>> {
    let samples = Samples::read(&dir.join("mc.csv"))?;
    let mut written = Vec::new();
    written.extend(super::write_figure(
        dir,
        &McHistograms {
            samples: &samples,
            target,
        },
    )?);
    written.extend(super::write_figure(
        dir,
        &PerigeeApogee { samples: &samples },
    )?);
    let points = super::impacts::read_points(&dir.join("mc.csv"))?;
    if !points.is_empty() {
        // The ellipses come from mc_summary.json (none drawn without it).
        let summary = dir.join("mc_summary.json");
        let dispersions = if summary.is_file() {
            crate::output::read_json::<crate::output::mc_summary::McSummary>(&summary)?.impacts
        } else {
            Default::default()
        };
        written.extend(super::write_figure(
            dir,
            &super::impacts::ImpactMaps {
                points: &points,
                dispersions: &dispersions,
            },
        )?);
    }
    Ok(written)
}
