//! Rotary damping derivatives against the analytic solution: a body spinning in pitch
//! through still air, with no gravity and no other aerodynamic force or moment, loses its
//! pitch rate exponentially, q(t) = q0 exp(λt) with λ = q̄ S L² Cmq / (2 V Iyy).

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::mission::{FileSource, MissionDocument};

const MISSION: &str = r#"
name = "pitch damping"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
altitude_m = 10000.0
epoch_utc = "2015-01-01T00:00:00Z"
[environment.gravity]
model = "none"
[initial_state]
velocity_ned_mps = [300.0, 0.0, 0.0]
body_rate_deg_s = [0.0, 30.0, 0.0]
body_rate_relative_to = "ned"
[[vehicle.stage]]
name = "spinner"
length_m = 0.2
diameter_m = 0.1
gross_mass_kg = 10.0
mass_model = { model = "rigid", x_cg_m = 0.1, ixx_kg_m2 = 2.0, iyy_kg_m2 = 1.0, izz_kg_m2 = 2.0 }
aero = { table_csv = "zero.csv", reference_area_m2 = 0.01, reference_length_m = 0.2, moment_reference_x_m = 0.1, damping = { cmq = -50.0 } }
[flight]
end_time_s = 2.0
[integrator]
method = "rk4"
step_s = 0.001
[output]
interval_s = 0.5
"#;

#[test]
fn val_pitch_damping_decays_the_rate_exponentially() {
    let dir = std::env::temp_dir().join(format!("lvs-damping-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut zero = String::from("mach,alpha_deg,beta_deg,ca,cy,cn,cl,cm,cln\n");
    for mach in [0.0, 10.0] {
        for alpha in [-180.0, 180.0] {
            for beta in [-90.0, 90.0] {
                zero.push_str(&format!("{mach},{alpha},{beta},0,0,0,0,0,0\n"));
            }
        }
    }
    std::fs::write(dir.join("zero.csv"), zero).unwrap();
    let m =
        MissionDocument::from_toml_str(MISSION, "damping.toml", FileSource::Directory(dir.clone()))
            .unwrap()
            .build()
            .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let f = fly(&m, FlightOptions { dof: Dof::Six });
    assert_eq!(f.status.name(), "ended", "{:?}", f.status);
    let first = &f.rows[0];
    let (qbar, speed) = (first.diagnostics.qbar_pa, first.state.v_ecef.norm());
    let lambda = qbar * 0.01 * 0.2 * 0.2 * -50.0 / (2.0 * speed * 1.0);
    // The pitch rate relative to the air: the body rate less the Earth's and the NED
    // frame's rotation, both about 1e-4 rad/s and nearly constant here.
    let q_rel = |r: &lv_core::flight::TrajectoryRow| {
        let c = lv_core::frames::dcm_from_quat(&r.state.q_body_from_ecef);
        (r.state.w_body_rad_s - c * m.earth_rotation.omega_ecef()).y
    };
    let q0 = q_rel(first);
    assert!((q0 - 30f64.to_radians()).abs() < 1e-4, "{q0}");
    for r in &f.rows[1..] {
        let expected = q0 * (lambda * r.t_s).exp();
        let got = q_rel(r);
        assert!(
            (got / expected - 1.0).abs() < 1e-3,
            "t {} s: q {got} rad/s, analytic {expected} (λ = {lambda} 1/s)",
            r.t_s
        );
    }
    // A real decay: over 2 s the rate falls to exp(2λ) ≈ 0.29 of its start.
    assert!((lambda * 2.0).exp() < 0.35, "{lambda}");
}
