//! The isothermal exponential atmosphere: ρ = ρ0 e^(−h/H) and p = p0 e^(−h/H), the
//! textbook model of quick ascent studies and of published benchmarks.

use super::us1976_constants::{GAMMA, M0_KG_KMOL, R_STAR};
use super::AtmosphereState;

/// An exponential atmosphere. Being isothermal, its temperature is T = p0/(ρ0 R) and its
/// speed of sound √(γ p0/ρ0), both constant (R and γ of sea-level air, as in the 1976
/// standard).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExponentialAtmosphere {
    /// Density at zero altitude ρ0, kg/m³.
    pub density_sea_level_kg_m3: f64,
    /// Pressure at zero altitude p0, Pa.
    pub pressure_sea_level_pa: f64,
    /// Scale height H, m.
    pub scale_height_m: f64,
}

impl ExponentialAtmosphere {
    /// The air at altitude `alt_m` (m; any finite value, negative included).
    pub fn state_at(&self, alt_m: f64) -> AtmosphereState {
        let decay = (-alt_m / self.scale_height_m).exp();
        let (rho0, p0) = (self.density_sea_level_kg_m3, self.pressure_sea_level_pa);
        AtmosphereState {
            temperature_k: p0 / (rho0 * R_STAR / M0_KG_KMOL),
            pressure_pa: p0 * decay,
            density_kg_m3: rho0 * decay,
            speed_of_sound_m_s: (GAMMA * p0 / rho0).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_scale_height_up_is_one_e_fold_and_sea_level_air_has_its_sound_speed() {
        let atm = ExponentialAtmosphere {
            density_sea_level_kg_m3: 1.225,
            pressure_sea_level_pa: 101_325.0,
            scale_height_m: 7_200.0,
        };
        let s = atm.state_at(7_200.0);
        assert!((s.density_kg_m3 - 1.225 / std::f64::consts::E).abs() < 1e-15);
        assert!((s.pressure_pa - 101_325.0 / std::f64::consts::E).abs() < 1e-10);
        // √(1.4 · 101325 / 1.225) = 340.294 m/s, the 1976 standard's sea-level value.
        assert!((s.speed_of_sound_m_s - 340.294).abs() < 1e-3);
        assert!((s.temperature_k - 288.15).abs() < 0.01);
    }
}
