//! US Standard Atmosphere 1976 (NOAA-S/T 76-1562, Part 1), dispatch and the lower
//! atmosphere (−5 km to 86 km): the seven geopotential layers of molecular-scale
//! temperature, exactly as the standard defines them (its Eqs. 23, 33a, 33b, 42, 50).

use super::us1976_upper;
use super::AtmosphereState;
use crate::error::EnvironmentError;

pub use super::us1976_constants::UPPER_MODEL_TOP_M;
use super::us1976_constants::{G0_M_S2, GAMMA, M0_KG_KMOL, R0_M, R_STAR};

/// Lowest altitude of the standard, m.
pub const MIN_ALTITUDE_M: f64 = -5_000.0;
/// Geometric altitude (86 km) where the mixed lower atmosphere hands over to the
/// diffusive upper atmosphere, m.
const Z7_M: f64 = 86_000.0;

/// Base geopotential heights H_b of the seven layers (Table 4), m'.
const H_BASE_M: [f64; 8] = [
    0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0,
];
/// Molecular-scale temperature gradients L_Mb (Table 4), K/m'.
const LAPSE_K_M: [f64; 7] = [-0.0065, 0.0, 0.0010, 0.0028, 0.0, -0.0028, -0.0020];
/// Sea-level temperature and pressure.
const T0_K: f64 = 288.15;
const P0_PA: f64 = 101_325.0;

/// M/M0 from 80 km to 86 km geometric altitude in 0.5 km steps (Table 8); kinetic
/// temperature T = T_M · M/M0, linearly interpolated between entries.
const M_RATIO_80_86: [f64; 13] = [
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786,
    0.999741, 0.999694, 0.999641, 0.999579,
];

/// Geopotential altitude H = r0 Z / (r0 + Z), m', from geometric altitude Z, m (Eq. 18).
pub fn geopotential_altitude_m(z_m: f64) -> f64 {
    R0_M * z_m / (R0_M + z_m)
}

/// (T_M, p) at the base of each layer, computed from the defining constants.
fn layer_bases() -> [(f64, f64); 8] {
    let mut bases = [(T0_K, P0_PA); 8];
    for b in 0..7 {
        let (tb, pb) = bases[b];
        let dh = H_BASE_M[b + 1] - H_BASE_M[b];
        bases[b + 1] = layer_state(tb, pb, LAPSE_K_M[b], dh);
    }
    bases
}

/// Molecular-scale temperature and pressure a geopotential height `dh` above a layer
/// base (Eqs. 23, 33a, 33b).
fn layer_state(tb_k: f64, pb_pa: f64, lapse_k_m: f64, dh_m: f64) -> (f64, f64) {
    let g0m_r = G0_M_S2 * M0_KG_KMOL / R_STAR;
    let tm = tb_k + lapse_k_m * dh_m;
    let p = if lapse_k_m == 0.0 {
        pb_pa * (-g0m_r * dh_m / tb_k).exp()
    } else {
        pb_pa * (tb_k / tm).powf(g0m_r / lapse_k_m)
    };
    (tm, p)
}

fn molecular_weight_ratio(z_m: f64) -> f64 {
    if z_m <= 80_000.0 {
        return 1.0;
    }
    let x = ((z_m - 80_000.0) / 500.0).min(12.0);
    let i = (x as usize).min(11); // x ≥ 0: the truncation is the floor
    let frac = x - i as f64;
    M_RATIO_80_86[i] + (M_RATIO_80_86[i + 1] - M_RATIO_80_86[i]) * frac
}

fn lower_state(z_m: f64) -> AtmosphereState {
    static BASES: std::sync::OnceLock<[(f64, f64); 8]> = std::sync::OnceLock::new();
    let bases = BASES.get_or_init(layer_bases);
    let h = geopotential_altitude_m(z_m);
    let b = H_BASE_M[1..7].iter().take_while(|&&hb| h >= hb).count();
    let (tb, pb) = bases[b];
    let (tm, p) = layer_state(tb, pb, LAPSE_K_M[b], h - H_BASE_M[b]);
    AtmosphereState {
        temperature_k: tm * molecular_weight_ratio(z_m),
        pressure_pa: p,
        density_kg_m3: p * M0_KG_KMOL / (R_STAR * tm),
        speed_of_sound_m_s: (GAMMA * R_STAR * tm / M0_KG_KMOL).sqrt(),
    }
}

/// The 1976 standard at geometric altitude `z_m`.
pub(super) fn state_at(z_m: f64) -> Result<AtmosphereState, EnvironmentError> {
    if z_m < MIN_ALTITUDE_M {
        return Err(EnvironmentError::AltitudeBelowAtmosphere { alt_m: z_m });
    }
    Ok(if z_m <= Z7_M {
        lower_state(z_m)
    } else {
        us1976_upper::state_at(z_m)
    })
}

/// The density alone at geometric altitude `z_m`: [`state_at`]'s, the same bits.
pub(super) fn density_kg_m3(z_m: f64) -> Result<f64, EnvironmentError> {
    if z_m <= Z7_M {
        return Ok(state_at(z_m)?.density_kg_m3);
    }
    Ok(us1976_upper::density_kg_m3(z_m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layer_base_pressures_match_table_4() {
        // Pressures at the layer bases as printed in the standard (Table 4 / Table I).
        let expected = [
            101_325.0, 22_632.06, 5_474.889, 868.0187, 110.9063, 66.93887, 3.956420, 0.3733836,
        ];
        for (b, (&(_, p), e)) in layer_bases().iter().zip(expected).enumerate() {
            assert!(((p - e) / e).abs() < 2e-6, "layer {b}: {p} vs {e}");
        }
    }

    #[test]
    fn continuous_at_86_km() {
        let below = state_at(Z7_M).unwrap();
        let above = state_at(Z7_M + 1e-6).unwrap();
        for (a, b) in [
            (below.temperature_k, above.temperature_k),
            (below.pressure_pa, above.pressure_pa),
            (below.density_kg_m3, above.density_kg_m3),
            (below.speed_of_sound_m_s, above.speed_of_sound_m_s),
        ] {
            assert!(((a - b) / a).abs() < 5e-4, "{a} vs {b}");
        }
    }
}
