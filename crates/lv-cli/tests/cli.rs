//! The `lvs` binary as a user meets it: output, exit codes and error messages.

mod common;

use common::{default_text, lvs, missions_dir, temp_dir};
use std::process::Output;

#[test]
fn site_reports_the_launch_site() {
    let out = lvs(&["site"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Minotaur-I"), "{text}");
    assert!(text.contains("lat 34.576350 deg"), "{text}");
    assert!(text.contains("air at pad"), "{text}");
}

fn without_first_line(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .skip(1) // the first line names the source
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn the_committed_mission_file_is_the_embedded_one() {
    let path = missions_dir().join("minotaur1_sso.toml");
    for cmd in ["site", "check", "params"] {
        let from_file = lvs(&[cmd, path.to_str().unwrap()]);
        let embedded = lvs(&[cmd]);
        assert!(from_file.status.success(), "{cmd}");
        assert_eq!(
            without_first_line(&from_file),
            without_first_line(&embedded),
            "{cmd}"
        );
    }
}

#[test]
fn check_prints_the_budget_the_hand_calculation_gives() {
    let out = lvs(&["check"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    // GLOW: Table 2 gross masses 35017.3 kg + payload 302 kg + fairing 170 kg.
    assert!(text.contains("GLOW      35489.3 kg"), "{text}");
    // Stage 4: 287 s × 9.80665 m/s² × ln(1174.3 / 404.1) = 3002.4 m/s; average vacuum thrust
    // 770.2 × 287 × 9.80665 / 66.8 = 32.45 kN against the quoted 36.9 kN.
    let stage4 = text.lines().find(|l| l.starts_with("4 ")).unwrap();
    assert!(
        stage4.contains("3002.4") && stage4.contains("32.45") && stage4.contains("36.90"),
        "{stage4}"
    );
    // Stage 1: ln(35489.3 / 14704.3) × 262 × 9.80665 = 2263.8 m/s; 871.19 kN vacuum average.
    let stage1 = text.lines().find(|l| l.starts_with("1 ")).unwrap();
    assert!(
        stage1.contains("2263.8") && stage1.contains("871.19"),
        "{stage1}"
    );
    assert!(text.contains("estimated values"), "{text}");
    assert!(text.contains("vehicle.fairing.mass_kg"), "{text}");
}

#[test]
fn check_prints_the_budget_by_phase_with_the_boosters() {
    let mission = missions_dir().join("benchmarks/delta3_gto.toml");
    let out = lvs(&["check", mission.to_str().unwrap()]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    // Phase 1: core and six GEM 46 for 75.2 s; (1083100 + 6 x 628500 N) / (366.092 +
    // 6 x 226.197 kg/s) x ln(301454 / 171863.9) = 2816.8 m/s x 0.56192 = 1582.8 m/s.
    let phases: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("phase burning"))
        .skip(1)
        .take(4)
        .collect();
    assert!(
        phases[0].contains("stage 1 + 6 x GEM 46, ground-lit")
            && phases[0].contains("301454.0   171863.9        1582.8"),
        "{text}"
    );
    assert!(
        phases[1].contains("stage 1 + 3 x GEM 46, air-lit"),
        "{text}"
    );
    assert!(phases[3].contains("+700.0"), "{text}");
    assert!(
        text.contains("total ideal dv by phase 11718.7 m/s"),
        "{text}"
    );
}
#[test]
fn params_lists_the_papers_eleven_parameters() {
    let out = lvs(&["params"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for name in [
        "glow",
        "stage1_isp",
        "stage2_isp",
        "stage3_isp",
        "stage4_isp",
        "pitchover_end",
        "pitchover_start",
        "stage2_ignition",
        "stage3_ignition",
        "stage4_ignition",
        "tvc_angle",
    ] {
        assert!(
            text.lines().any(|l| l.starts_with(&format!("{name} "))),
            "{name}: {text}"
        );
    }
    assert!(text.contains("-100 .. 50 kg"), "{text}");
}

#[test]
fn atmosphere_csv_has_units_in_the_header_and_refuses_bad_ranges_whole() {
    let out = lvs(&[
        "atmosphere",
        "--from-km",
        "0",
        "--to-km",
        "100",
        "--step-km",
        "10",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("alt_m,temperature_k,pressure_pa,density_kg_m3,speed_of_sound_m_s")
    );
    assert_eq!(lines.count(), 11);
    // Below the model: exit 2 and nothing half-written on stdout.
    let out = lvs(&["atmosphere", "--from-km", "-6", "--to-km", "10"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("below"));
    let out = lvs(&["atmosphere", "--step-km", "0"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn a_mission_beside_its_tables_loads_by_relative_path() {
    // A user copies the mission and its tables elsewhere: the relative paths still work.
    let dir = temp_dir("copy");
    std::fs::create_dir_all(dir.join("minotaur1")).unwrap();
    for k in 1..=4 {
        let name = format!("minotaur1/aero_stack{k}.csv");
        std::fs::copy(missions_dir().join(&name), dir.join(&name)).unwrap();
    }
    std::fs::copy(
        missions_dir().join("minotaur1_sso.toml"),
        dir.join("m.toml"),
    )
    .unwrap();
    let out = lvs(&["check", dir.join("m.toml").to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(default_text().contains("aero_stack1.csv"));
}

#[test]
fn run_flies_and_writes_whole_outputs() {
    let dir = temp_dir("run");
    let out = common::lvs_in(&dir, &["run", "--dof", "3", "--out", "o"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("insertion at"), "{stdout}");
    let csv = std::fs::read_to_string(dir.join("o/trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,phase,stage,lat_deg,lon_deg,alt_geodetic_m,"),
        "{header}"
    );
    assert!(
        header.ends_with(
            ",tvc_pitch_deg,tvc_yaw_deg,axial_accel_g,wind_north_mps,wind_east_mps,\
             wind_down_mps,airspeed_mps,alpha_total_deg,qalpha_pa_deg,iip_lat_deg,iip_lon_deg,\
             iip_time_s"
        ),
        "{header}"
    );
    let columns = header.split(',').count();
    assert!(csv.lines().skip(1).all(|l| l.split(',').count() == columns));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("o/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["dof"], "3dof");
    assert!(summary["insertion"]["alt_geodetic_m"].as_f64().unwrap() > 100e3);
    // No temporary files are left behind.
    let names: Vec<String> = std::fs::read_dir(dir.join("o"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 3, "{names:?}");
    // The falls of stages 1-3 and the fairing, each on the ground.
    let impacts = std::fs::read_to_string(dir.join("o/impacts.csv")).unwrap();
    let mut lines = impacts.lines();
    assert_eq!(
        lines.next().unwrap(),
        "body,status,mass_kg,separation_t_s,end_t_s,lat_deg,lon_deg,v_rel_mps,iip_lat_deg,\
         iip_lon_deg,iip_t_s"
    );
    let bodies: Vec<(&str, &str)> = lines
        .map(|l| {
            let mut cells = l.split(',');
            (cells.next().unwrap(), cells.next().unwrap())
        })
        .collect();
    assert_eq!(
        bodies,
        [
            ("stage1", "impact"),
            ("fairing", "impact"),
            ("stage2", "impact"),
            ("stage3", "impact")
        ]
    );
    assert_eq!(summary["impacts"].as_array().unwrap().len(), 4);
}

#[test]
fn export_of_a_folder_without_results_is_bad_input() {
    let dir = temp_dir("export-empty");
    std::fs::create_dir_all(dir.join("empty")).unwrap();
    let out = common::lvs_in(&dir, &["export", "empty"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nothing to export"));
    assert!(!dir.join("empty/lvs.kml").exists() && !dir.join("empty/lvs.geojson").exists());
}

#[test]
fn fall_trajectories_run_in_mission_time_from_the_separation_to_the_impact() {
    let dir = temp_dir("falls");
    let out = common::lvs_in(
        &dir,
        &["run", "--dof", "3", "--out", "o", "--fall-trajectories"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let vehicle = std::fs::read_to_string(dir.join("o/trajectory.csv")).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("o/summary.json")).unwrap())
            .unwrap();
    let cells = |line: &str| line.split(',').map(str::to_string).collect::<Vec<_>>();
    let header = cells(vehicle.lines().next().unwrap());
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    for fall in summary["impacts"].as_array().unwrap() {
        let body = fall["body"].as_str().unwrap();
        let text = std::fs::read_to_string(dir.join(format!("o/fall_{body}.csv"))).unwrap();
        let mut lines = text.lines();
        assert_eq!(cells(lines.next().unwrap()), header, "{body}");
        let rows: Vec<Vec<String>> = lines.map(cells).collect();
        let number = |row: &[String], name: &str| row[at(name)].parse::<f64>().unwrap();
        let (first, last) = (&rows[0], &rows[rows.len() - 1]);
        // It starts where and when the body left: the vehicle's row at that time.
        let t_sep = fall["separation_t_s"].as_f64().unwrap();
        assert_eq!(number(first, "t_s"), t_sep, "{body}");
        let at_separation = vehicle
            .lines()
            .skip(1)
            .map(cells)
            .filter(|r| number(r, "t_s") == t_sep)
            .last()
            .unwrap();
        // (The fall starts from the separation state passed through geodetic coordinates
        // and the local NED frame: equal to rounding.)
        for (c, tolerance) in [
            ("x_ecef_m", 1e-5),
            ("y_ecef_m", 1e-5),
            ("z_ecef_m", 1e-5),
            ("vx_ecef_mps", 1e-8),
            ("vy_ecef_mps", 1e-8),
            ("vz_ecef_mps", 1e-8),
        ] {
            let d = number(first, c) - number(&at_separation, c);
            assert!(d.abs() < tolerance, "{body} {c}: {d}");
        }
        // It ends on the ground where impacts.csv says, at its time.
        assert_eq!(
            number(last, "t_s"),
            fall["end_t_s"].as_f64().unwrap(),
            "{body}"
        );
        assert_eq!(
            number(last, "lat_deg"),
            fall["lat_deg"].as_f64().unwrap(),
            "{body}"
        );
        assert_eq!(
            number(last, "lon_deg"),
            fall["lon_deg"].as_f64().unwrap(),
            "{body}"
        );
        assert!(number(last, "alt_geodetic_m").abs() < 1e-3, "{body}");
        // Its IIP columns are on the mission's clock: the first row's is the separation
        // state's, as impacts.csv has it.
        assert!(
            (number(first, "iip_lat_deg") - fall["iip_lat_deg"].as_f64().unwrap()).abs() < 1e-9
        );
        let iip_t_s = t_sep + number(first, "iip_time_s");
        assert!(
            (iip_t_s - fall["iip_t_s"].as_f64().unwrap()).abs() < 1e-6,
            "{body}"
        );
    }
}

#[test]
fn run_set_changes_the_mission_and_rejects_nonsense() {
    let dir = temp_dir("set");
    let out = common::lvs_in(
        &dir,
        &[
            "run",
            "--dof",
            "3",
            "--out",
            "o",
            "--set",
            "vehicle.payload.mass_kg=400",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A text field: the stage-4 ignition rule.
    let out = common::lvs_in(
        &dir,
        &[
            "run",
            "--dof",
            "3",
            "--out",
            "apogee",
            "--set",
            "flight.ignition[2].trigger=apogee",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("stage 4: apogee -116.541 s"), "{stdout}");
    for bad in [
        "nope=1",
        "glow",
        "glow=abc",
        "flight.pitchover.end_s=1",
        "flight.ignition[2].trigger=sometime",
        "flight.ignition[2].time_s=soon",
    ] {
        let out = common::lvs_in(&dir, &["run", "--dof", "3", "--out", "p", "--set", bad]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{bad}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!dir.join("p").exists(), "{bad}");
    }
    let out = common::lvs_in(&dir, &["run", "--dof", "4"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn sweep_writes_one_row_per_case_and_a_summary() {
    let dir = temp_dir("sweep");
    let out = common::lvs_in(
        &dir,
        &[
            "sweep",
            "--param",
            "stage4_isp",
            "--from",
            "-4",
            "--to",
            "4",
            "--steps",
            "3",
            "--dof",
            "3",
            "--out",
            "s",
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("stage4_isp"), "{stdout}");
    let csv = std::fs::read_to_string(dir.join("s/sweep.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("case,param,delta,value,status,t_insertion_s,alt_geodetic_m"));
    assert_eq!(lines.len(), 5, "{csv}");
    assert!(lines[1].starts_with("0,nominal,0,"));
    assert!(lines[2].starts_with("1,stage4_isp,-4,"));
    for bad in [
        &["sweep", "--param", "nope"][..],
        &["sweep"][..],
        &["sweep", "--all", "--param", "glow"][..],
    ] {
        let out = common::lvs_in(&dir, bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
    }
}
