//! The US Standard Atmosphere 1976 from 86 km to 1000 km as the standard computes it
//! (NOAA-S/T 76-1562, Part 1, §1.3): the temperature profile (Eqs. 27–31) and the number
//! densities of N2, O, O2, Ar, He and H, by integrating its diffusion equations (Eqs. 32–39)
//! with its constants (Tables 6, 7 and §1.3.3) upward from the 86 km composition, and
//! atomic hydrogen downward from its 500 km reference with the escape flux (RK4, 50 m
//! steps). The result, ln N and ln ρ with their exact derivatives every 100 m, is computed
//! by `build.rs` when lvs is compiled (this file is compiled there too, so it imports only
//! the standard's constants) and checked against a run of the same integration by a test.

use super::us1976_constants::{G0_M_S2, M0_KG_KMOL, R0_M, R_STAR, UPPER_MODEL_TOP_M};

/// Boltzmann constant of the standard, J/K.
pub const K_BOLTZMANN: f64 = 1.380_622e-23;
/// Avogadro constant of the standard, 1/kmol.
pub const N_AVOGADRO: f64 = 6.022_169e26;

/// Species order used throughout: N2, O, O2, Ar, He, H.
const N_SPECIES: usize = 6;
const N2: usize = 0;
const O: usize = 1;
const O2: usize = 2;
const HE: usize = 4;
const H: usize = 5;
/// Molecular weights, kg/kmol (Table 3).
const M_SPECIES: [f64; N_SPECIES] = [28.0134, 15.9994, 31.9988, 39.948, 4.0026, 1.00797];
/// Number densities at 86 km, 1/m³ (§1.3.3; O is defining, the others follow from it).
const N_AT_86_KM: [f64; 5] = [1.129794e20, 8.6e16, 3.030898e19, 1.3514e18, 7.58173e14];
/// Thermal-diffusion coefficients α_i (Table 6).
const ALPHA: [f64; N_SPECIES] = [0.0, 0.0, 0.0, 0.0, -0.40, -0.25];
/// Molecular-diffusion coefficients D_i = a_i (T/273.15)^b_i / n (Table 6), for O…H.
const A_DIFF: [f64; N_SPECIES] = [0.0, 6.986e20, 4.863e20, 4.487e20, 1.700e21, 3.305e21];
const B_DIFF: [f64; N_SPECIES] = [0.0, 0.750, 0.750, 0.870, 0.691, 0.500];
/// Vertical-transport coefficients (Table 7), for O, O2, Ar, He: Q_i (1/m³), U_i (m),
/// W_i (1/m³); and the extra atomic-oxygen term below 97 km.
const Q_FLUX: [f64; 4] = [-5.809_644e-13, 1.366_212e-13, 9.434_079e-14, -2.457_369e-13];
const U_FLUX_M: [f64; 4] = [56_903.11, 86_000.0, 86_000.0, 86_000.0];
const W_FLUX: [f64; 4] = [2.706_240e-14, 8.333_333e-14, 8.333_333e-14, 6.666_667e-13];
const Q_O_LOW: f64 = -3.416_248e-12;
const U_O_LOW_M: f64 = 97_000.0;
const W_O_LOW: f64 = 5.008_765e-13;
/// Atomic hydrogen: number density at 500 km (1/m³) and vertical flux (1/(m²·s)).
const N_H_AT_500_KM: f64 = 8.0e10;
const PHI_H: f64 = 7.2e11;

/// Layer boundaries in geometric altitude, m.
pub const Z7_M: f64 = 86_000.0;
pub const Z8_M: f64 = 91_000.0;
const Z_M_CHANGE: f64 = 100_000.0;
pub const Z9_M: f64 = 110_000.0;
const Z_EDDY_END_M: f64 = 115_000.0;
pub const Z10_M: f64 = 120_000.0;
const Z_H_START_M: f64 = 150_000.0;
pub const Z11_M: f64 = 500_000.0;
/// Temperatures that define the profile, K.
const T7_K: f64 = 186.867_3;
const T9_K: f64 = 240.0;
const T10_K: f64 = 360.0;
const T_INF_K: f64 = 1000.0;
/// Elliptical segment 91–110 km: T = Tc + A √(1 − ((Z − Z8)/a)²).
const TC_K: f64 = 263.190_5;
const A_ELLIPSE_K: f64 = -76.323_2;
const A_ELLIPSE_M: f64 = -19_942.9;
/// Linear segment gradient 110–120 km, K/m, and the exponential-segment λ, 1/m.
const LK9_K_M: f64 = 0.012;
const LAMBDA_1_M: f64 = LK9_K_M / (T_INF_K - T10_K);

/// Integration step and table spacing, m.
const STEP_M: f64 = 50.0;
const STEPS_PER_NODE: usize = 2;
pub const NODE_SPACING_M: f64 = STEP_M * STEPS_PER_NODE as f64;

/// Kinetic temperature T (K) and its gradient dT/dZ (K/m) at geometric altitude `z_m` ≥ 86 km.
pub fn temperature(z_m: f64) -> (f64, f64) {
    if z_m < Z8_M {
        (T7_K, 0.0)
    } else if z_m < Z9_M {
        let x = (z_m - Z8_M) / A_ELLIPSE_M;
        let root = (1.0 - x * x).sqrt();
        (
            TC_K + A_ELLIPSE_K * root,
            -A_ELLIPSE_K * x / (A_ELLIPSE_M * root),
        )
    } else if z_m < Z10_M {
        (T9_K + LK9_K_M * (z_m - Z9_M), LK9_K_M)
    } else {
        let ratio = (R0_M + Z10_M) / (R0_M + z_m);
        let xi = (z_m - Z10_M) * ratio;
        let decay = (T_INF_K - T10_K) * (-LAMBDA_1_M * xi).exp();
        (T_INF_K - decay, LAMBDA_1_M * ratio * ratio * decay)
    }
}

fn gravity_m_s2(z_m: f64) -> f64 {
    G0_M_S2 * (R0_M / (R0_M + z_m)).powi(2)
}

/// Eddy-diffusion coefficient K, m²/s (Eq. 7a–c).
fn eddy_diffusion_m2_s(z_m: f64) -> f64 {
    const K7: f64 = 120.0;
    if z_m < 95_000.0 {
        K7
    } else if z_m < Z_EDDY_END_M {
        let d = z_m - 95_000.0;
        K7 * (1.0 - 4.0e8 / (4.0e8 - d * d)).exp()
    } else {
        0.0
    }
}

/// Vertical transport term v_i/(D_i + K), 1/m, for species O, O2, Ar, He (index 1–4).
fn transport_1_m(z_m: f64, species: usize) -> f64 {
    let j = species - 1;
    let d = z_m - U_FLUX_M[j];
    let mut x = Q_FLUX[j] * d * d * (-W_FLUX[j] * d * d * d).exp();
    if species == O && z_m < U_O_LOW_M {
        let d = U_O_LOW_M - z_m;
        x += Q_O_LOW * d * d * (-W_O_LOW * d * d * d).exp();
    }
    x
}

/// d(ln n_i)/dZ for N2, O, O2, Ar, He at `z_m`, given their number densities `n`.
fn log_density_slopes(z_m: f64, n: &[f64; 5]) -> [f64; 5] {
    let (t, dt_dz) = temperature(z_m);
    let g = gravity_m_s2(z_m);
    let below_100 = z_m < Z_M_CHANGE;
    let mut slope = [0.0; 5];
    let m_n2 = if below_100 { M0_KG_KMOL } else { M_SPECIES[N2] };
    slope[N2] = -dt_dz / t - m_n2 * g / (R_STAR * t);
    for i in O..=HE {
        let f = if z_m < Z_EDDY_END_M {
            // Mixing with the major gases: N2 for O and O2; N2, O, O2 for Ar and He.
            let major = if i <= O2 { &n[..1] } else { &n[..3] };
            let n_major: f64 = major.iter().sum();
            let m_mix = if below_100 {
                M0_KG_KMOL
            } else {
                major
                    .iter()
                    .zip(M_SPECIES)
                    .map(|(ni, mi)| ni * mi)
                    .sum::<f64>()
                    / n_major
            };
            let d = A_DIFF[i] * (t / 273.15).powf(B_DIFF[i]) / n_major;
            let k = eddy_diffusion_m2_s(z_m);
            d / (d + k) * (M_SPECIES[i] + m_mix * k / d + ALPHA[i] * R_STAR * dt_dz / g)
        } else {
            M_SPECIES[i] + ALPHA[i] * R_STAR * dt_dz / g
        };
        slope[i] = -dt_dz / t - g * f / (R_STAR * t) - transport_1_m(z_m, i);
    }
    slope
}

/// ln N and ln ρ (N: total number density, 1/m³; ρ: kg/m³) with d/dZ, every 100 m from
/// 86 km.
pub struct UpperTable {
    /// ln N.
    pub ln_n: Vec<f64>,
    /// d(ln N)/dZ, 1/m.
    pub d_ln_n: Vec<f64>,
    /// ln ρ.
    pub ln_rho: Vec<f64>,
    /// d(ln ρ)/dZ, 1/m.
    pub d_ln_rho: Vec<f64>,
}

/// Integrates the standard's equations into the table.
pub fn build_table() -> UpperTable {
    let n_steps = ((UPPER_MODEL_TOP_M - Z7_M) / STEP_M).round() as usize;
    let z_at = |k: usize| Z7_M + STEP_M * k as f64;

    // 1. N2, O, O2, Ar, He upward from 86 km: RK4 on y = ln n.
    let mut y: [f64; 5] = N_AT_86_KM.map(f64::ln);
    let mut fine: Vec<[f64; 5]> = Vec::with_capacity(n_steps + 1);
    fine.push(N_AT_86_KM);
    let slopes_at = |z: f64, y: &[f64; 5]| log_density_slopes(z, &y.map(f64::exp));
    for k in 0..n_steps {
        let z = z_at(k);
        let h = STEP_M;
        let add = |y: &[f64; 5], d: &[f64; 5], s: f64| std::array::from_fn(|i| y[i] + s * d[i]);
        let k1 = slopes_at(z, &y);
        let k2 = slopes_at(z + 0.5 * h, &add(&y, &k1, 0.5 * h));
        let k3 = slopes_at(z + 0.5 * h, &add(&y, &k2, 0.5 * h));
        let k4 = slopes_at(z + h, &add(&y, &k3, h));
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        fine.push(y.map(f64::exp));
    }

    // 2. Atomic hydrogen, 150–1000 km: with τ(Z) = ∫_{500 km}^{Z} g M_H/(R* T) dZ,
    //    n_H(Z) = (T11/T)^(1+α) e^{−τ} [n_H(500) + ∫_Z^{500 km} (φ/D_H)(T/T11)^(1+α) e^{τ} dZ'].
    let (t11, _) = temperature(Z11_M);
    let k_h0 = ((Z_H_START_M - Z7_M) / STEP_M).round() as usize;
    let k_h11 = ((Z11_M - Z7_M) / STEP_M).round() as usize;
    let diffusion_h = |k: usize| {
        let (t, _) = temperature(z_at(k));
        let n_others: f64 = fine[k].iter().sum();
        A_DIFF[H] * (t / 273.15).powf(B_DIFF[H]) / n_others
    };
    let tau_integrand = |k: usize| {
        let z = z_at(k);
        gravity_m_s2(z) * M_SPECIES[H] / (R_STAR * temperature(z).0)
    };
    let mut tau_from_150 = vec![0.0; n_steps + 1];
    for k in k_h0 + 1..=n_steps {
        tau_from_150[k] =
            tau_from_150[k - 1] + 0.5 * STEP_M * (tau_integrand(k - 1) + tau_integrand(k));
    }
    let tau = |k: usize| tau_from_150[k] - tau_from_150[k_h11];
    let flux_integrand = |k: usize| {
        let t = temperature(z_at(k)).0;
        PHI_H / diffusion_h(k) * (t / t11).powf(1.0 + ALPHA[H]) * tau(k).exp()
    };
    let mut flux_from_150 = vec![0.0; n_steps + 1];
    for k in k_h0 + 1..=n_steps {
        flux_from_150[k] =
            flux_from_150[k - 1] + 0.5 * STEP_M * (flux_integrand(k - 1) + flux_integrand(k));
    }
    let n_h = |k: usize| {
        if k < k_h0 {
            return 0.0;
        }
        let t = temperature(z_at(k)).0;
        let integral = flux_from_150[k_h11] - flux_from_150[k];
        (t11 / t).powf(1.0 + ALPHA[H]) * (-tau(k)).exp() * (N_H_AT_500_KM + integral)
    };

    // 3. Totals and their exact slopes at the table nodes.
    let n_nodes = n_steps / STEPS_PER_NODE + 1;
    let mut table = UpperTable {
        ln_n: Vec::with_capacity(n_nodes),
        d_ln_n: Vec::with_capacity(n_nodes),
        ln_rho: Vec::with_capacity(n_nodes),
        d_ln_rho: Vec::with_capacity(n_nodes),
    };
    for node in 0..n_nodes {
        let k = node * STEPS_PER_NODE;
        let z = z_at(k);
        let n5 = fine[k];
        let s5 = log_density_slopes(z, &n5);
        let mut n = [0.0; N_SPECIES];
        let mut dn = [0.0; N_SPECIES];
        for i in 0..5 {
            n[i] = n5[i];
            dn[i] = n5[i] * s5[i];
        }
        if k >= k_h0 {
            let (t, dt_dz) = temperature(z);
            n[H] = n_h(k);
            dn[H] = -PHI_H / diffusion_h(k)
                - n[H]
                    * ((1.0 + ALPHA[H]) * dt_dz / t
                        + gravity_m_s2(z) * M_SPECIES[H] / (R_STAR * t));
        }
        let total: f64 = n.iter().sum();
        let d_total: f64 = dn.iter().sum();
        let mass: f64 = n.iter().zip(M_SPECIES).map(|(ni, mi)| ni * mi).sum();
        let d_mass: f64 = dn.iter().zip(M_SPECIES).map(|(di, mi)| di * mi).sum();
        table.ln_n.push(total.ln());
        table.d_ln_n.push(d_total / total);
        table.ln_rho.push((mass / N_AVOGADRO).ln());
        table.d_ln_rho.push(d_mass / mass);
    }
    table
}
