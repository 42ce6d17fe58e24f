//! Helpers shared by the workspace-level tests.

// Each test binary includes this module and uses a subset of it.
#![allow(dead_code)]

use std::path::PathBuf;

/// Path of a file in `tests/fixtures/`.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("fixtures")
        .join(name)
}

/// Reads a fixture CSV (lines starting with `#` are comments) into rows of f64.
pub fn read_fixture(name: &str) -> Vec<Vec<f64>> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(fixture(name))
        .unwrap_or_else(|e| panic!("cannot open fixture {name}: {e}"));
    reader
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect()
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// The time of the first event of a flight that `kind` picks, s.
pub fn event_time(
    f: &lv_core::flight::Flight,
    kind: impl Fn(&lv_core::flight::EventKind) -> bool,
) -> f64 {
    f.events
        .iter()
        .find(|e| kind(&e.kind))
        .expect("the event")
        .t_s
}

/// The Delta III benchmark vehicle's table (Betts, Example 6.15;
/// `../shared/benchmarks/delta3-gto.md`): masses in kg, thrusts in N, burn times in s.
pub mod delta3 {
    /// Gross mass of one solid booster.
    pub const BOOSTER_GROSS_KG: f64 = 19_290.0;
    /// Propellant of one solid booster.
    pub const BOOSTER_PROPELLANT_KG: f64 = 17_010.0;
    /// Thrust of one solid booster (constant).
    pub const BOOSTER_THRUST_N: f64 = 628_500.0;
    /// Burn time of one solid booster.
    pub const BOOSTER_BURN_S: f64 = 75.2;
    /// Gross mass of the core (stage 1).
    pub const CORE_GROSS_KG: f64 = 104_380.0;
    /// Propellant of the core.
    pub const CORE_PROPELLANT_KG: f64 = 95_550.0;
    /// Thrust of the core (constant).
    pub const CORE_THRUST_N: f64 = 1_083_100.0;
    /// Burn time of the core.
    pub const CORE_BURN_S: f64 = 261.0;
    /// Gross mass of the second stage.
    pub const UPPER_GROSS_KG: f64 = 19_300.0;
    /// Propellant of the second stage.
    pub const UPPER_PROPELLANT_KG: f64 = 16_820.0;
    /// Thrust of the second stage (constant).
    pub const UPPER_THRUST_N: f64 = 110_094.0;
    /// Longest burn of the second stage.
    pub const UPPER_BURN_S: f64 = 700.0;
    /// Payload.
    pub const PAYLOAD_KG: f64 = 4_164.0;
}
