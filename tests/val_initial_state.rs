//! Flights that start in the air: the transport rate against a finite difference of the
//! NED frame along a path, and body rates given relative to NED or to inertial space
//! meaning the same motion.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::frames::{
    dcm_ned_from_ecef, ecef_to_geodetic, geodetic_to_ecef, transport_rate_ned_rad_s, Geodetic,
    Matrix3, Vector3,
};
use lv_core::mission::{FileSource, Mission};

#[test]
fn val_transport_rate_is_the_turning_of_the_ned_frame() {
    // A body moving at 2 km/s north-east and climbing, at 40°N, 10 km: the NED frame's
    // rotation relative to ECEF, from Ċ = −[ω×] C with C = C_ned←ecef, by central
    // differences of the frame along the ECEF straight-line motion.
    let p = Geodetic::from_degrees(40.0, -75.0, 10_000.0);
    let v_ned = Vector3::new(1400.0, 1400.0, -300.0);
    let c0 = dcm_ned_from_ecef(p.lat_rad, p.lon_rad);
    let v_ecef = c0.transpose() * v_ned;
    let r0 = geodetic_to_ecef(&p);
    let frame_at = |dt: f64| {
        let g = ecef_to_geodetic(&(r0 + v_ecef * dt));
        dcm_ned_from_ecef(g.lat_rad, g.lon_rad)
    };
    let h = 1e-3;
    let c_dot = (frame_at(h) - frame_at(-h)) / (2.0 * h);
    // −[ω×] = Ċ Cᵀ in NED axes.
    let skew: Matrix3 = -(c_dot * c0.transpose());
    let numeric = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
    let analytic = transport_rate_ned_rad_s(&p, &v_ned);
    assert!(
        (numeric - analytic).norm() < 1e-9 * analytic.norm().max(1e-6) + 1e-12,
        "numeric {numeric:?} vs analytic {analytic:?}"
    );
}

fn brick(rates: &str, frame: &str, velocity: &str) -> Mission {
    let text = include_str!("../missions/nesc/atmos_02.toml")
        .replace(
            "body_rate_deg_s = [10.0, 20.0, 30.0]",
            &format!("body_rate_deg_s = {rates}"),
        )
        .replace(
            "body_rate_relative_to = \"inertial\"",
            &format!("body_rate_relative_to = \"{frame}\""),
        )
        .replace(
            "velocity_ned_mps = [0.0, 0.0, 0.0]",
            &format!("velocity_ned_mps = {velocity}"),
        );
    Mission::from_toml_str(&text, "brick.toml", FileSource::Embedded).unwrap()
}

#[test]
fn body_rates_relative_to_ned_add_the_earth_and_transport_rates() {
    // The workbook's Atmos_02 rates relative to the local frame (9.995821927, 20, 30 deg/s)
    // are its inertial rates (10, 20, 30) less the Earth's rotation: the same motion.
    let ned = brick("[9.995821927, 20.0, 30.0]", "ned", "[0.0, 0.0, 0.0]");
    let inertial = brick("[10.0, 20.0, 30.0]", "inertial", "[0.0, 0.0, 0.0]");
    let w = |m: &Mission| {
        fly(m, FlightOptions { dof: Dof::Six }).rows[0]
            .state
            .w_body_rad_s
    };
    let d = (w(&ned) - w(&inertial)).map(f64::to_degrees);
    // The workbook rounds ω_e to 4.178073e-3 deg/s; WGS-84's is 4.1780745e-3.
    assert!(d.norm() < 2e-9, "{d:?} deg/s");
    // Moving east at 200 m/s over the equator, the local frame turns about north at
    // v_E/(R_N + h): a body at rest relative to NED turns inertially by ω_e + that.
    let moving = brick("[0.0, 0.0, 0.0]", "ned", "[0.0, 200.0, 0.0]");
    let w0 = w(&moving);
    let expected = 7.292115e-5 + 200.0 / (6_378_137.0 + 9144.0);
    assert!((w0.x - expected).abs() < 1e-12, "{} vs {expected}", w0.x);
    assert!(w0.y.abs() < 1e-15 && w0.z.abs() < 1e-15, "{w0:?}");
}

#[test]
fn stage_two_ignites_a_coast_after_burnout_and_the_flight_runs_to_its_end_time() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/nesc/atmos_17.toml");
    let m = lv_core::mission::MissionDocument::from_file(&path)
        .unwrap()
        .build()
        .unwrap();
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    let at = |name: &str| f.events.iter().find(|e| e.name() == name).unwrap().t_s;
    // Depletion at m_p / ṁ = 180,000 kg / (17 MN / (360 s × 9.8066 m/s²)).
    let burnout = 180_000.0 / (17e6 / (360.0 * 9.8066));
    assert!((at("stage1_burnout") - burnout).abs() < 1e-9);
    assert!((at("stage2_ignition") - (burnout + 96.79)).abs() < 1e-9);
    assert_eq!(at("stage1_separation"), at("stage2_ignition"));
    // Insertion at stage-2 burnout, then a coast to flight.end_time_s; no liftoff event
    // for a flight that starts in the air.
    assert!(at("insertion") < 200.0);
    assert_eq!(f.events.last().unwrap().name(), "end");
    assert_eq!(f.rows.last().unwrap().t_s, 200.0);
    assert!(f.insertion.is_some());
    assert!(f.events.iter().all(|e| e.name() != "liftoff"));
}
