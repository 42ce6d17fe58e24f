//! The planet models of `[environment.earth]`, `[environment.gravity]` and
//! `[environment.atmosphere]` against closed-form results: a circular orbit's period on a
//! sphere, the parabola over a flat Earth, a sphere's NED frame, the exponential
//! atmosphere in a flight's rows, the Coriolis deflection of a dropped body; and the
//! drag-only bodies (no table) falling at the closed-form speed.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions, FlightStatus};
use lv_core::frames::{Geodetic, Matrix3, PlanetShape, Vector3};
use lv_core::mission::{FileSource, Mission};
use std::f64::consts::TAU;

const MU_M3_S2: f64 = 3.986_004_418e14;
const SPHERE_RADIUS_M: f64 = 6_371_000.0;
const G_MPS2: f64 = 9.806_65;

/// A body without motor or aerodynamics (the NESC brick) starting in the air at
/// (`lat_deg`, 0°, `alt_m`) with `v_ned_mps`, over the planet the `environment` TOML
/// describes, flown to `end_s` or to impact.
fn drop_mission(
    environment: &str,
    lat_deg: f64,
    alt_m: f64,
    v_ned_mps: [f64; 3],
    end_s: f64,
) -> Mission {
    drop_mission_with(environment, lat_deg, alt_m, v_ned_mps, end_s, "")
}

/// [`drop_mission`] with more keys of the stage (`stage_keys`, TOML after its mass model).
fn drop_mission_with(
    environment: &str,
    lat_deg: f64,
    alt_m: f64,
    v_ned_mps: [f64; 3],
    end_s: f64,
    stage_keys: &str,
) -> Mission {
    let text = format!(
        r#"name = "planet check"
[launch]
latitude_deg = {lat_deg}
longitude_deg = 0.0
altitude_m = {alt_m}
epoch_utc = "2015-01-01T00:00:00Z"

{environment}

[initial_state]
velocity_ned_mps = [{}, {}, {}]
yaw_deg = 0.0
pitch_deg = 0.0
roll_deg = 0.0
body_rate_deg_s = [0.0, 0.0, 0.0]
body_rate_relative_to = "ned"

[[vehicle.stage]]
name = "brick"
length_m = 0.2032
diameter_m = 0.1016
gross_mass_kg = 2.267961895
mass_model = {{ model = "rigid", x_cg_m = 0.1016, ixx_kg_m2 = 0.0025682174741, iyy_kg_m2 = 0.0084210110376, izz_kg_m2 = 0.0097546559392 }}
{stage_keys}

[flight]
end_time_s = {end_s}

[integrator]
method = "rk4"
method_3dof = "rk4"
step_s = 0.01
step_3dof_s = 0.01
coast_step_s = 0.01
max_time_s = {end_s}

[output]
interval_s = 1.0
"#,
        v_ned_mps[0], v_ned_mps[1], v_ned_mps[2]
    );
    Mission::from_toml_str(&text, "planet.toml", FileSource::Embedded).unwrap()
}

fn fly3(m: &Mission) -> Flight {
    fly(m, FlightOptions { dof: Dof::Three })
}

#[test]
fn val_a_circular_orbit_on_a_sphere_returns_after_its_period() {
    // Inverse-square gravity, no air, no rotation: a body at 400 km moving east at the
    // circular speed √(μ/r) comes back to its start after 2π √(r³/μ) and its radius never
    // changes.
    let alt_m = 400e3;
    let r = SPHERE_RADIUS_M + alt_m;
    let v_c = (MU_M3_S2 / r).sqrt();
    let period_s = TAU * (r.powi(3) / MU_M3_S2).sqrt();
    let env = format!(
        "[environment.earth]\nshape = \"sphere\"\nradius_m = {SPHERE_RADIUS_M}\nrotation_rad_s = 0.0\n\
         [environment.gravity]\nmodel = \"point_mass\"\nmu_m3_s2 = {MU_M3_S2}\n\
         [environment.atmosphere]\nmodel = \"none\""
    );
    let m = drop_mission(&env, 0.0, alt_m, [0.0, v_c, 0.0], period_s);
    let f = fly3(&m);
    assert_eq!(f.status, FlightStatus::Ended);
    let first = &f.rows[0];
    let last = f.rows.last().unwrap();
    assert!((last.t_s - period_s).abs() < 1e-9);
    let miss_m = (last.state.r_ecef - first.state.r_ecef).norm();
    println!("after one period: {miss_m:.2e} m from the start");
    // 555,000 steps of a 6.8e6 m radius: rounding alone accumulates to ~1e-3 m.
    assert!(
        miss_m < 2e-3,
        "missed the start by {miss_m} m after one period"
    );
    let worst_alt_m = f
        .rows
        .iter()
        .map(|row| (row.geodetic.alt_m - alt_m).abs())
        .fold(0.0, f64::max);
    println!("altitude within {worst_alt_m:.2e} m");
    assert!(worst_alt_m < 1e-5, "altitude wandered by {worst_alt_m} m");
    // Half a period later it is over the antimeridian, on the equator.
    let half = f
        .rows
        .iter()
        .min_by(|a, b| {
            (a.t_s - period_s / 2.0)
                .abs()
                .total_cmp(&(b.t_s - period_s / 2.0).abs())
        })
        .unwrap();
    let lon_expected = TAU * half.t_s / period_s;
    let dlon = (half.geodetic.lon_rad.rem_euclid(TAU) - lon_expected).abs();
    assert!(dlon < 1e-9, "longitude off by {dlon} rad");
    assert!(half.geodetic.lat_rad.abs() < 1e-12);
}

#[test]
fn val_ballistic_flight_over_a_flat_earth_is_the_parabola() {
    // Uniform gravity, vacuum, a plane: x = v_N t, y = v_E t, h = h0 − v_D t − g t²/2,
    // down to the impact at h = 0.
    let (h0, v): (f64, [f64; 3]) = (1000.0, [120.0, -45.0, -200.0]);
    let env = "[environment.earth]\nshape = \"flat\"\n\
               [environment.gravity]\nmodel = \"uniform\"\n\
               [environment.atmosphere]\nmodel = \"none\"";
    let lat_deg = 10.0;
    let m = drop_mission(env, lat_deg, h0, v, 200.0);
    assert_eq!(m.earth_rotation.omega_rad_s, 0.0);
    let f = fly3(&m);
    assert_eq!(f.status, FlightStatus::Impact);
    let north0 = 6_378_137.0 * lat_deg.to_radians();
    for row in &f.rows {
        let t = row.t_s;
        let expected = Vector3::new(
            h0 - v[2] * t - 0.5 * G_MPS2 * t * t,
            v[1] * t,
            north0 + v[0] * t,
        );
        let err = (row.state.r_ecef - expected).norm();
        assert!(err < 1e-6 * (1.0 + t * t), "t = {t}: off by {err} m");
        assert!((row.geodetic.alt_m - expected.x).abs() < 1e-6 * (1.0 + t * t));
        // The NED frame of a plane does not turn: the velocity's NED components are the
        // parabola's rates.
        let v_ned = row.diagnostics.dcm_ned_from_ecef * row.state.v_ecef;
        let v_expected = Vector3::new(v[0], v[1], v[2] + G_MPS2 * t);
        assert!((v_ned - v_expected).norm() < 1e-9 * (1.0 + t), "t = {t}");
    }
    let t_impact = (-v[2] + (v[2] * v[2] + 2.0 * G_MPS2 * h0).sqrt()) / G_MPS2;
    let last = f.rows.last().unwrap();
    assert!(
        (last.t_s - t_impact).abs() < 1e-6,
        "impact at {} s, the parabola's at {t_impact} s",
        last.t_s
    );
    assert!(last.geodetic.alt_m.abs() < 1e-4);
    assert!(f.insertion.is_none(), "a plane has no orbit to insert into");
}

#[test]
fn val_a_non_rotating_spheres_ned_frame_is_its_radial_frame() {
    // On a sphere, down is −r̂, east is ẑ × r̂ normalized and north completes the triad;
    // the height is |r| − R and the latitude geocentric.
    let shape = PlanetShape::Sphere {
        radius_m: SPHERE_RADIUS_M,
    };
    for (lat, lon, alt) in [
        (34.6, -120.6, 0.0),
        (-62.0, 75.0, 11_800.0),
        (0.0, 179.0, 4e5),
    ] {
        let p = Geodetic::from_degrees(lat, lon, alt);
        let r = shape.geodetic_to_ecef(&p);
        let down = -r.normalize();
        let east = Vector3::z().cross(&r).normalize();
        let north = east.cross(&down);
        let expected = Matrix3::from_rows(&[north.transpose(), east.transpose(), down.transpose()]);
        let (alt_m, c) = shape.altitude_and_ned(&r);
        assert!((c - expected).norm() < 1e-14, "{p:?}");
        assert!((alt_m - (r.norm() - SPHERE_RADIUS_M)).abs() < 1e-9);
        let g = shape.ecef_to_geodetic(&r);
        assert!((g.lat_rad - (r.z / r.norm()).asin()).abs() < 1e-13);
        // The transport rate is the turning of that frame along a path (central
        // differences of the frame along the straight-line motion).
        let v_ned = Vector3::new(1400.0, 900.0, -300.0);
        let v_ecef = c.transpose() * v_ned;
        let frame_at = |dt: f64| shape.altitude_and_ned(&(r + v_ecef * dt)).1;
        let h = 1e-3;
        let c_dot = (frame_at(h) - frame_at(-h)) / (2.0 * h);
        let skew: Matrix3 = -(c_dot * c.transpose());
        let numeric = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
        let analytic = shape.transport_rate_ned_rad_s(&p, &v_ned);
        assert!(
            (numeric - analytic).norm() < 1e-9 * analytic.norm(),
            "{numeric:?} vs {analytic:?}"
        );
    }
    // Released at rest over a sphere that does not turn, a body falls along its radius.
    let env = format!(
        "[environment.earth]\nshape = \"sphere\"\nradius_m = {SPHERE_RADIUS_M}\nrotation_rad_s = 0.0\n\
         [environment.gravity]\nmodel = \"point_mass\"\n\
         [environment.atmosphere]\nmodel = \"none\""
    );
    let f = fly3(&drop_mission(&env, 45.0, 2000.0, [0.0, 0.0, 0.0], 100.0));
    assert_eq!(f.status, FlightStatus::Impact);
    let last = f.rows.last().unwrap();
    assert!((last.geodetic.lat_rad - 45f64.to_radians()).abs() < 1e-15);
    assert!(last.geodetic.lon_rad.abs() < 1e-15);
}

#[test]
fn val_the_exponential_atmosphere_sets_each_rows_dynamic_pressure_and_mach() {
    // A body thrown up through ρ = ρ0 e^(−h/H): every row's q̄ is ½ ρ0 e^(−h/H) V² and its
    // Mach number V/√(γ p0/ρ0), at the row's own altitude and airspeed.
    let (rho0, scale_height_m, p0): (f64, f64, f64) = (1.225, 7200.0, 101_325.0);
    let env = format!(
        "[environment.earth]\nshape = \"flat\"\n\
         [environment.gravity]\nmodel = \"uniform\"\n\
         [environment.atmosphere]\nmodel = \"exponential\"\ndensity_sea_level_kg_m3 = {rho0}\nscale_height_m = {scale_height_m}"
    );
    let f = fly3(&drop_mission(&env, 0.0, 100.0, [300.0, 0.0, -900.0], 400.0));
    assert_eq!(f.status, FlightStatus::Impact);
    let sound_mps = (1.4 * p0 / rho0).sqrt();
    for row in &f.rows {
        let d = &row.diagnostics;
        let rho = rho0 * (-row.geodetic.alt_m / scale_height_m).exp();
        let v = row.state.v_ecef.norm();
        assert!((d.airspeed_mps - v).abs() < 1e-9);
        let q = 0.5 * rho * v * v;
        assert!(
            (d.qbar_pa - q).abs() <= 1e-12 * q.max(1.0),
            "t = {}",
            row.t_s
        );
        assert!((d.mach - v / sound_mps).abs() < 1e-12, "t = {}", row.t_s);
    }
}

#[test]
fn val_a_dropped_body_lands_east_by_the_coriolis_deflection() {
    // Dropped from rest relative to a turning sphere in uniform gravity and vacuum, a body
    // lands east of the point below it by (1/3) ω g t³ cos φ (the textbook result, first
    // order in ω; g the effective gravity along the fall, t the fall time). To the next
    // order the centrifugal acceleration's horizontal part, ω² R sin φ cos φ toward the
    // equator, gives a velocity whose Coriolis force adds −(1/3) ω³ R sin²φ cos φ t³ (0.26 %
    // at 60°), so the closed form checked is (1/3) ω t³ cos φ (g − ω² R sin²φ). Over a
    // sphere that does not turn the body lands straight below. The closed form is a flat
    // Earth's: the curvature of the fall adds terms of order h/R (3e-4 here), its
    // tolerance.
    let omega = 7.292_115e-5;
    let h0 = 2000.0;
    for lat_deg in [0.0, 45.0, -60.0] {
        let lat = f64::to_radians(lat_deg);
        let env = |w: f64| {
            format!(
                "[environment.earth]\nshape = \"sphere\"\nradius_m = {SPHERE_RADIUS_M}\nrotation_rad_s = {w}\n\
                 [environment.gravity]\nmodel = \"uniform\"\n\
                 [environment.atmosphere]\nmodel = \"none\""
            )
        };
        let east_m = |f: &Flight| {
            let last = f.rows.last().unwrap();
            last.geodetic.lon_rad * SPHERE_RADIUS_M * last.geodetic.lat_rad.cos()
        };
        let still = fly3(&drop_mission(&env(0.0), lat_deg, h0, [0.0; 3], 100.0));
        assert_eq!(still.status, FlightStatus::Impact);
        assert!(east_m(&still).abs() < 1e-9, "{}", east_m(&still));
        let turning = fly3(&drop_mission(&env(omega), lat_deg, h0, [0.0; 3], 100.0));
        assert_eq!(turning.status, FlightStatus::Impact);
        let t = turning.rows.last().unwrap().t_s;
        let g_eff = G_MPS2 - omega * omega * (SPHERE_RADIUS_M + h0) * lat.cos().powi(2);
        // The fall time is the effective gravity's.
        assert!(
            (t - (2.0 * h0 / g_eff).sqrt()).abs() < 1e-3 * t,
            "fall of {t} s"
        );
        let r = SPHERE_RADIUS_M + h0;
        let expected =
            omega * t.powi(3) * lat.cos() * (g_eff - omega * omega * r * lat.sin().powi(2)) / 3.0;
        let got = east_m(&turning);
        println!("{lat_deg}°: {got} m east, closed form {expected} m");
        assert!(
            (got - expected).abs() < h0 / SPHERE_RADIUS_M * expected,
            "at {lat_deg}°: {got} m east, closed form {expected} m"
        );
    }
}

#[test]
fn val_drag_only_bodies_fall_at_the_closed_form_speed() {
    // Dropped from rest in uniform gravity through air of constant density (an exponential
    // atmosphere with a scale height of 1e12 m), a body with drag alone falls at
    // v = v_t tanh(g t / v_t) and has fallen (v_t²/g) ln cosh(g t / v_t), with the terminal
    // speed v_t = √(2 m g / (ρ CD S)) = √(2 g β / ρ). A constant CD·S and a ballistic
    // coefficient of the same value are the same body.
    let rho = 1.225_f64;
    let env = format!(
        "[environment.earth]\nshape = \"flat\"\n\
         [environment.gravity]\nmodel = \"uniform\"\n\
         [environment.atmosphere]\nmodel = \"exponential\"\ndensity_sea_level_kg_m3 = {rho}\nscale_height_m = 1e12"
    );
    let mass_kg = 2.267961895;
    let cd_s = 0.47 * 0.0081;
    let beta = mass_kg / cd_s;
    let v_t = (2.0 * G_MPS2 * beta / rho).sqrt();
    let h0 = 10_000.0;
    for aero in [
        "aero = { cd = 0.47, reference_area_m2 = 0.0081 }".to_string(),
        format!("aero = {{ ballistic_coefficient_kg_m2 = {beta} }}"),
    ] {
        let m = drop_mission_with(&env, 0.0, h0, [0.0; 3], 60.0, &aero);
        let f = fly3(&m);
        assert!(f.rows.len() > 50, "{aero}");
        for row in &f.rows {
            let t = row.t_s;
            let x = G_MPS2 * t / v_t;
            let v_expected = v_t * x.tanh();
            let fallen = v_t * v_t / G_MPS2 * x.cosh().ln();
            let v_down = (row.diagnostics.dcm_ned_from_ecef * row.state.v_ecef).z;
            assert!(
                (v_down - v_expected).abs() < 1e-7 * v_t,
                "{aero}: t = {t}: {v_down} vs {v_expected}"
            );
            assert!(
                (h0 - row.geodetic.alt_m - fallen).abs() < 1e-6 * h0,
                "{aero}: t = {t}"
            );
        }
        println!(
            "{aero}: terminal speed {v_t:.3} m/s, at 60 s {:.6}",
            f.rows.last().unwrap().state.v_ecef.norm()
        );
    }
}
