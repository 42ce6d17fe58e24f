//! DCMs, quaternions and 3-2-1 Euler angles, in the single convention documented in
//! [`crate::frames`].

use super::{Matrix3, Quaternion, Vector3};
use nalgebra::Rotation3;

/// 3-2-1 Euler angles of a frame b relative to a frame a, rad.
///
/// `dcm_b_from_a = R1(roll) · R2(pitch) · R3(yaw)`. Yaw and roll are in (−π, π], pitch in
/// [−π/2, π/2].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Euler321 {
    /// Rotation about the z axis of frame a (first), rad.
    pub yaw_rad: f64,
    /// Rotation about the intermediate y axis (second), rad.
    pub pitch_rad: f64,
    /// Rotation about the x axis of frame b (third), rad.
    pub roll_rad: f64,
}

/// Frame (passive) rotation about x by `angle_rad`: components in the rotated frame.
pub fn r1(angle_rad: f64) -> Matrix3 {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Frame (passive) rotation about y by `angle_rad`.
pub fn r2(angle_rad: f64) -> Matrix3 {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Frame (passive) rotation about z by `angle_rad`.
pub fn r3(angle_rad: f64) -> Matrix3 {
    let (s, c) = angle_rad.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The matrix of the active rotation by the rotation vector `angle_axis_rad` (unit axis
/// times angle, rad, right hand): `m * v` is `v` turned by that angle about that axis, in
/// the same frame. (As a DCM it maps components in a frame to a frame turned by
/// `-angle_axis_rad`.) For a small angle it is `I + [angle_axis_rad ×]`.
pub fn rotation_by(angle_axis_rad: &Vector3) -> Matrix3 {
    *Rotation3::from_scaled_axis(*angle_axis_rad).matrix()
}

/// `dcm_b_from_a` from the 3-2-1 Euler angles of b relative to a.
pub fn dcm_from_euler321(e: &Euler321) -> Matrix3 {
    r1(e.roll_rad) * r2(e.pitch_rad) * r3(e.yaw_rad)
}

/// 3-2-1 Euler angles from `dcm_b_from_a`.
///
/// At gimbal lock (|pitch| = 90°) yaw and roll are not separable; roll is set to zero and
/// the whole rotation about the vertical is given to yaw.
pub fn euler321_from_dcm(c: &Matrix3) -> Euler321 {
    let s_pitch = (-c[(0, 2)]).clamp(-1.0, 1.0);
    let pitch_rad = s_pitch.asin();
    if s_pitch.abs() > 1.0 - 1e-12 {
        // C21 = −sψ·cφ + cψ·sθ·sφ, C22 = cψ·cφ + sψ·sθ·sφ; with φ = 0: (−sψ, cψ).
        Euler321 {
            yaw_rad: crate::math::atan2(-c[(1, 0)], c[(1, 1)]),
            pitch_rad,
            roll_rad: 0.0,
        }
    } else {
        Euler321 {
            yaw_rad: crate::math::atan2(c[(0, 1)], c[(0, 0)]),
            pitch_rad,
            roll_rad: crate::math::atan2(c[(1, 2)], c[(2, 2)]),
        }
    }
}

/// `q_b_from_a` from `dcm_b_from_a`. The matrix must be a proper rotation (orthonormal,
/// det = +1); nalgebra's conversion picks the numerically largest component first
/// (Shepperd's method), so it is accurate for every attitude.
pub fn quat_from_dcm(c: &Matrix3) -> Quaternion {
    Quaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*c))
}

/// `dcm_b_from_a` from `q_b_from_a`.
pub fn dcm_from_quat(q: &Quaternion) -> Matrix3 {
    q.to_rotation_matrix().into_inner()
}

/// `q_b_from_a` from the 3-2-1 Euler angles of b relative to a.
pub fn quat_from_euler321(e: &Euler321) -> Quaternion {
    // A frame rotation by +x about an axis is the active rotation by −x.
    let qx = Quaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), -e.roll_rad);
    let qy = Quaternion::from_axis_angle(&nalgebra::Vector3::y_axis(), -e.pitch_rad);
    let qz = Quaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), -e.yaw_rad);
    qx * qy * qz
}

/// 3-2-1 Euler angles from `q_b_from_a`.
pub fn euler321_from_quat(q: &Quaternion) -> Euler321 {
    euler321_from_dcm(&dcm_from_quat(q))
}

/// The attitude `dcm_b_from_a` whose x axis is the unit vector `x_a` and whose roll is zero
/// about it with respect to `down_a` (the y axis horizontal, perpendicular to `x_a` and
/// `down_a`): the same attitude as Euler angles (heading of `x_a`, its elevation, 0)
/// relative to a local NED frame whose down axis is `down_a`, without trigonometry.
/// `x_a` must not be parallel to `down_a`.
pub fn dcm_from_x_axis_zero_roll(x_a: &Vector3, down_a: &Vector3) -> Matrix3 {
    // A unit vector divided by 1 is itself: the same bits.
    dcm_from_direction_zero_roll(x_a, 1.0, down_a)
}

/// [`dcm_from_x_axis_zero_roll`] with the x axis along `direction_a` of length
/// `length` (|direction_a| > 0): the two unit axes are scaled from `direction_a` each, so
/// that neither normalization waits for the other (the y axis's length is |down × d|).
#[inline]
pub fn dcm_from_direction_zero_roll(
    direction_a: &Vector3,
    length: f64,
    down_a: &Vector3,
) -> Matrix3 {
    let x = direction_a / length;
    let y = down_a.cross(direction_a);
    let y = y / y.norm();
    let z = x.cross(&y);
    Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()])
}

/// [`dcm_from_x_axis_zero_roll`] as the quaternion `q_b_from_a`.
pub fn quat_from_x_axis_zero_roll(x_a: &Vector3, down_a: &Vector3) -> Quaternion {
    quat_from_dcm(&dcm_from_x_axis_zero_roll(x_a, down_a))
}

/// An angle, rad, with its sine and cosine: taken once where the angle is a constant of
/// many evaluations (a law's heading).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SinCos {
    /// The angle, rad.
    pub rad: f64,
    /// sin(rad).
    pub sin: f64,
    /// cos(rad).
    pub cos: f64,
}

impl SinCos {
    /// `angle_rad` with its sine and cosine.
    #[inline]
    pub fn of(angle_rad: f64) -> Self {
        let (sin, cos) = crate::math::sin_cos(angle_rad);
        Self {
            rad: angle_rad,
            sin,
            cos,
        }
    }
}

/// `dcm_b_from_n` of the 3-2-1 Euler angles yaw, pitch and zero roll of b relative to n,
/// from their sines and cosines: R2(pitch) · R3(yaw), no trigonometry.
#[inline]
pub fn dcm_from_yaw_pitch(yaw: &SinCos, pitch: &SinCos) -> Matrix3 {
    let (sy, cy, sp, cp) = (yaw.sin, yaw.cos, pitch.sin, pitch.cos);
    Matrix3::new(cp * cy, cp * sy, -sp, -sy, cy, 0.0, sp * cy, sp * sy, cp)
}

/// An attitude `b_from_a` in the form that built it: the other forms are computed only
/// where they are asked for (the 3DOF equations need only the DCM, the autopilot only the
/// quaternion).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Attitude {
    /// As `dcm_b_from_a`.
    Dcm(Matrix3),
    /// As `q_b_from_a`.
    Quat(Quaternion),
    /// As the 3-2-1 Euler angles `yaw` and `pitch_rad` (zero roll) of b relative to a frame
    /// n that is itself `dcm_n_from_a` (a law given in the local NED frame's angles). Its
    /// DCM takes one sine and cosine (the pitch's), its quaternion those of the half
    /// angles.
    YawPitchFrom {
        /// Yaw of b relative to n, with its sine and cosine.
        yaw: SinCos,
        /// Pitch of b relative to n, rad.
        pitch_rad: f64,
        /// `dcm_n_from_a`.
        dcm_n_from_a: Matrix3,
    },
}

impl Attitude {
    /// `q_b_from_a`.
    #[inline]
    pub fn quat(&self) -> Quaternion {
        match self {
            Self::Dcm(c) => quat_from_dcm(c),
            Self::Quat(q) => *q,
            Self::YawPitchFrom {
                yaw,
                pitch_rad,
                dcm_n_from_a,
            } => {
                quat_from_euler321(&Euler321 {
                    yaw_rad: yaw.rad,
                    pitch_rad: *pitch_rad,
                    roll_rad: 0.0,
                }) * quat_from_dcm(dcm_n_from_a)
            }
        }
    }

    /// `dcm_b_from_a`.
    #[inline]
    pub fn dcm(&self) -> Matrix3 {
        match self {
            Self::Dcm(c) => *c,
            Self::Quat(q) => dcm_from_quat(q),
            Self::YawPitchFrom {
                yaw,
                pitch_rad,
                dcm_n_from_a,
            } => dcm_from_yaw_pitch(yaw, &SinCos::of(*pitch_rad)) * dcm_n_from_a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angles() -> Vec<Euler321> {
        let mut v = Vec::new();
        for yaw in [-179.0, -90.0, -30.0, 0.0, 45.0, 120.0, 180.0] {
            for pitch in [-89.0, -60.0, 0.0, 10.0, 55.22, 89.0] {
                for roll in [-170.0, -45.0, 0.0, 30.0, 179.0] {
                    v.push(Euler321 {
                        yaw_rad: f64::to_radians(yaw),
                        pitch_rad: f64::to_radians(pitch),
                        roll_rad: f64::to_radians(roll),
                    });
                }
            }
        }
        v
    }

    /// A yaw-pitch attitude's three forms are one rotation: its DCM is the Euler DCM's
    /// (zero roll) times the frame's, and its quaternion's DCM, over every quadrant.
    #[test]
    fn yaw_pitch_attitude_forms_agree() {
        let c_n_a = dcm_from_euler321(&Euler321 {
            yaw_rad: 0.7,
            pitch_rad: -0.4,
            roll_rad: 2.1,
        });
        for e in angles().into_iter().filter(|e| e.roll_rad == 0.0) {
            let a = Attitude::YawPitchFrom {
                yaw: SinCos::of(e.yaw_rad),
                pitch_rad: e.pitch_rad,
                dcm_n_from_a: c_n_a,
            };
            let euler = dcm_from_euler321(&e) * c_n_a;
            assert!((a.dcm() - euler).norm() < 2e-15, "{e:?}");
            assert!((dcm_from_quat(&a.quat()) - euler).norm() < 2e-15, "{e:?}");
        }
    }

    /// Built from a direction of any length, the zero-roll attitude is the one built from
    /// its unit vector.
    #[test]
    fn zero_roll_from_a_direction_is_from_its_unit_vector() {
        let down = Vector3::new(0.3, -0.2, -0.9).normalize();
        for d in [
            Vector3::new(7000.0, 12.0, -300.0),
            Vector3::new(-0.002, 0.001, 0.0005),
            Vector3::new(1.0, 1.0, 1.0),
        ] {
            let a = dcm_from_direction_zero_roll(&d, d.norm(), &down);
            let b = dcm_from_x_axis_zero_roll(&d.normalize(), &down);
            assert!((a - b).norm() < 1e-15, "{d}");
            assert!((a * a.transpose() - Matrix3::identity()).norm() < 1e-15);
        }
    }

    #[test]
    fn pure_yaw_maps_north_to_body_axes() {
        // Heading 90° (east): the NED east axis is the body x axis.
        let c = dcm_from_euler321(&Euler321 {
            yaw_rad: 90f64.to_radians(),
            pitch_rad: 0.0,
            roll_rad: 0.0,
        });
        assert!((c * Vector3::y() - Vector3::x()).norm() < 1e-15);
        // Pitch up 30°: the body x axis points 30° above the horizon (−D component).
        let c = dcm_from_euler321(&Euler321 {
            yaw_rad: 0.0,
            pitch_rad: 30f64.to_radians(),
            roll_rad: 0.0,
        });
        let x_body_in_ned = c.transpose() * Vector3::x();
        assert!((x_body_in_ned.z + 0.5).abs() < 1e-15);
    }

    #[test]
    fn euler_dcm_quat_round_trips() {
        for e in angles() {
            let c = dcm_from_euler321(&e);
            let q = quat_from_euler321(&e);
            assert!((dcm_from_quat(&q) - c).norm() < 1e-14, "{e:?}");
            let q2 = quat_from_dcm(&c);
            // q and −q are the same rotation.
            assert!(q.angle_to(&q2) < 1e-12, "{e:?}");
            let c2 = dcm_from_quat(&q2);
            assert!((c2 - c).norm() < 1e-14);
            let e2 = euler321_from_dcm(&c);
            assert!((dcm_from_euler321(&e2) - c).norm() < 1e-12, "{e:?} {e2:?}");
            assert!((e2.pitch_rad - e.pitch_rad).abs() < 1e-12);
        }
    }

    #[test]
    fn gimbal_lock_keeps_the_rotation() {
        let e = Euler321 {
            yaw_rad: 0.3,
            pitch_rad: std::f64::consts::FRAC_PI_2,
            roll_rad: 0.2,
        };
        let c = dcm_from_euler321(&e);
        let e2 = euler321_from_dcm(&c);
        assert!((dcm_from_euler321(&e2) - c).norm() < 1e-12);
        assert_eq!(e2.roll_rad, 0.0);
    }

    #[test]
    fn x_axis_attitude_equals_the_euler_construction() {
        // NED itself as frame a: down = +z.
        for (yaw, pitch) in [(0.3, 0.2), (3.3, -0.7), (1.9, 1.2)] {
            let e = Euler321 {
                yaw_rad: yaw,
                pitch_rad: pitch,
                roll_rad: 0.0,
            };
            let c = dcm_from_euler321(&e);
            let x = c.transpose() * Vector3::x();
            let q = quat_from_x_axis_zero_roll(&x, &Vector3::z());
            assert!((dcm_from_quat(&q) - c).norm() < 1e-12, "{e:?}");
        }
    }

    #[test]
    fn composition_order_matches_dcms() {
        let a = quat_from_euler321(&Euler321 {
            yaw_rad: 0.4,
            pitch_rad: -0.2,
            roll_rad: 1.0,
        });
        let b = quat_from_euler321(&Euler321 {
            yaw_rad: -1.1,
            pitch_rad: 0.7,
            roll_rad: 0.1,
        });
        assert!((dcm_from_quat(&(b * a)) - dcm_from_quat(&b) * dcm_from_quat(&a)).norm() < 1e-14);
    }
}
