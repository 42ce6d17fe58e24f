//! Every trajectory row of every shipped mission (Minotaur-I and the NESC check cases, 3DOF
//! and 6DOF) against the state it names, recomputed here from the vehicle's own models and
//! the event timeline, not from the sequencer's bookkeeping: the attached stack's mass
//! (payload, fairing until its jettison, each attached stage's inert mass and the
//! propellant its motor has not burned), the active motor's thrust at the row's ambient
//! pressure, and the axial acceleration (thrust along the nozzle plus the axial aerodynamic
//! force at the row's Mach, α, β and q, over that mass). Rows at an event time hold the state
//! just after the events, preceded by the arriving state where the two differ; the mass never
//! increases along a trajectory.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, EventKind, Flight, FlightEvent, TrajectoryRow};
use lv_core::mission::{Mission, MissionDocument};
use lv_core::vehicle::{StageNumber, G0_M_S2};
use std::path::Path;

fn missions() -> Vec<(String, Mission)> {
    let mut out = vec![(
        "minotaur1_sso (embedded)".to_string(),
        Mission::default_mission().unwrap(),
    )];
    for name in ["atmos_01", "atmos_02", "atmos_17"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("missions/nesc/{name}.toml"));
        out.push((
            name.to_string(),
            MissionDocument::from_file(&path).unwrap().build().unwrap(),
        ));
    }
    out
}

/// Whether `e` has happened by a row at `t_s`: before it, or at it on the row after events.
fn happened(e: &FlightEvent, t_s: f64, after: bool) -> bool {
    e.t_s < t_s || (after && e.t_s == t_s)
}

/// The time of the first event of kind `kind` that has happened by the row.
fn time_of(f: &Flight, kind: EventKind, t_s: f64, after: bool) -> Option<f64> {
    f.events
        .iter()
        .find(|e| e.kind == kind && happened(e, t_s, after))
        .map(|e| e.t_s)
}

struct Expected {
    stage: StageNumber,
    mass_kg: f64,
    thrust_n: f64,
    axial_accel_g: f64,
}

/// What a row at its time must hold, from the vehicle models and the events before it (and
/// at it, for the row after the events).
fn expected(m: &Mission, f: &Flight, r: &TrajectoryRow, after: bool) -> Expected {
    let t = r.t_s;
    let v = &m.vehicle;
    let ignition = |k: usize| {
        if k == 0 {
            Some(0.0)
        } else {
            time_of(
                f,
                EventKind::Ignition {
                    stage: StageNumber::of_index(k),
                },
                t,
                after,
            )
        }
    };
    let bottom = (0..v.stages.len())
        .rev()
        .find(|&k| ignition(k).is_some())
        .unwrap_or(0);
    let mut mass_kg = v.payload.mass_kg;
    if let Some(fairing) = &v.fairing {
        if time_of(f, EventKind::FairingJettison, t, after).is_none() {
            mass_kg += fairing.properties.mass_kg;
        }
    }
    for (k, s) in v.stages.iter().enumerate().skip(bottom) {
        let p = &s.propulsion;
        let burned = ignition(k).map_or(0.0, |t0| p.propellant_burned_kg((t - t0).max(0.0)));
        mass_kg += s.inert_mass_kg() + p.propellant_mass_kg() - burned;
    }
    let d = &r.diagnostics;
    let stage = &v.stages[bottom];
    let burnt_out = time_of(
        f,
        EventKind::Burnout {
            stage: StageNumber::of_index(bottom),
        },
        t,
        after,
    )
    .is_some();
    let thrust_n = match ignition(bottom) {
        Some(t0) if !burnt_out => {
            let p_pa = m.atmosphere.state_at(d.alt_geodetic_m).unwrap().pressure_pa;
            stage.propulsion.thrust_n(t - t0, p_pa)
        }
        _ => 0.0,
    };
    let aero_axial_n = match stage.aero.as_ref().and_then(|a| a.table()) {
        Some(table) if d.qbar_pa > 1e-3 => {
            let c = table.lookup(d.mach, d.alpha_rad, d.beta_rad).coefficients;
            table.force_and_moment(&c, d.qbar_pa, &d.mass.cg_body_m).0.x
        }
        _ => 0.0,
    };
    let nozzle = d.tvc_rad[0].cos() * d.tvc_rad[1].cos();
    Expected {
        stage: StageNumber::of_index(bottom),
        mass_kg,
        thrust_n,
        axial_accel_g: (thrust_n * nozzle + aero_axial_n) / (mass_kg * G0_M_S2),
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn val_every_row_holds_the_state_it_names_and_mass_never_increases() {
    for (name, m) in missions() {
        for dof in [Dof::Three, Dof::Six] {
            let f = fly(&m, lv_core::flight::FlightOptions { dof });
            let rows = &f.rows;
            assert!(rows.len() > 10, "{name} {dof:?}: {} rows", rows.len());
            let mut event_rows = 0;
            for (i, r) in rows.iter().enumerate() {
                // At a time with two rows the first is the arriving state, the second the
                // state after the events; a lone row at an event time is the latter.
                let after = rows.get(i + 1).is_none_or(|n| n.t_s != r.t_s);
                let at_event = f.events.iter().any(|e| e.t_s == r.t_s);
                event_rows += usize::from(at_event && after);
                let e = expected(&m, &f, r, after);
                let d = &r.diagnostics;
                let at = format!(
                    "{name} {dof:?} row {i} at {} s (after events: {after})",
                    r.t_s
                );
                assert_eq!(r.stage, e.stage, "{at}: stage");
                assert!(
                    close(d.mass.mass_kg, e.mass_kg, 1e-12),
                    "{at}: mass {} kg, the stack's {} kg",
                    d.mass.mass_kg,
                    e.mass_kg
                );
                assert!(
                    close(d.thrust_n, e.thrust_n, 1e-12),
                    "{at}: thrust {} N, the motor's {} N",
                    d.thrust_n,
                    e.thrust_n
                );
                let axial = d.specific_force_body.x / G0_M_S2;
                assert!(
                    close(axial, e.axial_accel_g, 1e-9),
                    "{at}: axial acceleration {axial} g, expected {} g",
                    e.axial_accel_g
                );
            }
            // Every event time has its row.
            for ev in &f.events {
                assert!(
                    rows.iter().any(|r| r.t_s == ev.t_s),
                    "{name} {dof:?}: no row at {} ({} s)",
                    ev.kind,
                    ev.t_s
                );
            }
            assert!(event_rows > 0, "{name} {dof:?}");
            for w in rows.windows(2) {
                assert!(
                    w[1].t_s >= w[0].t_s,
                    "{name} {dof:?}: time goes back at {} s",
                    w[1].t_s
                );
                assert!(
                    w[1].diagnostics.mass.mass_kg <= w[0].diagnostics.mass.mass_kg,
                    "{name} {dof:?}: mass grows from {} to {} kg at {} s",
                    w[0].diagnostics.mass.mass_kg,
                    w[1].diagnostics.mass.mass_kg,
                    w[1].t_s
                );
                assert!(
                    w[0] != w[1],
                    "{name} {dof:?}: two identical rows at {} s",
                    w[0].t_s
                );
            }
        }
    }
}

#[test]
fn val_the_rows_at_minotaur_stage_2_ignition_are_the_stack_before_and_after_separation() {
    // The example: at 62 s the stack after separation is 12412.3 kg (stages 2-4,
    // payload, fairing: Table 2 gross masses 7032 + 4036 + 872.3, 302 kg, 170 kg).
    let m = Mission::default_mission().unwrap();
    let f = fly(&m, lv_core::flight::FlightOptions { dof: Dof::Six });
    let at62: Vec<&TrajectoryRow> = f.rows.iter().filter(|r| r.t_s == 62.0).collect();
    assert_eq!(at62.len(), 2, "an arriving and an after-separation row");
    let stage1_inert = 23_077.0 - 20_785.0;
    let upper = 7_032.0 + 4_036.0 + 872.3 + 302.0 + 170.0;
    assert!((at62[0].diagnostics.mass.mass_kg - (upper + stage1_inert)).abs() < 1e-6);
    assert_eq!(at62[0].diagnostics.thrust_n, 0.0);
    assert!((at62[1].diagnostics.mass.mass_kg - upper).abs() < 1e-6);
    assert!(at62[1].diagnostics.thrust_n > 2e5);
    assert!(at62[1].diagnostics.specific_force_body.x / G0_M_S2 > 2.0);
}
