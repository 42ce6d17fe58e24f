//! The Minotaur-I reference mission with closed-loop guidance of stages 3 and 4
//! (`missions/minotaur1_sso_guided.toml`), in 3DOF: the nominal and a stage-4 motor 2 % hot
//! burn out on the target (741.3 km circular, 98.3°) within 1 km and 0.05°; 2 % cold, the
//! flight is named short of propellant and flies the optimal law to burnout, its apogee on
//! the target's altitude and its perigee low.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::params::KeyPath;
use std::path::Path;

/// Stage 4's vacuum Isp in the reference mission, s (paper Table 2).
const STAGE4_ISP_S: f64 = 287.0;

fn guided(stage4_isp_factor: f64) -> Flight {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/minotaur1_sso_guided.toml");
    let mut doc = MissionDocument::from_file(&path).unwrap();
    let isp = KeyPath::parse("vehicle.stage[3].motor.isp_vac_s").unwrap();
    doc.set_value(&isp, STAGE4_ISP_S * stage4_isp_factor)
        .unwrap();
    fly(&doc.build().unwrap(), FlightOptions { dof: Dof::Three })
}

/// Perigee and apogee altitudes (km) and inclination (deg) at burnout, and the shortfall.
fn outcome(f: &Flight, what: &str) -> (f64, f64, f64, f64) {
    assert!(f.status.ended_as_planned(), "{what}: {:?}", f.status);
    let e = &f.insertion.as_ref().expect("an insertion").elements;
    let report = f.guidance.as_ref().expect("a guidance report");
    assert_eq!(report.failed_cycles, 0, "{what}");
    let o = (
        e.perigee_altitude_m() / 1e3,
        e.apogee_altitude_m() / 1e3,
        e.inclination_rad.to_degrees(),
        report.shortfall_kg(),
    );
    println!(
        "{what}: {:.3} x {:.3} km, {:.4}°, short {:.3} kg",
        o.0, o.1, o.2, o.3
    );
    o
}

fn assert_on_target(o: (f64, f64, f64, f64), what: &str) {
    let (perigee_km, apogee_km, inclination_deg, shortfall_kg) = o;
    assert!(
        (perigee_km - 741.3).abs() <= 1.0,
        "{what}: perigee {perigee_km} km"
    );
    assert!(
        (apogee_km - 741.3).abs() <= 1.0,
        "{what}: apogee {apogee_km} km"
    );
    assert!(
        (inclination_deg - 98.3).abs() <= 0.05,
        "{what}: {inclination_deg}°"
    );
    assert!(shortfall_kg <= 0.02, "{what}: short by {shortfall_kg} kg");
}

#[test]
fn guided_minotaur_burns_out_on_target_nominal_and_hot_and_names_the_cold_motor_short() {
    assert_on_target(outcome(&guided(1.0), "nominal"), "nominal");
    assert_on_target(outcome(&guided(1.02), "stage 4 +2 %"), "stage 4 +2 %");

    let (perigee_km, apogee_km, _, shortfall_kg) = outcome(&guided(0.98), "stage 4 -2 %");
    assert!(shortfall_kg > 1.0, "short by {shortfall_kg} kg");
    assert!((apogee_km - 741.3).abs() <= 1.0, "apogee {apogee_km} km");
    assert!(perigee_km < 741.3 - 50.0, "perigee {perigee_km} km");
}
