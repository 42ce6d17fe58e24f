//! `lvs target`: bad problems are bad input (exit 2, with the key path), goals that cannot
//! be met fail with the goal's name and its miss (exit 1; with `--out` the best point is
//! written, marked NOT MET, its free parameters named), and a met goal writes a tuned
//! mission that flies what was asked.

mod common;

use common::{lvs_in, minotaur_mission as mission, temp_dir};

#[test]
fn a_free_parameter_without_bounds_or_an_unknown_goal_is_bad_input() {
    let cwd = temp_dir("target-bad");
    let m = mission();
    for (args, key) in [
        (
            vec!["target", &m, "--free", "flight.azimuth_deg"],
            "targeting.bounds.\"flight.azimuth_deg\"",
        ),
        (
            vec!["target", &m, "--goal", "altitude=741300"],
            "--goal: unknown quantity \"altitude\"",
        ),
        (vec!["target", &m, "--free", "no.such.key"], "--free"),
        (
            vec!["target", &m, "--goal", "alt_m=abc"],
            "--goal alt_m=abc: \"abc\" is not a number",
        ),
    ] {
        let out = lvs_in(&cwd, &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(key), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn a_goal_beyond_the_bounds_fails_naming_the_goal_and_writes_the_best_point_marked_not_met() {
    let cwd = temp_dir("target-unmet");
    let out = lvs_in(
        &cwd,
        &[
            "target",
            &mission(),
            "--free",
            "flight.steering_inclination_deg",
            "--goal",
            "inclination_deg=99.5",
            "--out",
            "tuned.toml",
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("targeting failed: goal inclination_deg not met: residual"),
        "{err}"
    );
    // The search ends at the upper bound of the aim (98.8 deg), about 0.7 deg short.
    assert!(err.contains("98.8"), "{err}");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("NOT MET after"), "{text}");
    let named = text
        .lines()
        .find(|l| {
            l.trim_start()
                .starts_with("flight.steering_inclination_deg")
                && l.contains("->")
        })
        .unwrap_or_else(|| panic!("the free parameter is not named: {text}"));
    assert!(named.contains("98.8"), "{named}");
    let tuned = std::fs::read_to_string(cwd.join("tuned.toml")).unwrap();
    assert!(tuned.contains("NOT MET"), "{tuned}");
    assert!(
        tuned.contains("steering_inclination_deg = 98.8"),
        "the best point's value is written"
    );
    // The written file is a mission that flies.
    let check = lvs_in(&cwd, &["check", "tuned.toml"]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
}

#[test]
fn max_flights_caps_the_search_and_too_few_for_a_step_is_bad_input() {
    let cwd = temp_dir("target-max-flights");
    let m = mission();
    let args = |n: &'static str| {
        vec![
            "target",
            m.as_str(),
            "--free",
            "flight.steering_inclination_deg",
            "--goal",
            "inclination_deg=98.4+-0.000001",
            "--max-flights",
            n,
        ]
    };
    let out = lvs_in(&cwd, &args("2"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--max-flights 2"), "{err}");
    let out = lvs_in(&cwd, &args("3"));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("at most 3 flights"), "{text}");
    assert_eq!(
        out.status.code(),
        Some(1),
        "a goal to 1e-6 deg in 3 flights"
    );
    assert!(text.contains("NOT MET after 3 flights"), "{text}");
}

#[test]
fn a_met_goal_writes_a_tuned_mission_that_flies_it() {
    let cwd = temp_dir("target-met");
    let out = lvs_in(
        &cwd,
        &[
            "target",
            &mission(),
            "--free",
            "flight.steering_inclination_deg",
            "--goal",
            "inclination_deg=98.4+-0.001",
            "--out",
            "tuned.toml",
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("goals met in"), "{stdout}");
    let tuned = std::fs::read_to_string(cwd.join("tuned.toml")).unwrap();
    assert!(tuned.contains("# lvs-target: the free values below were found by `lvs target"));
    assert!(tuned.contains("# lvs target (from 98.30"), "{tuned}");
    // The tuned file sits elsewhere than its tables and flies where it is written.
    let run = lvs_in(&cwd, &["run", "tuned.toml", "--out", "run"]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cwd.join("run/summary.json")).unwrap())
            .unwrap();
    let incl = summary["insertion"]["inclination_deg"].as_f64().unwrap();
    assert!((incl - 98.4).abs() <= 0.001, "{incl}");
}

#[test]
fn a_misspelt_bounds_key_is_bad_input_for_check_target_and_retarget() {
    let cwd = temp_dir("target-bounds-typo");
    let text = common::default_text().replace(
        "\"vehicle.payload.mass_kg\" = { lower",
        "\"vehicle.paylod.mass_kg\" = { lower",
    );
    std::fs::write(cwd.join("typo.toml"), text).unwrap();
    for args in [
        vec!["check", "typo.toml"],
        vec!["target", "typo.toml"],
        vec!["sweep", "typo.toml", "--param", "stage1_isp", "--retarget"],
    ] {
        let out = lvs_in(&cwd, &args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("typo.toml: targeting.bounds.\"vehicle.paylod.mass_kg\""),
            "{args:?}: {err}"
        );
    }
    assert!(!cwd.join("lvs-output").exists());
}

#[test]
fn an_optional_field_left_at_its_default_can_be_freed_and_is_written_when_tuned() {
    // Without `flight.steering_inclination_deg` the steering aims at the target's
    // inclination (98.3 deg): targeting starts there and writes the key into [flight].
    let cwd = temp_dir("target-omitted-field");
    let text: String = common::default_text()
        .lines()
        .filter(|l| {
            !l.starts_with("steering_inclination_deg = ")
                && !l.starts_with("\"flight.steering_inclination_deg\" = \"the steering")
        })
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(!text.contains("\nsteering_inclination_deg"));
    let tables = cwd.join("minotaur1");
    std::fs::create_dir_all(&tables).unwrap();
    for entry in std::fs::read_dir(common::missions_dir().join("minotaur1")).unwrap() {
        let p = entry.unwrap().path();
        std::fs::copy(&p, tables.join(p.file_name().unwrap())).unwrap();
    }
    std::fs::write(cwd.join("omitted.toml"), text).unwrap();
    let out = lvs_in(
        &cwd,
        &[
            "target",
            "omitted.toml",
            "--free",
            "flight.steering_inclination_deg",
            "--goal",
            "inclination_deg=98.4+-0.001",
            "--out",
            "tuned.toml",
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("flight.steering_inclination_deg: 98.3 in [97.8, 98.8]"),
        "the start is the target's inclination: {stdout}"
    );
    let tuned = std::fs::read_to_string(cwd.join("tuned.toml")).unwrap();
    let line = tuned
        .lines()
        .find(|l| l.starts_with("steering_inclination_deg = "))
        .expect("the tuned value is written");
    assert!(line.ends_with("# lvs target (from 98.3)"), "{line}");
}
