//! The 6DOF attitude autopilot: attitude error → commanded moment → nozzle deflection and
//! RCS torque, within each stage's limits.

use crate::frames::{Matrix3, Quaternion, Vector3};
use crate::model::AutopilotSettings;
use crate::vehicle::ControlLimits;

/// What the autopilot asks of the effectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffectorCommand {
    /// Commanded nozzle deflections (pitch, yaw), rad, within the deflection limit. Positive
    /// pitch deflection gives a nose-up moment, positive yaw a nose-right moment.
    pub tvc_rad: [f64; 2],
    /// RCS torque, body axes, N·m, within the RCS limit on each axis.
    pub rcs_torque_nm: Vector3,
}

/// Attitude error as the small rotation (body axes, rad) that takes the body to the command.
pub fn attitude_error_body(q_cmd_from_ecef: &Quaternion, q_body_from_ecef: &Quaternion) -> Vector3 {
    // q_cmd_from_body has rotation matrix C_cmd/body = I − [φ×] for a frame rotation φ of
    // the body, i.e. it is the active rotation by −φ.
    -(q_cmd_from_ecef * q_body_from_ecef.inverse()).scaled_axis()
}

/// Effector commands for attitude error `error_rad` and body rate relative to the Earth
/// `rate_rad_s` (both body axes), with inertia `inertia_kg_m2` about the cg, thrust
/// `thrust_n` acting `lever_m` aft of the cg.
pub fn effector_command(
    gains: &AutopilotSettings,
    limits: &ControlLimits,
    error_rad: &Vector3,
    rate_rad_s: &Vector3,
    inertia_kg_m2: &Matrix3,
    thrust_n: f64,
    lever_m: f64,
) -> EffectorCommand {
    let wn = gains.bandwidth_rad_s;
    let accel = wn * wn * error_rad - 2.0 * gains.damping_ratio * wn * rate_rad_s;
    let moment = inertia_kg_m2 * accel;
    let authority = thrust_n * lever_m;
    let clamp_rcs = |m: f64| m.clamp(-limits.rcs_torque_max_nm, limits.rcs_torque_max_nm);
    if authority > 0.0 {
        let deflect = |m: f64| {
            (m / authority)
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-limits.tvc_max_rad, limits.tvc_max_rad)
        };
        EffectorCommand {
            tvc_rad: [deflect(moment.y), deflect(moment.z)],
            rcs_torque_nm: Vector3::new(clamp_rcs(moment.x), 0.0, 0.0),
        }
    } else {
        EffectorCommand {
            tvc_rad: [0.0, 0.0],
            rcs_torque_nm: moment.map(clamp_rcs),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{quat_from_euler321, Euler321};
    use crate::vehicle::TvcKind;

    #[test]
    fn error_sign_and_deflection_sign_make_a_restoring_moment() {
        // Body pitched 2° below the command: the error is a positive (nose-up) pitch rotation,
        // and the pitch deflection is positive (nose-up moment).
        let cmd = quat_from_euler321(&Euler321 {
            yaw_rad: 0.0,
            pitch_rad: 0.5,
            roll_rad: 0.0,
        });
        let body = quat_from_euler321(&Euler321 {
            yaw_rad: 0.0,
            pitch_rad: 0.5 - 0.035,
            roll_rad: 0.0,
        });
        let e = attitude_error_body(&cmd, &body);
        assert!(
            (e.y - 0.035).abs() < 1e-6 && e.x.abs() < 1e-9 && e.z.abs() < 1e-9,
            "{e}"
        );
        let gains = AutopilotSettings {
            bandwidth_rad_s: 3.0,
            damping_ratio: 0.8,
            actuator_time_constant_s: 0.05,
        };
        let limits = ControlLimits {
            tvc_kind: TvcKind::Tvc,
            tvc_max_rad: 0.1,
            tvc_rate_max_rad_s: 0.3,
            rcs_torque_max_nm: 10.0,
        };
        let c = effector_command(
            &gains,
            &limits,
            &e,
            &Vector3::zeros(),
            &(1e5 * Matrix3::identity()),
            1e6,
            6.0,
        );
        assert!(c.tvc_rad[0] > 0.0 && c.tvc_rad[1].abs() < 1e-12);
        // Coasting: the RCS does it, saturated at its limit.
        let c = effector_command(
            &gains,
            &limits,
            &e,
            &Vector3::zeros(),
            &(1e5 * Matrix3::identity()),
            0.0,
            6.0,
        );
        assert_eq!(c.rcs_torque_nm.y, 10.0);
    }
}
