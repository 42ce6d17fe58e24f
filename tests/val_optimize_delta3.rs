//! `lvs optimize` on the Delta III benchmark (Betts, Example 6.15;
//! `../shared/benchmarks/delta3-gto.md`): from the file's start steering (a pitch-over and
//! gravity turn read at the nodes), the optimum mass at cutoff against the published
//! optimum, and the tuned mission flown again, by itself and with another integrator.

mod common;

use common::{array_field, launch_frame_axis, mass_at_insertion_kg, ned_axis, node_table};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::params::KeyPath;
use lv_sens::optimize::{optimize, problem_of, Outcome};
use std::path::Path;

/// Betts's optimum mass at cutoff, kg (ASSET: 7529.749 kg).
const PUBLISHED_OPTIMUM_KG: f64 = 7529.712;

/// The benchmark's elements at cutoff within its accuracy: a ± 1 km, e ± 1e-4, i, RAAN and
/// argument of perigee ± 0.01°.
fn assert_on_target(f: &Flight, what: &str) {
    let e = f.insertion.as_ref().expect("an insertion").elements;
    let wrap = |d: f64| (d + 540.0).rem_euclid(360.0) - 180.0;
    let checks = [
        ("a (m)", e.semi_major_axis_m - 24_361_140.0, 1000.0),
        ("e", e.eccentricity - 0.7308, 1e-4),
        ("i (deg)", e.inclination_rad.to_degrees() - 28.5, 0.01),
        ("RAAN (deg)", wrap(e.raan_rad.to_degrees() - 269.8), 0.01),
        (
            "argp (deg)",
            wrap(e.arg_perigee_rad.to_degrees() - 130.5),
            0.01,
        ),
    ];
    for (name, miss, tol) in checks {
        assert!(
            miss.abs() <= tol,
            "{what}: {name} misses by {miss} (tolerance {tol})"
        );
    }
}

#[test]
fn val_delta3_optimum_is_within_0p1_percent_of_the_published_one_and_flies_on_target() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/benchmarks/delta3_gto.toml");
    let doc = MissionDocument::from_file(&path).unwrap();
    let problem = problem_of(&doc, None).unwrap();
    assert_eq!(problem.free.len(), 42, "21 pitch and 21 yaw nodes");
    let r = optimize(&doc, &problem, Dof::Three).unwrap();
    assert_eq!(r.outcome, Outcome::Optimal, "{}", r.solver_status);
    assert!(r.point.meets(&problem), "misses {:?}", r.point.misses);
    let m = r.point.objective.unwrap();
    assert!(
        m >= 7522.0,
        "optimum {m} kg, more than 0.1 % below {PUBLISHED_OPTIMUM_KG} kg"
    );
    // A direct method on a coarser control than Betts's cannot do better than his optimum
    // by more than the integration's error (the fixed-step check below: 0.02 kg).
    assert!(
        m <= 7529.749 + 0.1,
        "optimum {m} kg exceeds the published 7529.712 kg (Betts), 7529.749 kg (ASSET)"
    );
    assert!(r.kkt_dual_infeasibility < 1e-5 && r.kkt_primal_infeasibility < 1e-2);

    // The tuned mission, flown again as `lvs run` would: the same mass, on target.
    let tuned = r.document.build().unwrap();
    let f = fly(&tuned, FlightOptions { dof: Dof::Three });
    assert_eq!(mass_at_insertion_kg(&f), m);
    assert_on_target(&f, "tuned mission");

    // With fixed RK4 steps of 0.01 s instead of the adaptive method: the optimum is a
    // property of the trajectory, not of the integrator.
    let mut fixed = r.document.clone();
    fixed
        .set_text(&KeyPath::parse("integrator.method_3dof").unwrap(), "rk4")
        .unwrap();
    fixed
        .set_value(&KeyPath::parse("integrator.step_3dof_s").unwrap(), 0.01)
        .unwrap();
    let f = fly(&fixed.build().unwrap(), FlightOptions { dof: Dof::Three });
    let m_fixed = mass_at_insertion_kg(&f);
    assert!(
        (m_fixed - m).abs() < 0.1,
        "RK4 at 0.01 s gives {m_fixed} kg against {m} kg"
    );
    assert_on_target(&f, "RK4 at 0.01 s");

    // The node's multiplier is the optimum's rate of change with the wanted RAAN: optimize
    // again from this optimum with the goal 0.5 deg higher (measured: -0.642 kg/deg here,
    // -0.649 kg/deg across 269.3 ... 270.3 deg).
    let k = problem
        .goals
        .iter()
        .position(|g| g.quantity == lv_core::model::GoalQuantity::RaanDeg)
        .unwrap();
    let slope = r.goal_sensitivities[k];
    let mut moved = problem_of(&r.document, None).unwrap();
    moved.goals[k].value += 0.5;
    let r2 = optimize(&r.document, &moved, Dof::Three).unwrap();
    assert_eq!(r2.outcome, Outcome::Optimal, "{}", r2.solver_status);
    let m2 = r2.point.objective.unwrap();
    let predicted = m + 0.5 * (slope + r2.goal_sensitivities[k]) / 2.0;
    assert!(
        (m2 - predicted).abs() < 0.05 * (m2 - m).abs(),
        "re-optimized {m2} kg, predicted {predicted} kg from the multipliers {slope} and {}",
        r2.goal_sensitivities[k]
    );
}

#[test]
fn val_inertial_program_points_the_body_axis_where_the_table_says_in_every_row() {
    // Each row's attitude (Euler angles from its own local NED frame) turned into the
    // launch inertial frame (the pad's NED frame at lift-off, fixed in ECI) through ECEF and
    // ECI: the elevation and azimuth of the body x axis there are the program's, at the
    // row's time, until cutoff.
    use lv_core::guidance::GuidancePhase;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/benchmarks/delta3_gto.toml");
    let doc = MissionDocument::from_file(&path).unwrap();
    let m = doc.build().unwrap();
    let read = |key: &str| array_field(&doc, key);
    let law = "flight.steering[0].law";
    let (ts, pitch, yaw) = (
        read(&format!("{law}.time_s")),
        read(&format!("{law}.pitch_deg")),
        read(&format!("{law}.yaw_deg")),
    );
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let cutoff = f.insertion.as_ref().unwrap().t_s;
    let mut worst: f64 = 0.0;
    let mut rows = 0;
    // (The lift-off row is the pad's, before the program's phase starts at 0 s.)
    let program = f
        .rows
        .iter()
        .filter(|r| r.t_s <= cutoff && r.phase == GuidancePhase::InertialProgram);
    for r in program {
        let x = launch_frame_axis(&m, r);
        let want = ned_axis(
            node_table(&ts, &pitch, r.t_s).to_radians(),
            node_table(&ts, &yaw, r.t_s).to_radians(),
        );
        worst = worst.max((x - want).norm());
        rows += 1;
    }
    assert!(rows > 900, "{rows} rows");
    assert!(worst < 1e-9, "body axis off the program by {worst} rad");
}
