//! The Minotaur-I reference mission flown by lvs against the paper's target (Section 3):
//! a 741.3 km circular orbit (mean altitude, above the equatorial radius), 7482.2 m/s, flight-path angle 0, inclination 98.3°. The paper's own tool
//! reached 741.5 km, 7496 m/s and 0.015° (its Table 3).

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions, FlightStatus};
use lv_core::mission::Mission;

mod common;

fn nominal(dof: Dof) -> (Mission, Flight) {
    let m = Mission::default_mission().unwrap();
    let f = fly(&m, FlightOptions { dof });
    (m, f)
}

#[test]
fn val_nominal_6dof_reaches_the_target_orbit() {
    let (m, f) = nominal(Dof::Six);
    assert_eq!(f.status, FlightStatus::Orbit);
    let i = f.insertion.as_ref().unwrap();
    let t = m.target.unwrap();
    println!(
        "6DOF insertion: {:.3} km, {:.2} m/s, gamma {:.4} deg, i {:.4} deg",
        i.alt_geodetic_m / 1e3,
        i.v_inertial_mps,
        i.gamma_inertial_rad.to_degrees(),
        i.elements.inclination_rad.to_degrees()
    );
    // The target's altitude is the orbit's (above the equatorial radius).
    assert!(
        (i.elements.mean_altitude_m() - t.mean_altitude_m).abs() < 1_000.0,
        "mean altitude {}",
        i.elements.mean_altitude_m()
    );
    assert!(
        (i.v_inertial_mps - t.velocity_mps).abs() < 15.0,
        "velocity {}",
        i.v_inertial_mps
    );
    assert!(i.gamma_inertial_rad.to_degrees().abs() < 0.1);
    assert!(
        (i.elements.inclination_rad - t.inclination_rad)
            .to_degrees()
            .abs()
            < 0.1
    );
    // Every stage separated after burning out, and the timeline is in order.
    assert!(f.events.iter().all(|e| !e.name().contains("unburnt")));
    assert!(f.events.windows(2).all(|w| w[0].t_s <= w[1].t_s));
}

#[test]
fn val_3dof_and_6dof_nominal_trajectories_agree() {
    // Same flight plan, the 3DOF model flying the commanded attitude exactly: the 6DOF
    // autopilot's tracking lag and nozzle deflections cost a little; stated tolerance
    // 15 km and 40 m/s at insertion, 0.5 km and 10 m/s at stage-1 burnout.
    let (_, f3) = nominal(Dof::Three);
    let (_, f6) = nominal(Dof::Six);
    let at = |f: &Flight, name: &str| f.events.iter().find(|e| e.name() == name).unwrap().clone();
    let (b3, b6) = (at(&f3, "stage1_burnout"), at(&f6, "stage1_burnout"));
    assert!(
        (b3.alt_geodetic_m - b6.alt_geodetic_m).abs() < 500.0,
        "{} vs {}",
        b3.alt_geodetic_m,
        b6.alt_geodetic_m
    );
    assert!((b3.v_inertial_mps - b6.v_inertial_mps).abs() < 10.0);
    let (i3, i6) = (f3.insertion.unwrap(), f6.insertion.unwrap());
    println!(
        "3DOF - 6DOF at insertion: {:.2} km, {:.1} m/s",
        (i3.alt_geodetic_m - i6.alt_geodetic_m) / 1e3,
        i3.v_inertial_mps - i6.v_inertial_mps
    );
    assert!((i3.alt_geodetic_m - i6.alt_geodetic_m).abs() < 15_000.0);
    assert!((i3.v_inertial_mps - i6.v_inertial_mps).abs() < 40.0);
}

#[test]
fn val_rk4_and_the_adaptive_method_agree_on_insertion() {
    // The paper's fixed-step RK4 (0.0625 s powered, 0.5 s coast) against Dormand–Prince 5(4)
    // in every regime with error control at rtol 1e-9: the bound is 100 m in
    // insertion altitude.
    let adaptive = common::nominal_with(&[
        ("coast_method = \"rk4\" #", "coast_method = \"adaptive\" #"),
        (
            "relative_tolerance_6dof = 2e-6",
            "relative_tolerance_6dof = 1e-9",
        ),
    ]);
    let rk4 = common::nominal_with(&[("method = \"adaptive\"  #", "method = \"rk4\"  #")]);
    use lv_core::model::IntegratorMethod::{Adaptive, Rk4};
    let (a, r) = (&adaptive.integrator, &rk4.integrator);
    assert_eq!((a.method, a.coast_method), (Adaptive, Adaptive));
    assert_eq!((r.method, r.coast_method, r.step_s), (Rk4, Rk4, 0.0625));
    let fa = fly(&adaptive, FlightOptions { dof: Dof::Six });
    let fr = fly(&rk4, FlightOptions { dof: Dof::Six });
    let (ia, ir) = (fa.insertion.unwrap(), fr.insertion.unwrap());
    println!(
        "RK4 - adaptive at insertion: {:.1} m, {:.3} m/s",
        ir.alt_geodetic_m - ia.alt_geodetic_m,
        ir.v_inertial_mps - ia.v_inertial_mps
    );
    assert!((ir.alt_geodetic_m - ia.alt_geodetic_m).abs() < 100.0);
    assert!((ir.v_inertial_mps - ia.v_inertial_mps).abs() < 0.5);
}

#[test]
fn the_variable_mass_terms_change_the_nominal_little() {
    // Jet damping and dJ/dt (an option, off in the paper's Eq. 2) damp the attitude motion;
    // on this slowly turning ascent they move insertion by well under a kilometre.
    let text = format!(
        "{}\n[dynamics]\nvariable_mass_terms = true\n",
        lv_core::mission::DEFAULT_MISSION_TOML
    );
    let m = lv_core::mission::Mission::from_toml_str(
        &text,
        "vm.toml",
        lv_core::mission::FileSource::Embedded,
    )
    .unwrap();
    assert!(m.variable_mass_terms.jet_damping);
    assert_eq!(m.variable_mass_terms.inertia_rate_factor, 1.0);
    let with = fly(&m, FlightOptions { dof: Dof::Six }).insertion.unwrap();
    let (_, f) = nominal(Dof::Six);
    let without = f.insertion.unwrap();
    println!(
        "variable-mass terms: {:.1} m, {:.3} m/s",
        with.alt_geodetic_m - without.alt_geodetic_m,
        with.v_inertial_mps - without.v_inertial_mps
    );
    assert!((with.alt_geodetic_m - without.alt_geodetic_m).abs() < 1_000.0);
    assert!((with.v_inertial_mps - without.v_inertial_mps).abs() < 5.0);
}
