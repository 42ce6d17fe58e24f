//! The speed-comparison mission (missions/bench/one_stage_1000s.toml, OpenTsiolkovsky's
//! sample_01) flies as the sample describes: 15 kN vacuum thrust less p·A_e for 120 s at a
//! flow of T_vac/(Isp g0), then its 82.26 kg body coasts to 1000 s with the sample's
//! ballistic coefficient (the stage's `aero_power_off`).

use lv_core::dynamics::Dof;
use lv_core::environment::AtmosphereModel;
use lv_core::flight::{fly, FlightOptions, FlightStatus};
use lv_core::frames::Vector3;
use lv_core::mission::Mission;
use std::path::Path;

#[test]
fn the_bench_mission_flies_as_the_sample_describes() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/bench/one_stage_1000s.toml");
    let m = Mission::from_file(&path).unwrap();
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    // Its one stage's burnout is the insertion (suborbital), and the flight coasts on to
    // the file's end time.
    assert_eq!(f.status, FlightStatus::Suborbital);
    assert_eq!(f.rows.last().unwrap().t_s, 1000.0);
    let names: Vec<String> = f.events.iter().map(|e| e.name()).collect();
    assert!(names.contains(&"stage1_burnout".to_string()), "{names:?}");
    let burnout = f
        .events
        .iter()
        .find(|e| e.name() == "stage1_burnout")
        .unwrap();
    assert_eq!(burnout.t_s, 120.0);
    // The file's propellant, 917.7446 kg, is the sample's 15 kN/(Isp g0) x 120 s to 0.1 g.
    let flow_kg_s = 917.7446_f64 / 120.0;
    let thrust_vac_n = flow_kg_s * 200.0 * 9.806_65;
    assert!((thrust_vac_n - 15_000.0).abs() < 1e-3);
    let a_exit_m2 = 5.0 * std::f64::consts::PI / 4.0 * 0.1_f64.powi(2);
    for r in f.rows.iter().filter(|r| r.t_s > 0.0 && r.t_s < 120.0) {
        let d = &r.diagnostics;
        assert!(
            (d.mass.mass_kg - (1000.0 - flow_kg_s * r.t_s)).abs() < 1e-9,
            "{}",
            r.t_s
        );
        let p_pa = AtmosphereModel::UsStandard1976
            .state_at(d.alt_geodetic_m)
            .unwrap()
            .pressure_pa;
        assert!(
            (d.thrust_n - (thrust_vac_n - p_pa * a_exit_m2)).abs() < 1e-6,
            "{}",
            r.t_s
        );
    }
    // After burnout the body coasts without thrust, its drag that of m/(CD S) = 100 kg/m²:
    // a deceleration of q̄/100 along the air-relative velocity. The burn's table gave
    // CA = 0.2 on the 0.196 m² section instead: 25.5 times as much at 82.26 kg.
    let mut in_air = 0;
    for r in f.rows.iter().filter(|r| r.t_s > 120.0) {
        let d = &r.diagnostics;
        assert!((d.mass.mass_kg - 82.2554).abs() < 1e-9);
        assert_eq!(d.thrust_n, 0.0);
        if d.qbar_pa > 1.0 {
            in_air += 1;
            let drag_mps2 = d.qbar_pa / 100.0;
            assert!(
                (d.specific_force_body - Vector3::new(-drag_mps2, 0.0, 0.0)).norm()
                    < 1e-9 * drag_mps2,
                "{}: {:?} against {drag_mps2}",
                r.t_s,
                d.specific_force_body
            );
        }
    }
    assert!(in_air > 100, "{in_air} rows of the coast in the air");
    // One stage: nothing is dropped, so nothing falls.
    assert!(f.dropped.is_empty());
}

/// Two thirds of its steps end above the air, where a step's checks skip the angles and
/// the Mach number: no row may be made from such an end.
#[test]
fn every_row_above_the_air_has_its_angles_and_mach_number() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/bench/one_stage_1000s.toml");
    let m = Mission::from_file(&path).unwrap();
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let above = f
        .rows
        .iter()
        .filter(|r| r.diagnostics.qbar_pa <= 1e-3)
        .count();
    assert!(above > f.rows.len() / 2, "{above} of {} rows", f.rows.len());
    for r in &f.rows {
        let d = &r.diagnostics;
        assert!(d.row_ready, "t = {} s", r.t_s);
        let quantities = [
            d.mach,
            d.alpha_rad,
            d.beta_rad,
            d.q_body_from_ecef.w,
            r.euler_ned.pitch_rad,
        ];
        assert!(
            quantities.iter().all(|v| v.is_finite()),
            "t = {} s: {quantities:?}",
            r.t_s
        );
    }
}

#[test]
fn power_off_aero_without_the_power_on_aero_is_refused_by_its_key() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/bench/one_stage_1000s.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("aero = "))
        .expect("the stage's aero line");
    let e = Mission::from_toml_str(
        &text.replace(line, ""),
        "no_aero.toml",
        lv_core::mission::FileSource::Embedded,
    )
    .unwrap_err();
    assert_eq!(e.key_path, "vehicle.stage[0].aero_power_off", "{e}");
}

#[test]
fn a_power_off_table_moves_with_the_mission_written_elsewhere() {
    // The one-stage file with its coast given as a table: written into another folder
    // (as `lvs target` and Python's Mission.to_toml do), the power-off table's path is
    // rewritten with the others, so the moved mission still builds and flies the same.
    let bench = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/bench");
    let text = std::fs::read_to_string(bench.join("one_stage_1000s.toml")).unwrap();
    let off = "aero_power_off = { ballistic_coefficient_kg_m2 = 100.0 }";
    assert!(text.contains(off));
    let text = text.replace(
        off,
        "aero_power_off = { table_csv = \"aero_burn.csv\", reference_area_m2 = 0.19634954084936207, reference_length_m = 0.5, moment_reference_x_m = 2.5 }",
    );
    let doc = lv_core::mission::MissionDocument::from_toml_str(
        &text,
        "power_off_table.toml",
        lv_core::mission::FileSource::Directory(bench.clone()),
    )
    .unwrap();
    let elsewhere = std::env::temp_dir().join(format!("lvs_power_off_{}", std::process::id()));
    std::fs::create_dir_all(&elsewhere).unwrap();
    let (moved, tables) = doc.relocated(&elsewhere).unwrap();
    assert!(
        tables.is_empty(),
        "tables on disk are referred to, not copied"
    );
    let (here, there) = (doc.build().unwrap(), moved.build());
    std::fs::remove_dir_all(&elsewhere).unwrap();
    let there = there.unwrap();
    assert!(there.vehicle.stages[0].aero_power_off.is_some());
    assert_eq!(
        here.vehicle.stages[0].aero_power_off,
        there.vehicle.stages[0].aero_power_off
    );
}
