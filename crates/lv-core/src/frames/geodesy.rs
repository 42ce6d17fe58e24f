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

/// ECEF position (m) → geodetic, by one step of Bowring's iteration (Bowring 1976, Survey
/// Review 23(181)) from his improved start in the parametric latitude β,
/// tan β₀ = (b z / a p)(1 + e′² b / r) (Bowring 1985, Survey Review 28(218)); the height is
/// h = p cos φ + z sin φ − a √(1 − e² sin² φ), well conditioned at every latitude. No
/// trigonometry and no cube root: four square roots and a few divisions. Its error from
/// the converged iteration is below 3e-13 rad (2 µm on the ground) and the height's is at
/// rounding (1e-8 m) from −10 km to 4·10⁸ m (tested here, and against `pymap3d` in Python);
/// outside the ellipsoid's evolute (|r| > 43 km), where every flight is. Poles (x = y = 0)
/// are handled exactly.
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

/// The height above the ellipsoid at an ECEF position, m: [`ecef_to_geodetic`]'s height,
/// the same bits, without the angles or the frame (a root finder's function).
pub fn altitude_m(r_ecef: &Vector3) -> f64 {
    Inversion::of(r_ecef).alt_m
}

/// Bowring's inversion up to the angles: the height, each angle as the pair its arc
/// tangent takes, and their sines and cosines.
struct Inversion {
    alt_m: f64,
    /// Latitude: atan2(lat_num, lat_den).
    lat_num: f64,
    lat_den: f64,
    /// Longitude: atan2(lon_num, lon_den).
    lon_num: f64,
    lon_den: f64,
    s_lat: f64,
    c_lat: f64,
    s_lon: f64,
    c_lon: f64,
}

impl Inversion {
    fn of(r_ecef: &Vector3) -> Self {
        let (x, y, z) = (r_ecef.x, r_ecef.y, r_ecef.z);
        let p = (x * x + y * y).sqrt();
        if p < 1e-9 {
            // On the polar axis: latitude ±90° (atan2(±1, 0) is ±π/2 exactly), longitude 0,
            // height above the pole.
            let s_lat = if z >= 0.0 { 1.0 } else { -1.0 };
            return Self {
                alt_m: z.abs() - B_M,
                lat_num: s_lat,
                lat_den: 0.0,
                lon_num: 0.0,
                lon_den: 1.0,
                s_lat,
                c_lat: 0.0,
                s_lon: 0.0,
                c_lon: 1.0,
            };
        }
        let r = (x * x + y * y + z * z).sqrt();
        // The parametric latitude's tangent as a ratio, tan β₀ = n / d with
        // n = b z (r + e′² b) and d = a p r, so sin β₀ = n/h and cos β₀ = d/h with
        // h = √(n² + d²). Bowring's latitude ratio (z + e′² b sin³β₀) / (p − e² a cos³β₀)
        // is taken times h³: the same ratio without a division (its scale is undone by
        // the normalization below). No overflow below |r| ~ 1e15 m.
        let (n, d) = (B_M * z * (r + EP2 * B_M), A_M * p * r);
        let h = (n * n + d * d).sqrt();
        let h3 = h * h * h;
        let lat_num = z * h3 + EP2 * B_M * n * n * n;
        let lat_den = p * h3 - E2 * A_M * d * d * d;
        let hyp = (lat_num * lat_num + lat_den * lat_den).sqrt();
        let inv_hyp = 1.0 / hyp;
        let (s_lat, c_lat) = (lat_num * inv_hyp, lat_den * inv_hyp);
        // The height p cos φ + z sin φ − a √(1 − e² sin²φ) over the one hypotenuse: two
        // independent roots and one division rather than a chain of them.
        let w = (lat_den * lat_den + (1.0 - E2) * lat_num * lat_num).sqrt();
        let inv_p = 1.0 / p;
        Self {
            alt_m: (p * lat_den + z * lat_num - A_M * w) / hyp,
            lat_num,
            lat_den,
            lon_num: y,
            lon_den: x,
            s_lat,
            c_lat,
            s_lon: y * inv_p,
            c_lon: x * inv_p,
        }
    }

    fn lat_rad(&self) -> f64 {
        crate::math::atan2(self.lat_num, self.lat_den)
    }

    fn lon_rad(&self) -> f64 {
        crate::math::atan2(self.lon_num, self.lon_den)
    }

    fn dcm_ned_from_ecef(&self) -> Matrix3 {
        ned_from_sines(self.s_lat, self.c_lat, self.s_lon, self.c_lon)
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
pub(super) fn ned_from_sines(s_lat: f64, c_lat: f64, s_lon: f64, c_lon: f64) -> Matrix3 {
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
            assert_eq!(altitude_m(&r).to_bits(), g.alt_m.to_bits(), "{r:?}");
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
    fn val_one_bowring_step_meets_its_stated_error_from_the_ground_to_the_moon() {
        // Round trip through the closed-form forward map: latitude within 5e-13 rad, height
        // within rounding (1e-8 m plus 1e-15 of the radius), every latitude, −10 km to
        // 4e8 m.
        for i in 0..=3600 {
            let lat_deg = -89.999 + f64::from(i) * (179.998 / 3600.0);
            for alt_m in [-10e3, 0.0, 1e3, 86e3, 400e3, 741.3e3, 2e6, 1e7, 3.6e7, 4e8] {
                let p = Geodetic::from_degrees(lat_deg, 17.0, alt_m);
                let r = geodetic_to_ecef(&p);
                let back = ecef_to_geodetic(&r);
                assert!(
                    (back.lat_rad - p.lat_rad).abs() < 5e-13,
                    "{p:?} -> {back:?}"
                );
                let tol_m = 1e-8 + 1e-15 * r.norm();
                assert!((back.alt_m - alt_m).abs() < tol_m, "{p:?} -> {back:?}");
                assert!(
                    (back.lon_rad - p.lon_rad).abs() < 1e-15,
                    "{p:?} -> {back:?}"
                );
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
