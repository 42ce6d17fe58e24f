//! Atmosphere models: none (vacuum), the US Standard Atmosphere 1976 to 1000 km, an
//! exponential atmosphere, or a table; with the Mach number and dynamic pressure helpers of
//! the paper's Eqs. 7 and 9.

mod exponential;
mod table;
mod us1976;
mod us1976_constants;
// Its integration runs in build.rs and again in a test; at run time only the temperature
// profile and the constants are used.
#[cfg_attr(not(test), allow(dead_code))]
mod us1976_diffusion;
mod us1976_upper;

pub use exponential::ExponentialAtmosphere;
pub use table::{parse_atmosphere_csv, AtmosphereTable};
pub use us1976::{geopotential_altitude_m, MIN_ALTITUDE_M, UPPER_MODEL_TOP_M};

use crate::error::EnvironmentError;
use std::sync::Arc;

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
#[derive(Debug, Clone, PartialEq)]
pub enum AtmosphereModel {
    /// No atmosphere (vacuum), for verification runs.
    None,
    /// US Standard Atmosphere 1976 (NOAA-S/T 76-1562), −5 km to 1000 km geometric
    /// altitude; above 1000 km pressure and density decay with their 1000 km scale heights.
    UsStandard1976,
    /// Isothermal exponential density and pressure.
    Exponential(ExponentialAtmosphere),
    /// A table against altitude.
    Table(Arc<AtmosphereTable>),
}

impl AtmosphereModel {
    /// The air at geometric altitude `alt_m` (m above mean sea level; lvs passes the
    /// height above the planet's surface: the WGS-84 ellipsoid by default).
    ///
    /// Errors below −5 km for the 1976 standard, below a table's first row, and for a
    /// non-finite altitude.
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
            Self::Exponential(e) => Ok(e.state_at(alt_m)),
            Self::Table(t) => t.state_at(alt_m),
        }
    }

    /// The density alone at `alt_m`, kg/m³: the same bits as
    /// [`Self::state_at`]`(alt_m)?.density_kg_m3`, and the same errors, at less cost where
    /// the model computes the density apart (above 86 km in the 1976 standard, its
    /// temperature, number density and speed of sound are skipped).
    pub fn density_kg_m3(&self, alt_m: f64) -> Result<f64, EnvironmentError> {
        match self {
            Self::UsStandard1976 if alt_m.is_finite() => us1976::density_kg_m3(alt_m),
            _ => Ok(self.state_at(alt_m)?.density_kg_m3),
        }
    }
}

impl std::fmt::Display for AtmosphereModel {
    /// One line for `lvs check`: the model and its constants.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::None => f.write_str("none (vacuum)"),
            Self::UsStandard1976 => f.write_str("US Standard Atmosphere 1976"),
            Self::Exponential(e) => write!(
                f,
                "exponential, rho0 = {} kg/m^3, p0 = {} Pa, scale height {} m",
                e.density_sea_level_kg_m3, e.pressure_sea_level_pa, e.scale_height_m
            ),
            Self::Table(t) => write!(
                f,
                "table from {} m to {} m, decaying above",
                t.bottom_m(),
                t.top_m()
            ),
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

    #[test]
    fn the_density_alone_is_the_states_density_to_the_bit() {
        let exponential = AtmosphereModel::Exponential(ExponentialAtmosphere {
            density_sea_level_kg_m3: 1.225,
            pressure_sea_level_pa: 101_325.0,
            scale_height_m: 7_200.0,
        });
        for model in [
            AtmosphereModel::UsStandard1976,
            exponential,
            AtmosphereModel::None,
        ] {
            for k in 0..=2200 {
                let alt_m = -5_000.0 + 517.3 * f64::from(k);
                let state = model.state_at(alt_m).unwrap();
                let rho = model.density_kg_m3(alt_m).unwrap();
                assert_eq!(
                    rho.to_bits(),
                    state.density_kg_m3.to_bits(),
                    "{model} {alt_m}"
                );
            }
            assert_eq!(
                model.density_kg_m3(f64::NAN).is_err(),
                model.state_at(f64::NAN).is_err()
            );
        }
        let us = AtmosphereModel::UsStandard1976;
        assert_eq!(
            us.density_kg_m3(-5000.1),
            Err(us.state_at(-5000.1).unwrap_err())
        );
    }
}
