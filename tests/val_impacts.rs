//! Where the pieces fall: the instantaneous impact point against the closed-form conic, and
//! every dropped body's flown fall against the IIP of its separation state in vacuum.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::frames::{Geodetic, Vector3};
use lv_core::iip::{instantaneous_impact_point, Planet};
use lv_core::impact::{FallRows, FallStatus};
use lv_core::mission::Mission;
use lv_sens::flight_output::falls;
use std::f64::consts::TAU;

mod common;
use common::nominal_with as mission_with;

const MU: f64 = 3.986004418e14;
const R_SPHERE_M: f64 = 6_371_000.0;

/// A sphere of 6371 km with point-mass gravity, turning at `omega_rad_s`.
fn sphere(omega_rad_s: f64) -> Mission {
    let earth = format!(
        "[environment.earth]\nshape = \"sphere\"\nradius_m = {R_SPHERE_M}\nrotation_rad_s = {omega_rad_s:e}\n\n[environment.gravity]"
    );
    mission_with(&[
        ("[environment.gravity]", &earth),
        (
            "model = \"j2\"",
            &format!("model = \"point_mass\"\nmu_m3_s2 = {MU}"),
        ),
    ])
}

/// Distance between two points on the ground, m (the chord, which is the arc to 1e-7 at
/// these distances).
fn ground_distance_m(m: &Mission, a: &Geodetic, b: &Geodetic) -> f64 {
    let flat = |p: &Geodetic| m.shape.geodetic_to_ecef(&Geodetic { alt_m: 0.0, ..*p });
    (flat(a) - flat(b)).norm()
}

#[test]
fn val_the_iip_on_a_sphere_is_the_closed_form_conic() {
    // Over the equator heading east at 100 km, 3 km/s inertial at 20 deg above the
    // horizontal: the arc stays in the equatorial plane, so the impact longitude is the
    // range angle θ = ν1 − ν0 less the planet's turn in the time of flight, where the conic
    // r = p / (1 + e cos ν) meets r = R at cos ν1 = (p/R − 1)/e on its descending branch.
    for omega in [0.0, 7.292115e-5] {
        let m = sphere(omega);
        let r0 = R_SPHERE_M + 100_000.0;
        let (v, gamma) = (3000.0_f64, 20f64.to_radians());
        let r_eci = Vector3::new(r0, 0.0, 0.0);
        let v_eci = Vector3::new(v * gamma.sin(), v * gamma.cos(), 0.0);
        // At t = 0 the frames coincide only up to the epoch's rotation angle: build the
        // ECEF state from the ECI one.
        let (r_ecef, v_ecef) = m.earth_rotation.eci_to_ecef(0.0, &r_eci, &v_eci);
        let iip = instantaneous_impact_point(&Planet::of(&m), 0.0, &r_ecef, &v_ecef).unwrap();

        let h = r0 * v * gamma.cos();
        let p = h * h / MU;
        let energy = 0.5 * v * v - MU / r0;
        let a = -MU / (2.0 * energy);
        let e = (1.0 - p / a).sqrt();
        // ν0 from r0 = p/(1 + e cos ν0), climbing (sin ν0 > 0).
        let nu0 = ((p / r0 - 1.0) / e).acos();
        let nu1 = TAU - ((p / R_SPHERE_M - 1.0) / e).acos();
        let big_e = |nu: f64| 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (0.5 * nu).tan()).atan();
        let mean = |nu: f64| {
            let ee = big_e(nu).rem_euclid(TAU);
            ee - e * ee.sin()
        };
        let tof = (mean(nu1) - mean(nu0)) / (MU / (a * a * a)).sqrt();
        let lon_eci = nu1 - nu0;
        let lon_ecef = lon_eci - m.earth_rotation.angle_rad(tof);
        let wrap = |x: f64| (x + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
        println!(
            "omega {omega:e}: range angle {:.9} deg, tof {tof:.6} s; IIP lon {:.9} deg, tof {:.6} s",
            lon_eci.to_degrees(),
            iip.position.lon_rad.to_degrees(),
            iip.time_of_flight_s
        );
        assert!(
            (iip.time_of_flight_s - tof).abs() < 1e-6,
            "{} vs {tof}",
            iip.time_of_flight_s
        );
        assert!(wrap(iip.position.lon_rad - lon_ecef).abs() < 1e-10);
        assert!(iip.position.lat_rad.abs() < 1e-12);
        // The vis-viva speed there.
        let v_impact = (MU * (2.0 / R_SPHERE_M - 1.0 / a)).sqrt();
        assert!((iip.v_inertial_mps - v_impact).abs() < 1e-6);
    }
}

#[test]
fn val_an_orbit_and_a_state_on_the_ground_have_the_iips_they_should() {
    let m = sphere(0.0);
    // A circular orbit at 300 km: no impact.
    let r = R_SPHERE_M + 300e3;
    let v_circ = (MU / r).sqrt();
    let x = Vector3::new(r, 0.0, 0.0);
    let (r_ecef, v_ecef) = m
        .earth_rotation
        .eci_to_ecef(0.0, &x, &Vector3::new(0.0, v_circ, 0.0));
    assert!(instantaneous_impact_point(&Planet::of(&m), 0.0, &r_ecef, &v_ecef).is_none());
    // On the ground: its own impact point, now.
    let ground = m
        .shape
        .geodetic_to_ecef(&Geodetic::from_degrees(10.0, 20.0, 0.0));
    let iip =
        instantaneous_impact_point(&Planet::of(&m), 0.0, &ground, &(-ground.normalize())).unwrap();
    assert_eq!(iip.time_of_flight_s, 0.0);
    assert!((iip.position.lat_rad.to_degrees() - 10.0).abs() < 1e-9);
}

#[test]
fn val_in_vacuum_every_dropped_body_falls_on_the_iip_of_its_separation() {
    // Minotaur-I over the rotating WGS-84 ellipsoid with point-mass gravity and no air:
    // each stage and the fairing, flown from its separation by the integrator, must come
    // down where the Kepler arc of its separation state meets the ellipsoid.
    let m = mission_with(&[
        (
            "model = \"j2\"",
            &format!("model = \"point_mass\"\nmu_m3_s2 = {MU}"),
        ),
        ("model = \"us1976\"", "model = \"none\""),
    ]);
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let mut names: Vec<&str> = f.dropped.iter().map(|b| b.name.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["fairing", "stage1", "stage2", "stage3"]);
    for fall in falls(&m, &f, FallRows::Ends) {
        let iip = fall.iip_at_separation.expect("a suborbital arc");
        let miss = ground_distance_m(&m, &fall.end, &iip.position);
        let dt = fall.end_t_s - (fall.separation_t_s + iip.time_of_flight_s);
        println!(
            "{}: separated {:.2} s, fell {:.2} s to {:.5}, {:.5} deg; IIP {:.5}, {:.5} deg; {miss:.3e} m, {dt:.3e} s apart",
            fall.body,
            fall.separation_t_s,
            fall.end_t_s - fall.separation_t_s,
            fall.end.lat_rad.to_degrees(),
            fall.end.lon_rad.to_degrees(),
            iip.position.lat_rad.to_degrees(),
            iip.position.lon_rad.to_degrees()
        );
        assert_eq!(fall.status, FallStatus::Impact, "{}", fall.body);
        assert!(miss < 100.0, "{}: {miss} m", fall.body);
        assert!(dt.abs() < 0.1, "{}: {dt} s", fall.body);
    }
}

#[test]
fn val_a_light_body_falls_at_its_terminal_speed_whatever_the_ascent_s_step() {
    // A body of m/(CD S) = 0.1 kg/m² let go at rest 5 km above the ellipsoid, from a mission
    // flown with RK4 at 0.5 s: at sea level its speed relaxes to terminal at a rate
    // 2 g/v_t ≈ 15.5 /s, beyond RK4's stability at that step (|λh| ≤ 2.79), so the fall
    // must choose its own steps. Analytic check: the fall is quasi-steady at the terminal
    // speed v_t(z) = √(2 g(z) β / ρ(z)) (the speed settles in v_t/g ≈ 0.1 s, the density
    // changes over kilometres), so it lands at v_t(0) after ∫ dz / v_t(z), below the drop.
    let beta_kg_m2 = 0.1;
    let h0_m = 5_000.0;
    let mut m = mission_with(&[]);
    m.wind = Default::default();
    m.integrator.method_3dof = lv_core::model::IntegratorMethod::Rk4;
    m.integrator.step_3dof_s = 0.5;
    let drop = Geodetic {
        lat_rad: 42.5_f64.to_radians(),
        lon_rad: 143.5_f64.to_radians(),
        alt_m: h0_m,
    };
    let body = lv_core::flight::DroppedBody {
        name: "feather".to_string(),
        t_s: 100.0,
        r_ecef: m.shape.geodetic_to_ecef(&drop),
        v_ecef: Vector3::zeros(),
        mass_kg: 0.5,
        length_m: 0.1,
        diameter_m: 0.1,
        drag: lv_core::vehicle::DragOnly::Ballistic {
            ballistic_coefficient_kg_m2: beta_kg_m2,
        },
    };
    // g(z) is the apparent gravity of the turning Earth, gravitation less ω × (ω × r).
    let omega = m.earth_rotation.omega_ecef();
    let terminal_mps = |alt_m: f64| {
        let p = Geodetic { alt_m, ..drop };
        let r = m.shape.geodetic_to_ecef(&p);
        let down = m
            .shape
            .dcm_ned_from_ecef(p.lat_rad, p.lon_rad)
            .row(2)
            .transpose();
        let g = m.gravity.acceleration_ecef(&r, &down).unwrap() - omega.cross(&omega.cross(&r));
        let rho = m.atmosphere.state_at(alt_m).unwrap().density_kg_m3;
        (2.0 * g.norm() * beta_kg_m2 / rho).sqrt()
    };
    // ∫ dz / v_t by Simpson's rule on 1 m panels.
    let n = 5_000;
    let dz = h0_m / n as f64;
    let expected_fall_s: f64 = (0..=n)
        .map(|k| {
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w / terminal_mps(k as f64 * dz)
        })
        .sum::<f64>()
        * dz
        / 3.0;
    let mut ends = Vec::new();
    for rows in [FallRows::Ends, FallRows::EveryInterval] {
        let fall = lv_core::impact::fall(&m, &body, rows);
        ends.push((fall.end_t_s, fall.end, fall.end_v_rel_mps));
        let fell_s = fall.end_t_s - body.t_s;
        let drift_m = ground_distance_m(&m, &fall.end, &drop);
        println!(
            "{rows:?}: {:?} after {fell_s:.2} s (quasi-steady {expected_fall_s:.2} s) at \
             {:.5} m/s (terminal {:.5} m/s), {drift_m:.3} m from below the drop, {} rows",
            fall.status,
            fall.end_v_rel_mps,
            terminal_mps(0.0),
            fall.flight.rows.len()
        );
        assert_eq!(fall.status, FallStatus::Impact);
        assert!((fell_s / expected_fall_s - 1.0).abs() < 1e-4, "{fell_s} s");
        assert!(
            (fall.end_v_rel_mps / terminal_mps(0.0) - 1.0).abs() < 1e-4,
            "{} m/s",
            fall.end_v_rel_mps
        );
        assert!(drift_m < 1.0, "{drift_m} m");
    }
    // The rows kept do not change the steps: the same impact, to the bit.
    assert_eq!(ends[0], ends[1]);
}
