//! An atmosphere given as a table of altitude against density, pressure and the speed of
//! sound (or the temperature), for a planet or a day the standard does not describe.
//!
//! Between rows, density and pressure are interpolated in their logarithm (exact for an
//! isothermal layer) and the speed of sound and temperature linearly. Above the top row
//! the top interval's exponential decay continues and the speed of sound and temperature
//! hold; below the first row the table is undefined and lookups are errors.

use super::us1976_constants::{GAMMA, M0_KG_KMOL, R_STAR};
use super::AtmosphereState;
use crate::error::{EnvironmentError, ModelError};
use crate::vehicle::tables::{header_has, read_rows};

/// Columns of a table with the speed of sound.
pub const COLUMNS_WITH_SOUND: [&str; 4] = [
    "altitude_m",
    "density_kg_m3",
    "pressure_pa",
    "speed_of_sound_mps",
];
/// Columns of a table with the temperature (the speed of sound is then √(γ R T)).
pub const COLUMNS_WITH_TEMPERATURE: [&str; 4] = [
    "altitude_m",
    "density_kg_m3",
    "pressure_pa",
    "temperature_k",
];

/// A tabulated atmosphere.
#[derive(Debug, Clone, PartialEq)]
pub struct AtmosphereTable {
    altitude_m: Vec<f64>,
    ln_density: Vec<f64>,
    ln_pressure: Vec<f64>,
    temperature_k: Vec<f64>,
    speed_of_sound_m_s: Vec<f64>,
}

impl AtmosphereTable {
    /// The altitude of the first row, below which the table is undefined, m.
    pub fn bottom_m(&self) -> f64 {
        self.altitude_m[0]
    }

    /// The altitude of the last row, m.
    pub fn top_m(&self) -> f64 {
        *self.altitude_m.last().expect("two rows or more")
    }

    /// The air at altitude `alt_m` (m).
    pub fn state_at(&self, alt_m: f64) -> Result<AtmosphereState, EnvironmentError> {
        if alt_m < self.bottom_m() {
            return Err(EnvironmentError::AltitudeBelowTable {
                alt_m,
                bottom_m: self.bottom_m(),
            });
        }
        let i = crate::vehicle::interval_index(&self.altitude_m, alt_m);
        let (h0, h1) = (self.altitude_m[i], self.altitude_m[i + 1]);
        // Above the top row: the decay continues and the rest holds.
        let s = (alt_m - h0) / (h1 - h0);
        let s_held = s.min(1.0);
        let lerp = |v: &[f64], s: f64| v[i] + s * (v[i + 1] - v[i]);
        Ok(AtmosphereState {
            temperature_k: lerp(&self.temperature_k, s_held),
            pressure_pa: lerp(&self.ln_pressure, s).exp(),
            density_kg_m3: lerp(&self.ln_density, s).exp(),
            speed_of_sound_m_s: lerp(&self.speed_of_sound_m_s, s_held),
        })
    }
}

/// Parses a table with the header [`COLUMNS_WITH_SOUND`] or [`COLUMNS_WITH_TEMPERATURE`]
/// (`#` lines are comments): two rows or more, altitudes strictly increasing, every
/// density, pressure and speed of sound or temperature positive, and density and pressure
/// falling over the top interval (so that the continuation above it decays).
pub fn parse_atmosphere_csv(text: &str) -> Result<AtmosphereTable, ModelError> {
    let with_temperature = header_has(text, "temperature_k");
    let rows = if with_temperature {
        read_rows(text, &COLUMNS_WITH_TEMPERATURE)?
    } else {
        read_rows(text, &COLUMNS_WITH_SOUND)?
    };
    if rows.len() < 2 {
        return Err(ModelError::new(
            "an atmosphere table needs two rows or more",
        ));
    }
    let altitude_m: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    if let Some(i) = crate::vehicle::first_non_increasing(&altitude_m) {
        return Err(ModelError::new(format!(
            "altitudes must increase strictly, but {} follows {}",
            altitude_m[i + 1],
            altitude_m[i]
        )));
    }
    if let Some(r) = rows.iter().find(|r| r[1..].iter().any(|v| *v <= 0.0)) {
        return Err(ModelError::new(format!(
            "at altitude {} m: density, pressure and {} must be positive",
            r[0],
            if with_temperature {
                "temperature"
            } else {
                "speed of sound"
            }
        )));
    }
    let n = rows.len();
    if rows[n - 1][1] >= rows[n - 2][1] || rows[n - 1][2] >= rows[n - 2][2] {
        return Err(ModelError::new(
            "density and pressure must fall from the second-last row to the last, so that the table continues above its top",
        ));
    }
    let specific_gas_constant = R_STAR / M0_KG_KMOL;
    let (temperature_k, speed_of_sound_m_s) = rows
        .iter()
        .map(|r| {
            if with_temperature {
                (r[3], (GAMMA * specific_gas_constant * r[3]).sqrt())
            } else {
                (r[3] * r[3] / (GAMMA * specific_gas_constant), r[3])
            }
        })
        .unzip();
    Ok(AtmosphereTable {
        altitude_m,
        ln_density: rows.iter().map(|r| r[1].ln()).collect(),
        ln_pressure: rows.iter().map(|r| r[2].ln()).collect(),
        temperature_k,
        speed_of_sound_m_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &str = "# an isothermal layer\naltitude_m,density_kg_m3,pressure_pa,temperature_k\n0,1.2,100000,290\n1000,1.1,90000,280\n2000,1.0,80000,270\n";

    #[test]
    fn interpolates_in_the_logarithm_and_continues_the_top_decay() {
        let t = parse_atmosphere_csv(TABLE).unwrap();
        let s = t.state_at(500.0).unwrap();
        assert!((s.density_kg_m3 - (1.2_f64 * 1.1).sqrt()).abs() < 1e-12);
        assert!((s.temperature_k - 285.0).abs() < 1e-12);
        // 1000 m above the top: one more interval's ratio, the temperature held.
        let s = t.state_at(3000.0).unwrap();
        assert!((s.density_kg_m3 - 1.0 / 1.1).abs() < 1e-12);
        assert!((s.pressure_pa - 80_000.0 * 0.8 / 0.9).abs() < 1e-6);
        assert_eq!(s.temperature_k, 270.0);
        assert_eq!(
            t.state_at(-1.0),
            Err(EnvironmentError::AltitudeBelowTable {
                alt_m: -1.0,
                bottom_m: 0.0
            })
        );
    }

    #[test]
    fn bad_tables_are_refused_with_the_reason() {
        let err = |text: &str| parse_atmosphere_csv(text).unwrap_err().reason;
        assert!(
            err("altitude_m,density_kg_m3,pressure_pa,speed_of_sound_mps\n0,1,1,340\n")
                .contains("two rows")
        );
        assert!(err(&TABLE.replace("1000,", "0,")).contains("increase strictly"));
        assert!(err(&TABLE.replace("1.1,", "-1.1,")).contains("positive"));
        assert!(err(&TABLE.replace("2000,1.0", "2000,1.3")).contains("fall"));
    }
}
