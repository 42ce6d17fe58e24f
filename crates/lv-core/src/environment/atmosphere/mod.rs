//! Atmosphere models: none (vacuum) or the US Standard Atmosphere 1976 to 1000 km, with
//! the Mach number and dynamic pressure helpers of the paper's Eqs. 7 and 9.

mod us1976;
mod us1976_constants;
// Its integration runs in build.rs and again in a test; at run time only the temperature
// profile and the constants are used.
#[cfg_attr(not(test), allow(dead_code))]
mod us1976_diffusion;
mod us1976_upper;

pub use us1976::{geopotential_altitude_m, MIN_ALTITUDE_M, UPPER_MODEL_TOP_M};

use crate::error::EnvironmentError;

/// The state of the air at one altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereState {
    /// Kinetic temperature, K.
    pub temperature_k: f64,
    /// Static pressure, Pa.
    pub pressure_pa: f64,
    /// Mass density, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s (+∞ in vacuum, so that the Mach number is zero there).
    pub speed_of_sound_m_s: f64,
}

impl AtmosphereState {
    /// Vacuum: zero pressure and density, infinite speed of sound.
    pub const VACUUM: Self = Self {
        temperature_k: 0.0,
        pressure_pa: 0.0,
        density_kg_m3: 0.0,
        speed_of_sound_m_s: f64::INFINITY,
    };
}

/// An atmosphere model, chosen in the mission file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtmosphereModel {
    /// No atmosphere (vacuum), for verification runs.
    None,
    /// US Standard Atmosphere 1976 (NOAA-S/T 76-1562), −5 km to 1000 km geometric
    /// altitude; above 1000 km pressure and density decay with their 1000 km scale heights.
    UsStandard1976,
}

impl AtmosphereModel {
    /// The air at geometric altitude `alt_m` (m above mean sea level; lvs passes the
    /// height above the WGS-84 ellipsoid).
    ///
    /// Errors below −5 km for the 1976 standard, and for a non-finite altitude.
    pub fn state_at(&self, alt_m: f64) -> Result<AtmosphereState, EnvironmentError> {
        if !alt_m.is_finite() {
            return Err(EnvironmentError::NonFinite {
                quantity: "altitude (m)",
                value: alt_m,
            });
        }
        match self {
            Self::None => Ok(AtmosphereState::VACUUM),
            Self::UsStandard1976 => us1976::state_at(alt_m),
        }
    }
}

/// Mach number M = V/a (paper Eq. 7); `speed_m_s` is the air-relative speed.
pub fn mach_number(speed_m_s: f64, speed_of_sound_m_s: f64) -> f64 {
    speed_m_s / speed_of_sound_m_s
}

/// Dynamic pressure q = ½ ρ V² (paper Eq. 9), Pa; `speed_m_s` is the air-relative speed.
pub fn dynamic_pressure_pa(density_kg_m3: f64, speed_m_s: f64) -> f64 {
    0.5 * density_kg_m3 * speed_m_s * speed_m_s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vacuum_gives_zero_mach_and_q() {
        let s = AtmosphereModel::None.state_at(1000.0).unwrap();
        assert_eq!(mach_number(300.0, s.speed_of_sound_m_s), 0.0);
        assert_eq!(dynamic_pressure_pa(s.density_kg_m3, 300.0), 0.0);
    }

    #[test]
    fn below_minus_5_km_is_an_error_not_a_clamp() {
        let m = AtmosphereModel::UsStandard1976;
        assert!(m.state_at(-5000.0).is_ok());
        assert_eq!(
            m.state_at(-5000.1),
            Err(EnvironmentError::AltitudeBelowAtmosphere { alt_m: -5000.1 })
        );
        assert!(m.state_at(f64::NAN).is_err());
    }

    #[test]
    fn helpers_match_definitions() {
        assert!((mach_number(680.58, 340.29) - 2.0).abs() < 1e-15);
        assert!((dynamic_pressure_pa(1.225, 100.0) - 6125.0).abs() < 1e-9);
    }
}
