//! Answers a script can trust: a vehicle with many stages flies, settings that would make
//! a run unbounded are bad input, every table of a mission file rejects keys it does not
//! know, the exit code tells a flight that ended early from one that flew its plan, and
//! the verdict and the altitudes say what they judge and measure.

mod common;

use common::{default_text, lvs_in, missions_dir, temp_dir, ScratchDir};
use std::path::{Path, PathBuf};

/// Writes `text` as `name.toml` in a fresh folder and returns its path.
fn write_mission(name: &str, text: &str) -> (ScratchDir, PathBuf) {
    let dir = temp_dir(name);
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text).unwrap();
    (dir, file)
}

fn code_and_stderr(cwd: &Path, args: &[&str]) -> (Option<i32>, String) {
    let o = lvs_in(cwd, args);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

#[test]
fn a_vehicle_with_more_stages_than_before_flies_without_a_panic() {
    // The Minotaur with its last stage repeated up to twelve stages, each ignited after the
    // burnout of the one below; the stack is heavy, so whatever the outcome, it is a status.
    let mut doc: toml::Table = toml::from_str(&default_text()).unwrap();
    let stages = doc["vehicle"]["stage"].as_array().unwrap().clone();
    let ignitions = doc["flight"]["ignition"].as_array().unwrap().clone();
    let mut stage_list = stages.clone();
    let mut ignition_list = ignitions.clone();
    // Small stages (a tenth of the Orion 38) with short burns, so that the flight reaches
    // the twelfth well before it falls back.
    let mut small = stages[3].clone();
    small["gross_mass_kg"] = toml::Value::Float(87.23);
    let motor = small["motor"].as_table_mut().unwrap();
    motor.insert("propellant_mass_kg".into(), toml::Value::Float(77.02));
    motor.insert("burn_time_s".into(), toml::Value::Float(20.0));
    for k in stages.len() + 1..=12 {
        stage_list.push(small.clone());
        let mut ig = toml::Table::new();
        ig.insert("stage".into(), toml::Value::Integer(k as i64));
        ig.insert(
            "trigger".into(),
            toml::Value::String("after_burnout".into()),
        );
        ig.insert("burnout_delay_s".into(), toml::Value::Float(1.0));
        ignition_list.push(toml::Value::Table(ig));
    }
    doc["vehicle"].as_table_mut().unwrap()["stage"] = toml::Value::Array(stage_list);
    doc["flight"].as_table_mut().unwrap()["ignition"] = toml::Value::Array(ignition_list);
    let (_dir, file) = write_mission("twelve-stages", &toml::to_string(&doc).unwrap());
    let cwd = file.parent().unwrap();
    let (code, err) = code_and_stderr(cwd, &["check", file.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    for dof in ["3", "6"] {
        let (code, err) = code_and_stderr(cwd, &["run", file.to_str().unwrap(), "--dof", dof]);
        assert!(
            matches!(code, Some(0) | Some(3)),
            "{dof}DOF: exit {code:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        let summary = std::fs::read_to_string(cwd.join("lvs-output/summary.json")).unwrap();
        assert!(summary.contains("stage12_ignition"), "{summary}");
    }
}

#[test]
fn settings_that_would_make_a_run_unbounded_are_bad_input() {
    for (replace, with, key) in [
        (
            "interval_s = 1.0",
            "interval_s = 1e-300",
            "output.interval_s",
        ),
        (
            "max_time_s = 3600.0",
            "max_time_s = 1e300",
            "integrator.max_time_s",
        ),
        (
            "max_time_s = 3600.0",
            "max_time_s = 3600.0\nmax_steps = 0",
            "integrator.max_steps",
        ),
    ] {
        let text = default_text();
        assert!(text.contains(replace));
        let (_dir, file) = write_mission("unbounded", &text.replacen(replace, with, 1));
        let cwd = file.parent().unwrap();
        for cmd in ["check", "run"] {
            let (code, err) = code_and_stderr(cwd, &[cmd, file.to_str().unwrap()]);
            assert_eq!(code, Some(2), "{cmd} {with}: {err}");
            assert!(err.contains(key), "{cmd}: {err}");
        }
        assert!(
            !cwd.join("lvs-output").exists(),
            "{with}: an output was written"
        );
    }
    // A flight that runs out of steps ends, diverged, with the key path that bounds it.
    let (_dir, file) = write_mission(
        "few-steps",
        &default_text().replacen(
            "max_time_s = 3600.0",
            "max_time_s = 3600.0\nmax_steps = 100",
            1,
        ),
    );
    let cwd = file.parent().unwrap();
    let (code, err) = code_and_stderr(cwd, &["run", file.to_str().unwrap()]);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("integrator.max_steps = 100"), "{err}");
}

/// One step into a TOML value: a key or an array index.
#[derive(Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every table of `value` (inline and array-of-tables entries included), as its path.
fn tables(value: &toml::Value, path: Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        toml::Value::Table(t) => {
            out.push(path.clone());
            for (k, v) in t {
                let mut p = path.clone();
                p.push(Step::Key(k.clone()));
                tables(v, p, out);
            }
        }
        toml::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                let mut p = path.clone();
                p.push(Step::Index(i));
                tables(v, p, out);
            }
        }
        _ => {}
    }
}

fn table_mut<'a>(value: &'a mut toml::Value, path: &[Step]) -> &'a mut toml::Table {
    let v = path.iter().fold(value, |v, s| match s {
        Step::Key(k) => v.get_mut(k.as_str()).unwrap(),
        Step::Index(i) => v.get_mut(*i).unwrap(),
    });
    v.as_table_mut().unwrap()
}

fn path_text(path: &[Step]) -> String {
    path.iter()
        .map(|s| match s {
            Step::Key(k) => format!(".{k}"),
            Step::Index(i) => format!("[{i}]"),
        })
        .collect()
}

#[test]
fn every_table_of_every_mission_rejects_an_unknown_key() {
    let nesc = |name: &str| {
        std::fs::read_to_string(missions_dir().join(format!("nesc/{name}.toml")))
            .unwrap()
            .replace(
                "\"twostage/",
                &format!("\"{}/nesc/twostage/", missions_dir().display()),
            )
    };
    let minotaur = default_text();
    // The tagged variants no shipped mission uses, on the Minotaur.
    let variants = minotaur
        .replacen("model = \"j2\"", "model = \"none\"", 1)
        .replacen("model = \"us1976\"", "model = \"none\"", 1)
        .replacen("type = \"gravity_turn\"", "type = \"inertial_hold\"", 1);
    let point_mass = minotaur.replacen("model = \"j2\"", "model = \"point_mass\"", 1);
    let mut checked = 0;
    for (name, text) in [
        ("minotaur", minotaur.clone()),
        ("variants", variants),
        ("point_mass", point_mass),
        ("atmos_01", nesc("atmos_01")),
        ("atmos_02", nesc("atmos_02")),
        ("atmos_17", nesc("atmos_17")),
    ] {
        let value: toml::Value = toml::from_str(&text).unwrap();
        let mut paths = Vec::new();
        tables(&value, Vec::new(), &mut paths);
        for path in paths {
            let shown = path_text(&path);
            let mut mutant = value.clone();
            table_mut(&mut mutant, &path).insert("zz_not_a_key".into(), toml::Value::Integer(1));
            let (_dir, file) = write_mission("unknown-key", &toml::to_string(&mutant).unwrap());
            let (code, err) =
                code_and_stderr(file.parent().unwrap(), &["check", file.to_str().unwrap()]);
            assert_eq!(
                code,
                Some(2),
                "{name}: a key in [{shown}] was accepted: {err}"
            );
            assert!(err.contains("zz_not_a_key"), "{name} [{shown}]: {err}");
            checked += 1;
        }
    }
    assert!(checked > 150, "{checked} tables");
}

#[test]
fn the_exit_code_tells_a_flight_that_ended_early() {
    let cwd = temp_dir("exit-codes");
    // Diverged: out of time before insertion. The outputs are written all the same.
    let (code, err) = code_and_stderr(
        &cwd,
        &[
            "run",
            "--dof",
            "3",
            "--set",
            "integrator.max_time_s=30",
            "--out",
            "short",
        ],
    );
    assert_eq!(code, Some(3), "{err}");
    assert!(
        err.contains("diverged") && err.contains("max_time_s"),
        "{err}"
    );
    assert!(cwd.join("short/trajectory.csv").is_file() && cwd.join("short/summary.json").is_file());
    // Impact: the dropped sphere of NESC case 1 from 100 m instead of 30,000 ft hits the
    // ground before its plan ends at 30 s.
    let sphere = missions_dir().join("nesc/atmos_01.toml");
    let (code, err) = code_and_stderr(
        &cwd,
        &[
            "run",
            sphere.to_str().unwrap(),
            "--set",
            "launch.altitude_m=100",
            "--out",
            "fall",
        ],
    );
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("impact"), "{err}");
    let summary = std::fs::read_to_string(cwd.join("fall/summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"impact\""), "{summary}");
    // As planned: the nominal, and the sphere that falls for its 30 s.
    assert_eq!(
        code_and_stderr(&cwd, &["run", "--dof", "3", "--out", "ok"]).0,
        Some(0)
    );
    assert_eq!(
        code_and_stderr(&cwd, &["run", sphere.to_str().unwrap(), "--out", "s"]).0,
        Some(0)
    );
    // The table is in every command's help.
    for cmd in ["run", "sweep", "mc", "target", "check"] {
        let o = lvs_in(&cwd, &[cmd, "--help"]);
        let help = String::from_utf8_lossy(&o.stdout);
        assert!(
            help.contains("Exit codes:") && help.contains("3  a flight ended in impact"),
            "{cmd}: {help}"
        );
    }
}

#[test]
fn a_goal_not_met_is_exit_code_1() {
    let cwd = temp_dir("exit-goal");
    let (code, err) = code_and_stderr(
        &cwd,
        &[
            "target",
            "--dof",
            "3",
            "--free",
            "flight.steering_inclination_deg",
            "--goal",
            "inclination_deg=120",
        ],
    );
    assert_eq!(code, Some(1), "{err}");
}

#[test]
fn the_summary_says_which_altitude_it_holds_and_the_nominal_meets_the_orbit_altitude() {
    let cwd = temp_dir("altitudes");
    let (code, err) = code_and_stderr(&cwd, &["run", "--out", "o"]);
    assert_eq!(code, Some(0), "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cwd.join("o/summary.json")).unwrap())
            .unwrap();
    let i = &s["insertion"];
    assert!(
        i.get("alt_m").is_none(),
        "an altitude without its reference: {i}"
    );
    let km = |v: &serde_json::Value| v.as_f64().unwrap() / 1e3;
    // The target's 741.3 km is the orbit's altitude above the equatorial radius: perigee
    // and apogee within 0.1 km of it; the geodetic altitude at insertion (at 17.9 deg N)
    // is some 2 km higher.
    for q in [
        "mean_alt_m",
        "perigee_alt_m",
        "apogee_alt_m",
        "radial_alt_m",
    ] {
        assert!((km(&i[q]) - 741.3).abs() < 0.1, "{q} = {} km", km(&i[q]));
    }
    assert!((km(&i["alt_geodetic_m"]) - 741.3).abs() > 1.0);
    assert_eq!(km(&s["target"]["mean_alt_m"]), 741.3);
    assert_eq!(s["target"]["within_limits"], true);
    let header = std::fs::read_to_string(cwd.join("o/trajectory.csv")).unwrap();
    assert!(header.lines().next().unwrap().contains(",alt_geodetic_m,"));
}

#[test]
fn the_summary_s_time_outside_the_aero_tables_does_not_depend_on_the_steps() {
    // The nominal's 6DOF flight under its adaptive steps and under RK4 at 0.0625 s: about
    // three times as many steps end outside the tables in the second, over the same time.
    let cwd = temp_dir("aero-outside");
    let summary = |out: &str, extra: &[&str]| {
        let mut args = vec!["run", "--out", out];
        args.extend_from_slice(extra);
        let (code, err) = code_and_stderr(&cwd, &args);
        assert_eq!(code, Some(0), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        let text = std::fs::read_to_string(cwd.join(out).join("summary.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()
    };
    let adaptive = summary("adaptive", &[]);
    let rk4 = summary("rk4", &["--set", "integrator.method=rk4"]);
    let (n_a, n_r) = (
        adaptive["aero_outside_table_count"].as_u64().unwrap(),
        rk4["aero_outside_table_count"].as_u64().unwrap(),
    );
    let (s_a, s_r) = (
        adaptive["aero_outside_table_s"].as_f64().unwrap(),
        rk4["aero_outside_table_s"].as_f64().unwrap(),
    );
    assert!(n_r > 2 * n_a, "{n_r} RK4 steps against {n_a} adaptive ones");
    assert!(
        s_a > 1.0 && (s_a - s_r).abs() < 1.0,
        "{s_a} s against {s_r} s"
    );
    // The extremes carry the times of the points they were found at.
    let t = |s: &serde_json::Value| s["max_qbar_t_s"].as_f64().unwrap();
    assert!(
        (t(&adaptive) - t(&rk4)).abs() < 0.5,
        "{} {}",
        t(&adaptive),
        t(&rk4)
    );
}
