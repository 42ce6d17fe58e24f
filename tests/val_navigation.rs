//! Closed-loop guidance flown with inertial navigation errors, on the vacuum two-stage
//! fixture (a liquid top stage, cut off by guidance).
//!
//! The oracle is the loop's own closure: guidance steers the *navigated* state onto the
//! target, so the navigated orbit at cutoff (the true state plus the navigation error the
//! flight reports) must meet the target as closely as a perfectly navigated flight does,
//! while the true orbit misses by what the navigation error says: its speed by the error's
//! along-track component, to first order. The error propagation itself is checked against
//! closed forms in `lv_core::navigation` (constant errors under thrust; Clohessy–Wiltshire
//! in orbit).

mod common;

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::frames::Vector3;
use lv_core::mission::{FileSource, Mission};
use lv_core::orbit::OrbitalElements;

/// The fixture's planet: μ and the sphere's radius.
const MU_M3_S2: f64 = 3.986012e14;
const RADIUS_M: f64 = 6_378_145.0;
/// The target: 400 km circular.
const TARGET_ALT_M: f64 = 400_000.0;
const TARGET_V_MPS: f64 = 7_668.560_943_331_511;

fn guided(navigation: &str) -> Mission {
    let mut value = common::vacuum_two_stage_closed_loop();
    let stages = value["vehicle"]["stage"].as_array_mut().unwrap();
    let engine = stages[1]["engine"].as_table_mut().unwrap();
    assert!(engine.remove("cutoff").is_some());
    value
        .as_table_mut()
        .unwrap()
        .insert("navigation".into(), toml::from_str(navigation).unwrap());
    let text = toml::to_string(&value).unwrap();
    Mission::from_toml_str(&text, "vacuum_two_stage.toml", FileSource::Embedded).unwrap()
}

/// The true ECI state at insertion.
fn insertion_state(m: &Mission, f: &Flight) -> (Vector3, Vector3) {
    let t = f.insertion.as_ref().expect("an insertion").t_s;
    let row = f.rows.iter().rev().find(|r| r.t_s == t).expect("its row");
    m.earth_rotation
        .ecef_to_eci(t, &row.state.r_ecef, &row.state.v_ecef)
}

fn elements(r: &Vector3, v: &Vector3) -> OrbitalElements {
    OrbitalElements::from_state(r, v, MU_M3_S2, RADIUS_M)
}

/// The largest of the perigee's and apogee's distances from the target altitude, m.
fn altitude_miss_m(e: &OrbitalElements) -> f64 {
    (e.perigee_altitude_m() - TARGET_ALT_M)
        .abs()
        .max((e.apogee_altitude_m() - TARGET_ALT_M).abs())
}

#[test]
fn val_guidance_puts_the_navigated_state_on_target_and_the_truth_misses_by_the_navigation_error() {
    let perfect_mission = guided("");
    let perfect = fly(&perfect_mission, FlightOptions { dof: Dof::Three });
    let report = perfect.guidance.as_ref().expect("guided");
    assert!(report.cut_off_on_target);
    assert!(report.navigation_error.is_none(), "perfect navigation");
    let (r, v) = insertion_state(&perfect_mission, &perfect);
    let perfect_miss_m = altitude_miss_m(&elements(&r, &v));
    assert!(perfect_miss_m < 1.0, "{perfect_miss_m} m");
    // The margin of a liquid stage cut off by guidance is the propellant left: its mass at
    // cutoff less the stage's dry mass and the payload.
    let stage = perfect_mission.vehicle.stages.last().unwrap();
    let dry_kg = stage.mass_properties(0.0).mass_kg;
    let payload_kg = perfect_mission.vehicle.payload.mass_kg;
    let margin_kg = report.propellant_margin_kg.expect("a margin");
    let left_kg = common::mass_at_insertion_kg(&perfect) - dry_kg - payload_kg;
    assert!(
        (margin_kg - left_kg).abs() < 1e-6,
        "{margin_kg} vs {left_kg}"
    );

    // 100 micro-g of bias and 100 ppm of scale factor along the thrust axis, 0.05 deg of
    // azimuth misalignment, 0.1 deg/h of drift: errors of metres and m/s over the ascent.
    let navigation = "accel_bias_x_mps2 = 9.8e-4\naccel_scale_x_ppm = 100.0\n\
                      misalignment_down_deg = 0.05\ngyro_drift_z_deg_h = 0.1";
    let mission = guided(navigation);
    let f = fly(&mission, FlightOptions { dof: Dof::Three });
    assert!(f.status.ended_as_planned(), "{:?}", f.status);
    let report = f.guidance.as_ref().expect("guided");
    assert!(report.cut_off_on_target);
    let nav = report.navigation_error.expect("a navigation error");
    println!(
        "navigation error at cutoff: {:.3} m, {:.4} m/s, {:.3e} rad",
        nav.dr_eci_m.norm(),
        nav.dv_eci_mps.norm(),
        nav.phi_eci_rad.norm()
    );
    assert!(nav.dv_eci_mps.norm() > 0.5, "the errors matter");

    let (r, v) = insertion_state(&mission, &f);
    let navigated = elements(&(r + nav.dr_eci_m), &(v + nav.dv_eci_mps));
    let navigated_miss_m = altitude_miss_m(&navigated);
    let truth = elements(&r, &v);
    let truth_miss_m = altitude_miss_m(&truth);
    println!("miss: navigated {navigated_miss_m:.3} m, truth {truth_miss_m:.1} m");
    assert!(navigated_miss_m < 1.0, "{navigated_miss_m} m");
    assert!(
        (navigated.inclination_rad.to_degrees() - 10.0).abs() < 1e-4,
        "{}",
        navigated.inclination_rad.to_degrees()
    );
    assert!(truth_miss_m > 100.0, "the truth misses: {truth_miss_m} m");
    // The true speed misses the target by the error's along-track part (first order; the
    // second-order part is |δv|²/v, below 1e-3 m/s here).
    let along = nav.dv_eci_mps.dot(&v.normalize());
    let truth_speed_miss = v.norm() - TARGET_V_MPS;
    let navigated_speed_miss = (v + nav.dv_eci_mps).norm() - TARGET_V_MPS;
    assert!(navigated_speed_miss.abs() < 0.01, "{navigated_speed_miss}");
    assert!(
        (truth_speed_miss + along).abs() < 0.01 + navigated_speed_miss.abs(),
        "truth {truth_speed_miss} m/s, along-track error {along} m/s"
    );
}

#[test]
fn navigation_errors_without_closed_loop_guidance_are_refused_by_key() {
    let text = std::fs::read_to_string(common::fixture("vacuum_two_stage.toml")).unwrap()
        + "\n[navigation]\naccel_bias_x_mps2 = 1e-3\n";
    let e = Mission::from_toml_str(&text, "open_loop.toml", FileSource::Embedded).unwrap_err();
    let message = e.to_string();
    assert!(message.contains("open_loop.toml"), "{message}");
    assert!(message.contains("navigation"), "{message}");
    assert!(message.contains("closed_loop"), "{message}");
    // An out-of-range error names its own key.
    let mut value = common::vacuum_two_stage_closed_loop();
    value.as_table_mut().unwrap().insert(
        "navigation".into(),
        toml::from_str("misalignment_down_deg = 45.0").unwrap(),
    );
    let text = toml::to_string(&value).unwrap();
    let e = Mission::from_toml_str(&text, "guided.toml", FileSource::Embedded).unwrap_err();
    assert!(
        e.to_string().contains("navigation.misalignment_down_deg"),
        "{e}"
    );
}
