//! Jet damping of liquid engines and of strap-on boosters (6DOF, `[dynamics]
//! variable_mass_terms`), against closed forms, in vacuum without gravity or effectors:
//!
//! - a liquid stage of constant inertia pitching at q: Iyy q' = -mdot l^2 q, so
//!   q = q0 exp(-mdot l^2 t / Iyy) (l the nozzle exit's distance aft of the cg);
//! - the same core rolling with a ring of boosters burning beside it: the boosters' own
//!   mass leaves with its angular momentum (the ring's -dJ/dt w and its jet damping
//!   -mdot R^2 p cancel), and what is left is their exits' -mdot r_e^2/2 p, so
//!   Jxx(t) p' = -mdot r_e^2/2 p with Jxx(t) = J0 - mdot R^2 t, and
//!   p = p0 (Jxx(t) / J0)^(r_e^2 / (2 R^2)).

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::mission::{FileSource, MissionDocument};

const IYY_KG_M2: f64 = 500.0;
const IXX_KG_M2: f64 = 40.0;
const X_CG_M: f64 = 2.0;
const CORE_MDOT_KG_S: f64 = 10.0;

fn mission(body_rate_deg_s: [f64; 3], boosters: &str) -> String {
    format!(
        r#"
name = "jet damping"
[launch]
latitude_deg = 0.0
longitude_deg = 0.0
altitude_m = 200000.0
epoch_utc = "2015-01-01T00:00:00Z"
[environment.gravity]
model = "none"
[environment.atmosphere]
model = "none"
[dynamics]
variable_mass_terms = true
[initial_state]
velocity_ned_mps = [0.0, 0.0, 0.0]
body_rate_deg_s = [{}, {}, {}]
body_rate_relative_to = "inertial"
[[vehicle.stage]]
name = "core"
length_m = 4.0
diameter_m = 1.0
gross_mass_kg = 1100.0
mass_model = {{ model = "table", csv = "constant.csv" }}
control = {{ tvc = "none", tvc_max_deg = 0.0, tvc_rate_max_deg_s = 1.0, rcs_torque_max_nm = 0.0 }}
[vehicle.stage.engine]
thrust_vac_n = 30000.0
mass_flow_kg_s = {CORE_MDOT_KG_S}
nozzle_exit_area_m2 = 0.1
propellant_mass_kg = 1000.0
[vehicle.payload]
mass_kg = 0.0
cg_above_top_stage_m = 0.0
{boosters}
[flight]
end_time_s = 20.0
[integrator]
method = "rk4"
step_s = 0.001
[output]
interval_s = 1.0
"#,
        body_rate_deg_s[0], body_rate_deg_s[1], body_rate_deg_s[2]
    )
}

fn fly_text(text: &str) -> lv_core::flight::Flight {
    // A folder per call: the tests of this file run on threads of one process.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("lvs-jet-damping-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Constant cg and inertia while the propellant drains: no dJ/dt of the core.
    std::fs::write(
        dir.join("constant.csv"),
        format!(
            "propellant_fraction,mass_kg,x_cg_m,ixx_kg_m2,iyy_kg_m2,izz_kg_m2\n\
             0,100,{X_CG_M},{IXX_KG_M2},{IYY_KG_M2},{IYY_KG_M2}\n\
             1,1100,{X_CG_M},{IXX_KG_M2},{IYY_KG_M2},{IYY_KG_M2}\n"
        ),
    )
    .unwrap();
    let m = MissionDocument::from_toml_str(text, "jet.toml", FileSource::Directory(dir.clone()))
        .unwrap()
        .build()
        .unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    let f = fly(&m, FlightOptions { dof: Dof::Six });
    assert_eq!(f.status.name(), "ended", "{:?}", f.status);
    f
}

#[test]
fn val_a_liquid_stage_s_jet_damping_decays_its_pitch_rate_exponentially() {
    let f = fly_text(&mission([0.0, 20.0, 0.0], ""));
    let q0 = f.rows[0].state.w_body_rad_s.y;
    let rate = CORE_MDOT_KG_S * X_CG_M * X_CG_M / IYY_KG_M2;
    let mut worst: f64 = 0.0;
    for row in &f.rows {
        let expected = q0 * (-rate * row.t_s).exp();
        let q = row.state.w_body_rad_s.y;
        worst = worst.max((q / expected - 1.0).abs());
    }
    // The last row: 20 s of damping at 0.08 /s.
    assert!((f.rows.last().unwrap().t_s - 20.0).abs() < 1e-12);
    assert!(worst < 1e-9, "worst relative error {worst:e}");
    println!("pitch rate against q0 exp(-mdot l^2 t / Iyy): worst {worst:.2e} relative");
}

#[test]
fn val_a_burning_booster_ring_keeps_its_share_of_the_roll_rate() {
    // Four solid boosters at R = 1.2 m, flat thrust: their mass falls linearly, so dJ/dt is
    // exact by central difference.
    let boosters = r#"
[[vehicle.booster]]
name = "strap-on"
count = 4
gross_mass_kg = 300.0
ignition_s = 0.0
jettison_time_s = 100.0
x_cg_m = 2.0
radius_m = 1.2
length_m = 4.0
diameter_m = 0.4
[vehicle.booster.motor]
type = "solid"
propellant_mass_kg = 250.0
isp_vac_s = 250.0
burn_time_s = 50.0
nozzle_exit_area_m2 = 0.05
"#;
    let f = fly_text(&mission([30.0, 0.0, 0.0], boosters));
    let p0 = f.rows[0].state.w_body_rad_s.x;
    let (count, radius_m, exit_r2) = (4.0, 1.2_f64, 0.05 / std::f64::consts::PI);
    let mdot_b = count * 250.0 / 50.0;
    let j0 = IXX_KG_M2 + count * 300.0 * radius_m * radius_m;
    let core_rate = CORE_MDOT_KG_S * 0.5 * (0.1 / std::f64::consts::PI);
    let mut worst: f64 = 0.0;
    for row in f.rows.iter().filter(|r| r.t_s > 0.0) {
        let t = row.t_s;
        // Both the core's exit term and the boosters' exits: with Jxx(t) = J0 - mdot_b R^2 t,
        // d ln p / dt = -(core_rate + mdot_b r_e^2 / 2) / Jxx(t).
        let a = mdot_b * radius_m * radius_m;
        let c = core_rate + mdot_b * 0.5 * exit_r2;
        let expected = p0 * ((j0 - a * t) / j0).powf(c / a);
        let p = row.state.w_body_rad_s.x;
        worst = worst.max((p / expected - 1.0).abs());
    }
    assert!(worst < 1e-9, "worst relative error {worst:e}");
    println!("roll rate against p0 (Jxx(t)/J0)^(c/(mdot R^2)): worst {worst:.2e} relative");
}
