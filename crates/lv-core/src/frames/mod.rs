//! Reference frames, geodesy and every rotation in lvs.
//!
//! # Frames
//! - **ECEF**: Earth-centred, Earth-fixed (WGS-84); x through (0°N, 0°E), z through the
//!   north pole.
//! - **ECI**: Earth-centred inertial, here the ECEF axes rotated back about z by the Earth
//!   rotation angle (see [`earth_rotation`]): an equatorial frame of date. Precession,
//!   nutation and polar motion are neglected (they move the axes by less than 1e-6 rad
//!   over an ascent).
//! - **NED**: north–east–down at a geodetic point (geodetic normal, not geocentric; on
//!   the other planet shapes, see [`shape`]).
//! - **Body**: x forward along the vehicle axis, y right, z down when the vehicle is level.
//! - **Wind**: x along the air-relative velocity (see [`angles::dcm_wind_from_body`]).
//!
//! # Rotation convention (the only one in lvs)
//! A direction cosine matrix `dcm_b_from_a` maps components of a vector in frame a to
//! components in frame b: `v_b = dcm_b_from_a * v_a`. Composition reads right to left:
//! `dcm_c_from_a = dcm_c_from_b * dcm_b_from_a`.
//!
//! A quaternion `q_b_from_a` is a [`nalgebra::UnitQuaternion`] with scalar part `w` and
//! Hamilton product whose rotation matrix *is* `dcm_b_from_a`, so `q_b_from_a * v_a = v_b`
//! and `q_c_from_a = q_c_from_b * q_b_from_a`. (This is the conjugate of the "frame
//! rotation" quaternion `q_b/a` of Stevens & Lewis; the components of one are the other's
//! with the vector part negated.)
//!
//! 3-2-1 Euler angles (yaw ψ, pitch θ, roll φ) of frame b relative to frame a are the
//! successive frame rotations about z, then the new y, then the new x:
//! `dcm_b_from_a = R1(φ) · R2(θ) · R3(ψ)`, with `R3(ψ) = [[cψ, sψ, 0], [−sψ, cψ, 0],
//! [0, 0, 1]]` and likewise for R1, R2. Body attitude relative to NED in these angles is
//! the usual heading/elevation/bank.

pub mod angles;
pub mod earth_rotation;
pub mod geodesy;
pub mod rotation;
pub mod shape;
pub mod wgs84;

pub use angles::{
    angle_of_attack_rad, dcm_wind_from_body, flight_path_angle_rad, heading_rad, sideslip_rad,
    total_angle_of_attack_rad,
};
pub use earth_rotation::{earth_rotation_angle_rad, EarthRotation, Epoch};
pub use geodesy::{
    altitude_and_ned, dcm_ned_from_ecef, ecef_to_geodetic, ecef_to_geodetic_and_ned,
    geodetic_to_ecef, transport_rate_ned_rad_s, Geodetic,
};
pub use rotation::{
    dcm_from_direction_zero_roll, dcm_from_euler321, dcm_from_quat, dcm_from_x_axis_zero_roll,
    dcm_from_yaw_pitch, euler321_from_dcm, euler321_from_quat, quat_from_dcm, quat_from_euler321,
    quat_from_x_axis_zero_roll, rotation_by, Attitude, Euler321, SinCos,
};
pub use shape::PlanetShape;

/// 3-vector of f64 (components in the frame its name states).
pub type Vector3 = nalgebra::Vector3<f64>;
/// 3×3 matrix of f64 (a DCM `dcm_b_from_a`, an inertia tensor…).
pub type Matrix3 = nalgebra::Matrix3<f64>;
/// Unit quaternion `q_b_from_a` (see the module documentation for the convention).
pub type Quaternion = nalgebra::UnitQuaternion<f64>;
