//! `lvs mc` on the guided Minotaur-I with navigation errors dispersed: the same bytes on one
//! thread and two, the guidance and navigation columns filled, and the summary's guidance
//! statistics counted from them.

mod common;

use common::{mission_arg, temp_dir};

#[test]
fn a_guided_monte_carlo_with_navigation_errors_is_the_same_bytes_on_one_thread_and_two() {
    let dir = temp_dir("guided-mc");
    let mission = mission_arg("minotaur1_sso_guided.toml");
    let run = |threads: &str, out: &str| {
        let o = common::lvs_in(
            &dir,
            &[
                "mc",
                &mission,
                "--samples",
                "6",
                "--seed",
                "5",
                "--dof",
                "3",
                "--threads",
                threads,
                "--out",
                out,
            ],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (
            std::fs::read(dir.join(out).join("mc.csv")).unwrap(),
            std::fs::read(dir.join(out).join("mc_summary.json")).unwrap(),
        )
    };
    let one = run("1", "one");
    assert_eq!(one, run("2", "two"));

    let text = String::from_utf8(one.0).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let num = |row: &[&str], name: &str| row[col(name)].parse::<f64>().unwrap();
    assert_eq!(rows.len(), 7);
    // The nominal navigates perfectly; every sample draws its own errors and ends guidance
    // with a navigation error of its own.
    assert_eq!(num(&rows[0], "nav_position_error_m"), 0.0);
    for row in &rows[1..] {
        assert_ne!(num(row, "navigation.misalignment_down_deg_delta"), 0.0);
        assert_ne!(num(row, "navigation.accel_bias_x_mps2_delta"), 0.0);
        assert!(num(row, "nav_position_error_m") > 0.0);
        assert!(num(row, "nav_velocity_error_mps") > 0.0);
        let on_target = row[col("guidance_on_target")];
        assert!(on_target == "true" || on_target == "false");
        // A margin that ran out is the shortfall, negative.
        if on_target == "false" && num(row, "guidance_shortfall_kg") > 0.0 {
            assert_eq!(
                num(row, "propellant_margin_kg"),
                -num(row, "guidance_shortfall_kg")
            );
        }
    }
    let summary: serde_json::Value = serde_json::from_slice(&one.1).unwrap();
    let g = &summary["guidance"];
    let on_target = rows[1..]
        .iter()
        .filter(|r| r[col("guidance_on_target")] == "true")
        .count();
    let ran_out = rows[1..]
        .iter()
        .filter(|r| r[col("guidance_on_target")] == "false")
        .filter(|r| num(r, "guidance_shortfall_kg") > 0.0)
        .count();
    assert_eq!(g["on_target"], on_target);
    assert_eq!(g["margin_ran_out"], ran_out);
    assert_eq!(g["columns"]["nav_position_error_m"]["count"], 6);
}
