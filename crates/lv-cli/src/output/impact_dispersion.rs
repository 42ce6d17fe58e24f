//! The impact dispersion of each dropped body over a Monte Carlo's samples (`lvs mc
//! --impacts`), from the `impact_<body>_*` columns of the finished `mc.csv`.
//!
//! The impact points are mapped to the local tangent plane at the nominal's impact point
//! (east and north, m, the plane's `PlanetShape::ned_offset_m`; the first sample's impact
//! point when the nominal has none). The mean point and the ellipses' outlines are mapped
//! back to the ground points with those plane coordinates (`PlanetShape::ground_point_at`). Over the samples that came down (`impact`):
//! - the mean point and the 2×2 covariance of (east, north), the sample covariance
//!   (n − 1, NumPy's `np.cov`);
//! - the 1σ and 3σ covariance ellipses, and the fraction of the samples inside each;
//! - the containment regions: the covariance ellipse scaled to hold at least 97 % and
//!   99.7 % of the samples (14 CFR 450.133 asks hazard areas to contain 97 % of the debris of
//!   normal flight), its scale the empirical quantile of the samples' Mahalanobis distances
//!   from the mean, the ⌈p·n⌉-th smallest (NumPy's `method="inverted_cdf"`), so at least p of
//!   the samples lie inside. The scale a normal distribution would need, √(−2 ln(1 − p)),
//!   is given beside it.
//!
//! The file is streamed twice, never held: the first pass sums the plane coordinates and
//! their products (about the origin, which is near the mean), the second measures each
//! sample's Mahalanobis distance and keeps only the largest few per cent the containment
//! scales need.

use super::mc_summary::{keep_largest, read_twice, ColumnPasses, Pass, Reading, Rows, Statistics};
use anyhow::{Context, Result};
use lv_core::frames::{Geodetic, PlanetShape};
use serde::{Deserialize, Serialize};
use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap};
use std::path::Path;

/// The containment regions: key in `ellipses` and the fraction of the samples they hold.
pub const CONTAINMENT: [(&str, f64); 2] = [("containment_97", 0.97), ("containment_99_7", 0.997)];

/// An ellipse of the impact covariance on the tangent plane, centred on the mean point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ellipse {
    /// Its size in standard deviations (Mahalanobis distance of its edge): 1 and 3 for the
    /// σ ellipses, the empirical quantile for a containment region.
    pub scale: f64,
    /// Semi-major axis, m.
    pub semi_major_m: f64,
    /// Semi-minor axis, m.
    pub semi_minor_m: f64,
    /// Azimuth of the major axis, deg clockwise from north, in [0, 180).
    pub major_azimuth_deg: f64,
    /// Fraction of the impacts inside it (on its edge counted inside).
    pub fraction_inside: f64,
    /// For a containment region: the scale that would hold the same fraction of a normal
    /// distribution, √(−2 ln(1 − p)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_scale: Option<f64>,
    /// Its edge on the ground, [latitude, longitude] in degrees, [`OUTLINE_POINTS`] points
    /// and the first repeated (for maps and GIS files).
    #[serde(default)]
    pub outline_lat_lon_deg: Vec<[f64; 2]>,
}

/// Points of an ellipse's outline.
pub const OUTLINE_POINTS: usize = 48;

/// One body's impact dispersion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyDispersion {
    /// Samples per fall status (`impact`, `stays_up`, `diverged`, `not_dropped`; empty for
    /// a sample that did not fly).
    pub status_counts: BTreeMap<String, usize>,
    /// Samples that came down: the statistics below are over them.
    pub impacts: usize,
    /// The tangent plane's origin, latitude and longitude, deg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin_lat_lon_deg: Option<[f64; 2]>,
    /// The mean impact point, latitude and longitude, deg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_lat_lon_deg: Option<[f64; 2]>,
    /// The mean impact point on the plane, east and north, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean_east_north_m: Option<[f64; 2]>,
    /// The covariance of (east, north), m² (rows east, north), from two or more impacts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub covariance_east_north_m2: Option<[[f64; 2]; 2]>,
    /// `sigma_1`, `sigma_3` and the [`CONTAINMENT`] regions, when the covariance is
    /// positive definite.
    #[serde(default)]
    pub ellipses: BTreeMap<String, Ellipse>,
    /// Mission time of the impact, s.
    pub t_s: Statistics,
    /// Earth-relative speed at impact, m/s.
    pub v_mps: Statistics,
}

impl Ellipse {
    /// The ellipse of `covariance` at `scale` standard deviations.
    fn of(covariance: &[[f64; 2]; 2], scale: f64, fraction_inside: f64) -> Self {
        let [[ee, en], [_, nn]] = *covariance;
        let half_sum = 0.5 * (ee + nn);
        let root = (0.25 * (ee - nn).powi(2) + en * en).sqrt();
        let (major, minor) = (half_sum + root, (half_sum - root).max(0.0));
        // The major axis' angle from east, counter-clockwise; azimuth is from north,
        // clockwise.
        let from_east_rad = 0.5 * (2.0 * en).atan2(ee - nn);
        let azimuth_deg = (90.0 - from_east_rad.to_degrees()).rem_euclid(180.0);
        Self {
            scale,
            semi_major_m: scale * major.sqrt(),
            semi_minor_m: scale * minor.sqrt(),
            major_azimuth_deg: azimuth_deg,
            fraction_inside,
            normal_scale: None,
            outline_lat_lon_deg: Vec::new(),
        }
    }

    /// Points of its edge, east and north, m, about the mean point (`n` points, the first
    /// repeated at the end).
    pub fn outline_east_north_m(&self, n: usize) -> Vec<[f64; 2]> {
        let az = self.major_azimuth_deg.to_radians();
        // Counter-clockwise on the map (east right, north up), as RFC 7946 asks of an outer ring.
        let (major, minor) = ((az.sin(), az.cos()), (-az.cos(), az.sin()));
        (0..=n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                let (a, b) = (self.semi_major_m * t.cos(), self.semi_minor_m * t.sin());
                [a * major.0 + b * minor.0, a * major.1 + b * minor.1]
            })
            .collect()
    }
}

impl Ellipse {
    /// With its outline about the mean point `mean_east_north_m` of the tangent plane at
    /// `origin` on `shape`.
    fn placed(
        mut self,
        shape: &PlanetShape,
        origin: &Geodetic,
        mean_east_north_m: [f64; 2],
    ) -> Self {
        let [e0, n0] = mean_east_north_m;
        self.outline_lat_lon_deg = self
            .outline_east_north_m(OUTLINE_POINTS)
            .into_iter()
            .map(|[e, n]| {
                let p = shape.ground_point_at(origin, n0 + n, e0 + e);
                [p.lat_rad.to_degrees(), p.lon_rad.to_degrees()]
            })
            .collect();
        self
    }
}

/// The bodies of a study file's header: the `<body>` of every `impact_<body>_status`.
pub fn bodies_of(headers: &[String]) -> Vec<String> {
    headers
        .iter()
        .filter_map(|h| h.strip_prefix("impact_")?.strip_suffix("_status"))
        .map(str::to_string)
        .collect()
}

/// The columns of one body.
struct BodyColumns {
    status: usize,
    t: usize,
    lat: usize,
    lon: usize,
    v: usize,
}

/// One body's running sums.
struct BodyPasses {
    columns: BodyColumns,
    status_counts: BTreeMap<String, usize>,
    origin: Option<Geodetic>,
    /// The origin's latitude and longitude as the CSV gives them, deg (the summary reports
    /// these, not their round trip through radians, which may move them by an ulp).
    origin_lat_lon_deg: Option<[f64; 2]>,
    n: usize,
    /// Σ (east, north) and Σ of their products about the origin, then the mean.
    sum: [f64; 2],
    products: [f64; 3],
    /// The inverse covariance and the Mahalanobis distances: how many samples lie within
    /// each σ ellipse, and the largest distances the containment quantiles need.
    inverse: Option<[[f64; 2]; 2]>,
    mean: [f64; 2],
    within: [usize; 2],
    keep: usize,
    largest: BinaryHeap<Reverse<super::mc_summary::Total>>,
    /// The impact time and speed.
    t: ColumnPasses,
    v: ColumnPasses,
}

/// The plane coordinates (east, north) of a row's impact of a body, when it came down.
fn plane_point(
    shape: &PlanetShape,
    origin: &Geodetic,
    record: &csv::StringRecord,
    c: &BodyColumns,
) -> Option<[f64; 2]> {
    let ned = shape.ned_offset_m(origin, &impact_point(record, c)?);
    Some([ned.y, ned.x])
}

/// A row's impact point of a body, when it came down.
fn impact_point(record: &csv::StringRecord, c: &BodyColumns) -> Option<Geodetic> {
    impact_lat_lon_deg(record, c).map(|[lat, lon]| Geodetic::from_degrees(lat, lon, 0.0))
}

/// A row's impact latitude and longitude of a body, deg, as written, when it came down.
fn impact_lat_lon_deg(record: &csv::StringRecord, c: &BodyColumns) -> Option<[f64; 2]> {
    if record.get(c.status) != Some("impact") {
        return None;
    }
    let lat = record.get(c.lat)?.parse::<f64>().ok()?;
    let lon = record.get(c.lon)?.parse::<f64>().ok()?;
    Some([lat, lon])
}

/// The impact dispersion of every body of the finished `mc.csv` at `path` (whose header is
/// `headers`; row 0 is the nominal), on `shape`.
pub fn impact_dispersions(
    path: &Path,
    headers: &[String],
    shape: &PlanetShape,
) -> Result<BTreeMap<String, BodyDispersion>> {
    let at = |name: String| {
        headers
            .iter()
            .position(|h| *h == name)
            .with_context(|| format!("{}: no column {name}", path.display()))
    };
    let bodies = bodies_of(headers);
    let mut passes: Vec<BodyPasses> = bodies
        .iter()
        .map(|b| {
            let column = |f: &str| at(lv_sens::record::impact_column(b, f));
            Ok(BodyPasses {
                columns: BodyColumns {
                    status: column("status")?,
                    t: column("t_s")?,
                    lat: column("lat_deg")?,
                    lon: column("lon_deg")?,
                    v: column("v_mps")?,
                },
                t: ColumnPasses::new(0, Rows::Samples),
                v: ColumnPasses::new(0, Rows::Samples),
                status_counts: BTreeMap::new(),
                origin: None,
                origin_lat_lon_deg: None,
                n: 0,
                sum: [-0.0; 2],
                products: [-0.0; 3],
                inverse: None,
                mean: [0.0; 2],
                within: [0; 2],
                keep: 0,
                largest: BinaryHeap::new(),
            })
        })
        .collect::<Result<_>>()?;
    read_twice(path, |reading| match reading {
        Reading::Record { pass, row, record } => {
            for b in &mut passes {
                b.read(shape, pass, row, record);
            }
        }
        Reading::FirstDone => passes.iter_mut().for_each(BodyPasses::start_second),
    })?;
    Ok(bodies
        .into_iter()
        .zip(passes)
        .map(|(name, b)| (name, b.finish(shape)))
        .collect())
}

/// The ⌈p·n⌉-th smallest of n values (1-based) as an index into the `m` largest, in
/// ascending order: index (⌈p·n⌉ − 1) − (n − m).
fn containment_index(p: f64, n: usize, m: usize) -> usize {
    let k = ((p * n as f64).ceil() as usize).clamp(1, n);
    (k - 1) - (n - m)
}

impl BodyPasses {
    /// The tangent plane's origin: this row's impact point, if the body came down.
    fn set_origin(&mut self, record: &csv::StringRecord) {
        self.origin_lat_lon_deg = impact_lat_lon_deg(record, &self.columns);
        self.origin = self
            .origin_lat_lon_deg
            .map(|[lat, lon]| Geodetic::from_degrees(lat, lon, 0.0));
    }

    /// Takes one record of `pass` (row 0 is the nominal).
    fn read(&mut self, shape: &PlanetShape, pass: Pass, row: usize, record: &csv::StringRecord) {
        if row == 0 {
            if pass == Pass::First {
                self.set_origin(record);
            }
            return;
        }
        if pass == Pass::First {
            let status = record.get(self.columns.status).unwrap_or_default();
            *self.status_counts.entry(status.to_string()).or_default() += 1;
            if self.origin.is_none() {
                self.set_origin(record);
            }
        }
        let Some(origin) = self.origin else { return };
        let Some([e, n]) = plane_point(shape, &origin, record, &self.columns) else {
            return;
        };
        let number = |i: usize| record.get(i).and_then(|v| v.parse::<f64>().ok());
        if let Some(t) = number(self.columns.t) {
            self.t.take(pass, t);
        }
        if let Some(v) = number(self.columns.v) {
            self.v.take(pass, v);
        }
        match (pass, self.inverse) {
            (Pass::First, _) => {
                self.n += 1;
                self.sum[0] += e;
                self.sum[1] += n;
                self.products[0] += e * e;
                self.products[1] += e * n;
                self.products[2] += n * n;
            }
            (Pass::Second, Some(inv)) => {
                let (de, dn) = (e - self.mean[0], n - self.mean[1]);
                let d = (de * (inv[0][0] * de + inv[0][1] * dn)
                    + dn * (inv[1][0] * de + inv[1][1] * dn))
                    .max(0.0)
                    .sqrt();
                self.within[0] += usize::from(d <= 1.0);
                self.within[1] += usize::from(d <= 3.0);
                keep_largest(&mut self.largest, self.keep, d);
            }
            (Pass::Second, None) => {}
        }
    }

    fn covariance(&self) -> Option<[[f64; 2]; 2]> {
        if self.n < 2 {
            return None;
        }
        let n = self.n as f64;
        let [se, sn] = self.sum;
        let [pee, pen, pnn] = self.products;
        let c = |pxy: f64, sx: f64, sy: f64| (pxy - sx * sy / n) / (n - 1.0);
        let (ee, en, nn) = (c(pee, se, se), c(pen, se, sn), c(pnn, sn, sn));
        Some([[ee, en], [en, nn]])
    }

    fn start_second(&mut self) {
        self.t.start_second();
        self.v.start_second();
        let Some([[ee, en], [_, nn]]) = self.covariance() else {
            return;
        };
        let n = self.n as f64;
        self.mean = [self.sum[0] / n, self.sum[1] / n];
        let det = ee * nn - en * en;
        if !(det > 0.0 && ee > 0.0) {
            return;
        }
        self.inverse = Some([[nn / det, -en / det], [-en / det, ee / det]]);
        // The largest distances hold every containment quantile.
        let smallest_k = CONTAINMENT
            .iter()
            .map(|&(_, p)| ((p * n).ceil() as usize).clamp(1, self.n))
            .min()
            .unwrap_or(self.n);
        self.keep = self.n - smallest_k + 1;
    }

    fn finish(self, shape: &PlanetShape) -> BodyDispersion {
        let covariance = self.covariance();
        let n = self.n;
        let mut ellipses = BTreeMap::new();
        let (mean_lat_lon_deg, mean_east_north_m) = match (self.origin, n > 0) {
            (Some(origin), true) => {
                let mean = [self.sum[0] / n as f64, self.sum[1] / n as f64];
                let p = shape.ground_point_at(&origin, mean[1], mean[0]);
                (
                    Some([p.lat_rad.to_degrees(), p.lon_rad.to_degrees()]),
                    Some(mean),
                )
            }
            _ => (None, None),
        };
        if let (Some(c), Some(_), Some(origin), Some(mean)) =
            (covariance, self.inverse, self.origin, mean_east_north_m)
        {
            let fraction = |k: usize| k as f64 / n as f64;
            let place = |e: Ellipse| e.placed(shape, &origin, mean);
            ellipses.insert(
                "sigma_1".into(),
                place(Ellipse::of(&c, 1.0, fraction(self.within[0]))),
            );
            ellipses.insert(
                "sigma_3".into(),
                place(Ellipse::of(&c, 3.0, fraction(self.within[1]))),
            );
            let largest: Vec<f64> = self
                .largest
                .into_sorted_vec()
                .into_iter()
                .rev()
                .map(|r| r.0 .0)
                .collect();
            for (name, p) in CONTAINMENT {
                let scale = largest[containment_index(p, n, largest.len())];
                let inside = n - largest.iter().filter(|&&d| d > scale).count();
                let mut e = Ellipse::of(&c, scale, fraction(inside));
                e.normal_scale = Some((-2.0 * (1.0 - p).ln()).sqrt());
                ellipses.insert(name.into(), place(e));
            }
        }
        BodyDispersion {
            status_counts: self.status_counts,
            impacts: n,
            origin_lat_lon_deg: self.origin_lat_lon_deg,
            mean_lat_lon_deg,
            mean_east_north_m,
            covariance_east_north_m2: covariance,
            ellipses,
            t_s: self.t.finish(),
            v_mps: self.v.finish(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ellipse_has_the_covariances_axes_and_azimuth() {
        // Variances 4 and 1 along azimuth 30 deg (east of north) and 120 deg.
        let az = 30f64.to_radians();
        let (u, v) = ((az.sin(), az.cos()), (az.cos(), -az.sin()));
        let c = |i: usize, j: usize| {
            let (a, b) = ([u.0, u.1], [v.0, v.1]);
            4.0 * a[i] * a[j] + 1.0 * b[i] * b[j]
        };
        let cov = [[c(0, 0), c(0, 1)], [c(1, 0), c(1, 1)]];
        let e = Ellipse::of(&cov, 3.0, 1.0);
        assert!((e.semi_major_m - 6.0).abs() < 1e-12, "{e:?}");
        assert!((e.semi_minor_m - 3.0).abs() < 1e-12, "{e:?}");
        assert!((e.major_azimuth_deg - 30.0).abs() < 1e-9, "{e:?}");
        // Its outline is at Mahalanobis distance 3 everywhere.
        let det = cov[0][0] * cov[1][1] - cov[0][1] * cov[1][0];
        for [x, y] in e.outline_east_north_m(16) {
            let d2 = (cov[1][1] * x * x - 2.0 * cov[0][1] * x * y + cov[0][0] * y * y) / det;
            assert!((d2.sqrt() - 3.0).abs() < 1e-9);
        }
    }

    #[test]
    fn the_containment_index_is_the_inverted_cdf_order_statistic() {
        // n = 1000, p = 0.97: the 970th smallest; with the 31 largest kept it is index 0.
        assert_eq!(containment_index(0.97, 1000, 31), 0);
        assert_eq!(containment_index(0.997, 1000, 31), 27);
        assert_eq!(containment_index(0.97, 10, 10), 9);
    }
}
