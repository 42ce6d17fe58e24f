//! The Delta III benchmark vehicle (Betts, Example 6.15; `missions/benchmarks/delta3_gto.toml`)
//! flown with the mission's own steering: its mass at each phase boundary against the
//! closed-form sums of the benchmark's table, its thrust and mass flow against the stated
//! constants in every row, and the second stage cut off where the target orbit's energy
//! is reached.

mod common;

use common::delta3::*;
use common::event_time;
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, EventKind, FlightOptions};
use lv_core::frames::earth_rotation_angle_rad;
use lv_core::mission::Mission;
use std::path::Path;

const TARGET_A_M: f64 = 24_361_140.0;

fn delta3() -> Mission {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/benchmarks/delta3_gto.toml");
    Mission::from_file(&path).unwrap()
}

/// The mass the benchmark's table gives at `t_s` (s after lift-off), kg, on the side of
/// each boundary that `after` says: boosters burn m_p/75.2 s each, the core m_p/261 s,
/// the second stage m_p/700 s from 261 s; burnt-out boosters drop their inert mass, the
/// core drops whole at 261 s.
fn closed_form_mass_kg(t_s: f64, after: bool) -> f64 {
    let booster_mdot = BOOSTER_PROPELLANT_KG / BOOSTER_BURN_S;
    let core_mdot = CORE_PROPELLANT_KG / CORE_BURN_S;
    let upper_mdot = UPPER_PROPELLANT_KG / UPPER_BURN_S;
    let past = |boundary: f64| t_s > boundary || (t_s == boundary && after);
    if past(CORE_BURN_S) {
        return UPPER_GROSS_KG + PAYLOAD_KG - upper_mdot * (t_s - CORE_BURN_S);
    }
    let mut m = CORE_GROSS_KG + UPPER_GROSS_KG + PAYLOAD_KG - core_mdot * t_s;
    // The six ground-lit boosters, then the three air-lit ones.
    for (count, ignition) in [(6.0, 0.0), (3.0, BOOSTER_BURN_S)] {
        let burnout = ignition + BOOSTER_BURN_S;
        if past(burnout) {
            continue;
        }
        let burning = (t_s - ignition).clamp(0.0, BOOSTER_BURN_S);
        m += count * (BOOSTER_GROSS_KG - booster_mdot * burning);
    }
    m
}

#[test]
fn val_delta3_masses_at_each_phase_boundary_are_the_closed_form_sums() {
    let m = delta3();
    // The launch meridian is the inertial x axis at t = 0 (the benchmark's frame).
    assert!(
        earth_rotation_angle_rad(&m.epoch)
            .min(std::f64::consts::TAU - earth_rotation_angle_rad(&m.epoch))
            < 1e-7
    );
    assert!((m.vehicle.glow_kg() - 301_454.0).abs() < 1e-9);
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    // The timeline: boosters at 0 / 75.2 / 150.4 s, the core's depletion at 261 s, the
    // second stage from there to its cutoff.
    let t = |kind: EventKind| event_time(&f, |e| *e == kind);
    // The ground-lit group's ignition is recorded at lift-off, before the first step.
    assert_eq!(t(EventKind::BoosterIgnition { group: 1 }), 0.0);
    assert_eq!(t(EventKind::BoosterJettison { group: 1 }), BOOSTER_BURN_S);
    assert_eq!(t(EventKind::BoosterIgnition { group: 2 }), BOOSTER_BURN_S);
    assert_eq!(
        t(EventKind::BoosterJettison { group: 2 }),
        2.0 * BOOSTER_BURN_S
    );
    let core_burnout = event_time(&f, |e| matches!(e, EventKind::Burnout { .. }));
    assert!((core_burnout - CORE_BURN_S).abs() < 1e-9);
    let cutoff = event_time(&f, |e| matches!(e, EventKind::Cutoff { .. }));
    assert!(cutoff > CORE_BURN_S && cutoff < CORE_BURN_S + UPPER_BURN_S);

    // Every row, the boundaries included (a boundary's rows are written before and after
    // its events: the first is the mass before, the last after).
    let mut worst = 0.0_f64;
    for (i, row) in f.rows.iter().enumerate() {
        let t = row.t_s;
        let repeated_later = f.rows.get(i + 1).is_some_and(|r| r.t_s == t);
        let repeated_before = i > 0 && f.rows[i - 1].t_s == t;
        let boundary = [BOOSTER_BURN_S, 2.0 * BOOSTER_BURN_S, CORE_BURN_S, cutoff].contains(&t);
        let expected = if t > cutoff || (t == cutoff && !repeated_later) {
            closed_form_mass_kg(cutoff, true)
        } else if boundary && repeated_later && !repeated_before {
            closed_form_mass_kg(t, false)
        } else if boundary && !repeated_later {
            closed_form_mass_kg(t, true)
        } else if boundary {
            continue;
        } else {
            closed_form_mass_kg(t, false)
        };
        let rel = (row.diagnostics.mass.mass_kg - expected).abs() / expected;
        assert!(
            rel < 1e-9,
            "t = {t}: {} kg, closed form {expected} kg",
            row.diagnostics.mass.mass_kg
        );
        worst = worst.max(rel);
    }
    // The thrust: boosters and core together, then the second stage, then nothing
    // (the benchmark's constants; no pressure term).
    for row in f.rows.iter().filter(|r| {
        ![
            0.0,
            BOOSTER_BURN_S,
            2.0 * BOOSTER_BURN_S,
            CORE_BURN_S,
            cutoff,
        ]
        .contains(&r.t_s)
    }) {
        let t = row.t_s;
        let expected = if t < 2.0 * BOOSTER_BURN_S {
            let boosters = if t < BOOSTER_BURN_S { 6.0 } else { 3.0 };
            CORE_THRUST_N + boosters * BOOSTER_THRUST_N
        } else if t < CORE_BURN_S {
            CORE_THRUST_N
        } else if t < cutoff {
            UPPER_THRUST_N
        } else {
            0.0
        };
        let err = (row.diagnostics.thrust_n - expected).abs();
        assert!(
            err <= 1e-9 * expected.max(1.0),
            "t = {t}: {} N vs {expected} N",
            row.diagnostics.thrust_n
        );
    }
    // The cutoff is where the orbit's energy is the target's −μ/(2a).
    let insertion = f.insertion.as_ref().expect("an insertion at cutoff");
    assert_eq!(insertion.t_s, cutoff);
    let a_err = (insertion.elements.semi_major_axis_m - TARGET_A_M).abs();
    assert!(a_err < 1.0, "a off by {a_err} m");
    let final_mass = closed_form_mass_kg(cutoff, true);
    println!(
        "cutoff at {cutoff:.3} s, mass {final_mass:.1} kg (the published optimum 7529.712 kg), a off by {a_err:.2e} m, e {:.4}; worst mass error {worst:.1e}",
        insertion.elements.eccentricity
    );
}

#[test]
fn every_body_the_flight_drops_has_its_study_columns_and_boosters_fall_with_one_boosters_mass() {
    let m = delta3();
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let mut dropped: Vec<String> = f.dropped.iter().map(|b| b.name.clone()).collect();
    dropped.sort();
    let mut bodies = lv_core::impact::droppable_bodies(&m);
    bodies.sort();
    assert_eq!(dropped, bodies);
    // Each burnt-out group drops one booster's inert mass: 19,290 - 17,010 kg.
    for name in ["booster1", "booster2"] {
        let b = f.dropped.iter().find(|b| b.name == name).unwrap();
        assert!((b.mass_kg - 2280.0).abs() < 1e-6, "{name}: {}", b.mass_kg);
    }
}
