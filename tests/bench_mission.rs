//! The speed-comparison mission (missions/bench/one_stage_1000s.toml, OpenTsiolkovsky's
//! sample_01) flies as the sample describes: 15 kN vacuum thrust less p·A_e for 120 s at a
//! flow of T_vac/(Isp g0), the body dropped to its 82.25 kg at burnout, then a coast to
//! 1000 s.

use lv_core::dynamics::Dof;
use lv_core::environment::AtmosphereModel;
use lv_core::flight::{fly, FlightOptions, FlightStatus};
use lv_core::mission::Mission;
use std::path::Path;

#[test]
fn the_bench_mission_flies_as_the_sample_describes() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/bench/one_stage_1000s.toml");
    let m = Mission::from_file(&path).unwrap();
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    assert_eq!(f.status, FlightStatus::Ended);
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
    // After burnout only the body coasts, without thrust.
    for r in f.rows.iter().filter(|r| r.t_s > 120.0) {
        assert!((r.diagnostics.mass.mass_kg - 82.2544).abs() < 1e-9);
        assert_eq!(r.diagnostics.thrust_n, 0.0);
    }
}
