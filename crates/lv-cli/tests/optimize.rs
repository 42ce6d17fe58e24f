//! `lvs optimize` at the command line: bad `[optimization]` input is exit 2 with its key
//! path and nothing written; a run that cannot meet its goals is exit 1, naming them, with
//! the best point written and marked NOT MET. (The optimum itself is checked in
//! `tests/val_optimize_delta3.rs`.)

mod common;

use common::{lvs, missions_dir, temp_dir};
use std::path::PathBuf;

/// The Delta III benchmark with `from` replaced by `to` in its text, written to a folder of
/// its own (it names no tables).
fn delta3_variant(name: &str, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(missions_dir().join("benchmarks/delta3_gto.toml")).unwrap();
    assert!(text.contains(from), "{from:?} is not in the file");
    let dir = temp_dir(name);
    let path = dir.join("delta3.toml");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    path
}

#[test]
fn a_mission_without_an_optimization_section_is_bad_input() {
    let out = lvs(&[
        "optimize",
        missions_dir().join("pegasus_xl.toml").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("optimization") && err.contains("no [optimization]"),
        "{err}"
    );
}

#[test]
fn bad_optimization_entries_are_exit_2_with_their_key_paths_and_write_nothing() {
    let cases = [
        (
            "objective = \"max_final_mass\"",
            "objective = \"max_payload\"",
            "optimization.objective",
        ),
        (
            "objective = \"max_final_mass\"",
            "objective = \"most_mass\"",
            "optimization.objective",
        ),
        (
            "\"flight.steering[0].law.yaw_deg\" = { lower = 0.0, upper = 180.0, scale = 1.0 }",
            "",
            "optimization.bounds",
        ),
        (
            "eccentricity = { value = 0.7308, tolerance = 1e-4 }",
            "eccentricity = { value = 0.7308, tolerance = -1e-4 }",
            "optimization.goals.eccentricity",
        ),
        (
            "max_flights = 20000",
            "max_flights = 20000\nrelative_step = 2.0",
            "optimization.relative_step",
        ),
    ];
    for (k, (from, to, key)) in cases.into_iter().enumerate() {
        let path = delta3_variant(&format!("optimize-bad-{k}"), from, to);
        let tuned = path.with_file_name("tuned.toml");
        let out = lvs(&[
            "optimize",
            path.to_str().unwrap(),
            "--out",
            tuned.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(key), "{to}: {err} does not name {key}");
        assert!(!tuned.exists(), "{to}: something was written");
    }
}

#[test]
fn an_optimization_out_of_flights_is_exit_1_naming_what_is_not_met_and_writes_the_best_point() {
    // An inclination below the launch latitude cannot be reached (the plane of a launch
    // from 28.5 deg inclines at least 28.5 deg); 90 flights are one gradient and a step.
    let path = delta3_variant(
        "optimize-infeasible",
        "inclination_deg = { value = 28.5, tolerance = 0.01 }",
        "inclination_deg = { value = 20.0, tolerance = 0.01 }",
    );
    let tuned = path.with_file_name("tuned.toml");
    let out = lvs(&[
        "optimize",
        path.to_str().unwrap(),
        "--max-flights",
        "90",
        "--out",
        tuned.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("not met") && err.contains("inclination_deg"),
        "{err}"
    );
    assert!(text.contains("NOT MET"), "{text}");
    let written = std::fs::read_to_string(&tuned).unwrap();
    assert!(written.contains("# lvs-optimize:") && written.contains("NOT MET"));
    // The written file is a mission that flies.
    let out = lvs(&["check", tuned.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_flight_budget_too_small_for_one_step_is_bad_input() {
    let path = missions_dir().join("benchmarks/delta3_gto.toml");
    let out = lvs(&["optimize", path.to_str().unwrap(), "--max-flights", "10"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--max-flights"), "{err}");
}
