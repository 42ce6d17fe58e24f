//! US Standard Atmosphere 1976 from 86 km to 1000 km (NOAA-S/T 76-1562, Part 1, §1.3),
//! read from the table that [`super::us1976_diffusion`] integrates from the standard's
//! equations when lvs is compiled (`build.rs`; nothing is integrated at run time): ln N and
//! ln ρ with their exact derivatives every 100 m, read back by cubic Hermite interpolation,
//! so values and slopes are continuous. Above 1000 km, ln N and ln ρ continue linearly with
//! their 1000 km slopes (an exponential decay with the local scale heights) while T follows
//! the exospheric formula.

use super::us1976_constants::{GAMMA, R_STAR, UPPER_MODEL_TOP_M};
use super::us1976_diffusion::{temperature, K_BOLTZMANN, NODE_SPACING_M, N_AVOGADRO, Z7_M};
use super::AtmosphereState;

// LN_N, D_LN_N, LN_RHO, D_LN_RHO: [f64; NODES], written by build.rs.
include!(concat!(env!("OUT_DIR"), "/us1976_upper_table.rs"));

/// Cubic Hermite interpolation of (value, slope) samples spaced `NODE_SPACING_M` from 86 km;
/// linear continuation past the last node.
fn hermite(values: &[f64], slopes: &[f64], z_m: f64) -> f64 {
    let last = values.len() - 1;
    let x = (z_m - Z7_M) / NODE_SPACING_M;
    if x >= last as f64 {
        return values[last] + slopes[last] * (z_m - UPPER_MODEL_TOP_M);
    }
    // x ≥ 0 above 86 km: the truncation is the floor (a conversion, not a call).
    let i = (x.max(0.0) as usize).min(last - 1);
    let s = x - i as f64;
    let h = NODE_SPACING_M;
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * values[i]
        + (s3 - 2.0 * s2 + s) * h * slopes[i]
        + (-2.0 * s3 + 3.0 * s2) * values[i + 1]
        + (s3 - s2) * h * slopes[i + 1]
}

/// The standard above 86 km geometric altitude.
pub(super) fn state_at(z_m: f64) -> AtmosphereState {
    let (t, _) = temperature(z_m);
    let n_total = hermite(&LN_N, &D_LN_N, z_m).exp();
    let rho = density_kg_m3(z_m);
    let mean_molecular_weight = rho * N_AVOGADRO / n_total;
    AtmosphereState {
        temperature_k: t,
        pressure_pa: n_total * K_BOLTZMANN * t,
        density_kg_m3: rho,
        // The standard defines the speed of sound only below 86 km, as √(γ R* T_M / M0) =
        // √(γ R* T / M); lvs continues that expression with the local mean molecular weight.
        speed_of_sound_m_s: (GAMMA * R_STAR * t / mean_molecular_weight).sqrt(),
    }
}

/// The density alone above 86 km, kg/m³ (what [`state_at`] computes it with).
pub(super) fn density_kg_m3(z_m: f64) -> f64 {
    hermite(&LN_RHO, &D_LN_RHO, z_m).exp()
}

#[cfg(test)]
mod tests {
    use super::super::us1976_diffusion::{Z10_M, Z11_M, Z8_M, Z9_M};
    use super::*;

    #[test]
    fn the_table_built_with_lvs_is_the_integration_of_the_standards_equations() {
        // build.rs ran the same integration when lvs was compiled; run it again here.
        let t = super::super::us1976_diffusion::build_table();
        assert_eq!(t.ln_n.len(), NODES);
        for (built, now) in [
            (&LN_N, &t.ln_n),
            (&D_LN_N, &t.d_ln_n),
            (&LN_RHO, &t.ln_rho),
            (&D_LN_RHO, &t.d_ln_rho),
        ] {
            for (k, (a, b)) in built.iter().zip(now.iter()).enumerate() {
                assert_eq!(a.to_bits(), b.to_bits(), "node {k}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn temperature_profile_is_continuous_at_segment_joins() {
        for z in [Z8_M, Z9_M, Z10_M] {
            let (a, _) = temperature(z - 1e-6);
            let (b, _) = temperature(z + 1e-6);
            assert!((a - b).abs() < 1e-3, "{z}: {a} vs {b}");
        }
        assert!((temperature(Z11_M).0 - 999.2356).abs() < 1e-3);
    }

    #[test]
    fn hermite_reproduces_nodes() {
        let z = Z7_M + 123.0 * NODE_SPACING_M;
        assert!((hermite(&LN_N, &D_LN_N, z) - LN_N[123]).abs() < 1e-12);
    }

    #[test]
    fn density_decays_smoothly_above_1000_km() {
        let a = state_at(999_000.0).density_kg_m3;
        let b = state_at(1_000_000.0).density_kg_m3;
        let c = state_at(1_001_000.0).density_kg_m3;
        assert!(c < b && b < a);
        // Equal ratios over equal steps: the slope is continuous through 1000 km.
        assert!(((a / b) / (b / c) - 1.0).abs() < 1e-3);
    }
}
