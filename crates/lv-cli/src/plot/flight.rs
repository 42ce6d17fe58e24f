//! A flight's figures, from `trajectory.csv` and `summary.json`: altitude, velocity and
//! flight-path angle against time (the paper's Figs. 2–4), loads (dynamic pressure, Mach,
//! axial acceleration), aerodynamic loads (q·α, the total angle of attack and the wind),
//! attitude (angle of attack and TVC deflections, 6DOF), and the ground track. Each stage
//! is its own series; the events are grey vertical lines.

use super::{add_legend, colour, draw_legend, draw_markers, padded_range, text, Drawn, Figure};
use crate::output::{read_json, StudyTable};
use anyhow::Result;
use lv_core::dynamics::Dof;
use lv_sens::flight_output::FlightSummary;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Markers drawn on each stage's line (besides the line itself).
const MARKERS_PER_STAGE: usize = 8;

/// What the figures need of a flight.
pub struct FlightData {
    /// Time since lift-off, s, per row.
    pub t_s: Vec<f64>,
    /// Stage number per row.
    pub stage: Vec<i64>,
    /// Numeric trajectory columns by name.
    pub columns: BTreeMap<String, Vec<f64>>,
    /// Event names and times, s.
    pub events: Vec<(String, f64)>,
    /// Whether the flight was 6DOF (attitude figures make sense).
    pub six_dof: bool,
    /// Where the dropped bodies came down: name, latitude and longitude (deg), for the
    /// falls that reached the ground.
    pub impacts: Vec<(String, f64, f64)>,
}

impl FlightData {
    /// Reads `DIR/trajectory.csv` and `DIR/summary.json`.
    pub fn read(dir: &Path) -> Result<Self> {
        let table = StudyTable::read(&dir.join("trajectory.csv"))?;
        let mut columns: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for name in [
            "alt_geodetic_m",
            "v_inertial_mps",
            "gamma_inertial_deg",
            "qbar_pa",
            "mach",
            "axial_accel_g",
            "alpha_deg",
            "tvc_pitch_deg",
            "tvc_yaw_deg",
            "lat_deg",
            "lon_deg",
            "thrust_n",
        ] {
            let values = table.numbers(name)?;
            columns.insert(
                name.to_string(),
                values.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
            );
        }
        // The wind and aerodynamic-load columns (absent from files written before them:
        // then their figure is not drawn).
        let loads: Result<Vec<_>> = [
            "qalpha_pa_deg",
            "alpha_total_deg",
            "wind_north_mps",
            "wind_east_mps",
        ]
        .iter()
        .map(|name| table.numbers(name).map(|v| (*name, v)))
        .collect();
        if let Ok(loads) = loads {
            for (name, values) in loads {
                columns.insert(
                    name.to_string(),
                    values.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
                );
            }
            let speed = columns["wind_north_mps"]
                .iter()
                .zip(&columns["wind_east_mps"])
                .map(|(n, e)| n.hypot(*e))
                .collect();
            columns.insert("wind_speed_mps".into(), speed);
        }
        // A finned vehicle's deflections (its figure drawn only then), and the IIP track.
        let fins: Result<Vec<_>> = ["fin_pitch_deg", "fin_yaw_deg", "fin_roll_deg"]
            .iter()
            .map(|name| table.numbers(name).map(|v| (*name, v)))
            .collect();
        let iip: Result<Vec<_>> = ["iip_lat_deg", "iip_lon_deg"]
            .iter()
            .map(|name| table.numbers(name).map(|v| (*name, v)))
            .collect();
        for (name, values) in fins.into_iter().flatten().chain(iip.into_iter().flatten()) {
            columns.insert(
                name.to_string(),
                values.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
            );
        }
        let t_s = table
            .numbers("t_s")?
            .iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect();
        let stage = table
            .numbers("stage")?
            .iter()
            .map(|v| v.unwrap_or(0.0) as i64)
            .collect();
        let summary: FlightSummary = read_json(&dir.join("summary.json"))?;
        let impacts = summary
            .impacts
            .iter()
            .filter(|f| f.status == "impact")
            .map(|f| (f.body.clone(), f.lat_deg, f.lon_deg))
            .collect();
        let events = summary
            .events
            .into_iter()
            .map(|e| (e.name, e.t_s))
            .collect();
        Ok(Self {
            t_s,
            stage,
            columns,
            events,
            six_dof: summary.dof == Dof::Six,
            impacts,
        })
    }

    /// The stages flown, in order.
    fn stages(&self) -> Vec<i64> {
        let mut s: Vec<i64> = Vec::new();
        for &k in &self.stage {
            if !s.contains(&k) {
                s.push(k);
            }
        }
        s
    }

    /// The rows of `stage` as `(x, y)` points, `y` divided by `per_unit`, in runs of
    /// powered flight (thrust > 0: `true`) and coast; each run after the first begins with
    /// the last point of the one before, so that the line is unbroken.
    pub fn runs(
        &self,
        x: &[f64],
        column: &str,
        per_unit: f64,
        stage: i64,
    ) -> Vec<(bool, Vec<(f64, f64)>)> {
        let y = &self.columns[column];
        let thrust = &self.columns["thrust_n"];
        let mut runs: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
        for i in 0..self.t_s.len() {
            if self.stage[i] != stage || !(x[i].is_finite() && y[i].is_finite()) {
                continue;
            }
            let p = (x[i], y[i] / per_unit);
            let powered = thrust[i] > 0.0;
            match runs.last_mut() {
                Some((kind, points)) if *kind == powered => points.push(p),
                last => {
                    let joint = last.and_then(|(_, points)| points.last().copied());
                    runs.push((powered, joint.into_iter().chain([p]).collect()));
                }
            }
        }
        runs
    }
}

/// Colour of unpowered flight (every stage's coast), drawn as a wide pale band.
const COAST: RGBColor = RGBColor(195, 195, 195);

/// Draws one stage's line: its powered runs in the stage's colour with a few markers (one
/// polyline each, in the file's row order), its coasts as a pale band; and the legend
/// entries (the coast's once per chart, tracked by `coast_labelled`).
fn stage_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    k: usize,
    stage: i64,
    runs: &[(bool, Vec<(f64, f64)>)],
    coast_labelled: &mut bool,
) -> Drawn {
    let mut labelled = false;
    for (powered, points) in runs {
        if !*powered {
            let series = chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    COAST.stroke_width(4),
                ))
                .map_err(text)?;
            if !*coast_labelled {
                series.label("coast (no thrust)").legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], COAST.stroke_width(4))
                });
                *coast_labelled = true;
            }
            continue;
        }
        let series = chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour(k).stroke_width(2),
            ))
            .map_err(text)?;
        if !labelled {
            add_legend(series, k, format!("stage {stage} burn"));
            labelled = true;
        }
        let every = (points.len() / MARKERS_PER_STAGE).max(1);
        let marks: Vec<(f64, f64)> = points.iter().step_by(every).copied().collect();
        draw_markers(chart, k, &marks)?;
    }
    Ok(())
}

/// One panel of a time figure: a trajectory column against time.
pub struct Panel {
    /// Column of `trajectory.csv`.
    pub column: &'static str,
    /// Divisor from the column's unit to the axis's (1000 for m → km).
    pub per_unit: f64,
    /// Axis label, with its unit.
    pub label: &'static str,
}

/// Columns against time, one panel each, every stage a series.
pub struct TimeFigure<'a> {
    /// File stem.
    pub stem: &'static str,
    /// Caption.
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Where the stage key goes in the first panel.
    pub legend: SeriesLabelPosition,
    /// The flight.
    pub data: &'a FlightData,
}

impl Figure for TimeFigure<'_> {
    fn stem(&self) -> &str {
        self.stem
    }

    fn size(&self) -> (u32, u32) {
        (900, 120 + 360 * self.panels.len() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        root.fill(&WHITE).map_err(text)?;
        let root = root.titled(&self.title, ("sans-serif", 22)).map_err(text)?;
        let areas = root.split_evenly((self.panels.len(), 1));
        let d = self.data;
        let t_range = padded_range(d.t_s.iter().copied(), 1.0);
        // The stage key is the same in every panel: drawn in the first only.
        let mut first = true;
        for (area, panel) in areas.iter().zip(&self.panels) {
            let y_range = padded_range(
                d.columns[panel.column].iter().map(|v| v / panel.per_unit),
                1e-9,
            );
            let mut chart = ChartBuilder::on(area)
                .margin(14)
                .x_label_area_size(44)
                .y_label_area_size(76)
                .build_cartesian_2d(t_range.clone(), y_range.clone())
                .map_err(text)?;
            chart
                .configure_mesh()
                .x_desc("time since lift-off (s)")
                .y_desc(panel.label)
                .label_style(("sans-serif", 15))
                .bold_line_style(RGBColor(225, 225, 225))
                .light_line_style(TRANSPARENT)
                .draw()
                .map_err(text)?;
            for (_, t) in &d.events {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(*t, y_range.start), (*t, y_range.end)],
                        5,
                        5,
                        RGBColor(150, 150, 150).stroke_width(1),
                    ))
                    .map_err(text)?;
            }
            let mut coast_labelled = false;
            for (k, stage) in d.stages().into_iter().enumerate() {
                let runs = d.runs(&d.t_s, panel.column, panel.per_unit, stage);
                stage_series(&mut chart, k, stage, &runs, &mut coast_labelled)?;
            }
            if first {
                draw_legend(&mut chart, self.legend.clone())?;
            }
            first = false;
        }
        Ok(())
    }
}

/// Latitude against longitude on a map: every stage a series, lift-off and the last point
/// marked, the instantaneous impact point's track, and where the dropped bodies came down.
pub struct GroundTrack<'a> {
    /// The flight.
    pub data: &'a FlightData,
}

/// Margins of the ground track: around the figure, left of the plot (latitude labels),
/// below it (longitude labels) and the caption's height, pixels.
const MAP_MARGIN: u32 = 14;
const MAP_Y_LABELS: u32 = 70;
const MAP_X_LABELS: u32 = 44;
const MAP_CAPTION: u32 = 40;

/// The IIP track's colour.
const IIP: RGBColor = RGBColor(0, 150, 115);

impl GroundTrack<'_> {
    /// The map's longitude and latitude ranges: the track, its IIP track while the IIP is
    /// within the track's neighbourhood, and the impact points.
    pub fn ranges(&self) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
        let d = self.data;
        let track = d.columns["lon_deg"]
            .iter()
            .copied()
            .zip(d.columns["lat_deg"].iter().copied());
        let impacts = d.impacts.iter().map(|(_, lat, lon)| (*lon, *lat));
        let (w, h) = self.size();
        let plot_w = w - 2 * MAP_MARGIN - MAP_Y_LABELS;
        let plot_h = h - 2 * MAP_MARGIN - MAP_X_LABELS - MAP_CAPTION;
        super::map::map_ranges(
            track.chain(impacts),
            1.0,
            (f64::from(plot_w), f64::from(plot_h)),
        )
    }
}

impl Figure for GroundTrack<'_> {
    fn stem(&self) -> &str {
        "ground_track"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn {
        root.fill(&WHITE).map_err(text)?;
        let d = self.data;
        let lon = &d.columns["lon_deg"];
        let lat = &d.columns["lat_deg"];
        let (x, y) = self.ranges();
        let root = root
            .titled(
                "Ground track, IIP track and impact points (WGS-84 geodetic; Natural Earth 1:110m coast)",
                ("sans-serif", 18),
            )
            .map_err(text)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(MAP_MARGIN)
            .x_label_area_size(MAP_X_LABELS)
            .y_label_area_size(MAP_Y_LABELS)
            .build_cartesian_2d(x, y)
            .map_err(text)?;
        super::map::draw_map_background(&mut chart, 15, 10)?;
        if let (Some(ilat), Some(ilon)) =
            (d.columns.get("iip_lat_deg"), d.columns.get("iip_lon_deg"))
        {
            let (xr, yr) = (chart.x_range(), chart.y_range());
            let mut labelled = false;
            for run in iip_runs(ilon, ilat, &xr, &yr) {
                let series = chart
                    .draw_series(LineSeries::new(run, IIP.stroke_width(1)))
                    .map_err(text)?;
                if !labelled {
                    series.label("instantaneous impact point").legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], IIP.stroke_width(1))
                    });
                    labelled = true;
                }
            }
        }
        let mut coast_labelled = false;
        for (k, stage) in d.stages().into_iter().enumerate() {
            let runs = d.runs(lon, "lat_deg", 1.0, stage);
            stage_series(&mut chart, k, stage, &runs, &mut coast_labelled)?;
        }
        let ends = [(0, "lift-off"), (lon.len().saturating_sub(1), "end")];
        for (i, name) in ends {
            if let (Some(&x), Some(&y)) = (lon.get(i), lat.get(i)) {
                chart
                    .draw_series([EmptyElement::at((x, y))
                        + Circle::new((0, 0), 6, BLACK.stroke_width(2))
                        + Text::new(name, (8, -16), ("sans-serif", 15))])
                    .map_err(text)?;
            }
        }
        for (body, lat, lon) in &d.impacts {
            chart
                .draw_series([EmptyElement::at((*lon, *lat))
                    + Cross::new((0, 0), 6, RGBColor(170, 0, 0).stroke_width(2))
                    + Text::new(format!("{body} impact"), (8, 4), ("sans-serif", 14))])
                .map_err(text)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    }
}

/// The IIP track as unbroken runs of points inside the map's box (an IIP far away, or none
/// once the arc no longer meets the ground, breaks the line).
fn iip_runs(
    lon: &[f64],
    lat: &[f64],
    x: &std::ops::Range<f64>,
    y: &std::ops::Range<f64>,
) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&lo, &la) in lon.iter().zip(lat) {
        let inside = lo.is_finite() && la.is_finite() && x.contains(&lo) && y.contains(&la);
        match (inside, runs.last_mut()) {
            (true, Some(run)) => run.push((lo, la)),
            (false, Some(run)) if !run.is_empty() => runs.push(Vec::new()),
            _ => {}
        }
    }
    runs.retain(|r| r.len() > 1);
    runs
}

/// Writes every flight figure of `dir` into `dir`; returns the written files.
pub fn write_all(dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    let d = FlightData::read(dir)?;
    let panel = |column, per_unit, label| Panel {
        column,
        per_unit,
        label,
    };
    let mut figures = vec![
        TimeFigure {
            stem: "altitude",
            title: "Altitude (paper Fig. 2)".into(),
            panels: vec![panel("alt_geodetic_m", 1e3, "altitude (km)")],
            legend: SeriesLabelPosition::LowerRight,
            data: &d,
        },
        TimeFigure {
            stem: "velocity",
            title: "Inertial velocity (paper Fig. 3)".into(),
            panels: vec![panel("v_inertial_mps", 1.0, "inertial velocity (m/s)")],
            legend: SeriesLabelPosition::LowerRight,
            data: &d,
        },
        TimeFigure {
            stem: "flight_path_angle",
            title: "Inertial flight-path angle (paper Fig. 4)".into(),
            panels: vec![panel(
                "gamma_inertial_deg",
                1.0,
                "inertial flight-path angle (deg)",
            )],
            legend: SeriesLabelPosition::UpperRight,
            data: &d,
        },
        TimeFigure {
            stem: "loads",
            title: "Dynamic pressure, Mach number and axial acceleration".into(),
            panels: vec![
                panel("qbar_pa", 1e3, "dynamic pressure (kPa)"),
                panel("mach", 1.0, "Mach number (-)"),
                panel("axial_accel_g", 1.0, "axial acceleration (g0)"),
            ],
            legend: SeriesLabelPosition::UpperRight,
            data: &d,
        },
    ];
    if d.columns.contains_key("qalpha_pa_deg") {
        figures.push(TimeFigure {
            stem: "aero_loads",
            title: "q·alpha, total angle of attack and the wind".into(),
            panels: vec![
                panel(
                    "qalpha_pa_deg",
                    1e3,
                    "dynamic pressure × total angle of attack (kPa·deg)",
                ),
                panel("alpha_total_deg", 1.0, "total angle of attack (deg)"),
                panel("wind_speed_mps", 1.0, "horizontal wind speed (m/s)"),
            ],
            legend: SeriesLabelPosition::UpperRight,
            data: &d,
        });
    }
    if d.six_dof {
        figures.push(TimeFigure {
            stem: "attitude",
            title: "Angle of attack and TVC deflections (6DOF)".into(),
            panels: vec![
                panel("alpha_deg", 1.0, "angle of attack (deg)"),
                panel("tvc_pitch_deg", 1.0, "TVC pitch deflection (deg)"),
                panel("tvc_yaw_deg", 1.0, "TVC yaw deflection (deg)"),
            ],
            legend: SeriesLabelPosition::LowerMiddle,
            data: &d,
        });
    }
    if d.six_dof && d.columns.contains_key("fin_pitch_deg") {
        figures.push(TimeFigure {
            stem: "fins",
            title: "Fin deflections (6DOF)".into(),
            panels: vec![
                panel("fin_pitch_deg", 1.0, "fin pitch deflection (deg)"),
                panel("fin_yaw_deg", 1.0, "fin yaw deflection (deg)"),
                panel("fin_roll_deg", 1.0, "fin roll deflection (deg)"),
            ],
            legend: SeriesLabelPosition::LowerMiddle,
            data: &d,
        });
    }
    let mut written = Vec::new();
    for f in &figures {
        written.extend(super::write_figure(dir, f)?);
    }
    written.extend(super::write_figure(dir, &GroundTrack { data: &d })?);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `points` of every polygon of an SVG filled with `colour`, pixels.
    fn polygons(svg: &str, colour: RGBColor) -> Vec<Vec<(f64, f64)>> {
        let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", colour.0, colour.1, colour.2);
        svg.split("<polygon")
            .skip(1)
            .filter(|p| p[..p.find('>').unwrap()].contains(&fill))
            .map(|p| {
                let start = p.find("points=\"").unwrap() + 8;
                let end = start + p[start..].find('"').unwrap();
                p[start..end]
                    .split_whitespace()
                    .map(|xy| {
                        let (x, y) = xy.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect()
            })
            .collect()
    }

    /// The centres of the SVG's circles of radius `r`, pixels, in drawing order.
    fn circles(svg: &str, r: u32) -> Vec<(f64, f64)> {
        let attr = |c: &str, name: &str| -> f64 {
            let start = c.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            c[start..start + c[start..].find('"').unwrap()]
                .parse()
                .unwrap()
        };
        svg.split("<circle")
            .skip(1)
            .map(|c| &c[..c.find("/>").unwrap()])
            .filter(|c| c.contains(&format!(" r=\"{r}\"")))
            .map(|c| (attr(c, "cx"), attr(c, "cy")))
            .collect()
    }

    fn distance_to_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let l2 = dx * dx + dy * dy;
        let t = if l2 > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
    }

    fn inside(p: (f64, f64), ring: &[(f64, f64)]) -> bool {
        let mut inside = false;
        for i in 0..ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) / (b.1 - a.1) * (b.0 - a.0) {
                inside = !inside;
            }
        }
        inside
    }

    #[test]
    fn val_the_maps_coast_passes_vandenberg_and_the_pacific_is_drawn_at_sea() {
        // The Minotaur-I pad (missions/minotaur1_sso.toml: SLC-8, 34.576350 N,
        // 120.632381 W) and a track south over the Pacific.
        let (pad_lat, pad_lon) = (34.576_350, -120.632_381);
        let (end_lat, end_lon) = (20.0, -126.0);
        let mut columns = BTreeMap::new();
        columns.insert("lat_deg".to_string(), vec![pad_lat, end_lat]);
        columns.insert("lon_deg".to_string(), vec![pad_lon, end_lon]);
        columns.insert("thrust_n".to_string(), vec![1.0, 1.0]);
        let data = FlightData {
            t_s: vec![0.0, 1.0],
            stage: vec![1, 1],
            columns,
            events: Vec::new(),
            six_dof: false,
            impacts: Vec::new(),
        };
        super::super::register_font();
        let mut svg = String::new();
        {
            let figure = GroundTrack { data: &data };
            let root = SVGBackend::with_string(&mut svg, figure.size()).into_drawing_area();
            figure.draw(&root).unwrap();
            root.present().unwrap();
        }
        // The figure's own coordinates: lift-off and end are its radius-6 circles; their
        // pixel offsets give the map's scale in each axis.
        let marks = circles(&svg, 6);
        assert_eq!(marks.len(), 2, "{marks:?}");
        let (pad, end) = (marks[0], marks[1]);
        let px_per_deg_lon = (end.0 - pad.0) / (end_lon - pad_lon);
        let px_per_deg_lat = (end.1 - pad.1) / (end_lat - pad_lat);
        let to_px = |lat: f64, lon: f64| {
            (
                pad.0 + (lon - pad_lon) * px_per_deg_lon,
                pad.1 + (lat - pad_lat) * px_per_deg_lat,
            )
        };
        // A degree of latitude is 110.9 km at 34.6 N (WGS-84 meridian radius of curvature).
        let km_per_px = 110.9 / px_per_deg_lat.abs();
        let land = polygons(&svg, super::super::map::LAND);
        assert!(!land.is_empty());
        // Drawn on land: inside a land outline and not in a sea it encloses.
        let seas = polygons(&svg, super::super::map::SEA);
        let on_land = |p| land.iter().any(|r| inside(p, r)) && !seas.iter().any(|r| inside(p, r));
        let nearest_px = land
            .iter()
            .flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()])))
            .map(|(a, b)| distance_to_segment(pad, a, b))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest_px * km_per_px < 10.0,
            "the pad is {:.1} km from the drawn coast ({km_per_px:.2} km per pixel)",
            nearest_px * km_per_px
        );
        // 300 km off Point Conception, and inland California (the test can fail).
        let at_sea = to_px(33.0, -123.5);
        assert!(!on_land(at_sea), "sea point drawn on land");
        assert!(on_land(to_px(33.8, -116.5)), "land point drawn at sea");
    }
}
