//! WGS-84 geodetic coordinates ↔ ECEF, and the local NED frame.

use super::wgs84::{A_M, B_M, E2, EP2};
use super::{Matrix3, Vector3};

/// A point given by geodetic latitude, longitude and height above the WGS-84 ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude, rad, in [−π/2, π/2].
    pub lat_rad: f64,
    /// Longitude, rad, east positive, in (−π, π].
    pub lon_rad: f64,
    /// Height above the ellipsoid, m.
    pub alt_m: f64,
}

impl Geodetic {
    /// Builds a point from degrees and metres (the edge units of mission files).
    pub fn from_degrees(lat_deg: f64, lon_deg: f64, alt_m: f64) -> Self {
        Self {
            lat_rad: lat_deg.to_radians(),
            lon_rad: lon_deg.to_radians(),
            alt_m,
        }
    }
}

/// Radius of curvature in the prime vertical N(φ) = a/√(1 − e² sin²φ), m.
pub fn prime_vertical_radius_m(lat_rad: f64) -> f64 {
    A_M / (1.0 - E2 * lat_rad.sin().powi(2)).sqrt()
}

/// Geodetic → ECEF position, m.
pub fn geodetic_to_ecef(p: &Geodetic) -> Vector3 {
    let (s_lat, c_lat) = p.lat_rad.sin_cos();
    let (s_lon, c_lon) = p.lon_rad.sin_cos();
    let n = prime_vertical_radius_m(p.lat_rad);
    Vector3::new(
        (n + p.alt_m) * c_lat * c_lon,
        (n + p.alt_m) * c_lat * s_lon,
        (n * (1.0 - E2) + p.alt_m) * s_lat,
    )
}

/// ECEF position (m) → geodetic, by Heikkinen's closed-form solution (Heikkinen 1982, as
/// given by Zhu, IEEE Trans. AES 30(3), 1994), which is exact for points outside the
/// ellipsoid's evolute (|r| ≳ 43 km, so everywhere a vehicle flies). Poles (x = y = 0) are
/// handled exactly. Tested to 1 mm and 1e-9 rad from −10 km to 2000 km against `pymap3d`.
pub fn ecef_to_geodetic(r_ecef: &Vector3) -> Geodetic {
    ecef_to_geodetic_and_ned(r_ecef).0
}

/// [`ecef_to_geodetic`] and the NED frame there (`dcm_ned_from_ecef`), the DCM built from
/// the sines and cosines the inversion already has (no further trigonometry).
pub fn ecef_to_geodetic_and_ned(r_ecef: &Vector3) -> (Geodetic, Matrix3) {
    let i = Inversion::of(r_ecef);
    let geodetic = Geodetic {
        lat_rad: i.lat_rad(),
        lon_rad: i.lon_rad(),
        alt_m: i.alt_m,
    };
    (geodetic, i.dcm_ned_from_ecef())
}

/// The height above the ellipsoid (m) and the NED frame (`dcm_ned_from_ecef`) at an ECEF
/// position: [`ecef_to_geodetic_and_ned`] without the two arc tangents of latitude and
/// longitude, the per-evaluation form the equations of motion use (they need neither
/// angle). The same bits as the full inversion's height and frame.
pub fn altitude_and_ned(r_ecef: &Vector3) -> (f64, Matrix3) {
    let i = Inversion::of(r_ecef);
    (i.alt_m, i.dcm_ned_from_ecef())
}

/// Heikkinen's inversion up to the angles: the height, and the latitude and longitude as
/// the (unnormalized) sine and cosine pairs their arc tangents take.
struct Inversion {
    alt_m: f64,
    /// On the polar axis: ±90°, longitude 0.
    polar_lat_rad: Option<f64>,
    /// Latitude: atan2(lat_num, p).
    lat_num: f64,
    p: f64,
    /// Longitude: atan2(y, x).
    x: f64,
    y: f64,
}

impl Inversion {
    fn of(r_ecef: &Vector3) -> Self {
        let (x, y, z) = (r_ecef.x, r_ecef.y, r_ecef.z);
        let p = x.hypot(y);
        if p < 1e-9 {
            // On the polar axis: latitude ±90°, height above the pole.
            let lat_rad = if z >= 0.0 {
                std::f64::consts::FRAC_PI_2
            } else {
                -std::f64::consts::FRAC_PI_2
            };
            return Self {
                alt_m: z.abs() - B_M,
                polar_lat_rad: Some(lat_rad),
                lat_num: 0.0,
                p,
                x,
                y,
            };
        }
        let a2 = A_M * A_M;
        let b2 = B_M * B_M;
        let z2 = z * z;
        let f = 54.0 * b2 * z2;
        let g = p * p + (1.0 - E2) * z2 - E2 * (a2 - b2);
        let c = E2 * E2 * f * p * p / (g * g * g);
        let s = (1.0 + c + (c * c + 2.0 * c).sqrt()).cbrt();
        let k = s + 1.0 + 1.0 / s;
        let big_p = f / (3.0 * k * k * g * g);
        let q = (1.0 + 2.0 * E2 * E2 * big_p).sqrt();
        let r0 = -(big_p * E2 * p) / (1.0 + q)
            + (0.5 * a2 * (1.0 + 1.0 / q)
                - big_p * (1.0 - E2) * z2 / (q * (1.0 + q))
                - 0.5 * big_p * p * p)
                .max(0.0)
                .sqrt();
        let u = ((p - E2 * r0).powi(2) + z2).sqrt();
        let v = ((p - E2 * r0).powi(2) + (1.0 - E2) * z2).sqrt();
        let z0 = b2 * z / (A_M * v);
        Self {
            alt_m: u * (1.0 - b2 / (A_M * v)),
            polar_lat_rad: None,
            lat_num: z + EP2 * z0,
            p,
            x,
            y,
        }
    }

    fn lat_rad(&self) -> f64 {
        self.polar_lat_rad
            .unwrap_or_else(|| self.lat_num.atan2(self.p))
    }

    fn lon_rad(&self) -> f64 {
        match self.polar_lat_rad {
            Some(_) => 0.0,
            None => self.y.atan2(self.x),
        }
    }

    fn dcm_ned_from_ecef(&self) -> Matrix3 {
        match self.polar_lat_rad {
            Some(lat_rad) => dcm_ned_from_ecef(lat_rad, 0.0),
            None => {
                let hyp = self.lat_num.hypot(self.p);
                let (s_lat, c_lat) = (self.lat_num / hyp, self.p / hyp);
                let (s_lon, c_lon) = (self.y / self.p, self.x / self.p);
                ned_from_sines(s_lat, c_lat, s_lon, c_lon)
            }
        }
    }
}

/// Transport rate: the angular velocity of the NED frame relative to ECEF, in NED axes,
/// rad/s, for a body at `p` moving at `v_ned_mps` relative to the Earth:
/// (v_E/(R_N + h), −v_N/(R_M + h), −v_E tan φ/(R_N + h)), with the WGS-84 radii of
/// curvature R_N = a/√(1 − e² sin²φ) (prime vertical) and R_M = a(1 − e²)/(1 − e² sin²φ)^{3/2}
/// (meridian).
pub fn transport_rate_ned_rad_s(p: &Geodetic, v_ned_mps: &Vector3) -> Vector3 {
    let s = p.lat_rad.sin();
    let w = 1.0 - E2 * s * s;
    let r_n = A_M / w.sqrt();
    let r_m = A_M * (1.0 - E2) / (w * w.sqrt());
    Vector3::new(
        v_ned_mps.y / (r_n + p.alt_m),
        -v_ned_mps.x / (r_m + p.alt_m),
        -v_ned_mps.y * p.lat_rad.tan() / (r_n + p.alt_m),
    )
}

/// DCM from ECEF to the north–east–down frame at geodetic latitude/longitude (rad).
/// Its rows are the N, E and D unit vectors in ECEF components.
pub fn dcm_ned_from_ecef(lat_rad: f64, lon_rad: f64) -> Matrix3 {
    let (s_lat, c_lat) = lat_rad.sin_cos();
    let (s_lon, c_lon) = lon_rad.sin_cos();
    ned_from_sines(s_lat, c_lat, s_lon, c_lon)
}

/// `dcm_ned_from_ecef` from the sines and cosines of latitude and longitude.
fn ned_from_sines(s_lat: f64, c_lat: f64, s_lon: f64, c_lon: f64) -> Matrix3 {
    Matrix3::new(
        -s_lat * c_lon,
        -s_lat * s_lon,
        c_lat,
        -s_lon,
        c_lon,
        0.0,
        -c_lat * c_lon,
        -c_lat * s_lon,
        -s_lat,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_altitude_and_frame_alone_are_the_full_inversions_bit_for_bit() {
        let mut points = vec![
            Vector3::new(0.0, 0.0, 7.0e6),
            Vector3::new(0.0, 0.0, -6.4e6),
        ];
        for lat in (-90..=90).step_by(15) {
            for lon in (-180..180).step_by(45) {
                for alt in [-5.0e3, 0.0, 117.0, 86.0e3, 741.3e3, 3.6e7] {
                    let g = Geodetic::from_degrees(f64::from(lat), f64::from(lon), alt);
                    points.push(geodetic_to_ecef(&g));
                }
            }
        }
        for r in points {
            let (g, dcm) = ecef_to_geodetic_and_ned(&r);
            let (alt_m, dcm_alone) = altitude_and_ned(&r);
            assert_eq!(alt_m.to_bits(), g.alt_m.to_bits(), "{r:?}");
            for (a, b) in dcm.iter().zip(dcm_alone.iter()) {
                assert_eq!(a.to_bits(), b.to_bits(), "{r:?}");
            }
        }
    }

    #[test]
    fn equator_and_pole_points() {
        let r = geodetic_to_ecef(&Geodetic::from_degrees(0.0, 0.0, 0.0));
        assert!((r - Vector3::new(A_M, 0.0, 0.0)).norm() < 1e-9);
        let r = geodetic_to_ecef(&Geodetic::from_degrees(90.0, 0.0, 0.0));
        assert!((r - Vector3::new(0.0, 0.0, B_M)).norm() < 1e-6);
    }

    #[test]
    fn round_trip_over_globe_and_altitudes() {
        // −10 km … 2000 km, pole to pole including the poles and the equator.
        for lat_deg in (-90..=90).step_by(5) {
            for lon_deg in (-180..=180).step_by(45) {
                for alt_m in [-10_000.0, 0.0, 117.0, 86_000.0, 741_300.0, 2_000_000.0] {
                    let p = Geodetic::from_degrees(lat_deg as f64, lon_deg as f64, alt_m);
                    let r = geodetic_to_ecef(&p);
                    let back = ecef_to_geodetic(&r);
                    assert!((back.lat_rad - p.lat_rad).abs() < 1e-9, "{p:?} -> {back:?}");
                    assert!((back.alt_m - alt_m).abs() < 1e-3, "{p:?} -> {back:?}");
                    let r2 = geodetic_to_ecef(&back);
                    assert!((r2 - r).norm() < 1e-3, "{p:?}");
                }
            }
        }
    }

    #[test]
    fn ned_from_the_inversion_equals_the_trigonometric_one() {
        for (lat, lon, alt) in [
            (34.57, -120.6, 117.0),
            (-80.0, 170.0, 741e3),
            (0.0, 0.0, 0.0),
            (89.9, 45.0, 2e6),
        ] {
            let p = Geodetic::from_degrees(lat, lon, alt);
            let (g, c) = ecef_to_geodetic_and_ned(&geodetic_to_ecef(&p));
            assert!((c - dcm_ned_from_ecef(g.lat_rad, g.lon_rad)).norm() < 1e-12);
        }
    }

    #[test]
    fn ned_dcm_is_orthonormal_and_down_is_geodetic_normal() {
        let (lat, lon) = (34.576_f64.to_radians(), -120.632_f64.to_radians());
        let c = dcm_ned_from_ecef(lat, lon);
        assert!((c * c.transpose() - Matrix3::identity()).norm() < 1e-14);
        assert!((c.determinant() - 1.0).abs() < 1e-14);
        // Moving 1 m "up" (−D) from a point raises its geodetic height by 1 m.
        let p = Geodetic {
            lat_rad: lat,
            lon_rad: lon,
            alt_m: 100.0,
        };
        let up_ecef = -c.transpose() * Vector3::z();
        let q = ecef_to_geodetic(&(geodetic_to_ecef(&p) + up_ecef));
        assert!((q.alt_m - 101.0).abs() < 1e-6);
        assert!((q.lat_rad - lat).abs() < 1e-12);
    }
}
