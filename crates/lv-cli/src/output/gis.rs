//! GIS files of a results folder (`lvs export`): the ground track (with its geodetic
//! altitude), the instantaneous impact point's track, where each dropped body came down,
//! and, from a Monte Carlo with `--impacts`, every sample's impact points and each body's
//! dispersion ellipses, as GeoJSON (RFC 7946: WGS-84 longitude, latitude, metres; written
//! with the `geojson` crate) and KML 2.2 (Google Earth; written with the `kml` crate).
//!
//! Lines that cross the antimeridian are split there (RFC 7946 § 3.1.9), so no segment runs
//! the long way round the Earth.

use super::impact_dispersion::{bodies_of, BodyDispersion};
use super::mc_summary::McSummary;
use super::{read_json, StudyTable};
use anyhow::{Context, Result};
use geojson::{Feature, FeatureCollection, Geometry, JsonObject};
use kml::types::{AltitudeMode, Coord, LineString, LinearRing, MultiGeometry, Placemark, Point};
use kml::types::{Geometry as KmlGeometry, Polygon};
use kml::{Kml, KmlDocument};
use lv_sens::flight_output::FlightSummary;
use serde_json::json;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// A place on the map with what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// Its name in the GIS file.
    pub name: String,
    /// What it is.
    pub kind: LayerKind,
    /// Its shape.
    pub shape: Shape,
    /// Its properties (units in the names).
    pub properties: JsonObject,
}

/// What a layer shows; its name is the `kind` property of the GIS files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayerKind {
    /// The vehicle's ground track, at its altitude.
    GroundTrack,
    /// The instantaneous impact point's track.
    IipTrack,
    /// Where a dropped body came down.
    Impact,
    /// A body's Monte Carlo impact points.
    McImpacts,
    /// A body's dispersion ellipse or containment region.
    Ellipse,
}

impl LayerKind {
    /// The name in the files: `ground_track`, `iip_track`, `impact`, `mc_impacts`,
    /// `ellipse`.
    pub fn name(self) -> &'static str {
        match self {
            Self::GroundTrack => "ground_track",
            Self::IipTrack => "iip_track",
            Self::Impact => "impact",
            Self::McImpacts => "mc_impacts",
            Self::Ellipse => "ellipse",
        }
    }
}

/// The shape of a layer: points are (longitude deg, latitude deg, height m).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Lines in the air (the ground track at its altitude).
    Lines3d(Vec<Vec<[f64; 3]>>),
    /// Lines on the ground.
    Lines(Vec<Vec<[f64; 2]>>),
    /// A point on the ground.
    Point([f64; 2]),
    /// Points on the ground.
    Points(Vec<[f64; 2]>),
    /// A closed ring on the ground (first point repeated last).
    Ring(Vec<[f64; 2]>),
}

/// `points` split where consecutive longitudes differ by more than 180° (the line crossed
/// the antimeridian).
fn split_at_antimeridian<const N: usize>(
    points: impl Iterator<Item = [f64; N]>,
) -> Vec<Vec<[f64; N]>> {
    let mut runs: Vec<Vec<[f64; N]>> = vec![Vec::new()];
    for p in points {
        let run = runs.last_mut().expect("one run at least");
        if run.last().is_some_and(|q| (p[0] - q[0]).abs() > 180.0) {
            runs.push(vec![p]);
        } else {
            run.push(p);
        }
    }
    runs.retain(|r| r.len() > 1);
    runs
}

/// The layers of a results folder, and the mission they are of.
#[derive(Debug, Clone, PartialEq)]
pub struct Layers {
    /// The mission's name (from `summary.json` or `mc_summary.json`; empty without them).
    pub mission: String,
    /// The layers.
    pub layers: Vec<Layer>,
}

/// The layers of the results folder `dir`: whatever of `trajectory.csv`, `summary.json`,
/// `mc.csv` and `mc_summary.json` it holds.
pub fn layers(dir: &Path) -> Result<Layers> {
    let mut out = Vec::new();
    let mut mission = String::new();
    let trajectory = dir.join("trajectory.csv");
    if trajectory.is_file() {
        let t = StudyTable::read(&trajectory)?;
        let [lat, lon, alt] = ["lat_deg", "lon_deg", "alt_geodetic_m"].map(|c| t.numbers(c));
        let (lat, lon, alt) = (lat?, lon?, alt?);
        let track = (0..lat.len()).filter_map(|i| Some([lon[i]?, lat[i]?, alt[i]?]));
        out.push(Layer {
            name: "ground track".into(),
            kind: LayerKind::GroundTrack,
            shape: Shape::Lines3d(split_at_antimeridian(track)),
            properties: JsonObject::new(),
        });
        if let (Ok(ilat), Ok(ilon)) = (t.numbers("iip_lat_deg"), t.numbers("iip_lon_deg")) {
            // Unbroken runs where the arc meets the ground.
            let mut runs: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
            for (la, lo) in ilat.iter().zip(&ilon) {
                match (la, lo, runs.last_mut()) {
                    (Some(la), Some(lo), Some(run)) => run.push([*lo, *la]),
                    (_, _, Some(run)) if !run.is_empty() => runs.push(Vec::new()),
                    _ => {}
                }
            }
            let runs = runs
                .into_iter()
                .flat_map(|r| split_at_antimeridian(r.into_iter()))
                .collect();
            out.push(Layer {
                name: "instantaneous impact point".into(),
                kind: LayerKind::IipTrack,
                shape: Shape::Lines(runs),
                properties: JsonObject::new(),
            });
        }
    }
    let summary = dir.join("summary.json");
    if summary.is_file() {
        let s: FlightSummary = read_json(&summary)?;
        mission.clone_from(&s.mission);
        for f in s.impacts.iter().filter(|f| f.status == "impact") {
            let properties = json!({
                "body": f.body, "mass_kg": f.mass_kg, "separation_t_s": f.separation_t_s,
                "impact_t_s": f.end_t_s, "v_rel_mps": f.v_rel_mps,
                "lat_deg": f.lat_deg, "lon_deg": f.lon_deg,
            });
            out.push(Layer {
                name: format!("{} impact", f.body),
                kind: LayerKind::Impact,
                shape: Shape::Point([f.lon_deg, f.lat_deg]),
                properties: object(properties),
            });
        }
    }
    let mc = dir.join("mc.csv");
    if mc.is_file() {
        let summary = dir.join("mc_summary.json");
        let summary = if summary.is_file() {
            Some(
                read_json::<McSummary>(&summary)
                    .with_context(|| format!("reading {}", summary.display()))?,
            )
        } else {
            None
        };
        if let Some(s) = &summary {
            mission.clone_from(&s.mission);
        }
        out.extend(mc_layers(&mc, summary.as_ref())?);
    }
    Ok(Layers {
        mission,
        layers: out,
    })
}

/// A JSON object value as the map it is.
fn object(v: serde_json::Value) -> JsonObject {
    match v {
        serde_json::Value::Object(m) => m,
        _ => JsonObject::new(),
    }
}

/// The Monte Carlo's impact points per body, and the ellipses of its summary.
fn mc_layers(mc: &Path, summary: Option<&McSummary>) -> Result<Vec<Layer>> {
    let t = StudyTable::read(mc)?;
    let bodies = bodies_of(t.headers());
    if bodies.is_empty() {
        return Ok(Vec::new());
    }
    let sample = t.numbers("sample")?;
    let mut out = Vec::new();
    for body in &bodies {
        let column = |f: &str| lv_sens::record::impact_column(body, f);
        let status = t.texts(&column("status"))?;
        let lat = t.numbers(&column("lat_deg"))?;
        let lon = t.numbers(&column("lon_deg"))?;
        let points: Vec<[f64; 2]> = (0..sample.len())
            .filter(|&i| sample[i] != Some(0.0) && status[i] == "impact")
            .filter_map(|i| Some([lon[i]?, lat[i]?]))
            .collect();
        out.push(Layer {
            name: format!("{body} Monte Carlo impacts"),
            kind: LayerKind::McImpacts,
            properties: object(json!({ "body": body, "count": points.len() })),
            shape: Shape::Points(points),
        });
    }
    let none = BTreeMap::<String, BodyDispersion>::new();
    let dispersions = summary.map_or(&none, |s| &s.impacts);
    for (body, d) in dispersions {
        for (name, e) in &d.ellipses {
            let ring: Vec<[f64; 2]> = e
                .outline_lat_lon_deg
                .iter()
                .map(|[la, lo]| [*lo, *la])
                .collect();
            out.push(Layer {
                name: format!("{body} {name}"),
                kind: LayerKind::Ellipse,
                shape: Shape::Ring(ring),
                properties: object(json!({
                    "body": body, "ellipse": name, "scale": e.scale,
                    "semi_major_m": e.semi_major_m, "semi_minor_m": e.semi_minor_m,
                    "major_azimuth_deg": e.major_azimuth_deg,
                    "fraction_inside": e.fraction_inside,
                })),
            });
        }
    }
    Ok(out)
}

/// The layers as a GeoJSON feature collection (each layer a feature with its `name` and
/// `kind` among its properties).
pub fn geojson(layers: &[Layer]) -> FeatureCollection {
    FeatureCollection::new(layers.iter().map(|l| {
        let geometry = match &l.shape {
            Shape::Lines3d(runs) if runs.len() == 1 => Geometry::new_line_string(runs[0].clone()),
            Shape::Lines3d(runs) => Geometry::new_multi_line_string(runs.clone()),
            Shape::Lines(runs) if runs.len() == 1 => Geometry::new_line_string(runs[0].clone()),
            Shape::Lines(runs) => Geometry::new_multi_line_string(runs.clone()),
            Shape::Point(p) => Geometry::new_point(*p),
            Shape::Points(ps) => Geometry::new_multi_point(ps.clone()),
            Shape::Ring(r) => Geometry::new_polygon([r.clone()]),
        };
        let mut properties = l.properties.clone();
        properties.insert("name".into(), l.name.clone().into());
        properties.insert("kind".into(), l.kind.name().into());
        Feature {
            geometry: Some(geometry),
            properties: Some(properties),
            ..Feature::default()
        }
    }))
}

fn coord(p: &[f64]) -> Coord {
    Coord::new(p[0], p[1], p.get(2).copied())
}

fn line(points: &[[f64; 3]], mode: AltitudeMode) -> KmlGeometry {
    KmlGeometry::LineString(LineString {
        coords: points.iter().map(|p| coord(p)).collect(),
        altitude_mode: mode,
        ..LineString::default()
    })
}

fn ground_line(points: &[[f64; 2]]) -> KmlGeometry {
    KmlGeometry::LineString(LineString {
        coords: points.iter().map(|p| coord(p)).collect(),
        tessellate: true,
        ..LineString::default()
    })
}

fn several(geometries: Vec<KmlGeometry>) -> KmlGeometry {
    if geometries.len() == 1 {
        geometries.into_iter().next().expect("one")
    } else {
        KmlGeometry::MultiGeometry(MultiGeometry {
            geometries,
            ..MultiGeometry::default()
        })
    }
}

/// The layers as a KML 2.2 document: one placemark per layer, its properties in the
/// description.
pub fn kml(layers: &[Layer], title: &str) -> Kml {
    let placemarks: Vec<Kml> = layers
        .iter()
        .map(|l| {
            let geometry = match &l.shape {
                Shape::Lines3d(runs) => several(
                    runs.iter()
                        .map(|r| line(r, AltitudeMode::Absolute))
                        .collect(),
                ),
                Shape::Lines(runs) => several(runs.iter().map(|r| ground_line(r)).collect()),
                Shape::Point(p) => KmlGeometry::Point(Point {
                    coord: coord(p),
                    ..Point::default()
                }),
                Shape::Points(ps) => several(
                    ps.iter()
                        .map(|p| {
                            KmlGeometry::Point(Point {
                                coord: coord(p),
                                ..Point::default()
                            })
                        })
                        .collect(),
                ),
                Shape::Ring(r) => KmlGeometry::Polygon(Polygon {
                    outer: LinearRing {
                        coords: r.iter().map(|p| coord(p)).collect(),
                        tessellate: true,
                        ..LinearRing::default()
                    },
                    tessellate: true,
                    ..Polygon::default()
                }),
            };
            let description = l
                .properties
                .iter()
                .map(|(k, v)| format!("{k}: {v}"))
                .collect::<Vec<_>>()
                .join("; ");
            Kml::Placemark(Placemark {
                name: Some(l.name.clone()),
                description: (!description.is_empty()).then_some(description),
                geometry: Some(geometry),
                ..Placemark::default()
            })
        })
        .collect();
    let document = Kml::Document {
        attrs: HashMap::new(),
        elements: std::iter::once(Kml::Element(kml::types::Element {
            name: "name".into(),
            content: Some(title.to_string()),
            ..Default::default()
        }))
        .chain(placemarks)
        .collect(),
    };
    Kml::KmlDocument(KmlDocument {
        attrs: HashMap::from([(
            "xmlns".to_string(),
            "http://www.opengis.net/kml/2.2".to_string(),
        )]),
        elements: vec![document],
        ..KmlDocument::default()
    })
}

/// The KML document as text, with its XML declaration.
pub fn kml_text(document: &Kml) -> Result<String> {
    let mut bytes = b"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n".to_vec();
    kml::KmlWriter::from_writer(&mut bytes)
        .write(document)
        .map_err(|e| anyhow::anyhow!("writing KML: {e}"))?;
    bytes.push(b'\n');
    Ok(String::from_utf8(bytes).expect("KML is UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_split_where_it_crosses_the_antimeridian() {
        let runs = split_at_antimeridian(
            [[170.0, 0.0], [179.0, 1.0], [-179.0, 2.0], [-170.0, 3.0]].into_iter(),
        );
        assert_eq!(
            runs,
            vec![
                vec![[170.0, 0.0], [179.0, 1.0]],
                vec![[-179.0, 2.0], [-170.0, 3.0]]
            ]
        );
    }
}
