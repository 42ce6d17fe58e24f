//! The actuators' deflection and slew-rate limits in 6DOF flight, held fixed over each step
//! and switched where the demand crosses them (located on the step's dense output):
//! - the limits hold in every row: no nozzle deflection beyond its stage's limit, no slew
//!   between rows faster than its rate limit;
//! - the switches write no rows and no events;
//! - the insertion converges with the step as a smooth problem does: the nominal's RK4
//!   insertions at 0.02 s and 0.04 s, and its adaptive one, are within metres of RK4 at
//!   0.005 s. (With the limits clamped inside the derivative, RK4 at 0.04 s was 48 m and
//!   0.11 m/s off, and the error jumped about with the step.)

mod common;

use common::nominal_with;
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions, Insertion};
use lv_core::mission::Mission;

const METHOD_LINE: &str = "method = \"adaptive\"  # 6DOF";
const STEP_LINE: &str = "step_s = 0.0625 ";

fn rk4_at(step: &str) -> Insertion {
    let m = nominal_with(&[
        (METHOD_LINE, "method = \"rk4\"  # 6DOF"),
        (STEP_LINE, &format!("step_s = {step} ")),
    ]);
    fly(&m, FlightOptions { dof: Dof::Six }).insertion.unwrap()
}

#[test]
fn val_the_6dof_insertion_converges_with_the_step() {
    let reference = rk4_at("0.005");
    let nominal = fly(
        &Mission::default_mission().unwrap(),
        FlightOptions { dof: Dof::Six },
    )
    .insertion
    .unwrap();
    // (label, insertion, altitude tolerance m, speed tolerance m/s): fourth order, from
    // 0.2 m at 0.02 s; the adaptive step within its tolerance's reach.
    for (label, i, alt_m, v_mps) in [
        ("RK4 0.02 s", rk4_at("0.02"), 0.5, 0.001),
        ("RK4 0.04 s", rk4_at("0.04"), 2.5, 0.003),
        ("adaptive", nominal, 3.0, 0.004),
    ] {
        let d_alt = i.alt_geodetic_m - reference.alt_geodetic_m;
        let d_v = i.v_inertial_mps - reference.v_inertial_mps;
        assert!(
            d_alt.abs() < alt_m && d_v.abs() < v_mps,
            "{label}: {d_alt} m, {d_v} m/s off RK4 at 0.005 s"
        );
    }
}

fn fine_rows() -> (Mission, Flight) {
    let m = nominal_with(&[("interval_s = 1.0", "interval_s = 0.01")]);
    let f = fly(&m, FlightOptions { dof: Dof::Six });
    assert!(f.status.ended_as_planned(), "{:?}", f.status);
    (m, f)
}

#[test]
fn val_the_nozzle_stays_within_its_deflection_and_rate_limits_in_every_row() {
    let (m, f) = fine_rows();
    let mut slews = 0;
    for pair in f.rows.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let control = m.vehicle.stages[b.stage.index()].control;
        for k in 0..2 {
            assert!(
                b.state.tvc_rad[k].abs() <= control.tvc_max_rad * (1.0 + 1e-9),
                "t = {} s: nozzle {k} at {} deg, limit {} deg",
                b.t_s,
                b.state.tvc_rad[k].to_degrees(),
                control.tvc_max_rad.to_degrees()
            );
        }
        let dt = b.t_s - a.t_s;
        if dt <= 0.0 || a.stage != b.stage || b.diagnostics.thrust_n <= 0.0 {
            continue; // an event's pair of rows, or a staging, or no thrust to slew under
        }
        for k in 0..2 {
            let rate = (b.state.tvc_rad[k] - a.state.tvc_rad[k]) / dt;
            assert!(
                rate.abs() <= control.tvc_rate_max_rad_s * (1.0 + 1e-6),
                "t = {} s: nozzle {k} slews at {} deg/s, limit {} deg/s",
                b.t_s,
                rate.to_degrees(),
                control.tvc_rate_max_rad_s.to_degrees()
            );
            if rate.abs() > 0.999 * control.tvc_rate_max_rad_s {
                slews += 1;
            }
        }
    }
    // The flight does reach the rate limit (stage-2 ignition, staging transients).
    assert!(slews > 50, "{slews} row intervals at the rate limit");
}

#[test]
fn val_the_limit_switches_write_no_rows_and_no_events() {
    let (m, f) = fine_rows();
    let interval = m.integrator.output_interval_s;
    for r in &f.rows {
        let on_grid = ((r.t_s / interval).round() * interval - r.t_s).abs() < 1e-9;
        let at_event = f.events.iter().any(|e| e.t_s == r.t_s);
        assert!(
            on_grid || at_event,
            "a row at {} s, neither an output time nor an event",
            r.t_s
        );
    }
}
