//! The instantaneous impact point (IIP): where the vehicle would come down if its thrust
//! and drag stopped now — the vacuum two-body (Kepler) arc from the current state to the
//! planet's surface, with the planet turning under it for the time of flight.
//!
//! The arc lies in the plane of the inertial position and velocity; its radius at an angle
//! θ past the current position is the conic's, r = p / (1 + e cos(ν0 + θ)). The impact is
//! the first θ where the arc meets the planet's shape (WGS-84 or a sphere; where it does
//! not depend on the turn about the polar axis), located on the shape's smooth surface
//! level ((x² + y²)/a² + z²/b² − 1, the height's sign): bracketed by the arc's closed-form
//! crossings of the polar- and equatorial-radius spheres, between which the surface lies,
//! and located by Newton's method on the level and its exact derivative along the arc,
//! kept inside the bracket; the time of flight is Kepler's equation between the eccentric anomalies
//! of the two points, E0 from the state (tan E0 = r·v / √(μa) / (1 − r/a)) and E1 on the
//! descending branch (cos E1 = (1 − r1/a)/e, sin E1 < 0).

use crate::frames::{EarthRotation, Geodetic, PlanetShape, Vector3};
use crate::model::Mission;
use std::f64::consts::TAU;

/// What the IIP depends on: the planet's shape, its gravitational parameter and its turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planet {
    /// The surface.
    pub shape: PlanetShape,
    /// μ of the gravity model, m³/s² (`None`: a model without one).
    pub mu_m3_s2: Option<f64>,
    /// The turn, with its angle at mission time zero.
    pub earth_rotation: EarthRotation,
}

impl Planet {
    /// `mission`'s planet.
    pub fn of(mission: &Mission) -> Self {
        Self {
            shape: mission.shape,
            mu_m3_s2: mission.gravity.mu_m3_s2(),
            earth_rotation: mission.earth_rotation,
        }
    }
}

/// Where and when the arc from a state meets the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactPoint {
    /// Time from the state to the impact, s.
    pub time_of_flight_s: f64,
    /// The impact point, geodetic on the planet's shape (height zero).
    pub position: Geodetic,
    /// Inertial speed at the impact, m/s.
    pub v_inertial_mps: f64,
}

/// Angle tolerance of the located impact, rad (6 µm on the Earth's surface): the last
/// Newton step is below it.
const ANGLE_TOLERANCE_RAD: f64 = 1e-12;
/// Most steps of the impact's location (Newton's, or a bisection where a Newton step would
/// leave the bracket); from the bracket's secant point it takes three to five.
const MAX_LOCATION_STEPS: usize = 200;
/// A state this close to the surface, or below it, is its own impact point, m.
const ON_THE_GROUND_M: f64 = 1e-3;
/// Eccentricities closer to 1 than this are a radial (rectilinear) arc, not solved here.
const RADIAL_ECCENTRICITY_MARGIN: f64 = 1e-9;

/// The IIP of the state at mission time `t_s` (`r_ecef` m, `v_ecef` m/s Earth-relative) on
/// `planet`, or `None` where the arc has none: a planet without orbits (a plane)
/// or a gravity model without a μ, an unbound or radial arc (e within 1e-9 of 1 or above:
/// a fall from rest on a planet that does not turn), an arc whose perigee clears the
/// surface (an orbit). A state within 1 mm of the surface or below it is its own impact
/// point.
pub fn instantaneous_impact_point(
    planet: &Planet,
    t_s: f64,
    r_ecef: &Vector3,
    v_ecef: &Vector3,
) -> Option<ImpactPoint> {
    let shape = planet.shape;
    let mu = planet.mu_m3_s2?;
    if !shape.has_orbits() {
        return None;
    }
    let (r_eci, v_eci) = planet.earth_rotation.ecef_to_eci(t_s, r_ecef, v_ecef);
    if shape.altitude_m(&r_eci) <= ON_THE_GROUND_M {
        return Some(ImpactPoint {
            time_of_flight_s: 0.0,
            position: shape.ecef_to_geodetic(r_ecef),
            v_inertial_mps: v_eci.norm(),
        });
    }
    let arc = Arc::of(&r_eci, &v_eci, mu);
    let e = arc.eccentricity;
    // NaN elements (a degenerate state) fail the first test.
    let bound = e < 1.0 - RADIAL_ECCENTRICITY_MARGIN && arc.semi_major_axis_m > 0.0;
    if !bound {
        return None;
    }
    // The polar radius is the surface's lowest point: a perigee above it is an orbit.
    let polar_radius_m = shape.polar_radius_m();
    let p = arc.semi_latus_rectum_m;
    let perigee_radius_m = p / (1.0 + e);
    if perigee_radius_m > polar_radius_m {
        return None;
    }
    let u_r = r_eci.normalize();
    let u_t = arc.h.normalize().cross(&u_r);
    let (nu0, sin_nu0, cos_nu0) = (arc.nu0_rad, arc.sin_nu0, arc.cos_nu0);
    // The point an angle θ along the arc and its rate, d/dθ (r û) = r′ û + r û′ with
    // r′ = r² e sin(ν0 + θ) / p and û′ = −sin θ u_r + cos θ u_t.
    let at_with_rate = |theta: f64| {
        let (s, c) = crate::math::sin_cos(theta);
        // cos(ν0 + θ) from the angle-sum identity: one sine-cosine an evaluation.
        let r = p / (1.0 + e * (cos_nu0 * c - sin_nu0 * s));
        let dr = r * r * e * (sin_nu0 * c + cos_nu0 * s) / p;
        let u = c * u_r + s * u_t;
        (r * u, dr * u + r * (c * u_t - s * u_r))
    };
    let at = |theta: f64| at_with_rate(theta).0;
    // The surface lies between the polar and the equatorial radius, and on the descending
    // branch the arc's radius falls: the impact lies between the arc's crossings of those
    // two spheres, r = p / (1 + e cos ν) at cos ν = (p/R − 1)/e with ν in (π, 2π). The
    // equatorial crossing is the lower end only when it is still ahead of the state.
    let equatorial_radius_m = shape.equatorial_radius_m();
    let angle_to = |radius_m: f64| {
        let nu = TAU - ((p / radius_m - 1.0) / e).clamp(-1.0, 1.0).acos();
        (nu - nu0).rem_euclid(TAU)
    };
    let theta_hi = angle_to(polar_radius_m);
    let theta_lo = if r_eci.norm() > equatorial_radius_m && perigee_radius_m < equatorial_radius_m {
        angle_to(equatorial_radius_m).min(theta_hi)
    } else {
        0.0
    };
    // Located on the surface level, which has the height's sign and zero without its
    // inversion.
    let below = |theta: f64| -shape.surface_level(&at(theta));
    let lo = (theta_lo, below(theta_lo));
    let hi = (theta_hi, below(theta_hi));
    let theta = if lo.1 >= 0.0 {
        // On the surface at the lower end already (an equatorial crossing).
        theta_lo
    } else if hi.1 < 0.0 {
        // Above the surface at the polar radius: only by rounding, at the poles.
        theta_hi
    } else {
        // d(below)/dθ = −∇level · d(at)/dθ.
        locate_angle(
            |theta| {
                let (x, dx) = at_with_rate(theta);
                (
                    -shape.surface_level(&x),
                    -shape.surface_level_gradient(&x).dot(&dx),
                )
            },
            lo,
            hi,
        )
    };
    let r_impact_eci = at(theta);
    let tof = time_of_flight_s(
        mu,
        arc.semi_major_axis_m,
        e,
        &r_eci,
        &v_eci,
        r_impact_eci.norm(),
    );
    let t_impact = t_s + tof;
    let r_impact_ecef = planet.earth_rotation.dcm_ecef_from_eci(t_impact) * r_impact_eci;
    let v_impact = (mu * (2.0 / r_impact_eci.norm() - 1.0 / arc.semi_major_axis_m)).sqrt();
    let mut position = shape.ecef_to_geodetic(&r_impact_ecef);
    position.alt_m = 0.0;
    Some(ImpactPoint {
        time_of_flight_s: tof,
        position,
        v_inertial_mps: v_impact,
    })
}

/// What the impact needs of the conic through a state: its shape and where on it the state
/// is, without the orientation of its plane (the elements' inclination, node and perigee,
/// [`crate::orbit::OrbitalElements`], and their arc cosines).
struct Arc {
    /// Specific angular momentum r × v, m²/s.
    h: Vector3,
    /// p = h²/μ, m.
    semi_latus_rectum_m: f64,
    /// a = 1 / (2/r − v²/μ), m (negative for an unbound arc).
    semi_major_axis_m: f64,
    eccentricity: f64,
    /// True anomaly ν0 of the state, rad in [0, 2π), and its sine and cosine.
    nu0_rad: f64,
    sin_nu0: f64,
    cos_nu0: f64,
}

impl Arc {
    /// The arc of the inertial state `r_eci` (m), `v_eci` (m/s) about μ (m³/s²), from the
    /// conic's polar equation: e cos ν0 = p/r − 1 and e sin ν0 = |h| (r·v) / (μ r) (the
    /// radial speed ṙ = (μ/|h|) e sin ν), so ν0, its sine and cosine take one arc tangent
    /// and e one square root.
    fn of(r_eci: &Vector3, v_eci: &Vector3, mu: f64) -> Self {
        let r = r_eci.norm();
        let h = r_eci.cross(v_eci);
        let h2 = h.norm_squared();
        let p = h2 / mu;
        let e_cos = p / r - 1.0;
        let e_sin = h2.sqrt() * r_eci.dot(v_eci) / (mu * r);
        let e = (e_cos * e_cos + e_sin * e_sin).sqrt();
        Self {
            h,
            semi_latus_rectum_m: p,
            semi_major_axis_m: 1.0 / (2.0 / r - v_eci.norm_squared() / mu),
            eccentricity: e,
            nu0_rad: crate::math::atan2(e_sin, e_cos).rem_euclid(TAU),
            sin_nu0: e_sin / e,
            cos_nu0: e_cos / e,
        }
    }
}

/// The angle (rad) in the bracket from `lo` to `hi` (each an angle and `g` there, with
/// g(lo) < 0 ≤ g(hi)) where `g` (which gives its value and derivative) changes sign:
/// Newton's method from the bracket's secant point, the bracket narrowed at every step and
/// a step that would leave it replaced by a bisection, until a step is under
/// [`ANGLE_TOLERANCE_RAD`] (or the bracket is). Quadratic where `g` is smooth, so three to
/// five evaluations instead of a bracketing method's eight to twelve to the same tolerance.
fn locate_angle(g: impl Fn(f64) -> (f64, f64), lo: (f64, f64), hi: (f64, f64)) -> f64 {
    let ((mut a, g_a), (mut b, g_b)) = (lo, hi);
    let secant = b - g_b * (b - a) / (g_b - g_a);
    let mut theta = if secant > a && secant < b {
        secant
    } else {
        0.5 * (a + b)
    };
    for _ in 0..MAX_LOCATION_STEPS {
        let (value, slope) = g(theta);
        if value == 0.0 {
            return theta;
        }
        if value > 0.0 {
            b = theta;
        } else {
            a = theta;
        }
        let newton = theta - value / slope;
        let next = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        let step = (next - theta).abs();
        theta = next;
        if step <= ANGLE_TOLERANCE_RAD || b - a <= ANGLE_TOLERANCE_RAD {
            break;
        }
    }
    theta
}

/// Time from the state (`r_eci` m, `v_eci` m/s) to the first point of radius `r1_m` on the
/// descending branch of its ellipse (semi-major axis `a_m`, eccentricity `e`, about μ), s:
/// Kepler's equation M = E − e sin E between the two eccentric anomalies.
fn time_of_flight_s(mu: f64, a_m: f64, e: f64, r_eci: &Vector3, v_eci: &Vector3, r1_m: f64) -> f64 {
    // e sin E0 = r·v / √(μa), e cos E0 = 1 − r/a.
    let e0 = (r_eci.dot(v_eci) / (mu * a_m).sqrt())
        .atan2(1.0 - r_eci.norm() / a_m)
        .rem_euclid(TAU);
    let cos_e1 = ((1.0 - r1_m / a_m) / e).clamp(-1.0, 1.0);
    let e1 = TAU - cos_e1.acos();
    let mean = |big_e: f64| big_e - e * big_e.sin();
    let mut dm = mean(e1) - mean(e0);
    if dm < 0.0 {
        dm += TAU;
    }
    dm / (mu / (a_m * a_m * a_m)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_angle_located_is_the_root_to_its_tolerance_with_or_without_a_usable_slope() {
        // A smooth function: the root of cos θ − 0.3 in (0, π/2), in a few evaluations.
        let root = 0.3_f64.acos();
        let evaluations = std::cell::Cell::new(0);
        let g = |t: f64| {
            evaluations.set(evaluations.get() + 1);
            (0.3 - t.cos(), t.sin())
        };
        let (lo, hi) = ((0.0, g(0.0).0), (1.5, g(1.5).0));
        evaluations.set(0);
        let found = locate_angle(g, lo, hi);
        assert!((found - root).abs() < 1e-15, "{found} vs {root}");
        assert!(evaluations.get() <= 6, "{} evaluations", evaluations.get());
        // A slope that points the wrong way (or is zero): bisection keeps it in the
        // bracket and still converges.
        let bad = |t: f64| (t - 0.7, -1.0);
        let found = locate_angle(bad, (0.0, -0.7), (1.0, 0.3));
        assert!((found - 0.7).abs() <= 2.0 * ANGLE_TOLERANCE_RAD, "{found}");
        let flat = |t: f64| (t - 0.25, 0.0);
        let found = locate_angle(flat, (0.0, -0.25), (1.0, 0.75));
        assert!((found - 0.25).abs() <= 2.0 * ANGLE_TOLERANCE_RAD, "{found}");
    }

    /// Against the orbital elements (`orbit::OrbitalElements`, from the eccentricity
    /// vector and arc cosines): the same conic and anomaly, climbing and descending.
    #[test]
    fn the_arc_is_the_orbital_elements_conic() {
        let mu = 3.986004418e14;
        let r = Vector3::new(6.5e6, 1.2e6, -2.0e6);
        for v in [
            Vector3::new(900.0, 5200.0, 1800.0),
            Vector3::new(-1500.0, 3100.0, 700.0),
            Vector3::new(400.0, -2500.0, 6100.0),
        ] {
            let arc = Arc::of(&r, &v, mu);
            let el = crate::orbit::OrbitalElements::from_state(&r, &v, mu, 6.378137e6);
            let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs().max(1.0);
            assert!(close(arc.eccentricity, el.eccentricity, 1e-13), "{v:?}");
            assert!(close(arc.semi_major_axis_m, el.semi_major_axis_m, 1e-13));
            let perigee_m = arc.semi_latus_rectum_m / (1.0 + arc.eccentricity);
            assert!(close(perigee_m, el.perigee_radius_m, 1e-13));
            assert!((arc.nu0_rad - el.true_anomaly_rad).abs() < 1e-12, "{v:?}");
            let (s, c) = el.true_anomaly_rad.sin_cos();
            assert!((arc.sin_nu0 - s).abs() < 1e-12 && (arc.cos_nu0 - c).abs() < 1e-12);
        }
    }

    /// Oracle: the two-body equations integrated by RK4 (0.01 s steps, no rotation) from
    /// the same state until the geodetic height (WGS-84, `altitude_m`: the inversion, not
    /// the surface level) changes sign, the crossing interpolated between the two steps
    /// (its error under 0.2 mm at these speeds). From latitudes pole to pole, in four
    /// directions and at and near two apogees, the IIP's point and time of flight agree to
    /// 1 mm and 1 µs.
    #[test]
    fn val_the_impact_point_is_where_the_integrated_arc_meets_the_ellipsoid() {
        let shape = PlanetShape::Wgs84;
        let mu = 3.986004418e14;
        let planet = Planet {
            shape,
            mu_m3_s2: Some(mu),
            earth_rotation: EarthRotation {
                angle_at_epoch_rad: 0.0,
                omega_rad_s: 0.0,
            },
        };
        let accel = |r: &Vector3| -mu / r.norm().powi(3) * r;
        // The last four start at an apogee of their arc or within 1 cm/s of radial speed of
        // one, where a true anomaly taken by arc cosine (the orbital elements') loses half
        // its digits: it put the third of them 5.6 mm off.
        for (lat_deg, azimuth_deg, v_down_mps) in [
            (0.0, 90.0, -1200.0),
            (34.6, 195.0, -1200.0),
            (-62.0, 10.0, -1200.0),
            (88.0, 135.0, -1200.0),
            (34.6, 195.0, 0.0),
            (-20.0, 300.0, 0.0),
            (34.6, 195.0, 1e-3),
            (-20.0, 300.0, -1e-2),
        ] {
            let g = Geodetic::from_degrees(lat_deg, 20.0, 150e3);
            let r0 = crate::frames::geodetic_to_ecef(&g);
            let c = crate::frames::dcm_ned_from_ecef(g.lat_rad, g.lon_rad);
            let (sa, ca) = f64::to_radians(azimuth_deg).sin_cos();
            let v_ned = Vector3::new(2500.0 * ca, 2500.0 * sa, v_down_mps);
            // At an apsis the inertial velocity is perpendicular to the radius.
            let v0 = if v_down_mps.abs() < 1.0 {
                let v = c.transpose() * v_ned;
                v - r0.dot(&v) / r0.norm_squared() * r0 - v_down_mps * r0.normalize()
            } else {
                c.transpose() * v_ned
            };
            let iip = instantaneous_impact_point(&planet, 0.0, &r0, &v0).unwrap();
            let (mut r, mut v, mut t, h) = (r0, v0, 0.0, 0.01);
            let (r_hit, t_hit) = loop {
                let k1 = (v, accel(&r));
                let k2 = (v + 0.5 * h * k1.1, accel(&(r + 0.5 * h * k1.0)));
                let k3 = (v + 0.5 * h * k2.1, accel(&(r + 0.5 * h * k2.0)));
                let k4 = (v + h * k3.1, accel(&(r + h * k3.0)));
                let r1 = r + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                let v1 = v + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
                let (z0, z1) = (shape.altitude_m(&r), shape.altitude_m(&r1));
                if z1 <= 0.0 {
                    let f = z0 / (z0 - z1);
                    break (r + f * (r1 - r), t + f * h);
                }
                (r, v, t) = (r1, v1, t + h);
            };
            let r_iip = shape.geodetic_to_ecef(&iip.position);
            let miss_m = (r_iip - r_hit).norm();
            assert!(miss_m < 1e-3, "lat {lat_deg}, az {azimuth_deg}: {miss_m} m");
            assert!(
                (iip.time_of_flight_s - t_hit).abs() < 1e-6,
                "lat {lat_deg}: {} s vs {t_hit} s",
                iip.time_of_flight_s
            );
        }
    }

    #[test]
    fn kepler_time_is_half_a_period_from_apogee_to_perigee_and_a_quarter_on_the_minor_axis() {
        let (mu, a, e) = (3.986e14_f64, 7.0e6_f64, 0.3);
        let period = TAU * (a * a * a / mu).sqrt();
        // At apogee (E0 = π), moving on: to the perigee radius takes half a period.
        let ra = a * (1.0 + e);
        let va = (mu * (2.0 / ra - 1.0 / a)).sqrt();
        let (r, v) = (Vector3::new(-ra, 0.0, 0.0), Vector3::new(0.0, -va, 0.0));
        let rp = a * (1.0 - e);
        assert!((time_of_flight_s(mu, a, e, &r, &v, rp) - 0.5 * period).abs() < 1e-6);
        // From apogee to radius a (E1 = 3π/2): M goes from π to 3π/2 + e.
        let t = time_of_flight_s(mu, a, e, &r, &v, a);
        let expected = (0.5 * std::f64::consts::PI + e) / (TAU / period);
        assert!((t - expected).abs() < 1e-6, "{t} {expected}");
    }
}
