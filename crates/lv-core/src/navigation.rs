//! Inertial navigation errors: the state the flight computer believes, beside the truth.
//!
//! A strapdown inertial navigation system integrates what its accelerometers sense (the
//! specific force: thrust and aerodynamic acceleration) and its own gravity model from the
//! attitude its gyros keep. Its errors here are the classic four: the frame's misalignment
//! at launch, the accelerometers' bias and scale-factor error, and the gyros' drift (a
//! constant rate bias). They are small, so their effect is propagated as a linear error
//! state beside the true flight, in ECI (the inertial-frame error equations of Titterton &
//! Weston, *Strapdown Inertial Navigation Technology*, 2nd ed., 2004, ch. 12):
//!
//! - `φ̇ = C ε`: the navigation frame's attitude error, a small rotation of the navigation
//!   frame from the true one (a true vector `x` is known as `x̂ = rotation_by(φ) x`), with
//!   `C = dcm_eci_from_body` and `ε` the gyro drift in body axes;
//! - `δv̇ = φ × f + C (b + S f_b) + G δr`: the velocity error, with `f` the true specific
//!   force (ECI; `f_b` in body axes), `b` the accelerometer bias, `S` the diagonal of the
//!   scale-factor errors and `G = μ/r³ (3 r̂ r̂ᵀ − I)` the gradient of the point-mass
//!   gravity the navigator evaluates at its own position;
//! - `δṙ = δv`.
//!
//! The error state is advanced over each step of the flight by the trapezoidal rule on the
//! step's two ends (second order, as the velocity increments an IMU delivers). Guidance
//! sees `r + δr`, `v + δv`, and the attitude it commands is flown in the navigation frame,
//! so the true thrust direction is the command turned by `−φ`.

use crate::frames::{rotation_by, Matrix3, Vector3};

/// The navigation system's errors (the validated model of `[navigation]`), SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NavigationErrors {
    /// The navigation frame's misalignment at launch: a small rotation about the launch
    /// site's north, east and down axes, rad (the first two are the level tilts, the third
    /// the azimuth error).
    pub misalignment_ned_rad: Vector3,
    /// Accelerometer bias, body axes, m/s².
    pub accel_bias_body_mps2: Vector3,
    /// Accelerometer scale-factor error per body axis, dimensionless (1e-6 is 1 ppm).
    pub accel_scale_error_body: Vector3,
    /// Gyro drift (a constant rate bias), body axes, rad/s.
    pub gyro_drift_body_rad_s: Vector3,
}

impl NavigationErrors {
    /// Whether the navigation is perfect (every error zero): the navigated state is the true
    /// one.
    pub fn is_perfect(&self) -> bool {
        *self == Self::default()
    }
}

/// What the inertial sensors sense at one instant of the true flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// Position, ECI, m.
    pub r_eci_m: Vector3,
    /// The attitude, `dcm_eci_from_body`.
    pub dcm_eci_from_body: Matrix3,
    /// The true specific force (non-gravitational acceleration), body axes, m/s².
    pub specific_force_body_mps2: Vector3,
}

/// The navigation error state: navigated minus true, ECI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NavigationError {
    /// Position error, ECI, m.
    pub dr_eci_m: Vector3,
    /// Velocity error, ECI, m/s.
    pub dv_eci_mps: Vector3,
    /// The navigation frame's attitude error: the small rotation (rotation vector, ECI, rad)
    /// that takes a true vector to its navigated one.
    pub phi_eci_rad: Vector3,
}

impl NavigationError {
    /// The error at alignment: no position or velocity error, the frame misaligned by the
    /// model's launch misalignment (`dcm_eci_from_ned` of the launch site at the start).
    pub fn at_alignment(errors: &NavigationErrors, dcm_eci_from_ned: &Matrix3) -> Self {
        Self {
            phi_eci_rad: dcm_eci_from_ned * errors.misalignment_ned_rad,
            ..Self::default()
        }
    }

    /// A true vector as the navigation frame knows it (ECI).
    pub fn navigated(&self, x_eci: &Vector3) -> Vector3 {
        rotation_by(&self.phi_eci_rad) * x_eci
    }

    /// A vector given in the navigation frame (a commanded direction) as it truly points.
    pub fn truly(&self, x_nav_eci: &Vector3) -> Vector3 {
        rotation_by(&self.phi_eci_rad).transpose() * x_nav_eci
    }

    /// Advances the error over `h_s` seconds from the true flight's sample `p0` to `p1`,
    /// with the navigator's gravity constant `mu_m3_s2` (none: uniform gravity, no
    /// gradient). The trapezoidal rule on the two ends; the position error at the end is
    /// predicted for the gradient term from the start's velocity and acceleration errors.
    pub fn advance(
        &mut self,
        errors: &NavigationErrors,
        mu_m3_s2: Option<f64>,
        p0: &ImuSample,
        p1: &ImuSample,
        h_s: f64,
    ) {
        let drift = |p: &ImuSample| p.dcm_eci_from_body * errors.gyro_drift_body_rad_s;
        let phi1 = self.phi_eci_rad + 0.5 * h_s * (drift(p0) + drift(p1));
        let a0 = velocity_error_rate(errors, mu_m3_s2, p0, &self.phi_eci_rad, &self.dr_eci_m);
        let dr1_predicted = self.dr_eci_m + h_s * self.dv_eci_mps + 0.5 * h_s * h_s * a0;
        let a1 = velocity_error_rate(errors, mu_m3_s2, p1, &phi1, &dr1_predicted);
        let dv1 = self.dv_eci_mps + 0.5 * h_s * (a0 + a1);
        self.dr_eci_m += 0.5 * h_s * (self.dv_eci_mps + dv1);
        self.dv_eci_mps = dv1;
        self.phi_eci_rad = phi1;
    }
}

/// `δv̇ = φ × f + C (b + S f_b) + G δr` at one sample, ECI, m/s².
fn velocity_error_rate(
    errors: &NavigationErrors,
    mu_m3_s2: Option<f64>,
    p: &ImuSample,
    phi_eci_rad: &Vector3,
    dr_eci_m: &Vector3,
) -> Vector3 {
    let f_b = &p.specific_force_body_mps2;
    let f_eci = p.dcm_eci_from_body * f_b;
    let sensor_body =
        errors.accel_bias_body_mps2 + errors.accel_scale_error_body.component_mul(f_b);
    let gradient = mu_m3_s2.map_or(Vector3::zeros(), |mu| {
        gravity_gradient(mu, &p.r_eci_m) * dr_eci_m
    });
    phi_eci_rad.cross(&f_eci) + p.dcm_eci_from_body * sensor_body + gradient
}

/// The gradient of point-mass gravity at `r_eci_m`: `μ/r³ (3 r̂ r̂ᵀ − I)`, 1/s².
pub fn gravity_gradient(mu_m3_s2: f64, r_eci_m: &Vector3) -> Matrix3 {
    let r = r_eci_m.norm();
    let u = r_eci_m / r;
    mu_m3_s2 / r.powi(3) * (3.0 * u * u.transpose() - Matrix3::identity())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(f_b: Vector3) -> ImuSample {
        ImuSample {
            r_eci_m: Vector3::new(7e6, 0.0, 0.0),
            dcm_eci_from_body: Matrix3::identity(),
            specific_force_body_mps2: f_b,
        }
    }

    fn fly(errors: &NavigationErrors, f_b: Vector3, t_s: f64, steps: usize) -> NavigationError {
        let mut e = NavigationError::at_alignment(errors, &Matrix3::identity());
        let p = sample(f_b);
        let h = t_s / steps as f64;
        for _ in 0..steps {
            e.advance(errors, None, &p, &p, h);
        }
        e
    }

    #[test]
    fn val_constant_errors_under_constant_thrust_integrate_in_closed_form() {
        // Constant specific force along body x (= ECI x), no gradient: the errors' closed
        // forms are polynomials in t.
        let f = 30.0;
        let t = 100.0;
        let f_b = Vector3::new(f, 0.0, 0.0);
        let bias = NavigationErrors {
            accel_bias_body_mps2: Vector3::new(1e-3, 2e-3, -3e-3),
            ..Default::default()
        };
        let e = fly(&bias, f_b, t, 10);
        let b = bias.accel_bias_body_mps2;
        assert!((e.dv_eci_mps - b * t).norm() < 1e-12);
        assert!((e.dr_eci_m - 0.5 * b * t * t).norm() < 1e-9);

        let scale = NavigationErrors {
            accel_scale_error_body: Vector3::new(1e-4, 0.0, 0.0),
            ..Default::default()
        };
        let e = fly(&scale, f_b, t, 10);
        assert!((e.dv_eci_mps.x - 1e-4 * f * t).abs() < 1e-12);

        // A misalignment about z turns the sensed force: δv = φ × f t.
        let tilt = NavigationErrors {
            misalignment_ned_rad: Vector3::new(0.0, 0.0, 1e-4),
            ..Default::default()
        };
        let e = fly(&tilt, f_b, t, 10);
        assert!((e.dv_eci_mps.y - 1e-4 * f * t).abs() < 1e-12);
        assert!((e.dr_eci_m.y - 0.5 * 1e-4 * f * t * t).abs() < 1e-9);

        // A drift about z: φ = ε t, δv = ε f t²/2 (exact for the trapezoid, linear φ),
        // δr = ε f t³/6 to the rule's second order.
        let eps = 1e-6;
        let drift = NavigationErrors {
            gyro_drift_body_rad_s: Vector3::new(0.0, 0.0, eps),
            ..Default::default()
        };
        let e = fly(&drift, f_b, t, 1000);
        assert!((e.phi_eci_rad.z - eps * t).abs() < 1e-15);
        assert!((e.dv_eci_mps.y - 0.5 * eps * f * t * t).abs() < 1e-9);
        let exact = eps * f * t.powi(3) / 6.0;
        assert!(
            (e.dr_eci_m.y - exact).abs() < 1e-4 * exact,
            "{}",
            e.dr_eci_m.y
        );
    }

    #[test]
    fn val_position_error_in_orbit_follows_clohessy_wiltshire() {
        // A 100 m radial position error on a circular orbit, the inertial velocity right:
        // in the orbit's radial / along-track axes, Clohessy & Wiltshire (1960) with
        // x(0) = x0, ẋ(0) = 0 and ẏ(0) = −n x0 (the rotating frame's view of a zero
        // inertial velocity error) give x = 2 x0 − x0 cos nt, y = 2 x0 sin nt − 3 x0 n t.
        let mu: f64 = 3.986_004_418e14;
        let r0: f64 = 7.0e6;
        let n = (mu / r0.powi(3)).sqrt();
        let x0 = 100.0;
        let at = |t: f64| ImuSample {
            r_eci_m: r0 * Vector3::new((n * t).cos(), (n * t).sin(), 0.0),
            dcm_eci_from_body: Matrix3::identity(),
            specific_force_body_mps2: Vector3::zeros(),
        };
        let errors = NavigationErrors::default();
        let period = 2.0 * std::f64::consts::PI / n;
        // The largest miss against the closed form over one orbit (checked every quarter),
        // relative to the error's size there.
        let worst_miss = |h: f64| {
            let steps = (period / h).round() as usize;
            let mut e = NavigationError {
                dr_eci_m: Vector3::new(x0, 0.0, 0.0),
                ..Default::default()
            };
            let mut worst = 0.0_f64;
            for i in 0..steps {
                let t = i as f64 * h;
                e.advance(&errors, Some(mu), &at(t), &at(t + h), h);
                let t1 = t + h;
                if (i + 1) % (steps / 4) == 0 || i + 1 == steps {
                    let (c, s) = ((n * t1).cos(), (n * t1).sin());
                    let x = 2.0 * x0 - x0 * c;
                    let y = 2.0 * x0 * s - 3.0 * x0 * n * t1;
                    let dx = e.dr_eci_m.dot(&Vector3::new(c, s, 0.0)) - x;
                    let dy = e.dr_eci_m.dot(&Vector3::new(-s, c, 0.0)) - y;
                    worst = worst.max(dx.hypot(dy) / x.hypot(y));
                }
            }
            worst
        };
        // The trapezoidal rule is second order: its relative error over an orbit is of the
        // order of (n h)², 1.2e-6 at h = 1 s, and a quarter of that at 0.5 s.
        let (coarse, fine) = (worst_miss(1.0), worst_miss(0.5));
        assert!(coarse < 1e-5, "relative miss {coarse}");
        assert!(
            (coarse / fine - 4.0).abs() < 0.5,
            "order: {coarse} / {fine}"
        );
    }

    #[test]
    fn navigated_and_true_directions_are_inverse() {
        let e = NavigationError {
            phi_eci_rad: Vector3::new(1e-3, -2e-3, 5e-4),
            ..Default::default()
        };
        let x = Vector3::new(0.3, -0.4, 0.866).normalize();
        assert!((e.truly(&e.navigated(&x)) - x).norm() < 1e-15);
        // Small angle: x̂ ≈ x + φ × x.
        let small = x + e.phi_eci_rad.cross(&x);
        assert!((e.navigated(&x) - small).norm() < 1e-5);
    }
}
