//! `lvs optimize` at the command line: bad `[optimization]` input is exit 2 with its key
//! path and nothing written; a run that cannot meet its goals is exit 1, naming them, with
//! the best point written and marked NOT MET. (The optimum itself is checked in
//! `tests/val_optimize_delta3.rs`.)

mod common;

use common::{lvs, missions_dir, temp_dir, ScratchDir};
use std::path::PathBuf;

/// The Delta III benchmark with `from` replaced by `to` in its text, written to a folder of
/// its own (it names no tables).
fn delta3_variant(name: &str, from: &str, to: &str) -> (ScratchDir, PathBuf) {
    let text = std::fs::read_to_string(missions_dir().join("benchmarks/delta3_gto.toml")).unwrap();
    assert!(text.contains(from), "{from:?} is not in the file");
    let dir = temp_dir(name);
    let path = dir.join("delta3.toml");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    (dir, path)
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
        let (_dir, path) = delta3_variant(&format!("optimize-bad-{k}"), from, to);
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
    let (_dir, path) = delta3_variant(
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

#[test]
fn sweep_optimize_writes_each_cases_optimum_and_prints_the_exchange_ratios() {
    // The rocket equation's two-stage vehicle (its ratios are checked against the closed
    // form in tests/val_exchange_ratios.rs): two cases each side of stage 1's inert mass.
    let mission = missions_dir().join("../tests/fixtures/two_stage_vacuum.toml");
    let dir = temp_dir("sweep-optimize");
    let out = lvs(&[
        "sweep",
        mission.to_str().unwrap(),
        "--param",
        "stage1_inert_mass",
        "--values",
        "-20,-10,10,20",
        "--optimize",
        "--dof",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("nominal optimum payload_mass_kg = "),
        "{text}"
    );
    assert!(text.contains("exchange ratios"), "{text}");
    let ratio_line = text
        .lines()
        .find(|l| l.trim_start().starts_with("stage1_inert_mass") && l.contains(" per kg"))
        .unwrap_or_else(|| panic!("no ratio line in {text}"));
    let ratio: f64 = ratio_line
        .split_whitespace()
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    assert!((ratio + 0.10535).abs() < 1e-4, "{ratio_line}");

    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|c| *c == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    let (status, optimum, d_optimum, ratio, change) = (
        col("optimize_status"),
        col("optimum_payload_mass_kg"),
        col("d_optimum_payload_mass_kg"),
        col("exchange_ratio"),
        col("change_vehicle.payload.mass_kg"),
    );
    col("optimized_v_inertial_mps");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 5, "the nominal and four cases");
    let nominal: f64 = rows[0][optimum].parse().unwrap();
    for (k, (row, delta)) in rows[1..].iter().zip([-20.0, -10.0, 10.0, 20.0]).enumerate() {
        assert_eq!(row[status], "optimal", "case {}", k + 1);
        let value: f64 = row[optimum].parse().unwrap();
        let d: f64 = row[d_optimum].parse().unwrap();
        let r: f64 = row[ratio].parse().unwrap();
        let c: f64 = row[change].parse().unwrap();
        // Each row's numbers describe the same optimum: its change from the nominal's
        // (the nominal row's optimum is the same solve again, to its tolerance), its
        // ratio, and the free payload's change.
        assert!((value - nominal - d).abs() < 1e-4, "case {}", k + 1);
        assert!((d / delta - r).abs() < 1e-9, "case {}", k + 1);
        assert!(
            (c - d).abs() < 1e-9,
            "case {}: the payload is the objective",
            k + 1
        );
        // One-sided, each is off the slope by half the curvature times its step: the
        // same size either side, of opposite signs.
        assert!((r + 0.10535).abs() < 1e-3, "case {}: {r}", k + 1);
    }
}
