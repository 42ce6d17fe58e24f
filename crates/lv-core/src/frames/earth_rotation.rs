//! The Earth rotation angle and the ECEF ↔ ECI transformation.

use super::rotation::r3;
use super::wgs84::OMEGA_RAD_S;
use super::{Matrix3, Vector3};
use std::f64::consts::TAU;

/// An instant on the UT1 time scale, kept as a two-part Julian date for precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Epoch {
    /// Julian day number part (e.g. 2451545.0), days.
    pub jd_whole: f64,
    /// Fraction of the day on top of `jd_whole`, days.
    pub jd_fraction: f64,
}

impl Epoch {
    /// Parses an RFC 3339 UTC timestamp (`2026-06-01T18:30:00Z`) and applies UT1 − UTC
    /// (s; |UT1 − UTC| < 0.9 s by definition, so zero is a fair default for trajectory work).
    /// Leap seconds inside the timestamp's day are not modelled.
    pub fn from_utc_rfc3339(text: &str, ut1_minus_utc_s: f64) -> Result<Self, String> {
        let t = chrono::DateTime::parse_from_rfc3339(text)
            .map_err(|e| format!("not an RFC 3339 timestamp ({e}), e.g. 2026-06-01T18:30:00Z"))?;
        let unix_s = t.timestamp() as f64;
        let sub_s = f64::from(t.timestamp_subsec_nanos()) * 1e-9 + ut1_minus_utc_s;
        // JD 2440587.5 is 1970-01-01T00:00:00.
        let days = (unix_s / 86_400.0).floor();
        let sec_of_day = unix_s - days * 86_400.0 + sub_s;
        Ok(Self {
            jd_whole: 2_440_587.5 + days,
            jd_fraction: sec_of_day / 86_400.0,
        })
    }

    /// The J2000.0 epoch, 2000-01-01T12:00:00 UT1.
    pub fn j2000() -> Self {
        Self {
            jd_whole: 2_451_545.0,
            jd_fraction: 0.0,
        }
    }
}

/// Earth rotation angle θ at a UT1 epoch, rad in [0, 2π).
///
/// IERS Conventions (2010), eq. 5.15: θ = 2π (0.7790572732640 + 1.00273781191135448 Tu),
/// Tu = JD(UT1) − 2451545.0, evaluated with the day fractions kept apart as in SOFA's
/// `iauEra00`. Checked against ERFA's `era00` in `tests/val_frames.rs`.
pub fn earth_rotation_angle_rad(epoch: &Epoch) -> f64 {
    let (d1, d2) = if epoch.jd_whole < epoch.jd_fraction {
        (epoch.jd_fraction, epoch.jd_whole)
    } else {
        (epoch.jd_whole, epoch.jd_fraction)
    };
    let tu = (d1 - 2_451_545.0) + d2;
    let f = d1.rem_euclid(1.0) + d2.rem_euclid(1.0);
    (TAU * (f + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * tu)).rem_euclid(TAU)
}

/// The rotation of ECEF relative to ECI: θ(t) = θ0 + ω t about the common z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthRotation {
    /// Earth rotation angle at mission time t = 0, rad.
    pub angle_at_epoch_rad: f64,
    /// Rotation rate ω, rad/s.
    pub omega_rad_s: f64,
}

impl EarthRotation {
    /// WGS-84 rotation rate with the Earth rotation angle of `epoch` at t = 0.
    pub fn from_epoch(epoch: &Epoch) -> Self {
        Self {
            angle_at_epoch_rad: earth_rotation_angle_rad(epoch),
            omega_rad_s: OMEGA_RAD_S,
        }
    }

    /// Earth angular velocity relative to inertial space, in ECEF (and ECI) components, rad/s.
    pub fn omega_ecef(&self) -> Vector3 {
        Vector3::new(0.0, 0.0, self.omega_rad_s)
    }

    /// Rotation angle at mission time `t_s`, rad (not reduced modulo 2π).
    pub fn angle_rad(&self, t_s: f64) -> f64 {
        self.angle_at_epoch_rad + self.omega_rad_s * t_s
    }

    /// `dcm_ecef_from_eci` at mission time `t_s`.
    pub fn dcm_ecef_from_eci(&self, t_s: f64) -> Matrix3 {
        r3(self.angle_rad(t_s))
    }

    /// `dcm_eci_from_ecef` at mission time `t_s`.
    pub fn dcm_eci_from_ecef(&self, t_s: f64) -> Matrix3 {
        r3(-self.angle_rad(t_s))
    }

    /// Inertial velocity in ECEF axes, `v_ecef + ω × r_ecef`, m/s, of a body at `r_ecef` (m)
    /// moving at `v_ecef` (m/s) relative to the Earth.
    pub fn v_inertial_ecef(&self, r_ecef: &Vector3, v_ecef: &Vector3) -> Vector3 {
        v_ecef + self.omega_ecef().cross(r_ecef)
    }

    /// ECEF position and Earth-relative velocity → ECI position and inertial velocity:
    /// `v_eci = C (v_ecef + ω × r_ecef)`.
    pub fn ecef_to_eci(&self, t_s: f64, r_ecef: &Vector3, v_ecef: &Vector3) -> (Vector3, Vector3) {
        let c = self.dcm_eci_from_ecef(t_s);
        (c * r_ecef, c * self.v_inertial_ecef(r_ecef, v_ecef))
    }

    /// ECI position and inertial velocity → ECEF position and Earth-relative velocity.
    pub fn eci_to_ecef(&self, t_s: f64, r_eci: &Vector3, v_eci: &Vector3) -> (Vector3, Vector3) {
        let c = self.dcm_ecef_from_eci(t_s);
        let r_ecef = c * r_eci;
        (r_ecef, c * v_eci - self.omega_ecef().cross(&r_ecef))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn era_at_j2000_is_the_iers_constant() {
        let era = earth_rotation_angle_rad(&Epoch::j2000());
        assert!((era - TAU * 0.779_057_273_264_0).abs() < 1e-12);
    }

    #[test]
    fn epoch_parsing() {
        let e = Epoch::from_utc_rfc3339("2000-01-01T12:00:00Z", 0.0).unwrap();
        assert_eq!(e.jd_whole + e.jd_fraction, 2_451_545.0);
        let e = Epoch::from_utc_rfc3339("2026-12-12T06:00:00+00:00", 0.5).unwrap();
        assert!((e.jd_fraction - (6.0 * 3600.0 + 0.5) / 86_400.0).abs() < 1e-15);
        assert!(Epoch::from_utc_rfc3339("yesterday", 0.0).is_err());
    }

    #[test]
    fn ecef_eci_round_trip_over_a_day() {
        let rot = EarthRotation::from_epoch(&Epoch::j2000());
        let r = Vector3::new(-2_500_000.0, -4_500_000.0, 3_600_000.0);
        let v = Vector3::new(120.0, -300.0, 7_000.0);
        let mut t = 0.0;
        while t <= 86_400.0 {
            let (ri, vi) = rot.ecef_to_eci(t, &r, &v);
            let (r2, v2) = rot.eci_to_ecef(t, &ri, &vi);
            assert!((r2 - r).norm() < 1e-8 && (v2 - v).norm() < 1e-11, "t = {t}");
            t += 600.0;
        }
    }

    #[test]
    fn a_point_fixed_on_earth_moves_at_omega_r_in_eci() {
        let rot = EarthRotation::from_epoch(&Epoch::j2000());
        let r = Vector3::new(6_378_137.0, 0.0, 0.0);
        let (_, vi) = rot.ecef_to_eci(1234.0, &r, &Vector3::zeros());
        assert!((vi.norm() - OMEGA_RAD_S * 6_378_137.0).abs() < 1e-9);
        // After one sidereal rotation the frames realign.
        let t_sidereal = TAU / OMEGA_RAD_S;
        let d = rot.dcm_eci_from_ecef(t_sidereal) - rot.dcm_eci_from_ecef(0.0);
        assert!(d.norm() < 1e-12);
    }
}
