//! Closed-loop guidance of a solid top stage, which burns to depletion and cannot cut off:
//! the vacuum two-stage ascent of `tests/fixtures/vacuum_two_stage.toml` with its upper
//! stage a solid motor of 3,500 kg burning 200 s (a flat thrust curve).
//!
//! - With energy to spare, guidance spends it by steering off the optimum so that the orbit
//!   at burnout is the target: checked on the flight's own orbit at burnout (the flight's
//!   integration, not the guidance's prediction).
//! - Out of reach, guidance names the propellant it lacks; the same flight with that much
//!   more propellant (the same thrust, the burn longer in proportion) reaches the target.

mod common;

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::{FileSource, Mission};

/// The target of the fixture: 400 km circular, 10°.
const TARGET: (f64, f64, f64) = (400_000.0, 7_668.560943331511, 10.0);

/// The fixture, guided, with a solid upper stage of `propellant_kg` burning `burn_s` at
/// vacuum Isp `isp_s`.
fn solid_guided(propellant_kg: f64, burn_s: f64, isp_s: f64) -> Mission {
    let mut value = common::vacuum_two_stage_closed_loop();
    let stages = value["vehicle"]["stage"].as_array_mut().unwrap();
    let upper = stages[1].as_table_mut().unwrap();
    assert!(upper.remove("engine").is_some());
    let motor = format!(
        "type = \"solid\"\npropellant_mass_kg = {propellant_kg}\nburn_time_s = {burn_s}\nisp_vac_s = {isp_s}\nnozzle_exit_area_m2 = 0.0"
    );
    upper.insert("motor".into(), toml::from_str(&motor).unwrap());
    let mass_model = "model = \"geometry\"\ngrain_length_fraction = 0.8";
    upper.insert("mass_model".into(), toml::from_str(mass_model).unwrap());
    let guided = toml::to_string(&value).unwrap();
    Mission::from_toml_str(&guided, "vacuum_two_stage.toml", FileSource::Embedded).unwrap()
}

/// The orbit at burnout against the target: perigee and apogee within 100 m, the speed
/// within 0.1 m/s, the inclination within 0.01°.
fn assert_on_target(f: &Flight, what: &str) {
    let ins = f.insertion.as_ref().expect("an insertion");
    let e = &ins.elements;
    println!(
        "{what}: burnout {:.3} s, {:.3} x {:.3} m, {:.4} m/s, i {:.6}°",
        ins.t_s,
        e.perigee_altitude_m(),
        e.apogee_altitude_m(),
        ins.v_inertial_mps,
        e.inclination_rad.to_degrees()
    );
    for alt in [e.perigee_altitude_m(), e.apogee_altitude_m()] {
        assert!((alt - TARGET.0).abs() <= 100.0, "{what}: altitude {alt} m");
    }
    assert!(
        (ins.v_inertial_mps - TARGET.1).abs() <= 0.1,
        "{what}: speed"
    );
    let i = e.inclination_rad.to_degrees();
    assert!((i - TARGET.2).abs() <= 0.01, "{what}: inclination {i}°");
}

#[test]
fn val_solid_top_stage_spends_the_energy_it_has_to_spare_and_burns_out_on_target() {
    // Isp 250 s: well within reach (the stage still reaches the target at 210 s, not at
    // 190 s).
    let f = fly(
        &solid_guided(3500.0, 200.0, 250.0),
        FlightOptions { dof: Dof::Three },
    );
    assert!(f.status.ended_as_planned(), "{:?}", f.status);
    let report = f.guidance.as_ref().expect("a guidance report");
    assert!(report.cut_off_on_target);
    assert_eq!(report.failed_cycles, 0);
    assert_eq!(report.shortfall_kg(), 0.0);
    assert_on_target(&f, "Isp 250 s");
}

#[test]
fn val_solid_top_stage_out_of_reach_names_the_propellant_that_would_reach_the_target() {
    let short = fly(
        &solid_guided(3500.0, 200.0, 190.0),
        FlightOptions { dof: Dof::Three },
    );
    let report = short.guidance.as_ref().expect("a guidance report");
    assert!(!report.cut_off_on_target);
    let shortfall_kg = report.shortfall_kg();
    let e = &short.insertion.as_ref().expect("an insertion").elements;
    println!(
        "Isp 190 s: short by {shortfall_kg:.3} kg; {:.1} x {:.1} m at burnout",
        e.perigee_altitude_m(),
        e.apogee_altitude_m()
    );
    assert!(shortfall_kg > 10.0, "out of reach");
    assert!(e.perigee_altitude_m() < TARGET.0 - 10_000.0);

    // That much more propellant, at the same thrust for longer: on target at burnout.
    let propellant_kg = 3500.0 + shortfall_kg;
    let burn_s = 200.0 * propellant_kg / 3500.0;
    let f = fly(
        &solid_guided(propellant_kg, burn_s, 190.0),
        FlightOptions { dof: Dof::Three },
    );
    let report = f.guidance.as_ref().expect("a guidance report");
    assert!(report.shortfall_kg() < 1e-3 * shortfall_kg, "{report:?}");
    assert_on_target(&f, "with the shortfall added");
}
