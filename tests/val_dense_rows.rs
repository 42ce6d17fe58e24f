//! Rows written from the adaptive method's dense output (the nominal's 3DOF model steps
//! adaptively and does not land on the output times): each row sits on the output grid,
//! its diagnostics are those of its own state, and its state is the trajectory's, against
//! an independent fixed-step integration (RK4 at 0.01 s, landing on every output time).

use lv_core::dynamics::Dof;
use lv_core::environment::{dynamic_pressure_pa, mach_number};
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::frames::ecef_to_geodetic;
use lv_core::mission::Mission;

mod common;

fn nominal_3dof() -> (Mission, Flight) {
    let m = Mission::default_mission().unwrap();
    assert_eq!(
        m.integrator.method_3dof,
        lv_core::model::IntegratorMethod::Adaptive,
        "the nominal's 3DOF model steps adaptively"
    );
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    (m, f)
}

fn rk4_reference() -> Flight {
    let m = common::nominal_with(&[
        ("method_3dof = \"adaptive\"", "method_3dof = \"rk4\""),
        ("step_3dof_s = 1.0", "step_3dof_s = 0.01"),
        ("coast_step_s = 0.5", "coast_step_s = 0.01"),
    ]);
    fly(&m, FlightOptions { dof: Dof::Three })
}

#[test]
fn val_dense_output_rows_carry_their_own_states_diagnostics() {
    let (m, f) = nominal_3dof();
    let event_times: Vec<f64> = f.events.iter().map(|e| e.t_s).collect();
    let interval = m.integrator.output_interval_s;
    let mut grid_times = Vec::new();
    for pair in f.rows.windows(2) {
        assert!(pair[1].t_s >= pair[0].t_s, "rows in time order");
    }
    for row in &f.rows {
        let on_grid = (row.t_s / interval).fract() == 0.0;
        assert!(
            on_grid || event_times.contains(&row.t_s),
            "row at {} s is neither an output time nor an event",
            row.t_s
        );
        if on_grid && grid_times.last() != Some(&row.t_s) {
            grid_times.push(row.t_s);
        }
        // The altitude of the diagnostics and of the row are the state's.
        let g = ecef_to_geodetic(&row.state.r_ecef);
        assert_eq!(row.geodetic, g, "{} s", row.t_s);
        assert!((row.diagnostics.alt_geodetic_m - g.alt_m).abs() < 1e-6);
        // Mach number and dynamic pressure from the standard atmosphere at the row's own
        // altitude and speed (air fixed to the Earth): not a step end's.
        let air = m.atmosphere.state_at(g.alt_m).unwrap();
        let speed = row.state.v_ecef.norm();
        let mach = mach_number(speed, air.speed_of_sound_m_s);
        let qbar = dynamic_pressure_pa(air.density_kg_m3, speed);
        assert!(
            (row.diagnostics.mach - mach).abs() <= 1e-12 * mach.max(1.0),
            "{} s: Mach {} vs {mach}",
            row.t_s,
            row.diagnostics.mach
        );
        assert!(
            (row.diagnostics.qbar_pa - qbar).abs() <= 1e-9 * qbar.max(1.0),
            "{} s: q {} vs {qbar}",
            row.t_s,
            row.diagnostics.qbar_pa
        );
    }
    // Every output time has its row (an event at one may add a second).
    let end_s = f.rows.last().unwrap().t_s;
    assert_eq!(grid_times.len(), (end_s / interval).floor() as usize + 1);
}

#[test]
fn val_dense_output_rows_follow_a_fine_fixed_step_integration() {
    // Both flights write a row at every whole second; every one of the adaptive flight's
    // rows up to insertion is within 5 m and 0.01 m/s of the 0.01 s RK4 one at that time
    // (3.6 m and 0.008 m/s measured at the nominal's rtol 1e-8; 0.16 m/s at 1e-7, whose
    // 10 s steps under power the interpolant cannot follow).
    let (_, f) = nominal_3dof();
    let reference = rk4_reference();
    let t_insertion = f.insertion.as_ref().unwrap().t_s;
    let mut compared = 0;
    let (mut worst_m, mut worst_mps) = (0.0_f64, 0.0_f64);
    for row in f
        .rows
        .iter()
        .filter(|r| r.t_s.fract() == 0.0 && r.t_s <= t_insertion)
    {
        let Some(r) = reference.rows.iter().find(|r| r.t_s == row.t_s) else {
            panic!("the reference has no row at {} s", row.t_s)
        };
        worst_m = worst_m.max((row.state.r_ecef - r.state.r_ecef).norm());
        worst_mps = worst_mps.max((row.state.v_ecef - r.state.v_ecef).norm());
        compared += 1;
    }
    println!("{compared} rows: worst {worst_m:.2} m, {worst_mps:.4} m/s");
    assert!(compared > 500);
    assert!(
        worst_m < 5.0 && worst_mps < 0.01,
        "{worst_m} m, {worst_mps} m/s"
    );
}
