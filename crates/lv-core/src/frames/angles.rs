//! Flight-path angle, heading, angle of attack and sideslip, and the wind frame.

use super::rotation::{r2, r3};
use super::{Matrix3, Vector3};
use std::f64::consts::TAU;

/// Flight-path angle γ of a velocity given in NED components, rad in [−π/2, π/2]
/// (positive climbing). Zero for a zero vector.
pub fn flight_path_angle_rad(v_ned: &Vector3) -> f64 {
    // √(x² + y²), not hypot: a velocity's squares neither overflow nor underflow.
    let horizontal = (v_ned.x * v_ned.x + v_ned.y * v_ned.y).sqrt();
    crate::math::atan2(-v_ned.z, horizontal)
}

/// Heading (azimuth from north, clockwise) of a velocity in NED components, rad in
/// [0, 2π). Zero for a vertical or zero vector.
pub fn heading_rad(v_ned: &Vector3) -> f64 {
    crate::math::atan2(v_ned.y, v_ned.x).rem_euclid(TAU)
}

/// Angle of attack α = atan2(w, u) of the air-relative velocity in body components, rad.
pub fn angle_of_attack_rad(v_air_body: &Vector3) -> f64 {
    crate::math::atan2(v_air_body.z, v_air_body.x)
}

/// Sideslip β = asin(v / |V|) of the air-relative velocity in body components, rad.
/// Zero for a zero vector.
pub fn sideslip_rad(v_air_body: &Vector3) -> f64 {
    let speed = v_air_body.norm();
    if speed == 0.0 {
        0.0
    } else {
        (v_air_body.y / speed).clamp(-1.0, 1.0).asin()
    }
}

/// Total angle of attack α_t, rad in [0, π]: the angle between the body x axis and the
/// air-relative velocity of angle of attack α and sideslip β (cos α_t = cos α cos β).
pub fn total_angle_of_attack_rad(alpha_rad: f64, beta_rad: f64) -> f64 {
    let (sa, ca) = crate::math::sin_cos(alpha_rad);
    let (sb, cb) = crate::math::sin_cos(beta_rad);
    let off_axis = (sb * sb + (sa * cb) * (sa * cb)).sqrt();
    crate::math::atan2(off_axis, ca * cb)
}

/// `dcm_wind_from_body` for angle of attack α and sideslip β (rad): the wind x axis is the
/// air-relative velocity, so the body components `V (cos α cos β, sin β, sin α cos β)` map to
/// `(V, 0, 0)`. Equal to R3(β) · R2(−α) (Stevens, Lewis & Johnson 2015, eq. 2.3-2).
pub fn dcm_wind_from_body(alpha_rad: f64, beta_rad: f64) -> Matrix3 {
    r3(beta_rad) * r2(-alpha_rad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flight_path_and_heading() {
        let v = Vector3::new(0.0, 100.0, -100.0);
        assert!((flight_path_angle_rad(&v) - 45f64.to_radians()).abs() < 1e-15);
        assert!((heading_rad(&v) - 90f64.to_radians()).abs() < 1e-15);
        assert!((heading_rad(&Vector3::new(-1.0, -1.0, 0.0)) - 225f64.to_radians()).abs() < 1e-14);
    }

    #[test]
    fn aero_angles_and_wind_frame_agree() {
        for (alpha_deg, beta_deg) in [(0.0, 0.0), (5.0, -3.0), (-20.0, 20.0), (170.0, 10.0)] {
            let (a, b): (f64, f64) = (f64::to_radians(alpha_deg), f64::to_radians(beta_deg));
            let v_body = 250.0 * Vector3::new(a.cos() * b.cos(), b.sin(), a.sin() * b.cos());
            assert!((angle_of_attack_rad(&v_body) - a).abs() < 1e-12);
            assert!((sideslip_rad(&v_body) - b).abs() < 1e-12);
            let v_wind = dcm_wind_from_body(a, b) * v_body;
            assert!((v_wind - Vector3::new(250.0, 0.0, 0.0)).norm() < 1e-10);
            let total = (v_body.x / v_body.norm()).acos();
            assert!((total_angle_of_attack_rad(a, b) - total).abs() < 1e-12);
        }
    }
}
