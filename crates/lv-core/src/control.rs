//! The 6DOF attitude autopilot: attitude error → commanded moment → fin deflection, nozzle
//! deflection and RCS torque, within each stage's limits. The moment is allocated in that
//! order: the fins take what they can (each channel within its deflection limit), the
//! nozzle the pitch and yaw left over, the RCS the roll left over (and everything while
//! no thrust is there to deflect).

use crate::frames::{Matrix3, Quaternion, Vector3};
use crate::model::AutopilotSettings;
use crate::saturation::{ActuatorModes, Limited};
use crate::vehicle::ControlLimits;

/// What the autopilot asks of the effectors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffectorCommand {
    /// Commanded nozzle deflections (pitch, yaw), rad, within the deflection limit. Positive
    /// pitch deflection gives a nose-up moment, positive yaw a nose-right moment.
    pub tvc_rad: [f64; 2],
    /// RCS torque, body axes, N·m, within the RCS limit on each axis.
    pub rcs_torque_nm: Vector3,
    /// Commanded fin deflections (pitch, yaw, roll), rad, within the fins' limit; zero
    /// without fins or without their authority.
    pub fin_rad: [f64; 3],
    /// The nozzle deflections the moment asks for before their limit, rad, with it
    /// ([`Limited::NONE`] without thrust or TVC).
    pub tvc_demand: [Limited; 2],
    /// The fin deflections the moment asks for before their limit, rad, with it
    /// ([`Limited::NONE`] for a channel without authority).
    pub fin_demand: [Limited; 3],
}

/// What the fins can do at the moment: the moment about the centre of mass per radian of
/// each channel alone, N·m/rad (roll about x, pitch about y, yaw about z), and the
/// deflection limit, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinAuthority {
    /// Moment per radian of the roll, pitch and yaw channels, body axes, N·m/rad.
    pub moment_per_rad: Vector3,
    /// Largest deflection of each channel, rad.
    pub max_rad: f64,
}

/// Attitude error as the small rotation (body axes, rad) that takes the body to the command.
pub fn attitude_error_body(q_cmd_from_ecef: &Quaternion, q_body_from_ecef: &Quaternion) -> Vector3 {
    // q_cmd_from_body has rotation matrix C_cmd/body = I − [φ×] for a frame rotation φ of
    // the body, i.e. it is the active rotation by −φ. Its scaled axis: the angle
    // 2 atan2(|v|, |w|) along ±v, the sign of w (the shorter way round).
    let q = (q_cmd_from_ecef * q_body_from_ecef.inverse()).into_inner();
    let n = q.imag().norm();
    if n == 0.0 {
        return Vector3::zeros();
    }
    let angle = 2.0 * crate::math::atan2(n, q.w.abs());
    let toward = if q.w >= 0.0 { -angle } else { angle };
    q.imag() * (toward / n)
}

/// Effector commands for attitude error `error_rad` and rate error `rate_rad_s` (the body
/// rate relative to the Earth less the command's where its law gives a rate; both body axes), with inertia `inertia_kg_m2` about the cg, thrust
/// `thrust_n` acting `lever_m` aft of the cg, and the fins' authority `fins` if any; each
/// deflection limit flown in its mode of `modes` (see [`crate::saturation`]).
#[allow(clippy::too_many_arguments)]
pub fn effector_command(
    gains: &AutopilotSettings,
    limits: &ControlLimits,
    modes: &ActuatorModes,
    fins: Option<&FinAuthority>,
    error_rad: &Vector3,
    rate_rad_s: &Vector3,
    inertia_kg_m2: &Matrix3,
    thrust_n: f64,
    lever_m: f64,
) -> EffectorCommand {
    let wn = gains.bandwidth_rad_s;
    let accel = wn * wn * error_rad - 2.0 * gains.damping_ratio * wn * rate_rad_s;
    let moment = inertia_kg_m2 * accel;
    // The fins first; the rest of the moment to the nozzle and the RCS.
    let (fin_rad, fin_demand, moment) = match fins {
        None => ([0.0; 3], [Limited::NONE; 3], moment),
        Some(a) => {
            let deflect = |m: f64, per_rad: f64, k: usize| {
                if per_rad != 0.0 && a.max_rad > 0.0 {
                    let wanted = m / per_rad;
                    let d = modes.fin_deflection[k].apply(wanted, a.max_rad);
                    (
                        d,
                        Limited {
                            value: wanted,
                            max: a.max_rad,
                        },
                    )
                } else {
                    (0.0, Limited::NONE)
                }
            };
            let k = &a.moment_per_rad;
            let (pitch, yaw, roll) = (
                deflect(moment.y, k.y, 0),
                deflect(moment.z, k.z, 1),
                deflect(moment.x, k.x, 2),
            );
            let d = [pitch.0, yaw.0, roll.0];
            (
                d,
                [pitch.1, yaw.1, roll.1],
                moment - Vector3::new(k.x * d[2], k.y * d[0], k.z * d[1]),
            )
        }
    };
    let authority = thrust_n * lever_m;
    let clamp_rcs = |m: f64| m.clamp(-limits.rcs_torque_max_nm, limits.rcs_torque_max_nm);
    if authority > 0.0 {
        let max = limits.tvc_max_rad;
        let deflect = |m: f64, k: usize| {
            if max > 0.0 {
                let wanted = (m / authority).clamp(-1.0, 1.0).asin();
                let d = modes.tvc_deflection[k].apply(wanted, max);
                (d, Limited { value: wanted, max })
            } else {
                (0.0, Limited::NONE)
            }
        };
        let (pitch, yaw) = (deflect(moment.y, 0), deflect(moment.z, 1));
        EffectorCommand {
            tvc_rad: [pitch.0, yaw.0],
            rcs_torque_nm: Vector3::new(clamp_rcs(moment.x), 0.0, 0.0),
            fin_rad,
            tvc_demand: [pitch.1, yaw.1],
            fin_demand,
        }
    } else {
        EffectorCommand {
            tvc_rad: [0.0, 0.0],
            rcs_torque_nm: moment.map(clamp_rcs),
            fin_rad,
            tvc_demand: [Limited::NONE; 2],
            fin_demand,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{quat_from_euler321, Euler321};
    use crate::vehicle::TvcKind;

    /// The error is the rotation vector of q_cmd · q_body⁻¹, negated: nalgebra's
    /// `scaled_axis`, to rounding, for small and large errors (up to 179°) about every axis.
    #[test]
    fn attitude_error_is_the_scaled_axis_of_the_relative_rotation() {
        let body = quat_from_euler321(&Euler321 {
            yaw_rad: 1.1,
            pitch_rad: 0.4,
            roll_rad: -0.3,
        });
        assert_eq!(attitude_error_body(&body, &body), Vector3::zeros());
        for (k, angle) in [1e-9, 1e-4, 0.02, 0.7, 2.0, 3.12].into_iter().enumerate() {
            for axis in [
                Vector3::x(),
                Vector3::y(),
                Vector3::z(),
                Vector3::new(0.3, -0.5, 0.8),
            ] {
                let turn =
                    Quaternion::from_scaled_axis(axis.normalize() * angle * [1.0, -1.0][k % 2]);
                let cmd = turn * body;
                let expected = -(cmd * body.inverse()).scaled_axis();
                let got = attitude_error_body(&cmd, &body);
                assert!(
                    (got - expected).norm() <= 4e-16 * (1.0 + angle),
                    "{angle} {axis:?}"
                );
            }
        }
    }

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
            &ActuatorModes::CLAMPED,
            None,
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
            &ActuatorModes::CLAMPED,
            None,
            &e,
            &Vector3::zeros(),
            &(1e5 * Matrix3::identity()),
            0.0,
            6.0,
        );
        assert_eq!(c.rcs_torque_nm.y, 10.0);
    }

    #[test]
    fn fins_take_the_moment_first_and_the_nozzle_and_rcs_the_rest() {
        let gains = AutopilotSettings {
            bandwidth_rad_s: 2.0,
            damping_ratio: 0.7,
            actuator_time_constant_s: 0.05,
        };
        let limits = ControlLimits {
            tvc_kind: TvcKind::Tvc,
            tvc_max_rad: 0.1,
            tvc_rate_max_rad_s: 0.3,
            rcs_torque_max_nm: 1e9,
        };
        let inertia = 1e4 * Matrix3::identity();
        // A commanded moment of 2e4 (roll), 4e4 (pitch) and 2e4 (yaw) N·m.
        let error = Vector3::new(0.5, 1.0, 0.5);
        let fins = FinAuthority {
            moment_per_rad: Vector3::new(1e5, 1e6, 1e5),
            max_rad: 0.1,
        };
        let c = effector_command(
            &gains,
            &limits,
            &ActuatorModes::CLAMPED,
            Some(&fins),
            &error,
            &Vector3::zeros(),
            &inertia,
            1e5,
            5.0,
        );
        // Pitch within the fins' reach: all theirs, the nozzle undeflected.
        assert!((c.fin_rad[0] - 0.04).abs() < 1e-12, "{:?}", c.fin_rad);
        assert!(c.tvc_rad[0].abs() < 1e-12);
        // Yaw and roll beyond it: the fins at their limit (1e4 N·m each), the nozzle and
        // the RCS the other 1e4 N·m.
        assert_eq!([c.fin_rad[1], c.fin_rad[2]], [0.1, 0.1]);
        assert!((c.tvc_rad[1] - (1e4f64 / 5e5).asin()).abs() < 1e-12);
        assert!(
            (c.rcs_torque_nm.x - 1e4).abs() < 1e-9,
            "{}",
            c.rcs_torque_nm
        );
        let fins_weak = FinAuthority {
            moment_per_rad: Vector3::new(0.0, 1e5, 1e5),
            max_rad: 0.1,
        };
        let c = effector_command(
            &gains,
            &limits,
            &ActuatorModes::CLAMPED,
            Some(&fins_weak),
            &error,
            &Vector3::zeros(),
            &inertia,
            1e5,
            5.0,
        );
        assert_eq!(c.fin_rad, [0.1, 0.1, 0.0]);
        // The nozzle: (4e4 − 1e4) and (2e4 − 1e4) N·m from 1e5 N on 5 m.
        assert!((c.tvc_rad[0] - (3e4f64 / 5e5).asin()).abs() < 1e-12);
        assert!((c.tvc_rad[1] - (1e4f64 / 5e5).asin()).abs() < 1e-12);
        assert!((c.rcs_torque_nm.x - 2e4).abs() < 1e-9);
    }
}
