//! The equations of motion against conservation laws and closed-form results.

use lv_core::dynamics::{clock_ignition_s, Dof, PhaseContext, RigidBodyState, StateVector};
use lv_core::frames::{dcm_from_quat, geodetic_to_ecef, Geodetic, Matrix3, Quaternion, Vector3};
use lv_core::guidance::{Guidance, GuidanceMode};
use lv_core::integrate::{step_fixed, Method, Point};
use lv_core::mission::Mission;
use lv_core::vehicle::G0_M_S2;

mod common;
use common::nominal_with as mission_with;

fn context<'a>(
    m: &'a Mission,
    g: &'a Guidance,
    ignition_s: &'a [f64],
    dof: Dof,
    bottom: usize,
    active: Option<usize>,
    mode: &'a GuidanceMode,
) -> PhaseContext<'a> {
    PhaseContext::new(
        m,
        g,
        mode,
        dof,
        bottom,
        active,
        bottom == 0,
        false,
        ignition_s,
        &NO_SHUTDOWN,
        &[],
    )
}

/// No stage of these missions cuts off on a condition.
const NO_SHUTDOWN: [f64; 8] = [f64::INFINITY; 8];

/// The top stage (stage 4) coasting on its own, gravity turn, no motor burning.
fn coast_context<'a>(
    m: &'a Mission,
    g: &'a Guidance,
    ignition_s: &'a [f64],
    dof: Dof,
) -> PhaseContext<'a> {
    context(m, g, ignition_s, dof, 3, None, &GuidanceMode::GravityTurn)
}

fn propagate(ctx: &PhaseContext, x0: StateVector, t_end: f64, h: f64) -> StateVector {
    let n = (t_end / h).round() as usize;
    let mut p = Point::at(ctx, 0.0, x0).unwrap();
    for i in 0..n {
        p.t_s = i as f64 * h;
        p = step_fixed(ctx, Method::Rk4, &p, h).unwrap().end;
    }
    p.y
}

/// A near-circular 741 km orbit at 98.3° as ECEF position and Earth-relative velocity.
fn orbit_state(m: &Mission) -> StateVector {
    let r = geodetic_to_ecef(&Geodetic::from_degrees(10.0, 30.0, 741_300.0));
    let up = r.normalize();
    let east = Vector3::z().cross(&up).normalize();
    let north = up.cross(&east);
    let i = 98.3f64.to_radians();
    let v_circ = (3.986_004_418e14 / r.norm()).sqrt();
    let v_i = v_circ * (i.cos() * east + i.sin() * north);
    let v_ecef = v_i - m.earth_rotation.omega_ecef().cross(&r);
    RigidBodyState {
        r_ecef: r,
        v_ecef,
        q_body_from_ecef: Quaternion::identity(),
        w_body_rad_s: Vector3::zeros(),
        tvc_rad: [0.0, 0.0],
        fin_rad: [0.0; 3],
    }
    .pack()
}

fn jacobi(m: &Mission, x: &StateVector) -> f64 {
    let s = RigidBodyState::unpack(x);
    let w = m.earth_rotation.omega_ecef();
    0.5 * s.v_ecef.norm_squared()
        + m.gravity
            .potential_j_kg(&s.r_ecef, m.shape.altitude_and_ned(&s.r_ecef).0)
        - 0.5 * w.cross(&s.r_ecef).norm_squared()
}

#[test]
fn val_jacobi_integral_is_conserved_in_a_j2_coast() {
    // In the rotating frame, with a time-independent potential, the Jacobi integral
    // ½|v|² + V − ½|ω × r|² is constant (the Coriolis force does no work).
    let m = mission_with(&[("model = \"us1976\"", "model = \"none\"")]);
    let g = Guidance::new(&m);
    let ignition_s = clock_ignition_s(&m);
    let ctx = coast_context(&m, &g, &ignition_s, Dof::Three);
    let x0 = orbit_state(&m);
    let period = std::f64::consts::TAU
        * (RigidBodyState::unpack(&x0).r_ecef.norm().powi(3) / 3.986_004_418e14).sqrt();
    let x1 = propagate(&ctx, x0, (period / 2.0).round() * 2.0, 2.0);
    let (c0, c1) = (jacobi(&m, &x0), jacobi(&m, &x1));
    println!(
        "Jacobi integral over one orbit: relative change {:.2e}",
        (c1 - c0) / c0
    );
    assert!(
        ((c1 - c0) / c0).abs() < 1e-9,
        "{c0} -> {c1}: {:e}",
        (c1 - c0) / c0
    );
}

#[test]
fn val_rk4_error_falls_sixteenfold_when_the_step_halves() {
    let m = mission_with(&[("model = \"us1976\"", "model = \"none\"")]);
    let g = Guidance::new(&m);
    let ignition_s = clock_ignition_s(&m);
    let ctx = coast_context(&m, &g, &ignition_s, Dof::Three);
    let x0 = orbit_state(&m);
    let run = |h: f64| RigidBodyState::unpack(&propagate(&ctx, x0, 2000.0, h)).r_ecef;
    let (a, b, c) = (run(40.0), run(20.0), run(10.0));
    let ratio = (a - b).norm() / (b - c).norm();
    println!("RK4 error ratio for halved steps: {ratio:.2}");
    assert!((ratio - 16.0).abs() < 2.0, "error ratio {ratio}");
}

#[test]
fn val_torque_free_body_conserves_angular_momentum_and_energy() {
    let m = mission_with(&[
        ("model = \"us1976\"", "model = \"none\""),
        ("model = \"j2\"", "model = \"none\""),
        ("rcs_torque_max_nm = 300.0", "rcs_torque_max_nm = 0.0"),
        ("rcs_torque_max_nm = 100.0", "rcs_torque_max_nm = 0.0"),
        ("rcs_torque_max_nm = 50.0", "rcs_torque_max_nm = 0.0"),
    ]);
    let g = Guidance::new(&m);
    let ignition_s = clock_ignition_s(&m);
    let ctx = coast_context(&m, &g, &ignition_s, Dof::Six);
    let mut s = RigidBodyState::unpack(&orbit_state(&m));
    s.w_body_rad_s = Vector3::new(0.3, 0.5, -0.2);
    let x0 = s.pack();
    let full = [770.2_f64; 8];
    let mut remaining = [0.0; 8];
    remaining[3] = full[3];
    let j: Matrix3 = m
        .vehicle
        .stack_mass_properties(3, &remaining, false)
        .inertia_cg_kg_m2;
    let momentum_and_energy = |x: &StateVector, t: f64| {
        let s = RigidBodyState::unpack(x);
        let c_eci_body =
            m.earth_rotation.dcm_eci_from_ecef(t) * dcm_from_quat(&s.q_body_from_ecef).transpose();
        let w = s.w_body_rad_s;
        (c_eci_body * (j * w), 0.5 * w.dot(&(j * w)))
    };
    let (h0, e0) = momentum_and_energy(&x0, 0.0);
    let x1 = propagate(&ctx, x0, 60.0, 0.005);
    let (h1, e1) = momentum_and_energy(&x1, 60.0);
    println!(
        "torque-free 60 s: |dH|/|H| {:.2e}, dE/E {:.2e}",
        (h1 - h0).norm() / h0.norm(),
        (e1 - e0) / e0
    );
    assert!((h1 - h0).norm() / h0.norm() < 1e-9, "{h0} -> {h1}");
    assert!(((e1 - e0) / e0).abs() < 1e-9, "{e0} -> {e1}");
}

#[test]
fn val_vacuum_burn_without_gravity_gives_the_tsiolkovsky_delta_v() {
    // Stage 1 with a flat thrust curve, no gravity, no air, attitude held in inertial space:
    // the inertial velocity gained is Isp g0 ln(m0/mf) (the paper's Eq. 11).
    let m = mission_with(&[
        ("model = \"us1976\"", "model = \"none\""),
        ("model = \"j2\"", "model = \"none\""),
        ("thrust_shape = { tau = [0.0, 0.05, 0.3, 0.6, 0.9, 0.97, 1.0], level = [0.70, 1.15, 1.0, 0.9, 0.80, 0.3, 0.0] }\n", ""),
        ("\"vehicle.stage[0].motor.thrust_shape\" = \"KSP-RO M55 curve, itself marked 'guesses'\"\n", ""),
    ]);
    let r0 = geodetic_to_ecef(&m.launch_site);
    let g = Guidance::new(&m);
    let q0 = Quaternion::identity();
    let mode = GuidanceMode::InertialHold {
        q_body_from_eci: q0
            * lv_core::frames::quat_from_dcm(&m.earth_rotation.dcm_ecef_from_eci(0.0)),
    };
    let ignition_s = clock_ignition_s(&m);
    let ctx = context(&m, &g, &ignition_s, Dof::Three, 0, Some(0), &mode);
    let x0 = RigidBodyState {
        r_ecef: r0,
        v_ecef: Vector3::zeros(),
        q_body_from_ecef: q0,
        w_body_rad_s: Vector3::zeros(),
        tvc_rad: [0.0, 0.0],
        fin_rad: [0.0; 3],
    }
    .pack();
    let motor = m.vehicle.stages[0].propulsion.solid().unwrap();
    let x1 = propagate(&ctx, x0, motor.burn_time_s, motor.burn_time_s / 3065.0);
    let inertial = |x: &StateVector, t: f64| {
        let s = RigidBodyState::unpack(x);
        m.earth_rotation.ecef_to_eci(t, &s.r_ecef, &s.v_ecef).1
    };
    let dv = (inertial(&x1, motor.burn_time_s) - inertial(&x0, 0.0)).norm();
    let m0 = m.vehicle.glow_kg();
    let expected = motor.isp_vac_s * G0_M_S2 * (m0 / (m0 - motor.propellant_mass_kg)).ln();
    println!("vacuum burn: dv {dv:.6} m/s vs Tsiolkovsky {expected:.6} m/s");
    assert!(
        ((dv - expected) / expected).abs() < 1e-9,
        "{dv} vs {expected}"
    );
}

#[test]
fn the_integrators_rate_has_the_bits_of_the_full_derivative() {
    // The integrator evaluates its stages with `rate` (no diagnostics; for a point mass
    // that nothing steers, no attitude) and its step ends with `derivative`: both must be
    // the same equations. Every row state of three missions (table aerodynamics, a wind
    // profile with a gust and turbulence, a drag-only coast), in phases burning and not,
    // on the pad and off, in both models.
    use lv_core::dynamics::derivative;
    use lv_core::flight::{fly, FlightOptions};
    use lv_core::integrate::OdeSystem;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let missions = [
        Mission::default_mission().unwrap(),
        Mission::from_file(&root.join("missions/minotaur1_sso_wind.toml")).unwrap(),
        Mission::from_file(&root.join("missions/bench/one_stage_1000s.toml")).unwrap(),
    ];
    let mut unsteered_checked = 0;
    for m in &missions {
        let g = Guidance::new(m);
        let ignition_s = clock_ignition_s(m);
        let modes = [GuidanceMode::GravityTurn, GuidanceMode::Vertical];
        let dofs: &[Dof] = if m.vehicle.stages.len() == 1 {
            &[Dof::Three]
        } else {
            &[Dof::Three, Dof::Six]
        };
        for &dof in dofs {
            let flight = fly(m, FlightOptions { dof });
            for row in flight.rows.iter().step_by(7) {
                let x = row.state.pack();
                let bottom = row.stage.index();
                for mode in &modes {
                    for (burning, on_pad) in [(true, false), (false, false), (false, true)] {
                        let mut ctx = context(m, &g, &ignition_s, dof, bottom, Some(bottom), mode);
                        ctx.active_burning = burning;
                        ctx.on_pad = on_pad;
                        let full = derivative(&ctx, row.t_s, &x).unwrap().0;
                        let rate = ctx.rate(row.t_s, &x).unwrap();
                        let bits =
                            |v: &StateVector| v.iter().map(|c| c.to_bits()).collect::<Vec<_>>();
                        assert_eq!(
                            bits(&rate),
                            bits(&full),
                            "{} {dof} t {} burning {burning}",
                            m.name,
                            row.t_s
                        );
                        unsteered_checked += usize::from(dof == Dof::Three && !burning && !on_pad);
                    }
                }
            }
        }
    }
    assert!(unsteered_checked > 300, "{unsteered_checked}");
}
