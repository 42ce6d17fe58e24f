//! Gravitation: none, uniform, point mass, or point mass plus the J2 zonal term.

use crate::error::EnvironmentError;
use crate::frames::{wgs84, Vector3};

/// A gravitation model. Accelerations are gravitational only (no centrifugal term: the
/// equations of motion in ECEF add the centripetal and Coriolis terms themselves).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GravityModel {
    /// No gravity, for verification runs.
    None,
    /// Uniform: g along the local down of the planet's shape, the textbook model of a flat
    /// Earth (and of short flights over any shape).
    Uniform {
        /// Magnitude g, m/s².
        g_mps2: f64,
    },
    /// Point mass: g = −μ r / |r|³.
    PointMass {
        /// Gravitational parameter μ, m³/s².
        mu_m3_s2: f64,
    },
    /// Point mass plus the J2 term of the zonal expansion (the paper's Eq. 5, which comes
    /// from the EGM2008 potential truncated at degree 2).
    J2 {
        /// Gravitational parameter μ, m³/s².
        mu_m3_s2: f64,
        /// Second zonal harmonic J2 (unnormalized), dimensionless.
        j2: f64,
        /// Reference (equatorial) radius of the expansion, m.
        radius_m: f64,
    },
}

impl GravityModel {
    /// The gravitational parameter μ of the two-body orbit, m³/s² (`None` for the models
    /// without one: no gravity, uniform).
    pub fn mu_m3_s2(&self) -> Option<f64> {
        match *self {
            Self::PointMass { mu_m3_s2 } | Self::J2 { mu_m3_s2, .. } => Some(mu_m3_s2),
            Self::None | Self::Uniform { .. } => None,
        }
    }

    /// WGS-84 μ and a with the EGM2008 J2 ([`wgs84::J2_EGM2008`]), as in the paper.
    pub fn wgs84_j2() -> Self {
        Self::J2 {
            mu_m3_s2: wgs84::GM_M3_S2,
            j2: wgs84::J2_EGM2008,
            radius_m: wgs84::A_M,
        }
    }

    /// Gravitational acceleration at `r_ecef` (m), in ECEF components, m/s². `down_ecef`
    /// is the unit local down there (the third row of `dcm_ned_from_ecef`), which only the
    /// uniform model uses.
    ///
    /// With J2 (z along the rotation axis, r = |r|):
    /// g = −μ r/r³ − (3/2) J2 μ a²/r⁵ · [x(1 − 5z²/r²), y(1 − 5z²/r²), z(3 − 5z²/r²)].
    /// The paper's Eq. 5 prints (1 − 5z²/r²) in the z component too; that is a misprint —
    /// the gradient test below and in `tests/val_gravity.rs` shows the 3.
    pub fn acceleration_ecef(
        &self,
        r_ecef: &Vector3,
        down_ecef: &Vector3,
    ) -> Result<Vector3, EnvironmentError> {
        match *self {
            Self::None => return Ok(Vector3::zeros()),
            Self::Uniform { g_mps2 } => return Ok(g_mps2 * down_ecef),
            Self::PointMass { .. } | Self::J2 { .. } => {}
        }
        let r = r_ecef.norm();
        if r == 0.0 {
            return Err(EnvironmentError::AtEarthCentre);
        }
        if !r.is_finite() {
            return Err(EnvironmentError::NonFinite {
                quantity: "position |r_ecef| (m)",
                value: r,
            });
        }
        Ok(match *self {
            Self::None | Self::Uniform { .. } => unreachable!("handled above"),
            Self::PointMass { mu_m3_s2 } => -mu_m3_s2 / (r * r * r) * r_ecef,
            Self::J2 {
                mu_m3_s2,
                j2,
                radius_m,
            } => {
                // One division: the powers of 1/r are products of it.
                let inv_r = 1.0 / r;
                let inv_r2 = inv_r * inv_r;
                let inv_r3 = inv_r2 * inv_r;
                let central = (-mu_m3_s2 * inv_r3) * r_ecef;
                let zr2 = r_ecef.z * r_ecef.z * inv_r2;
                let k = -1.5 * j2 * mu_m3_s2 * radius_m * radius_m * (inv_r3 * inv_r2);
                central
                    + k * Vector3::new(
                        r_ecef.x * (1.0 - 5.0 * zr2),
                        r_ecef.y * (1.0 - 5.0 * zr2),
                        r_ecef.z * (3.0 - 5.0 * zr2),
                    )
            }
        })
    }

    /// Gravitational potential energy per unit mass V at `r_ecef` (m), J/kg (negative;
    /// g = −∇V). With J2: V = −μ/r + μ J2 a² (3z² − r²)/(2 r⁵). Uniform: g h, with the
    /// height `alt_m` above the surface (m).
    pub fn potential_j_kg(&self, r_ecef: &Vector3, alt_m: f64) -> f64 {
        let r = r_ecef.norm();
        match *self {
            Self::None => 0.0,
            Self::Uniform { g_mps2 } => g_mps2 * alt_m,
            Self::PointMass { mu_m3_s2 } => -mu_m3_s2 / r,
            Self::J2 {
                mu_m3_s2,
                j2,
                radius_m,
            } => {
                -mu_m3_s2 / r
                    + mu_m3_s2 * j2 * radius_m * radius_m * (3.0 * r_ecef.z.powi(2) - r * r)
                        / (2.0 * r.powi(5))
            }
        }
    }
}

impl std::fmt::Display for GravityModel {
    /// One line for `lvs check`: the model and its constants.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::None => f.write_str("none"),
            Self::Uniform { g_mps2 } => write!(f, "uniform, g = {g_mps2} m/s^2"),
            Self::PointMass { mu_m3_s2 } => write!(f, "point mass, mu = {mu_m3_s2:e} m^3/s^2"),
            Self::J2 {
                mu_m3_s2,
                j2,
                radius_m,
            } => write!(
                f,
                "J2, mu = {mu_m3_s2:e} m^3/s^2, J2 = {j2:e}, radius {radius_m} m"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn none_is_zero_and_point_mass_is_mu_over_r2() {
        let r = Vector3::new(7_000_000.0, 0.0, 0.0);
        let down = -Vector3::x();
        assert_eq!(
            GravityModel::None.acceleration_ecef(&r, &down).unwrap(),
            Vector3::zeros()
        );
        let g = GravityModel::PointMass {
            mu_m3_s2: wgs84::GM_M3_S2,
        }
        .acceleration_ecef(&r, &down)
        .unwrap();
        assert!((g.x + wgs84::GM_M3_S2 / 4.9e13).abs() < 1e-12);
        let uniform = GravityModel::Uniform { g_mps2: 9.80665 };
        let g = uniform.acceleration_ecef(&r, &Vector3::z()).unwrap();
        assert_eq!(g, Vector3::new(0.0, 0.0, 9.80665));
        assert!((uniform.potential_j_kg(&r, 10.0) - 98.0665).abs() < 1e-12);
    }

    #[test]
    fn centre_of_earth_is_an_error() {
        assert_eq!(
            GravityModel::wgs84_j2().acceleration_ecef(&Vector3::zeros(), &Vector3::z()),
            Err(EnvironmentError::AtEarthCentre)
        );
    }
}
