//! The Minotaur-I reference mission with closed-loop guidance of stages 3 and 4
//! (`missions/minotaur1_sso_guided.toml`), in 3DOF: the nominal and a stage-4 motor 2 % hot
//! burn out on the target (741.3 km circular, 98.3°) within 1 km and 0.05°; 2 % cold, the
//! flight is named short of propellant and flies the optimal law to burnout, its apogee on
//! the target's altitude and its perigee low. With a vehicle 100 kg light, guidance lights
//! stage 4 early (`top_ignition = "guided"`) and burns out on target in 3DOF and 6DOF; the
//! ignition it chooses is the one from which the optimal burn to the target is the motor's
//! whole, as a flight lit there as planned confirms. With `flight.guidance_loop = "open"` the
//! guided file flies as the open-loop reference does, to the bit.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::params::KeyPath;
use std::path::Path;

/// Stage 4's vacuum Isp in the reference mission, s (paper Table 2).
const STAGE4_ISP_S: f64 = 287.0;

/// The reference payload, kg (paper Sec. 3).
const PAYLOAD_KG: f64 = 302.0;

fn document() -> MissionDocument {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/minotaur1_sso_guided.toml");
    MissionDocument::from_file(&path).unwrap()
}

fn set(doc: &mut MissionDocument, key: &str, value: f64) {
    doc.set_value(&KeyPath::parse(key).unwrap(), value).unwrap();
}

fn guided(stage4_isp_factor: f64) -> Flight {
    let mut doc = document();
    set(
        &mut doc,
        "vehicle.stage[3].motor.isp_vac_s",
        STAGE4_ISP_S * stage4_isp_factor,
    );
    fly(&doc.build().unwrap(), FlightOptions { dof: Dof::Three })
}

/// Stage 4's ignition in `f`, s.
fn stage4_ignition_s(f: &Flight) -> f64 {
    f.events
        .iter()
        .find(|e| e.kind.to_string() == "stage4_ignition")
        .expect("stage 4 lit")
        .t_s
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

/// The vehicle 100 kg light (payload 202 kg), the stage-4 ignition planned at `ignition_s`
/// (the reference's when `None`) and guided or as planned.
fn light(ignition_s: Option<f64>, top_ignition: &str, dof: Dof) -> Flight {
    let mut doc = document();
    set(&mut doc, "vehicle.payload.mass_kg", PAYLOAD_KG - 100.0);
    if let Some(t) = ignition_s {
        set(&mut doc, "flight.ignition[2].time_s", t);
    }
    doc.set_text(
        &KeyPath::parse("flight.steering[3].law.top_ignition").unwrap(),
        top_ignition,
    )
    .unwrap();
    fly(&doc.build().unwrap(), FlightOptions { dof })
}

#[test]
fn guidance_lights_stage_4_early_to_spend_the_energy_of_a_light_vehicle() {
    let planned = light(None, "planned", Dof::Three);
    let spare_kg = planned
        .guidance
        .as_ref()
        .and_then(|g| g.propellant_margin_kg)
        .unwrap();
    let planned_s = stage4_ignition_s(&planned);
    let guided = light(None, "guided", Dof::Three);
    assert_on_target(outcome(&guided, "light, guided"), "light, guided");
    let chosen_s = stage4_ignition_s(&guided);
    println!("planned {planned_s:.2} s with {spare_kg:.2} kg to spare; guided {chosen_s:.2} s");
    assert!(spare_kg > 50.0, "{spare_kg} kg to spare");
    assert!(
        chosen_s < planned_s - 100.0,
        "lit at {chosen_s} s, planned {planned_s} s"
    );
    // Lit there as planned, the optimal burn to the target needs the motor's whole: the
    // energy to spare is gone (to the grams the cycles' re-solving moves the choice by).
    let there = light(Some(chosen_s), "planned", Dof::Three);
    let left_kg = there
        .guidance
        .as_ref()
        .and_then(|g| g.propellant_margin_kg)
        .unwrap();
    println!("lit at {chosen_s:.2} s as planned: {left_kg:.3} kg to spare");
    assert!(left_kg.abs() < 0.5, "{left_kg} kg to spare");
    // In 6DOF too (the autopilot tracks a smooth optimal turn, not a late waste turn).
    let six = light(None, "guided", Dof::Six);
    assert_on_target(outcome(&six, "light, guided, 6DOF"), "light, guided, 6DOF");
}

#[test]
fn the_guided_file_flown_open_loop_is_the_reference_flight() {
    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/minotaur1_sso.toml");
    let reference = MissionDocument::from_file(&reference)
        .unwrap()
        .build()
        .unwrap();
    let mut doc = document();
    doc.set_text(&KeyPath::parse("flight.guidance_loop").unwrap(), "open")
        .unwrap();
    // The navigation errors it disperses are set, and unused open loop.
    set(&mut doc, "navigation.accel_bias_x_mps2", 1e-3);
    let open = doc.build().unwrap();
    for dof in [Dof::Three, Dof::Six] {
        let (a, b) = (
            fly(&reference, FlightOptions { dof }),
            fly(&open, FlightOptions { dof }),
        );
        assert!(b.guidance.is_none(), "{dof:?}: no guidance flown");
        let (ia, ib) = (a.insertion.as_ref().unwrap(), b.insertion.as_ref().unwrap());
        assert_eq!(ia, ib, "{dof:?}: the same insertion to the bit");
        assert_eq!(a.rows.len(), b.rows.len(), "{dof:?}");
    }
}
