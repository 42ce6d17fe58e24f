//! One test per class of bad input: each exits with code 2, names the file and the key path
//! (and the line where the parser knows it), writes nothing to stdout and leaves no file
//! behind in the working directory.

mod common;

use common::{default_text, lvs_in, temp_dir};

/// Writes the default mission with `replace` → `with` (first occurrence) and runs
/// `lvs check` and `lvs run` on it; returns stderr of `check`.
fn rejects(name: &str, replace: &str, with: &str, key_path: &str) -> String {
    rejects_in(&default_text(), name, replace, with, key_path)
}

/// As [`rejects`], starting from the mission text `text`.
fn rejects_in(text: &str, name: &str, replace: &str, with: &str, key_path: &str) -> String {
    assert!(
        text.contains(replace),
        "test setup: {replace:?} not in the mission"
    );
    let dir = temp_dir(name);
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, text.replacen(replace, with, 1)).unwrap();
    let cwd = temp_dir(&format!("{name}-cwd"));
    let mut check_err = String::new();
    for cmd in ["check", "run", "params"] {
        let out = lvs_in(&cwd, &[cmd, file.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(2), "{cmd} {name}: {err}");
        assert!(out.stdout.is_empty(), "{cmd} {name} wrote to stdout");
        assert!(
            err.contains(&format!("{}: {key_path}", file.display())),
            "{cmd} {name}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(
            std::fs::read_dir(&cwd).unwrap().count(),
            0,
            "{cmd} {name} left a file"
        );
        if cmd == "check" {
            check_err = err;
        }
    }
    check_err
}

#[test]
fn malformed_toml() {
    let err = rejects("malformed", "[launch]", "[launch", "<file>");
    assert!(err.contains("line "), "{err}");
}

#[test]
fn missing_field() {
    let err = rejects(
        "missing",
        "burn_time_s = 66.0",
        "",
        "vehicle.stage[1].motor",
    );
    assert!(err.contains("missing field `burn_time_s`"), "{err}");
}

#[test]
fn unknown_field() {
    let err = rejects(
        "unknown",
        "isp_vac_s = 289.0",
        "isp_vac_s = 289.0\nisp_sl_s = 270.0",
        "vehicle.stage[2].motor",
    );
    assert!(err.contains("unknown field `isp_sl_s`"), "{err}");
}

#[test]
fn wrong_type() {
    let err = rejects(
        "type",
        "length_m = 4.12",
        "length_m = \"4.12 m\"",
        "vehicle.stage[1].length_m",
    );
    assert!(
        err.contains("invalid type") && err.contains("line "),
        "{err}"
    );
}

#[test]
fn zero_or_negative_mass_isp_and_burn_time() {
    rejects(
        "mass",
        "propellant_mass_kg = 3645.0",
        "propellant_mass_kg = 0.0",
        "vehicle.stage[2].motor.propellant_mass_kg",
    );
    rejects(
        "isp",
        "isp_vac_s = 262.0",
        "isp_vac_s = -262.0",
        "vehicle.stage[0].motor.isp_vac_s",
    );
    rejects(
        "burn",
        "burn_time_s = 66.8",
        "burn_time_s = 0",
        "vehicle.stage[3].motor.burn_time_s",
    );
    rejects(
        "payload",
        "mass_kg = 302.0",
        "mass_kg = -5.0",
        "vehicle.payload.mass_kg",
    );
}

#[test]
fn nan_and_infinity() {
    let err = rejects(
        "nan",
        "isp_vac_s = 288.0",
        "isp_vac_s = nan",
        "vehicle.stage[1].motor.isp_vac_s",
    );
    assert!(err.contains("NaN"), "{err}");
    rejects(
        "inf",
        "diameter_m = 1.28",
        "diameter_m = inf",
        "vehicle.stage[2].diameter_m",
    );
}

#[test]
fn table_not_monotonic_in_its_axes() {
    let err = rejects(
        "shape",
        "tau = [0.0, 0.5, 0.9, 1.0]",
        "tau = [0.0, 0.9, 0.5, 1.0]",
        "vehicle.stage[2].motor.thrust_shape",
    );
    assert!(err.contains("increase strictly"), "{err}");
    // A CSV mass table whose propellant fraction goes back.
    let dir = temp_dir("mass-table");
    let csv = dir.join("mass.csv");
    std::fs::write(
        &csv,
        "propellant_fraction,mass_kg,x_cg_m,ixx_kg_m2,iyy_kg_m2,izz_kg_m2\n0,102.1,0.7,10,20,20\n0.6,600,0.7,50,80,80\n0.5,500,0.7,40,70,70\n1,872.3,0.7,90,120,120\n",
    )
    .unwrap();
    let with = format!(
        "[vehicle.stage.mass_model]\nmodel = \"table\"\ncsv = \"{}\"\n\n[vehicle.stage.aero]\ntable_csv = \"",
        csv.display()
    );
    let text = default_text();
    let anchor = "[vehicle.stage.mass_model]\nmodel = \"geometry\"\ngrain_length_fraction = 0.85\n\n[vehicle.stage.aero]\ntable_csv = \"";
    // The fourth stage's block is the last occurrence.
    let at = text.rfind(anchor).unwrap();
    let replaced = format!("{}{}{}", &text[..at], with, &text[at + anchor.len()..]);
    let file = dir.join("m.toml");
    std::fs::write(&file, replaced).unwrap();
    let cwd = temp_dir("mass-table-cwd");
    let out = lvs_in(&cwd, &["check", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("vehicle.stage[3].mass_model.csv") && err.contains("increase strictly"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(&cwd).unwrap().count(), 0);
}

#[test]
fn missing_csv() {
    let err = rejects(
        "nocsv",
        "aero_stack2.csv",
        "aero_stack9.csv",
        "vehicle.stage[1].aero.table_csv",
    );
    assert!(
        err.contains("cannot read") && err.contains("aero_stack9.csv"),
        "{err}"
    );
}

#[test]
fn gross_mass_below_propellant_mass() {
    let err = rejects(
        "gross",
        "gross_mass_kg = 7032.0",
        "gross_mass_kg = 6000.0",
        "vehicle.stage[1].gross_mass_kg",
    );
    assert!(
        err.contains("must exceed the motor's propellant mass (6237 kg)"),
        "{err}"
    );
}

#[test]
fn flight_plan_out_of_order() {
    rejects(
        "ignition",
        "time_s = 130.0",
        "time_s = 50.0",
        "flight.ignition",
    );
    rejects(
        "pitchover",
        "end_s = 28.0 ",
        "end_s = 6.0",
        "flight.pitchover.end_s",
    );
}

#[test]
fn initial_states_and_rigid_bodies_are_checked() {
    let text = std::fs::read_to_string(common::missions_dir().join("nesc/atmos_02.toml")).unwrap();
    let err = rejects_in(
        &text,
        "no-rate-frame",
        "body_rate_relative_to = \"inertial\"",
        "",
        "initial_state",
    );
    assert!(err.contains("body_rate_relative_to"), "{err}");
    rejects_in(
        &text,
        "pitch",
        "pitch_deg = 0.0",
        "pitch_deg = 95.0",
        "initial_state.pitch_deg",
    );
    let err = rejects_in(
        &text,
        "inertia",
        "ixx_kg_m2 = 0.0025682174741",
        "ixx_kg_m2 = 0.02",
        "vehicle.stage[0].mass_model",
    );
    assert!(err.contains("principal moment"), "{err}");
    // Without an initial state the brick stands on a pad and needs a launch azimuth.
    let start = text.find("[initial_state]").unwrap();
    let end = text.find("[[vehicle.stage]]").unwrap();
    let err = rejects_in(
        &text,
        "no-initial",
        &text[start..end],
        "",
        "flight.azimuth_deg",
    );
    assert!(err.contains("initial_state"), "{err}");
}

#[test]
fn ignition_after_burnout_and_inertia_rate_options_are_checked() {
    let dir = common::missions_dir().join("nesc");
    let text = std::fs::read_to_string(dir.join("atmos_17.toml"))
        .unwrap()
        .replace("\"twostage/", &format!("\"{}/twostage/", dir.display()));
    let delay = text
        .lines()
        .find(|l| l.starts_with("burnout_delay_s"))
        .unwrap()
        .to_string();
    let err = rejects_in(
        &text,
        "no-delay",
        &delay,
        "",
        "flight.ignition[0].burnout_delay_s",
    );
    assert!(err.contains("after_burnout"), "{err}");
    rejects_in(
        &text,
        "both-vm",
        "[integrator]",
        "[dynamics]\nvariable_mass_terms = true\ninertia_rate_factor = 0.5\n\n[integrator]",
        "dynamics.inertia_rate_factor",
    );
    rejects_in(
        &text,
        "factor-range",
        "[integrator]",
        "[dynamics]\ninertia_rate_factor = 2.0\n\n[integrator]",
        "dynamics.inertia_rate_factor",
    );
}
