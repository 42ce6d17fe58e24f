//! The defining constants of the US Standard Atmosphere 1976 (NOAA-S/T 76-1562, Part 1)
//! that both layers of the model and the build-time integration of the upper atmosphere
//! use. Self-contained (no imports), so that `build.rs` can compile it too.

/// Standard gravity g0, m/s² (the standard's Table 2).
pub const G0_M_S2: f64 = 9.806_65;
/// Gas constant R* of the 1976 standard, J/(kmol·K) (not exactly k·N_A; the standard says so).
pub const R_STAR: f64 = 8_314.32;
/// Sea-level mean molecular weight M0, kg/kmol.
pub const M0_KG_KMOL: f64 = 28.9644;
/// Effective Earth radius r0 for geopotential, m.
pub const R0_M: f64 = 6_356_766.0;
/// Ratio of specific heats γ of air.
pub const GAMMA: f64 = 1.40;
/// Geometric altitude where the standard's tables end, m; above it an exponential
/// continuation with the 1000 km scale heights is used.
pub const UPPER_MODEL_TOP_M: f64 = 1_000_000.0;
