//! `lvs sweep --retarget`: each case flown as given and then re-targeted; the open-loop
//! miss and the re-targeted insertion side by side in `sweep.csv`, the same bytes whatever
//! the thread count, and a case the free parameters cannot save reported as `not_met`.

mod common;

use common::{lvs_in, minotaur_mission as mission, temp_dir};
use std::collections::HashMap;

/// The mission's four targeting parameters, the end of the stage-3 pitch program and the
/// payload mass (all with bounds in the mission's [targeting.bounds]).
const SIX_FREE: &str = "flight.pitchover.end_s,flight.ignition[2].time_s,\
flight.steering[2].law.pitch_offset_deg,flight.steering_inclination_deg,\
flight.steering[1].law.pitch_deg[2],vehicle.payload.mass_kg";

/// `sweep.csv` as one map of column to text per row.
fn rows(csv: &str) -> Vec<HashMap<String, String>> {
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let headers: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            headers
                .iter()
                .cloned()
                .zip(r.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn number(row: &HashMap<String, String>, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column} = {:?}", row[column]))
}

#[test]
fn a_four_per_cent_stage1_isp_error_is_retargeted_by_steering_and_payload() {
    let cwd = temp_dir("retarget-met");
    let run = |threads: &str, out: &str| {
        let o = lvs_in(
            &cwd,
            &[
                "sweep",
                &mission(),
                "--param",
                "stage1_isp",
                "--values",
                "-4,4",
                "--retarget",
                "--free",
                SIX_FREE,
                "--threads",
                threads,
                "--out",
                out,
            ],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8_lossy(&o.stdout).to_string();
        let csv = std::fs::read_to_string(cwd.join(out).join("sweep.csv")).unwrap();
        (stdout, csv)
    };
    let (stdout, csv) = run("2", "two");
    assert!(stdout.contains("3 of 3 cases re-targeted"), "{stdout}");
    let rows = rows(&csv);
    assert_eq!(rows.len(), 3);
    for (row, sign) in rows[1..].iter().zip([-1.0, 1.0]) {
        // Open loop: the paper's kind of miss, tens of kilometres (Table 4's range).
        let open_loop_miss = number(row, "d_alt_geodetic_m");
        assert!(
            open_loop_miss * sign > 50e3,
            "open-loop miss {open_loop_miss}"
        );
        // Re-targeted: the goals of the mission's [targeting.goals].
        assert_eq!(row["retarget_status"], "met", "{row:?}");
        assert!(number(row, "retarget_flights") <= 40.0);
        assert!((number(row, "retargeted_radial_alt_m") - 741_300.0).abs() <= 10.0);
        assert!(number(row, "retargeted_gamma_inertial_deg").abs() <= 1e-3);
        assert!(number(row, "retargeted_ecc") < 1e-3);
        assert!((number(row, "retargeted_inclination_deg") - 98.3).abs() <= 1e-3);
        // More Isp carries more payload, less carries less; the first stage's 4 % is a
        // few kilograms of the 302 kg payload at the smallest change of the steering.
        let payload = number(row, "change_vehicle.payload.mass_kg");
        assert!(
            payload * sign > 1.0 && payload.abs() < 30.0,
            "payload change {payload}"
        );
    }
    // The nominal needs nothing.
    assert_eq!(rows[0]["retarget_status"], "met");
    assert_eq!(number(&rows[0], "retarget_flights"), 1.0);
    assert_eq!(number(&rows[0], "change_vehicle.payload.mass_kg"), 0.0);
    let (_, one_thread) = run("1", "one");
    assert_eq!(csv, one_thread, "the thread count changed sweep.csv");
}

#[test]
fn a_case_the_free_parameters_cannot_save_is_not_met_with_its_best_point() {
    let cwd = temp_dir("retarget-unmet");
    // The mission's own four parameters (timing and stage-4 attitude) cannot absorb 4 % of
    // stage-1 Isp: the coast's apogee is tens of kilometres off.
    let o = lvs_in(
        &cwd,
        &[
            "sweep",
            &mission(),
            "--param",
            "stage1_isp",
            "--values",
            "4",
            "--retarget",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(cwd.join("lvs-output/sweep.csv")).unwrap();
    let rows = rows(&csv);
    let row = &rows[1];
    assert_eq!(row["status"], "orbit");
    assert_eq!(row["retarget_status"], "not_met", "{row:?}");
    assert!(row["retarget_reason"].contains("goal "), "{row:?}");
    assert!(number(row, "retarget_flights") <= 40.0);
    // The best point is reported, and it is closer to the target than the open loop.
    let best_miss = (number(row, "retargeted_radial_alt_m") - 741_300.0).abs();
    assert!(best_miss < number(row, "d_alt_geodetic_m").abs(), "{row:?}");
}

#[test]
fn free_and_goal_need_retarget() {
    let cwd = temp_dir("retarget-flags");
    let o = lvs_in(
        &cwd,
        &[
            "sweep",
            &mission(),
            "--param",
            "stage1_isp",
            "--free",
            "flight.pitchover.end_s",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--retarget"));
    assert!(!cwd.join("lvs-output").exists());
}

#[test]
fn a_retargeted_monte_carlo_reports_the_payload_each_sample_needs() {
    let cwd = temp_dir("retarget-mc");
    let o = lvs_in(
        &cwd,
        &[
            "mc",
            &mission(),
            "--samples",
            "3",
            "--seed",
            "2",
            "--retarget",
            "--free",
            SIX_FREE,
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(cwd.join("lvs-output/mc.csv")).unwrap();
    let rows = rows(&csv);
    assert_eq!(rows.len(), 4);
    for row in &rows {
        assert_eq!(row["retarget_status"], "met", "{row:?}");
        assert!((number(row, "retargeted_radial_alt_m") - 741_300.0).abs() <= 10.0);
        assert!(number(row, "change_vehicle.payload.mass_kg").abs() < 30.0);
    }
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(cwd.join("lvs-output/mc_summary.json")).unwrap(),
    )
    .unwrap();
    let r = &summary["retarget"];
    assert_eq!(r["fraction_met"], 1.0);
    assert_eq!(
        r["changes_over_met"]["change_vehicle.payload.mass_kg"]["count"],
        3
    );
}
