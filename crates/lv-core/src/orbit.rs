//! Osculating orbital elements from an inertial state.

use crate::frames::Vector3;
use std::f64::consts::TAU;

/// Classical orbital elements (angles in rad) and derived quantities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitalElements {
    /// Semi-major axis, m (negative for a hyperbola).
    pub semi_major_axis_m: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// Inclination, rad in [0, π].
    pub inclination_rad: f64,
    /// Right ascension of the ascending node, rad in [0, 2π) (in the ECI frame of lvs,
    /// whose x axis is the Greenwich meridian at the Earth rotation angle zero).
    pub raan_rad: f64,
    /// Argument of perigee, rad in [0, 2π).
    pub arg_perigee_rad: f64,
    /// True anomaly, rad in [0, 2π).
    pub true_anomaly_rad: f64,
    /// Perigee radius, m.
    pub perigee_radius_m: f64,
    /// Apogee radius, m (infinite when unbound).
    pub apogee_radius_m: f64,
    /// The radius the altitudes are above: the planet's equatorial radius, m.
    pub reference_radius_m: f64,
}

impl OrbitalElements {
    /// Elements of the ECI state (`r_eci` m, `v_eci` m/s) about a body of parameter
    /// `mu_m3_s2` and equatorial radius `reference_radius_m` (m, what altitudes are above).
    /// Circular or equatorial orbits get the usual conventions: zero argument of perigee
    /// (anomaly from the node) or zero node.
    pub fn from_state(
        r_eci: &Vector3,
        v_eci: &Vector3,
        mu_m3_s2: f64,
        reference_radius_m: f64,
    ) -> Self {
        let r = r_eci.norm();
        let v2 = v_eci.norm_squared();
        let h = r_eci.cross(v_eci);
        let node = Vector3::z().cross(&h);
        let e_vec = ((v2 - mu_m3_s2 / r) * r_eci - r_eci.dot(v_eci) * v_eci) / mu_m3_s2;
        let e = e_vec.norm();
        let energy = 0.5 * v2 - mu_m3_s2 / r;
        let a = -mu_m3_s2 / (2.0 * energy);
        let i = (h.z / h.norm()).clamp(-1.0, 1.0).acos();
        let small = 1e-11;
        let angle = |from: &Vector3, to: &Vector3, positive: bool| {
            let c = (from.dot(to) / (from.norm() * to.norm()))
                .clamp(-1.0, 1.0)
                .acos();
            if positive {
                c
            } else {
                TAU - c
            }
        };
        let raan = if node.norm() > small * h.norm() {
            angle(&Vector3::x(), &node, node.y >= 0.0)
        } else {
            0.0
        };
        let (argp, nu) = if e > small {
            let argp = if node.norm() > small * h.norm() {
                angle(&node, &e_vec, e_vec.z >= 0.0)
            } else {
                e_vec.y.atan2(e_vec.x).rem_euclid(TAU)
            };
            (argp, angle(&e_vec, r_eci, r_eci.dot(v_eci) >= 0.0))
        } else if node.norm() > small * h.norm() {
            (0.0, angle(&node, r_eci, r_eci.z >= 0.0))
        } else {
            (0.0, r_eci.y.atan2(r_eci.x).rem_euclid(TAU))
        };
        let p = h.norm_squared() / mu_m3_s2;
        Self {
            semi_major_axis_m: a,
            eccentricity: e,
            inclination_rad: i,
            raan_rad: raan,
            arg_perigee_rad: argp,
            true_anomaly_rad: nu,
            perigee_radius_m: p / (1.0 + e),
            apogee_radius_m: if e < 1.0 {
                p / (1.0 - e)
            } else {
                f64::INFINITY
            },
            reference_radius_m,
        }
    }

    /// Perigee altitude above the equatorial radius, m.
    pub fn perigee_altitude_m(&self) -> f64 {
        self.perigee_radius_m - self.reference_radius_m
    }

    /// Apogee altitude above the equatorial radius, m.
    pub fn apogee_altitude_m(&self) -> f64 {
        self.apogee_radius_m - self.reference_radius_m
    }

    /// Mean altitude: the semi-major axis less the equatorial radius, m (the mean of
    /// the perigee and apogee altitudes; a circular orbit's altitude as launch providers
    /// quote it). Infinite for an unbound orbit.
    pub fn mean_altitude_m(&self) -> f64 {
        if self.semi_major_axis_m > 0.0 {
            self.semi_major_axis_m - self.reference_radius_m
        } else {
            f64::INFINITY
        }
    }
}

/// Time since the osculating apoapsis of the two-body orbit through (`r` m, `v` m/s, any
/// inertial frame, or ECEF position with inertial velocity) and the period, both s: from
/// Kepler's equation, M = E − e sin E, time since apoapsis = (M − π)/n wrapped to
/// (−P/2, P/2], negative before the apoapsis. `None` for an unbound or circular orbit,
/// which has no apoapsis. The value jumps by one period at periapsis.
pub fn time_since_apoapsis_s(r: &Vector3, v: &Vector3, mu_m3_s2: f64) -> Option<(f64, f64)> {
    let r_norm = r.norm();
    let energy = 0.5 * v.norm_squared() - mu_m3_s2 / r_norm;
    if energy >= 0.0 {
        return None;
    }
    let a = -mu_m3_s2 / (2.0 * energy);
    // e cos E and e sin E from the radius and the radial velocity.
    let e_cos = 1.0 - r_norm / a;
    let e_sin = r.dot(v) / (mu_m3_s2 * a).sqrt();
    let e = e_cos.hypot(e_sin);
    if e < 1e-9 {
        return None;
    }
    let big_e = e_sin.atan2(e_cos);
    let mean_anomaly = big_e - e_sin;
    let n = (mu_m3_s2 / (a * a * a)).sqrt();
    let mut since = mean_anomaly - std::f64::consts::PI;
    if since <= -std::f64::consts::PI {
        since += TAU;
    }
    Some((since / n, TAU / n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::wgs84;

    /// Kepler propagation by hand: E from M by Newton, position and velocity in the
    /// perifocal frame (Vallado, Algorithm 2 with the perifocal formulas of Sec. 2.3).
    fn kepler_state(a: f64, e: f64, mean_anomaly: f64, mu: f64) -> (Vector3, Vector3) {
        let mut big_e = mean_anomaly;
        for _ in 0..50 {
            big_e -= (big_e - e * big_e.sin() - mean_anomaly) / (1.0 - e * big_e.cos());
        }
        let b = a * (1.0 - e * e).sqrt();
        let r = Vector3::new(a * (big_e.cos() - e), b * big_e.sin(), 0.0);
        let edot = (mu / (a * a * a)).sqrt() / (1.0 - e * big_e.cos());
        let v = Vector3::new(-a * big_e.sin() * edot, b * big_e.cos() * edot, 0.0);
        (r, v)
    }

    #[test]
    fn val_time_since_apoapsis_inverts_keplers_equation() {
        let mu = wgs84::GM_M3_S2;
        // A suborbital coast (perigee inside the Earth) and an elliptic orbit.
        for (a, e) in [(4.2e6, 0.55), (7.0e6, 0.01), (2.0e7, 0.7)] {
            let n = (mu / (a * a * a)).sqrt();
            for m in [0.1, 1.0, 2.9, 3.1, 3.13, 3.2, 4.0, 6.0] {
                let (r, v) = kepler_state(a, e, m, mu);
                let (since, period) = time_since_apoapsis_s(&r, &v, mu).unwrap();
                let mut expected = m - std::f64::consts::PI;
                if expected <= -std::f64::consts::PI {
                    expected += TAU;
                }
                assert!((period - TAU / n).abs() < 1e-9 * period);
                assert!(
                    (since - expected / n).abs() < 1e-6,
                    "a {a} e {e} M {m}: {since} vs {}",
                    expected / n
                );
            }
        }
        let (r, v) = kepler_state(7.0e6, 0.0, 1.0, mu);
        assert!(time_since_apoapsis_s(&r, &v, mu).is_none());
        assert!(time_since_apoapsis_s(&r, &(2.0 * v), mu).is_none());
    }

    #[test]
    fn val_vallado_example_2_5() {
        // Vallado, Fundamentals of Astrodynamics and Applications (4th ed.), Example 2-5
        // (RV2COE): r = (6524.834, 6862.875, 6448.296) km, v = (4.901327, 5.533756,
        // −1.976341) km/s → a = 36127.343 km, e = 0.832853, i = 87.870°, Ω = 227.898°,
        // ω = 53.38°, ν = 92.335°.
        let r = Vector3::new(6_524_834.0, 6_862_875.0, 6_448_296.0);
        let v = Vector3::new(4_901.327, 5_533.756, -1_976.341);
        let el = OrbitalElements::from_state(&r, &v, 3.986_004_418e14, wgs84::A_M);
        assert!(
            (el.semi_major_axis_m / 36_127_343.0 - 1.0).abs() < 1e-5,
            "{el:?}"
        );
        assert!((el.eccentricity - 0.832_853).abs() < 1e-5);
        assert!((el.inclination_rad.to_degrees() - 87.870).abs() < 1e-3);
        assert!((el.raan_rad.to_degrees() - 227.898).abs() < 1e-3);
        assert!((el.arg_perigee_rad.to_degrees() - 53.38).abs() < 1e-2);
        assert!((el.true_anomaly_rad.to_degrees() - 92.335).abs() < 1e-3);
    }

    #[test]
    fn circular_polar_orbit() {
        let mu = wgs84::GM_M3_S2;
        let r0 = wgs84::A_M + 741_300.0;
        let v0 = (mu / r0).sqrt();
        let el = OrbitalElements::from_state(
            &Vector3::new(r0, 0.0, 0.0),
            &Vector3::new(
                0.0,
                v0 * (98.3f64).to_radians().cos(),
                v0 * (98.3f64).to_radians().sin(),
            ),
            mu,
            wgs84::A_M,
        );
        assert!(el.eccentricity < 1e-12);
        assert!((el.inclination_rad.to_degrees() - 98.3).abs() < 1e-9);
        assert!((el.perigee_altitude_m() - 741_300.0).abs() < 1e-6);
        assert!((el.apogee_altitude_m() - 741_300.0).abs() < 1e-6);
    }
}
