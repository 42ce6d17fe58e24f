//! Mission variants (`base = "other.toml"`): a variant is its base with its own tables laid
//! over it, written out as one complete mission, and refused with a reason when its base
//! cannot be used. And a named parameter whose field a file leaves out (the wind's
//! rotation) starts from the value the loader takes for it.

use lv_core::mission::{FileSource, MissionDocument};
use lv_core::params::{NamedParam, Parameter};
use std::path::PathBuf;

fn missions() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("missions")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lvs-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_variant_is_its_base_with_its_tables_laid_over() {
    let base = MissionDocument::from_file(&missions().join("minotaur1_sso.toml")).unwrap();
    let wind = MissionDocument::from_file(&missions().join("minotaur1_sso_wind.toml")).unwrap();
    let (b, w) = (
        base.value.as_table().unwrap(),
        wind.value.as_table().unwrap(),
    );
    assert!(!w.contains_key("base"));
    assert_ne!(b["name"], w["name"]);
    // Untouched tables are the base's, to the last value.
    for key in [
        "launch",
        "target",
        "vehicle",
        "flight",
        "integrator",
        "targeting",
    ] {
        assert_eq!(b[key], w[key], "{key}");
    }
    // Merged tables keep the base's keys beside the variant's.
    let env = w["environment"].as_table().unwrap();
    assert_eq!(env["gravity"], b["environment"]["gravity"]);
    assert!(env.contains_key("wind"));
    let (bd, wd) = (
        b["dispersions"].as_table().unwrap(),
        w["dispersions"].as_table().unwrap(),
    );
    assert_eq!(wd.len(), bd.len() + 4);
    assert!(bd.iter().all(|(k, v)| wd.get(k) == Some(v)));
    let m = wind.build().unwrap();
    assert!(!m.wind.is_calm());
    assert_eq!(m.dispersions.len(), 15);
    // The wind's named parameters are the mission's (and the paper's eleven as always).
    let names: Vec<String> = m.sensitivity.iter().map(|r| r.param.to_string()).collect();
    assert_eq!(names.len(), 16, "{names:?}");
    for p in NamedParam::WIND {
        assert!(names.contains(&p.name()), "{names:?}");
    }
    assert_eq!(base.build().unwrap().sensitivity.len(), 11);
}

#[test]
fn a_variant_written_out_is_one_complete_mission() {
    let wind = MissionDocument::from_file(&missions().join("minotaur1_sso_wind.toml")).unwrap();
    let text = wind.to_toml_text(&[], None).unwrap();
    assert!(!text.contains("base ="), "{text}");
    // The base's comments stay.
    assert!(
        text.contains("# estimated: 0.7 s after stage-1 burnout"),
        "{text}"
    );
    let back: toml::Value = toml::from_str(&text).unwrap();
    assert_eq!(back, wind.value);
    let rebuilt =
        MissionDocument::from_toml_str(&text, "written.toml", FileSource::Directory(missions()))
            .unwrap()
            .build()
            .unwrap();
    assert_eq!(rebuilt, wind.build().unwrap());
}

#[test]
fn a_base_that_cannot_be_used_is_refused_with_its_reason() {
    let dir = temp_dir("variants");
    std::fs::write(dir.join("c.toml"), "name = \"c\"\n").unwrap();
    std::fs::write(dir.join("b.toml"), "base = \"c.toml\"\nname = \"b\"\n").unwrap();
    for (text, reason) in [
        ("base = \"../c.toml\"\n", "in the same folder"),
        ("base = 3\n", "in the same folder"),
        ("base = \"missing.toml\"\n", "cannot read"),
        ("base = \"b.toml\"\n", "one level only"),
    ] {
        let e = MissionDocument::from_toml_str(text, "a.toml", FileSource::Directory(dir.clone()))
            .unwrap_err();
        assert_eq!(e.key_path, "base", "{text}");
        assert!(e.reason.contains(reason), "{text}: {}", e.reason);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_named_parameter_whose_field_is_left_out_starts_from_the_loaders_value() {
    let mut doc = MissionDocument::from_file(&missions().join("nesc/atmos_07.toml")).unwrap();
    let turn = Parameter::Named(NamedParam::WindAzimuth);
    assert_eq!(turn.nominal(&doc.value).unwrap(), 0.0);
    assert_eq!(doc.apply(&turn, 90.0).unwrap(), 90.0);
    let m = doc.build().unwrap();
    // The wind toward the east, turned by 90°, blows toward the south.
    let v = m.wind.velocity_ned_mps(1000.0);
    assert!(
        (v - nalgebra::Vector3::new(-6.096, 0.0, 0.0)).norm() < 1e-12,
        "{v}"
    );
    let text = doc.to_toml_text(&[], None).unwrap();
    assert!(text.contains("rotation_deg = 90.0"), "{text}");
    // A mission without a wind has no such field.
    let calm = MissionDocument::default_mission().unwrap();
    assert!(turn.nominal(&calm.value).is_err());
}
