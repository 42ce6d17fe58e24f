//! Steering phases keyed to a stage's event: a phase starts at an offset after a stage's
//! ignition, burnout or separation, and a pitch program of such a phase counts its times
//! from its start. Keyed so as to start when the clock phases start, the nominal Minotaur-I
//! flight is the clock's row for row; with an ignition moved, the keyed program moves with
//! it.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::{FileSource, Mission, DEFAULT_MISSION_TOML};

const CLOCK_STEERING: &str = r#"[[flight.steering]]
start_s = 62.0
law = { type = "pitch_program", time_s = [62.0, 130.0, 201.0], pitch_deg = [50.0731, 31.2447, -7.102986767499593] }

[[flight.steering]]
start_s = 490.0
law = { type = "local_horizontal", pitch_offset_deg = -7.102871482504709 }"#;

/// The same steering keyed to events: from stage-2 ignition (62 s) with the program's
/// times from there, and 289 s after stage-3 burnout (201 s).
const KEYED_STEERING: &str = r#"[[flight.steering]]
start = { event = "ignition", stage = 2 }
law = { type = "pitch_program", time_s = [0.0, 68.0, 139.0], pitch_deg = [50.0731, 31.2447, -7.102986767499593] }

[[flight.steering]]
start = { event = "burnout", stage = 3, offset_s = 289.0 }
law = { type = "local_horizontal", pitch_offset_deg = -7.102871482504709 }"#;

/// Each upper stage on its own program from its own ignition (in the file's order the
/// stage-3 program is phase 2, as the targeting's key paths expect; the stage-2 program
/// phase 4).
const PER_STAGE_STEERING: &str = r#"[[flight.steering]]
start = { event = "ignition", stage = 3 }
law = { type = "pitch_program", time_s = [0.0, 35.5, 71.0], pitch_deg = [31.2447, 12.06886421, -7.102986767499593] }

[[flight.steering]]
start_s = 490.0
law = { type = "local_horizontal", pitch_offset_deg = -7.102871482504709 }

[[flight.steering]]
start = { event = "ignition", stage = 2 }
law = { type = "pitch_program", time_s = [0.0, 68.0], pitch_deg = [50.0731, 31.2447] }"#;

/// What the per-stage programs command when stage 3 lights at 135 s, on the clock.
const PER_STAGE_ON_THE_CLOCK_STAGE3_AT_135: &str = r#"[[flight.steering]]
start_s = 62.0
law = { type = "pitch_program", time_s = [62.0, 130.0, 135.0, 170.5, 206.0], pitch_deg = [50.0731, 31.2447, 31.2447, 12.06886421, -7.102986767499593] }

[[flight.steering]]
start_s = 490.0
law = { type = "local_horizontal", pitch_offset_deg = -7.102871482504709 }"#;

fn mission(steering: &str, replacements: &[(&str, &str)]) -> Result<Mission, String> {
    assert!(DEFAULT_MISSION_TOML.contains(CLOCK_STEERING));
    let mut text = DEFAULT_MISSION_TOML.replace(CLOCK_STEERING, steering);
    for (from, to) in replacements {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    // The file's [estimates] name the clock phases' law fields; they stay valid.
    Mission::from_toml_str(&text, "keyed.toml", FileSource::Embedded).map_err(|e| e.to_string())
}

fn event_time(f: &Flight, name: &str) -> f64 {
    f.events
        .iter()
        .find(|e| e.name() == name)
        .unwrap_or_else(|| panic!("no {name}"))
        .t_s
}

#[test]
fn keyed_to_the_events_the_clock_phases_start_at_the_nominal_flight_is_the_same() {
    for dof in [Dof::Three, Dof::Six] {
        let clock = fly(
            &mission(CLOCK_STEERING, &[]).unwrap(),
            FlightOptions { dof },
        );
        let keyed = fly(
            &mission(KEYED_STEERING, &[]).unwrap(),
            FlightOptions { dof },
        );
        assert_eq!(clock.rows.len(), keyed.rows.len());
        for (a, b) in clock.rows.iter().zip(&keyed.rows) {
            assert_eq!(a.t_s, b.t_s);
            assert_eq!(a.state, b.state, "t = {}", a.t_s);
        }
        let names = |f: &Flight| f.events.iter().map(|e| e.name()).collect::<Vec<_>>();
        assert_eq!(names(&clock), names(&keyed));
    }
}

#[test]
fn a_program_keyed_to_an_ignition_moves_with_it() {
    // Stage 3 lit 5 s late: its program starts then, the flight that of the clock program
    // with its stage-3 part 5 s later.
    let late = [("time_s = 130.0", "time_s = 135.0")];
    for dof in [Dof::Three, Dof::Six] {
        let keyed = fly(
            &mission(PER_STAGE_STEERING, &late).unwrap(),
            FlightOptions { dof },
        );
        let clock = fly(
            &mission(PER_STAGE_ON_THE_CLOCK_STAGE3_AT_135, &late).unwrap(),
            FlightOptions { dof },
        );
        let ignition = event_time(&keyed, "stage3_ignition");
        assert_eq!(ignition, 135.0);
        assert_eq!(event_time(&keyed, "steering_phase_2"), ignition);
        assert_eq!(keyed.rows.len(), clock.rows.len());
        let mut worst_m: f64 = 0.0;
        for (a, b) in keyed.rows.iter().zip(&clock.rows) {
            assert_eq!(a.t_s, b.t_s);
            worst_m = worst_m.max((a.state.r_ecef - b.state.r_ecef).norm());
        }
        assert!(worst_m < 1e-6, "{dof:?}: rows {worst_m} m apart");
    }
}

#[test]
fn a_phase_needs_one_start_and_an_event_the_stage_has() {
    let both = KEYED_STEERING.replacen(
        "start = { event = \"ignition\", stage = 2 }",
        "start_s = 62.0\nstart = { event = \"ignition\", stage = 2 }",
        1,
    );
    let e = mission(&both, &[]).unwrap_err();
    assert!(
        e.contains("flight.steering[1]") && e.contains("not both"),
        "{e}"
    );
    let top = KEYED_STEERING.replacen(
        "event = \"burnout\", stage = 3",
        "event = \"separation\", stage = 4",
        1,
    );
    let e = mission(&top, &[]).unwrap_err();
    assert!(
        e.contains("flight.steering[2].start") && e.contains("top stage"),
        "{e}"
    );
    let first = KEYED_STEERING.replacen("stage = 2 }", "stage = 1 }", 1);
    let e = mission(&first, &[]).unwrap_err();
    assert!(
        e.contains("flight.steering[1].start") && e.contains("lift-off"),
        "{e}"
    );
    let negative = KEYED_STEERING.replacen("offset_s = 289.0", "offset_s = -1.0", 1);
    let e = mission(&negative, &[]).unwrap_err();
    assert!(e.contains("flight.steering[2].start.offset_s"), "{e}");
}

#[test]
fn a_phase_keyed_to_an_altitude_or_a_dynamic_pressure_starts_where_the_flight_reaches_it() {
    let dof = Dof::Three;
    let clock = fly(
        &mission(CLOCK_STEERING, &[]).unwrap(),
        FlightOptions { dof },
    );
    // The altitude at which the clock's stage-2 program (phase 2) starts (62 s, climbing).
    let h62 = clock
        .rows
        .iter()
        .find(|r| r.t_s == 62.0)
        .unwrap()
        .diagnostics
        .alt_geodetic_m;
    let by_altitude = KEYED_STEERING.replacen(
        r#"start = { event = "ignition", stage = 2 }"#,
        &format!("start = {{ altitude_m = {h62} }}"),
        1,
    );
    let f = fly(&mission(&by_altitude, &[]).unwrap(), FlightOptions { dof });
    let start = event_time(&f, "steering_phase_2");
    assert!((start - 62.0).abs() < 1e-6, "phase 2 at {start} s");
    let (a, b) = (clock.insertion.unwrap(), f.insertion.unwrap());
    assert!(
        (a.alt_geodetic_m - b.alt_geodetic_m).abs() < 1.0,
        "{} m vs {} m",
        a.alt_geodetic_m,
        b.alt_geodetic_m
    );
    // Keyed to a dynamic pressure after max-q: it starts where q̄ falls through the value.
    let by_qbar = KEYED_STEERING.replacen(
        r#"start = { event = "ignition", stage = 2 }"#,
        "start = { qbar_below_pa = 5000.0 }",
        1,
    );
    let f = fly(&mission(&by_qbar, &[]).unwrap(), FlightOptions { dof });
    let start = event_time(&f, "steering_phase_2");
    let row = f.rows.iter().find(|r| r.t_s == start).unwrap();
    assert!(
        (row.diagnostics.qbar_pa - 5000.0).abs() < 1e-3,
        "q = {} Pa at {start} s",
        row.diagnostics.qbar_pa
    );
    assert!(
        start > f.max_qbar.1,
        "{start} s, max-q at {} s",
        f.max_qbar.1
    );
    // One kind of start per phase.
    let both = KEYED_STEERING.replacen(
        r#"start = { event = "ignition", stage = 2 }"#,
        r#"start = { event = "ignition", stage = 2, altitude_m = 1000.0 }"#,
        1,
    );
    let e = mission(&both, &[]).unwrap_err();
    assert!(e.contains("flight.steering[1].start:"), "{e}");
}
