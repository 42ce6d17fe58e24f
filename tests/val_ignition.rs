//! Ignition rules: a stage ignited at an offset from the predicted apogee instead of on the
//! clock. Checked against the clock rule (the same nominal flight) and against Kepler's
//! equation (the file's offset is the nominal coast's time from apogee, and a perturbed
//! flight ignites at that offset from its own coast's apogee).

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::frames::{wgs84, Vector3};
use lv_core::mission::{IgnitionRule, MissionDocument};
use lv_core::orbit::{time_since_apoapsis_s, OrbitalElements};
use lv_core::params::{KeyPath, NamedParam, Parameter};

fn document(apogee_trigger: bool) -> MissionDocument {
    let mut doc = MissionDocument::default_mission().unwrap();
    if apogee_trigger {
        doc.set_text(
            &KeyPath::parse("flight.ignition[2].trigger").unwrap(),
            "apogee",
        )
        .unwrap();
    }
    doc
}

fn flight(doc: &MissionDocument, dof: Dof) -> Flight {
    fly(&doc.build().unwrap(), FlightOptions { dof })
}

fn event_time(f: &Flight, name: &str) -> f64 {
    f.events
        .iter()
        .find(|e| e.name() == name)
        .unwrap_or_else(|| panic!("no {name} in {:?}", f.events))
        .t_s
}

#[test]
fn val_the_files_apogee_offset_is_the_nominal_coasts_time_from_apogee() {
    let doc = document(false);
    let m = doc.build().unwrap();
    let f = flight(&doc, Dof::Six);
    let t_ign = m.flight.ignition[3].clock_time_s().unwrap();
    let row = f
        .rows
        .iter()
        .find(|r| r.t_s == t_ign)
        .expect("a row at the ignition event");
    let r = row.state.r_ecef;
    let v_inertial: Vector3 = row.v_inertial_ecef;
    let mu = lv_core::frames::wgs84::GM_M3_S2;
    let (since, _) = time_since_apoapsis_s(&r, &v_inertial, mu).unwrap();
    let offset = KeyPath::parse("flight.ignition[2].apogee_offset_s")
        .unwrap()
        .get(&doc.value)
        .and_then(|v| v.as_float())
        .unwrap();
    assert!(
        (since - offset).abs() < 1e-6,
        "time from apogee at ignition {since} s, file offset {offset} s: retune the offset"
    );
}

#[test]
fn the_apogee_rule_at_the_nominal_offset_flies_the_nominal() {
    let clock = flight(&document(false), Dof::Six);
    let apogee = flight(&document(true), Dof::Six);
    let (tc, ta) = (
        event_time(&clock, "stage4_ignition"),
        event_time(&apogee, "stage4_ignition"),
    );
    assert!((tc - ta).abs() < 1e-6, "{tc} vs {ta}");
    let (ic, ia) = (clock.insertion.unwrap(), apogee.insertion.unwrap());
    assert!(
        (ic.alt_geodetic_m - ia.alt_geodetic_m).abs() < 1.0,
        "{} vs {}",
        ic.alt_geodetic_m,
        ia.alt_geodetic_m
    );
    assert!((ic.v_inertial_mps - ia.v_inertial_mps).abs() < 1e-3);
}

/// Apogee altitude of the coast's osculating orbit at stage-3 burnout, m.
fn coast_apogee_alt_m(f: &Flight) -> f64 {
    let t = event_time(f, "stage3_burnout");
    let row = f.rows.iter().find(|r| r.t_s == t).unwrap();
    let mu = lv_core::frames::wgs84::GM_M3_S2;
    OrbitalElements::from_state(&row.state.r_ecef, &row.v_inertial_ecef, mu, wgs84::A_M)
        .apogee_altitude_m()
}

#[test]
fn val_apogee_ignition_keeps_its_offset_and_the_insertion_tracks_the_coast_apogee() {
    let p = Parameter::Named(NamedParam::StageIsp(lv_core::vehicle::StageNumber::FIRST));
    let offset = -116.54073146244755;
    let mu = lv_core::frames::wgs84::GM_M3_S2;
    for apogee_rule in [false, true] {
        let nominal = flight(&document(apogee_rule), Dof::Three);
        for delta in [-2.0, 2.0] {
            let mut changed = document(apogee_rule);
            changed.apply(&p, delta).unwrap();
            let changed = flight(&changed, Dof::Three);
            let t_ign = event_time(&changed, "stage4_ignition");
            if apogee_rule {
                // The event is located where the perturbed coast is `offset` from its apogee
                // (Kepler's equation, independently of the bisection).
                let row = changed.rows.iter().find(|r| r.t_s == t_ign).unwrap();
                let (since, _) =
                    time_since_apoapsis_s(&row.state.r_ecef, &row.v_inertial_ecef, mu).unwrap();
                assert!((since - offset).abs() < 1e-5, "{since}");
                // Less stage-1 impulse: a lower coast whose apogee comes earlier.
                let t_nom = event_time(&nominal, "stage4_ignition");
                assert_eq!(t_ign < t_nom, delta < 0.0, "{t_ign} vs {t_nom}");
            } else {
                assert_eq!(t_ign, nominal_stage4_ignition_s());
            }
            // Stage 4 starts 109 s before the coast apogee and climbs under power: on either
            // rule the insertion altitude moves with the coast apogee (within 25 %).
            let d_insertion = changed.insertion.as_ref().unwrap().alt_geodetic_m
                - nominal.insertion.as_ref().unwrap().alt_geodetic_m;
            let d_apogee = coast_apogee_alt_m(&changed) - coast_apogee_alt_m(&nominal);
            assert!(
                (d_insertion / d_apogee - 1.0).abs() < 0.25,
                "rule {apogee_rule}, {delta} %: insertion {d_insertion} m, coast apogee \
                 {d_apogee} m"
            );
        }
    }

    // stage4_ignition acts on the rule's own field.
    let mut doc = document(true);
    let value = doc
        .apply(
            &Parameter::Named(NamedParam::StageIgnition(
                lv_core::vehicle::StageNumber::new(4).unwrap(),
            )),
            5.0,
        )
        .unwrap();
    let m = doc.build().unwrap();
    assert_eq!(
        m.flight.ignition[3],
        IgnitionRule::Apogee { offset_s: value }
    );
    assert!((value - (offset + 5.0)).abs() < 1e-9);
}

#[test]
fn ignition_rules_are_validated_with_their_key_paths() {
    let base = lv_core::mission::DEFAULT_MISSION_TOML;
    // The targeted stage-4 time as the file writes it (Display's shortest round trip).
    let stage4 = nominal_stage4_ignition_s();
    let clock4 = format!("trigger = \"clock\"\ntime_s = {stage4}");
    let apogee4 = format!("trigger = \"apogee\"\ntime_s = {stage4}");
    let cases = [
        (clock4.as_str(), apogee4.as_str(), None),
        (
            "trigger = \"clock\"\ntime_s = 130.0",
            "trigger = \"apogee\"\ntime_s = 130.0",
            Some("flight.ignition[1].apogee_offset_s"),
        ),
        (
            "trigger = \"clock\"\ntime_s = 62.0",
            "trigger = \"sometime\"\ntime_s = 62.0",
            Some("flight.ignition[0].trigger"),
        ),
        (
            "apogee_offset_s = -116.54073146244755",
            "apogee_offset_s = -1000.0",
            None,
        ),
    ];
    for (from, to, key) in cases {
        assert!(base.contains(from), "{from}");
        let text = base.replace(from, to);
        let result =
            MissionDocument::from_toml_str(&text, "m.toml", lv_core::mission::FileSource::Embedded)
                .and_then(|d| d.build());
        match key {
            // Stage 4 on the apogee rule: valid (the offset is given); an offset beyond
            // ±600 s is used only on the apogee rule, so still valid on the clock.
            None => assert!(result.is_ok(), "{to}: {result:?}"),
            Some(key) => {
                let e = result.expect_err(to).to_string();
                assert!(e.contains(key), "{key}: {e}");
            }
        }
    }
    // Stage 3 on the apogee rule with stage 4 on the clock: refused.
    let text = base.replace(
        "trigger = \"clock\"\ntime_s = 130.0",
        "trigger = \"apogee\"\napogee_offset_s = -5.0",
    );
    let e = MissionDocument::from_toml_str(&text, "m.toml", lv_core::mission::FileSource::Embedded)
        .and_then(|d| d.build())
        .expect_err("clock above an event")
        .to_string();
    assert!(
        e.contains("flight.ignition") && e.contains("on an event"),
        "{e}"
    );
}

/// The nominal's stage-4 clock ignition, s: the value `lvs target` wrote into the file.
fn nominal_stage4_ignition_s() -> f64 {
    let m = lv_core::mission::Mission::default_mission().unwrap();
    m.flight.clock_ignition_s()[3].expect("the nominal's stage 4 is on the clock")
}
