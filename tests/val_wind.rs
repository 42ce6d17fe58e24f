//! Wind against analytic results, on NESC case 7's sphere (CD = 0.1, drag along the
//! air-relative velocity) in its steady 6.096 m/s wind toward the east, with gravity and the
//! Earth's rotation taken out so that only the air acts:
//!
//! - a body moving with the air feels no aerodynamic force (and afterwards only the drag of
//!   the air it slowly leaves as the local east turns under its straight path);
//! - a body at rest in the wind is carried along by quadratic drag alone,
//!   du/dt = −k |u| u with u its velocity relative to the air and k = ρ S CD / (2 m): from
//!   u(0) = −W, u(t) = −W / (1 + k W t), so its drift speed W + u approaches W at that rate.
//!
//! Every row's wind columns are the wind model's at the row's altitude. And the case itself
//! needs the drag along the air-relative velocity: with the same table in stability axes
//! (drag in the body's x–z plane, blind to sideslip) the sphere ends 0.87 m/s short of the
//! reference tools' eastward drift.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::{FileSource, Mission, MissionDocument};
use std::path::PathBuf;

const WIND_EAST_MPS: f64 = 6.096;

fn nesc_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("missions/nesc")
}

/// Case 7 with the given replacements, no gravity and a non-rotating Earth.
fn sphere(replacements: &[(&str, &str)]) -> Mission {
    let mut text = std::fs::read_to_string(nesc_dir().join("atmos_07.toml")).unwrap();
    for (from, to) in replacements {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    let mut m =
        MissionDocument::from_toml_str(&text, "atmos_07.toml", FileSource::Directory(nesc_dir()))
            .unwrap()
            .build()
            .unwrap();
    m.gravity = lv_core::environment::GravityModel::None;
    m.earth_rotation.omega_rad_s = 0.0;
    m
}

fn east_mps(f: &Flight, k: usize) -> f64 {
    let r = &f.rows[k];
    (r.diagnostics.dcm_ned_from_ecef * r.state.v_ecef).y
}

fn wind_columns_are_the_models(m: &Mission, f: &Flight) {
    for r in &f.rows {
        assert_eq!(
            r.diagnostics.wind_ned_mps,
            m.wind.velocity_ned_mps(r.diagnostics.alt_geodetic_m),
            "t = {}",
            r.t_s
        );
    }
}

#[test]
fn val_a_body_moving_with_the_air_feels_no_aerodynamic_force() {
    let m = sphere(&[(
        "velocity_ned_mps = [0.0, 0.0, 0.0]",
        "velocity_ned_mps = [0.0, 6.096, 0.0]",
    )]);
    let f = fly(&m, FlightOptions { dof: Dof::Six });
    assert_eq!(f.status.name(), "ended", "{:?}", f.status);
    assert_eq!(f.rows.len(), 301);
    let d = &f.rows[0].diagnostics;
    assert!(d.airspeed_mps < 1e-12, "{}", d.airspeed_mps);
    assert!(d.qbar_pa < 1e-24, "{}", d.qbar_pa);
    assert!(
        d.specific_force_body.norm() < 1e-24,
        "{}",
        d.specific_force_body
    );
    // Then the body, carried straight on in ECEF, leaves the air only as the local east it
    // started along turns under it, by x/R after x metres: its dynamic pressure stays below
    // 1e-7 Pa, and so below the 1 mPa under which the dynamics skip the aerodynamic force.
    let r_earth_m = 6.378e6;
    for (k, r) in f.rows.iter().enumerate() {
        let d = &r.diagnostics;
        let turned = WIND_EAST_MPS * (WIND_EAST_MPS * r.t_s / r_earth_m);
        assert!(
            d.airspeed_mps <= 1.01 * turned + 1e-12,
            "t = {}: {}",
            r.t_s,
            d.airspeed_mps
        );
        assert!(d.qbar_pa < 1e-7, "t = {}: {}", r.t_s, d.qbar_pa);
        assert_eq!(d.specific_force_body.norm(), 0.0, "t = {}", r.t_s);
        assert!((east_mps(&f, k) - WIND_EAST_MPS).abs() < 1e-6);
    }
    wind_columns_are_the_models(&m, &f);
}

#[test]
fn val_a_body_released_in_a_steady_wind_drifts_toward_the_wind_speed_at_the_drag_rate() {
    // A body 100 times lighter than the case's (same shape), so that k W t reaches 0.5 in
    // the 30 s.
    let m = sphere(&[
        (
            "gross_mass_kg = 14.5939029372",
            "gross_mass_kg = 0.145939029372",
        ),
        (
            "ixx_kg_m2 = 4.880944614, iyy_kg_m2 = 4.880944614, izz_kg_m2 = 4.880944614",
            "ixx_kg_m2 = 0.04880944614, iyy_kg_m2 = 0.04880944614, izz_kg_m2 = 0.04880944614",
        ),
    ]);
    let f = fly(&m, FlightOptions { dof: Dof::Six });
    assert_eq!(f.status.name(), "ended", "{:?}", f.status);
    let rho = m.atmosphere.state_at(9144.0).unwrap().density_kg_m3;
    let k = rho * 0.01824146545 * 0.1 / (2.0 * 0.145939029372);
    let w = WIND_EAST_MPS;
    let mut last = 0.0;
    for (i, r) in f.rows.iter().enumerate() {
        let analytic = w - w / (1.0 + k * w * r.t_s);
        let flown = east_mps(&f, i);
        // The body climbs by x²/(2R) as it drifts straight in ECEF (under 1 mm here) and
        // its NED frame turns by x/R: both below 1e-5 of the speed.
        assert!(
            (flown - analytic).abs() < 1e-5 * w,
            "t = {}: {flown} flown, {analytic} analytic",
            r.t_s
        );
        assert!(flown >= last && flown < w, "t = {}: {flown}", r.t_s);
        last = flown;
    }
    let end = f.rows.last().unwrap();
    assert_eq!(end.t_s, 30.0);
    assert!(k * w * end.t_s > 0.5, "k W t = {}", k * w * end.t_s);
    wind_columns_are_the_models(&m, &f);
}

#[test]
fn val_case_7_needs_the_drag_along_the_air_relative_velocity() {
    let reference = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/nesc/atmos_07/sim_04.csv"),
    )
    .unwrap();
    let last = reference.lines().last().unwrap();
    let header = reference.lines().find(|l| l.starts_with("t_s")).unwrap();
    let at = |name: &str| -> f64 {
        let k = header.split(',').position(|c| c == name).unwrap();
        last.split(',').nth(k).unwrap().parse().unwrap()
    };
    assert_eq!(at("t_s"), 30.0);
    let east_30_s = |table: &str| {
        let dir = std::env::temp_dir().join(format!(
            "lvs-wind-axes-{}-{}",
            std::process::id(),
            table.len()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("atmos_07_aero.csv"), table).unwrap();
        let text = std::fs::read_to_string(nesc_dir().join("atmos_07.toml")).unwrap();
        let m = MissionDocument::from_toml_str(
            &text,
            "atmos_07.toml",
            FileSource::Directory(dir.clone()),
        )
        .unwrap()
        .build()
        .unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let f = fly(&m, FlightOptions { dof: Dof::Six });
        assert_eq!(f.rows.last().unwrap().t_s, 30.0);
        east_mps(&f, f.rows.len() - 1)
    };
    let wind_axes = std::fs::read_to_string(nesc_dir().join("atmos_07_aero.csv")).unwrap();
    let stability_axes = wind_axes.replace("cd,c_side,c_lift", "cd,cy,c_lift");
    assert_ne!(wind_axes, stability_axes);
    let reference_east = at("v_east_mps");
    assert!((east_30_s(&wind_axes) - reference_east).abs() < 1e-4);
    let miss = reference_east - east_30_s(&stability_axes);
    assert!((0.8..0.95).contains(&miss), "{miss}");
}
