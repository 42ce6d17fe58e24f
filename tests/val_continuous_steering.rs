//! `inertial_program` with `from_current_attitude`: the attitude commanded when the phase
//! begins is the program's first node, so the command is continuous into the phase.
//! Checked on `missions/minotaur1_sso_max_payload.toml` (phase 2 starts at stage-2
//! ignition, from stage 1's gravity turn), in 3DOF, where the attitude flown is the command:
//! - the body axis in the last row of the gravity turn and in the first of the program
//!   (both at 62 s) is the same;
//! - in every row of the program, the body axis in the launch inertial frame (from the
//!   row's own NED frame through ECEF and ECI) is the table's, linear from the start
//!   attitude to the first node and on through the nodes, within 1e-9 rad;
//! - the reference mission, whose pitch program is entered without it, steps there.

mod common;

use common::{array_field, launch_frame_axis, ned_axis, node_table};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::guidance::GuidancePhase;
use lv_core::mission::{Mission, MissionDocument};
use std::path::Path;

const PHASE_START_S: f64 = 62.0;

fn mission(file: &str) -> (MissionDocument, Mission) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions")
        .join(file);
    let doc = MissionDocument::from_file(&path).unwrap();
    let m = doc.build().unwrap();
    (doc, m)
}

/// The body axes (launch frame) of the last row before the phase start's steering event
/// and the first after it, both at the phase start.
fn axes_across_the_switch(
    m: &Mission,
    f: &Flight,
) -> (lv_core::frames::Vector3, lv_core::frames::Vector3) {
    let at: Vec<_> = f.rows.iter().filter(|r| r.t_s == PHASE_START_S).collect();
    let before = at
        .iter()
        .find(|r| r.phase == GuidancePhase::GravityTurn)
        .unwrap();
    let after = at
        .iter()
        .rev()
        .find(|r| r.phase != GuidancePhase::GravityTurn)
        .unwrap();
    (launch_frame_axis(m, before), launch_frame_axis(m, after))
}

#[test]
fn val_a_program_from_the_current_attitude_is_continuous_and_follows_its_nodes() {
    let (doc, m) = mission("minotaur1_sso_max_payload.toml");
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let (before, after) = axes_across_the_switch(&m, &f);
    let step = before.angle(&after);
    assert!(
        step < 1e-9,
        "the command steps {step} rad at the phase start"
    );

    // The table: the start attitude at 62 s, then the file's nodes.
    let read = |key: &str| array_field(&doc, key);
    let law = "flight.steering[1].law";
    let mut ts = vec![PHASE_START_S];
    ts.extend(read(&format!("{law}.time_s")));
    let start_pitch = (-before.z).asin().to_degrees();
    let start_yaw = before.y.atan2(before.x).to_degrees().rem_euclid(360.0);
    let mut pitch = vec![start_pitch];
    pitch.extend(read(&format!("{law}.pitch_deg")));
    let mut yaw = vec![start_yaw];
    yaw.extend(read(&format!("{law}.yaw_deg")));
    assert!((yaw[0] - yaw[1]).abs() < 180.0, "{yaw:?}");

    let mut worst: f64 = 0.0;
    let mut rows = 0;
    for r in f
        .rows
        .iter()
        .filter(|r| r.phase == GuidancePhase::InertialProgram)
    {
        let want = ned_axis(
            node_table(&ts, &pitch, r.t_s).to_radians(),
            node_table(&ts, &yaw, r.t_s).to_radians(),
        );
        worst = worst.max((launch_frame_axis(&m, r) - want).norm());
        rows += 1;
    }
    assert!(rows > 400, "{rows} rows");
    assert!(worst < 1e-9, "body axis off the program by {worst} rad");
}

#[test]
fn the_reference_pitch_program_steps_where_the_continuous_one_does_not() {
    // The reference mission enters its pitch program at 62 s without the option: the
    // command steps there (by some 36 deg in 3DOF), the step the optimized mission removes.
    let (_, m) = mission("minotaur1_sso.toml");
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let (before, after) = axes_across_the_switch(&m, &f);
    let step = before.angle(&after).to_degrees();
    assert!(step > 30.0, "the reference steps {step} deg");
}

#[test]
fn val_the_bilinear_tangent_law_points_the_body_axis_where_its_formula_says_in_every_row() {
    // tan θ = (a + b τ) / (c + d τ), τ from the phase start (0 s here), on the rocket
    // equation's two-stage vehicle; the body axis of every row, from its own NED frame
    // through ECEF and ECI into the launch frame, against the formula.
    let (a, b, c, d, yaw_deg): (f64, f64, f64, f64, f64) = (3.0, -0.012, 1.0, 0.004, 95.0);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/two_stage_vacuum.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let program = r#"law = { type = "inertial_program", time_s = [0.0, 1000.0], pitch_deg = [60.0, 60.0], yaw_deg = [90.0, 90.0] }"#;
    assert!(text.contains(program));
    let law = format!(
        "law = {{ type = \"bilinear_tangent\", a = {a}, b_per_s = {b}, c = {c}, d_per_s = {d}, yaw_deg = {yaw_deg} }}"
    );
    let m = Mission::from_toml_str(
        &text.replace(program, &law),
        "bilinear.toml",
        lv_core::mission::FileSource::Embedded,
    )
    .unwrap();
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let cutoff = f.insertion.as_ref().unwrap().t_s;
    let mut worst: f64 = 0.0;
    let mut rows = 0;
    for r in f
        .rows
        .iter()
        .filter(|r| r.phase == GuidancePhase::BilinearTangent && r.t_s <= cutoff)
    {
        let pitch = (a + b * r.t_s).atan2(c + d * r.t_s);
        let want = ned_axis(pitch, yaw_deg.to_radians());
        worst = worst.max((launch_frame_axis(&m, r) - want).norm());
        rows += 1;
    }
    assert!(rows > 30, "{rows} rows");
    assert!(worst < 1e-9, "body axis off the law by {worst} rad");

    // The attitude rate under thrust, as `max_attitude_rate_deg_s` limits it: with the yaw
    // fixed and no roll the attitude turns about the pitch axis alone, so between two rows
    // it turns by |θ(t2) − θ(t1)|; the largest such mean rate over consecutive rows with
    // thrust (the staging coast and the rows of one instant left out).
    let theta = |t: f64| (a + b * t).atan2(c + d * t);
    let expected = f
        .rows
        .windows(2)
        .filter(|w| {
            w[1].t_s > w[0].t_s
                && w[0].diagnostics.thrust_n > 0.0
                && w[1].diagnostics.thrust_n > 0.0
        })
        .map(|w| (theta(w[1].t_s) - theta(w[0].t_s)).abs() / (w[1].t_s - w[0].t_s))
        .fold(0.0, f64::max);
    let (rate, _) = f.max_attitude_rate_under_thrust(&m.earth_rotation);
    assert!(expected > 1e-3, "{expected} rad/s");
    assert!(
        (rate - expected).abs() < 1e-9 * expected,
        "measured {rate} rad/s, the law's {expected} rad/s"
    );
    // And the law's own largest rate, dθ/dτ = (b (c + d τ) − d (a + b τ)) / (num² + den²),
    // bounds it from above.
    let law_rate = (0..=3750)
        .map(|k| {
            let t = k as f64 * 0.1;
            let (num, den) = (a + b * t, c + d * t);
            ((b * den - d * num) / (num * num + den * den)).abs()
        })
        .fold(0.0, f64::max);
    assert!(rate <= law_rate * (1.0 + 1e-9), "{rate} > {law_rate}");
}

#[test]
fn a_bilinear_tangent_law_without_a_start_attitude_is_bad_input_at_its_key_path() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/two_stage_vacuum.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let program = r#"law = { type = "inertial_program", time_s = [0.0, 1000.0], pitch_deg = [60.0, 60.0], yaw_deg = [90.0, 90.0] }"#;
    for (law, key) in [
        (
            r#"law = { type = "bilinear_tangent", a = 0.0, b_per_s = 0.01, c = 0.0, yaw_deg = 90.0 }"#,
            "flight.steering[0].law",
        ),
        (
            r#"law = { type = "bilinear_tangent", a = 1.0, b_per_s = 0.01, yaw_deg = 400.0 }"#,
            "flight.steering[0].law.yaw_deg",
        ),
        (
            r#"law = { type = "bilinear_tangent", a = 1.0, b_per_s = 0.01, yaw_deg = 90.0, e = 1.0 }"#,
            "flight.steering[0].law",
        ),
    ] {
        let e = Mission::from_toml_str(
            &text.replace(program, law),
            "bad.toml",
            lv_core::mission::FileSource::Embedded,
        )
        .unwrap_err();
        assert!(e.to_string().contains(key), "{law}: {e}");
    }
}
