//! Study sets for the vehicle at hand: the stage parameters are numbered for the stages the
//! mission has, so a three-stage vehicle's set names no fourth stage and every case of its
//! `--all` sweep builds; `[sensitivity] params` chooses the set, key paths included; the
//! paper's eleven stay the Minotaur-I mission's set, in the paper's order.

use lv_core::mission::MissionDocument;
use lv_core::params::{NamedParam, Parameter};
use toml::Value;

/// The Minotaur-I mission without its fourth stage (and what names it).
fn three_stage() -> MissionDocument {
    let mut doc = MissionDocument::default_mission().unwrap();
    let v = doc.value.as_table_mut().unwrap();
    v["vehicle"]["stage"].as_array_mut().unwrap().pop();
    v["flight"]["ignition"].as_array_mut().unwrap().pop();
    v.remove("targeting");
    let dispersions = v["dispersions"].as_table_mut().unwrap();
    dispersions.retain(|k, _| !k.starts_with("stage4"));
    let ranges = v["sensitivity"]["range"].as_table_mut().unwrap();
    ranges.retain(|k, _| !k.starts_with("stage4"));
    let estimates = v["estimates"].as_table_mut().unwrap();
    estimates
        .retain(|k, _| !k.starts_with("vehicle.stage[3]") && !k.starts_with("flight.ignition[2]"));
    doc
}

fn names(doc: &MissionDocument) -> Vec<String> {
    doc.build()
        .unwrap()
        .sensitivity
        .iter()
        .map(|r| r.param.to_string())
        .collect()
}

#[test]
fn the_paper_s_eleven_are_the_minotaur_missions_set_in_order() {
    let doc = MissionDocument::default_mission().unwrap();
    let expected: Vec<String> = NamedParam::paper().iter().map(|p| p.name()).collect();
    assert_eq!(names(&doc), expected);
}

#[test]
fn a_three_stage_vehicle_s_set_names_its_own_stages_and_every_case_builds() {
    let doc = three_stage();
    let set = names(&doc);
    assert_eq!(
        set.join(","),
        "glow,stage1_isp,stage2_isp,stage3_isp,pitchover_end,pitchover_start,\
         stage2_ignition,stage3_ignition,tvc_angle"
    );
    // Every change of the default ranges applies and builds (`lvs sweep --all`'s cases).
    let m = doc.build().unwrap();
    let mut cases = 0;
    for r in &m.sensitivity {
        for delta in [r.from, r.to] {
            let mut case = doc.clone();
            case.apply(&r.param, delta).unwrap();
            case.build()
                .unwrap_or_else(|e| panic!("{} {delta}: {e}", r.param));
            cases += 1;
        }
    }
    assert_eq!(cases, 18);
    // A fourth stage's parameter is refused with the reason.
    let e = Parameter::parse("stage4_isp")
        .unwrap()
        .nominal(&doc.value)
        .unwrap_err();
    assert!(e.to_string().contains("vehicle.stage[3]"), "{e}");
}

#[test]
fn the_file_chooses_its_set_with_names_and_key_paths() {
    let mut doc = three_stage();
    let sensitivity = doc.value["sensitivity"].as_table_mut().unwrap();
    sensitivity.insert(
        "params".into(),
        Value::Array(vec![
            Value::String("stage2_thrust".into()),
            Value::String("vehicle.stage[1].motor.nozzle_exit_area_m2".into()),
            Value::String("stage3_inert_mass".into()),
        ]),
    );
    let mut range = toml::Table::new();
    range.insert("from".into(), Value::Float(-0.01));
    range.insert("to".into(), Value::Float(0.01));
    range.insert("steps".into(), Value::Integer(3));
    sensitivity["range"].as_table_mut().unwrap().insert(
        "vehicle.stage[1].motor.nozzle_exit_area_m2".into(),
        Value::Table(range),
    );
    let m = doc.build().unwrap();
    let got: Vec<(String, f64, f64, usize)> = m
        .sensitivity
        .iter()
        .map(|r| (r.param.to_string(), r.from, r.to, r.steps))
        .collect();
    assert_eq!(
        got,
        [
            ("stage2_thrust".to_string(), -10.0, 10.0, 21),
            (
                "vehicle.stage[1].motor.nozzle_exit_area_m2".to_string(),
                -0.01,
                0.01,
                3
            ),
            ("stage3_inert_mass".to_string(), -50.0, 50.0, 21),
        ]
    );
    // A name that does not resolve is refused with its key path.
    doc.value["sensitivity"]["params"]
        .as_array_mut()
        .unwrap()
        .push(Value::String("stage4_thrust".into()));
    let e = doc.build().unwrap_err();
    assert_eq!(e.key_path, "sensitivity.params[3]", "{e}");
}

#[test]
fn every_point_of_the_default_ranges_builds_for_each_committed_vehicle() {
    // The pitch-over's shifts stop a step short of a manoeuvre of no length (Falcon 1's
    // lasts from 8 to 18 s: its end shifts from -9 s) and of a start before lift-off (its
    // start from -8 s), the drop and the coasts after burnout short of less than none;
    // every point of every default range is a valid mission.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions");
    for file in [
        "minotaur1_sso.toml",
        "benchmarks/delta3_gto.toml",
        "pegasus_xl.toml",
        "falcon1_flight4.toml",
    ] {
        let doc = MissionDocument::from_file(&root.join(file)).unwrap();
        let m = doc.build().unwrap();
        for r in &m.sensitivity {
            for i in 0..r.steps {
                let delta = r.from + (r.to - r.from) * i as f64 / (r.steps - 1) as f64;
                let mut case = doc.clone();
                case.apply(&r.param, delta).unwrap();
                case.build()
                    .unwrap_or_else(|e| panic!("{file}: {} {delta}: {e}", r.param));
            }
        }
    }
    let doc = MissionDocument::from_file(&root.join("falcon1_flight4.toml")).unwrap();
    let ranges: Vec<(String, f64, f64)> = doc
        .build()
        .unwrap()
        .sensitivity
        .iter()
        .filter(|r| r.param.to_string().starts_with("pitchover"))
        .map(|r| (r.param.to_string(), r.from, r.to))
        .collect();
    assert_eq!(
        ranges,
        [
            ("pitchover_end".to_string(), -9.0, 10.0),
            ("pitchover_start".to_string(), -8.0, 9.0)
        ]
    );
}

#[test]
fn booster_parameters_act_on_their_group() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions");
    let doc = MissionDocument::from_file(&root.join("benchmarks/delta3_gto.toml")).unwrap();
    let nominal = doc.build().unwrap();
    let changed = |name: &str, delta: f64| {
        let mut d = doc.clone();
        d.apply(&Parameter::parse(name).unwrap(), delta).unwrap();
        d.build().unwrap()
    };
    // Thrust +10 %: the burn time divided by 1.1 at the same propellant and Isp.
    let m = changed("booster2_thrust", 10.0);
    let (b0, b) = (&nominal.vehicle.boosters[1], &m.vehicle.boosters[1]);
    let burn = |g: &lv_core::vehicle::BoosterGroup| g.burnout_s() - g.ignition_s;
    assert!((burn(b) - burn(b0) / 1.1).abs() < 1e-12);
    assert_eq!(m.vehicle.boosters[0], nominal.vehicle.boosters[0]);
    // Isp -2 %; inert mass +100 kg on each booster; ignition 3 s later.
    let m = changed("booster1_isp", -2.0);
    let isp = |m: &lv_core::mission::Mission| m.vehicle.boosters[0].propulsion.isp_vac_s();
    assert!((isp(&m) - 0.98 * isp(&nominal)).abs() < 1e-12);
    let m = changed("booster1_inert_mass", 100.0);
    assert_eq!(
        m.vehicle.boosters[0].inert_mass_kg(),
        nominal.vehicle.boosters[0].inert_mass_kg() + 100.0
    );
    assert_eq!(m.vehicle.glow_kg(), nominal.vehicle.glow_kg() + 600.0);
    let m = changed("booster2_ignition", 3.0);
    assert_eq!(m.vehicle.boosters[1].ignition_s, 75.2 + 3.0);
    // A group the vehicle does not have is refused, named.
    let e = Parameter::parse("booster3_isp")
        .unwrap()
        .nominal(&doc.value)
        .unwrap_err();
    assert!(e.to_string().contains("no booster group 3"), "{e}");
}

#[test]
fn a_liquid_stage_s_cutoff_is_a_parameter_of_its_condition() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions");
    let doc = MissionDocument::from_file(&root.join("benchmarks/delta3_gto.toml")).unwrap();
    let p = Parameter::parse("stage2_cutoff").unwrap();
    assert_eq!(
        p.key_path(&doc.value).unwrap().to_string(),
        "vehicle.stage[1].engine.cutoff.orbital_energy_j_kg"
    );
    let mut d = doc.clone();
    let value = d.apply(&p, -1.0).unwrap();
    assert!(
        (value - 0.99 * -8_181_086.763_591_523).abs() < 1e-6,
        "{value}"
    );
    d.build().unwrap();
    // A stage without a cutoff is refused, named.
    let e = Parameter::parse("stage1_cutoff")
        .unwrap()
        .nominal(&doc.value)
        .unwrap_err();
    assert!(e.to_string().contains("no engine cutoff"), "{e}");
}
