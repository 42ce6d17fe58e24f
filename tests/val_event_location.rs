//! Condition events of a whole flight, located on the integrator's dense output, against
//! their own definitions: the fairing leaves at the altitude the file names, the apogee row
//! has no radial velocity, and lift-off comes when the thrust first exceeds the weight. The
//! bounds follow from the 1e-9 s bracket the event time is located to (times the rate at
//! which each condition changes), with the interpolant's error well below it.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, EventKind, Flight, FlightOptions};
use lv_core::mission::Mission;

mod common;
use common::nominal_with;

/// The nominal with `method` in every regime (6DOF powered, 6DOF coasts, 3DOF) and the
/// adaptive method at rtol 1e-9.
fn mission(method: &str) -> Mission {
    let (powered, coast, three) = (
        format!("method = \"{method}\"  #"),
        format!("coast_method = \"{method}\" #"),
        format!("method_3dof = \"{method}\""),
    );
    let m = nominal_with(&[
        ("method = \"adaptive\"  #", &powered),
        ("coast_method = \"rk4\" #", &coast),
        ("method_3dof = \"adaptive\"", &three),
        ("relative_tolerance = 1e-8", "relative_tolerance = 1e-9"),
        (
            "relative_tolerance_6dof = 2e-6",
            "relative_tolerance_6dof = 1e-9",
        ),
    ]);
    let i = &m.integrator;
    assert!([i.method, i.coast_method, i.method_3dof]
        .iter()
        .all(|&x| x == i.method_3dof));
    m
}

fn event(f: &Flight, kind: EventKind) -> &lv_core::flight::FlightEvent {
    f.events
        .iter()
        .find(|e| e.kind == kind)
        .unwrap_or_else(|| panic!("no {kind} event"))
}

#[test]
fn val_condition_events_meet_their_conditions_for_rk4_and_the_adaptive_method() {
    for method in ["rk4", "adaptive"] {
        let m = mission(method);
        let jettison_alt_m = m
            .flight
            .fairing_jettison
            .and_then(|j| j.altitude_m)
            .expect("the nominal drops its fairing by altitude");
        for dof in [Dof::Six, Dof::Three] {
            let f = fly(&m, FlightOptions { dof });
            assert!(f.insertion.is_some(), "{method} {dof}: {:?}", f.status);
            // Climbing at ~1.2 km/s: 1e-9 s is 1.2 µm of altitude.
            let fairing = event(&f, EventKind::FairingJettison);
            let miss_m = fairing.alt_geodetic_m - jettison_alt_m;
            assert!(
                (0.0..1e-5).contains(&miss_m),
                "{method} {dof}: fairing jettison at {} m",
                fairing.alt_geodetic_m
            );
            // Lift-off: at t = 0 when the motor's thrust already exceeds the weight there (the
            // solid first stage), else where the first row at its time holds thrust just
            // above the weight.
            let liftoff = event(&f, EventKind::Liftoff);
            let row = f.rows.iter().find(|r| r.t_s == liftoff.t_s).unwrap();
            let excess_n = row.diagnostics.thrust_minus_weight_n;
            assert!(excess_n >= 0.0, "{method} {dof}");
            if liftoff.t_s > 0.0 {
                assert!(
                    excess_n < 1e-3 * row.diagnostics.thrust_n,
                    "{method} {dof}: thrust − weight {excess_n} N at lift-off"
                );
            }
        }
        // The 3DOF nominal coasts through an apogee before stage 4: radial velocity there
        // falls at ~3 m/s², so 1e-9 s is a few nm/s.
        let f = fly(&m, FlightOptions { dof: Dof::Three });
        let apogee = event(&f, EventKind::Apogee);
        let row = f.rows.iter().find(|r| r.t_s == apogee.t_s).unwrap();
        let r = row.state.r_ecef;
        let v_radial_mps = r.dot(&row.state.v_ecef) / r.norm();
        assert!(
            v_radial_mps.abs() < 1e-6,
            "{method}: radial velocity {v_radial_mps} m/s at apogee"
        );
    }
}
