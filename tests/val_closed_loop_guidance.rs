//! Closed-loop guidance (`law = { type = "closed_loop" }`) against the analytic optimum.
//!
//! Over a flat planet in uniform gravity and vacuum, with constant thrust, the steering that
//! reaches a height, a zero vertical speed and a horizontal speed in the least time (the
//! most mass left), the downrange distance free, is the linear-tangent law
//! tan θ = tan θ0 − c t (Bryson & Ho, *Applied Optimal Control*, 1975, §2.7). Its three
//! numbers (tan θ0, c and the burn time) follow from the three end conditions through the
//! closed-form velocity and height integrals, solved here on their own by Simpson's rule
//! and Newton's method (`tests/fixtures/flat_guided.toml` gives the vehicle and the start).
//! Every row guidance flies is checked against the law, and its cutoff against the target.

mod common;

use common::fixture;
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, EventKind, Flight, FlightOptions, FlightStatus};
use lv_core::guidance::GuidancePhase;
use lv_core::mission::{FileSource, Mission};

const G0_MPS2: f64 = 9.80665;
/// The fixture's vehicle and start: thrust N, Isp s, mass kg, propellant kg, the start's
/// height m, horizontal and vertical speed m/s.
const THRUST_N: f64 = 150_000.0;
const ISP_S: f64 = 320.0;
const MASS0_KG: f64 = 6_300.0;
const PROPELLANT_KG: f64 = 5_000.0;
const H0_M: f64 = 40_000.0;
const VX0_MPS: f64 = 1_500.0;
const VY0_MPS: f64 = 400.0;

/// The analytic problem: its end conditions.
#[derive(Clone, Copy)]
struct Goal {
    height_m: f64,
    speed_mps: f64,
}

fn mass_flow_kg_s() -> f64 {
    THRUST_N / (ISP_S * G0_MPS2)
}

/// Horizontal speed, vertical speed and height at `tf` under tan θ = p0 − c t: the thrust
/// integrals by Simpson's rule (the height's as ∫(tf − s) a sin θ ds).
fn end_state(p0: f64, c: f64, tf: f64) -> (f64, f64, f64) {
    let n = 20_000;
    let h = tf / n as f64;
    let (mut ix, mut iy, mut ih) = (0.0, 0.0, 0.0);
    for i in 0..=n {
        let s = i as f64 * h;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let a = THRUST_N / (MASS0_KG - mass_flow_kg_s() * s);
        let tan = p0 - c * s;
        let sec = (1.0 + tan * tan).sqrt();
        ix += w * a / sec;
        iy += w * a * tan / sec;
        ih += w * (tf - s) * a * tan / sec;
    }
    let k = h / 3.0;
    (
        VX0_MPS + k * ix,
        VY0_MPS - G0_MPS2 * tf + k * iy,
        H0_M + VY0_MPS * tf - 0.5 * G0_MPS2 * tf * tf + k * ih,
    )
}

/// (tan θ0, c, tf) meeting the goal, by Newton's method from a rough start.
fn linear_tangent_solution(goal: Goal) -> (f64, f64, f64) {
    let residual = |x: [f64; 3]| {
        let (vx, vy, h) = end_state(x[0], x[1], x[2]);
        [vx - goal.speed_mps, vy, (h - goal.height_m) / 100.0]
    };
    let mut x = [0.5, 0.005, 90.0];
    for _ in 0..50 {
        let f = residual(x);
        if f.iter().all(|v| v.abs() < 1e-9) {
            return (x[0], x[1], x[2]);
        }
        let mut j = nalgebra::Matrix3::zeros();
        for k in 0..3 {
            let mut xk = x;
            let dk = [1e-7, 1e-9, 1e-6][k];
            xk[k] += dk;
            let fk = residual(xk);
            for r in 0..3 {
                j[(r, k)] = (fk[r] - f[r]) / dk;
            }
        }
        let step = j
            .lu()
            .solve(&nalgebra::Vector3::new(-f[0], -f[1], -f[2]))
            .expect("a regular Jacobian");
        for k in 0..3 {
            x[k] += step[k];
        }
    }
    panic!("the analytic problem did not converge from {x:?}");
}

fn guided(goal: Goal) -> (Mission, Flight) {
    let m = guided_mission(goal, "");
    let f = fly(&m, FlightOptions { dof: Dof::Three });
    (m, f)
}

/// The fixture aimed at `goal`, with `control` (TOML of a `[vehicle.stage.control]` table,
/// or nothing) after its engine.
fn guided_mission(goal: Goal, control: &str) -> Mission {
    let text = std::fs::read_to_string(fixture("flat_guided.toml")).unwrap();
    let text = text.replace(
        "[vehicle.payload]",
        &format!("{control}\n[vehicle.payload]"),
    );
    let text = text.replace(
        "altitude_km = 120.0, speed_mps = 4000.0",
        &format!(
            "altitude_km = {}, speed_mps = {}",
            goal.height_m / 1e3,
            goal.speed_mps
        ),
    );
    Mission::from_toml_str(&text, "flat_guided.toml", FileSource::Embedded).unwrap()
}

/// The row just after the top stage's cutoff, and the event's propellant left.
fn at_cutoff(f: &Flight) -> (&lv_core::flight::TrajectoryRow, f64) {
    let e = f
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::Cutoff { .. }))
        .expect("a cutoff");
    let EventKind::Cutoff {
        propellant_left_kg, ..
    } = e.kind
    else {
        unreachable!()
    };
    let row = f
        .rows
        .iter()
        .find(|r| r.t_s == e.t_s && r.diagnostics.thrust_n == 0.0)
        .expect("the row after the cutoff");
    (row, propellant_left_kg)
}

#[test]
fn val_guidance_flies_the_linear_tangent_law_to_the_target() {
    let goal = Goal {
        height_m: 120_000.0,
        speed_mps: 4_000.0,
    };
    let (p0, c, tf) = linear_tangent_solution(goal);
    let (_, f) = guided(goal);
    assert_eq!(f.status, FlightStatus::Ended, "{:?}", f.status);
    let report = f.guidance.as_ref().expect("a guidance report");
    assert!(report.cut_off_on_target, "{report:?}");
    assert_eq!(report.failed_cycles, 0);
    // Every row under power: tan θ on the law (the flat NED frame does not turn, so the
    // row's pitch is the thrust's elevation).
    let powered: Vec<_> = f
        .rows
        .iter()
        .filter(|r| r.phase == GuidancePhase::ClosedLoop && r.diagnostics.thrust_n > 0.0)
        .collect();
    assert!(powered.len() > 80, "{} rows", powered.len());
    let worst_row = powered
        .iter()
        .map(|r| (r.euler_ned.pitch_rad.tan() - (p0 - c * r.t_s)).abs())
        .fold(0.0, f64::max);
    // The least-squares line through the rows' tan θ: the flown law's coefficients.
    let n = powered.len() as f64;
    let (st, sy) = powered.iter().fold((0.0, 0.0), |(a, b), r| {
        (a + r.t_s, b + r.euler_ned.pitch_rad.tan())
    });
    let (mt, my) = (st / n, sy / n);
    let (sxy, sxx) = powered.iter().fold((0.0, 0.0), |(a, b), r| {
        let dt = r.t_s - mt;
        (a + dt * (r.euler_ned.pitch_rad.tan() - my), b + dt * dt)
    });
    let slope = sxy / sxx;
    let intercept = my - slope * mt;
    let (row, left_kg) = at_cutoff(&f);
    let t_cutoff = row.t_s;
    let burned_kg = PROPELLANT_KG - left_kg;
    println!(
        "analytic: tan θ0 = {p0:.8}, c = {c:.8e} 1/s, tf = {tf:.6} s, {:.4} kg burned",
        mass_flow_kg_s() * tf
    );
    println!(
        "guidance: tan θ0 = {intercept:.8}, c = {:.8e} 1/s, cutoff {t_cutoff:.6} s, {burned_kg:.4} kg burned; worst row |Δtan θ| {worst_row:.2e}",
        -slope
    );
    assert!(
        ((intercept - p0) / p0).abs() < 1e-4,
        "tan θ0 {intercept} vs {p0}"
    );
    assert!(((-slope - c) / c).abs() < 1e-4, "c {} vs {c}", -slope);
    assert!(
        worst_row < 1e-4 * p0.abs(),
        "a row is {worst_row} off the law"
    );
    assert!(
        ((t_cutoff - tf) / tf).abs() < 1e-4,
        "cutoff {t_cutoff} vs {tf}"
    );
    // The target at cutoff: within 1 m and 0.01 m/s.
    let up = row.state.r_ecef.x;
    let v = row.v_inertial_ecef;
    println!(
        "at cutoff: height {:.4} m, vertical {:.5} m/s, horizontal {:.5} m/s, cross {:.2e} m/s",
        up, v.x, v.z, v.y
    );
    assert!((up - goal.height_m).abs() < 1.0, "height {up}");
    assert!(v.x.abs() < 0.01, "vertical speed {}", v.x);
    assert!(
        (v.z - goal.speed_mps).abs() < 0.01,
        "horizontal speed {}",
        v.z
    );
    assert!(v.y.abs() < 0.01, "cross-plane speed {}", v.y);
}

#[test]
fn in_6dof_the_autopilot_tracks_the_turning_command_to_the_target() {
    // A gimballed engine (±5°, 20°/s). Guidance's command turns (tan θ linear in time), and
    // the autopilot is given its rate: a PD loop on the attitude alone would lag a turn at
    // rate ω by 2ζω/ω_n (0.53 s at ω_n = 3 rad/s, ζ = 0.8), cutting off 0.4 m/s off the
    // vertical speed; with the rate it tracks, and the cutoff is on target.
    let goal = Goal {
        height_m: 120_000.0,
        speed_mps: 4_000.0,
    };
    let control = "[vehicle.stage.control]\ntvc = \"tvc\"\ntvc_max_deg = 5.0\ntvc_rate_max_deg_s = 20.0\nrcs_torque_max_nm = 0.0\n";
    let f = fly(
        &guided_mission(goal, control),
        FlightOptions { dof: Dof::Six },
    );
    assert_eq!(f.status, FlightStatus::Ended, "{:?}", f.status);
    let report = f.guidance.as_ref().expect("a guidance report");
    assert!(report.cut_off_on_target, "{report:?}");
    let (row, left_kg) = at_cutoff(&f);
    let (up, v) = (row.state.r_ecef.x, row.v_inertial_ecef);
    println!(
        "6DOF cutoff at {:.4} s: height {up:.3} m, vertical {:.4} m/s, horizontal {:.4} m/s, {left_kg:.2} kg left",
        row.t_s, v.x, v.z
    );
    assert!((up - goal.height_m).abs() < 1.0, "height {up}");
    assert!(v.x.abs() < 0.2, "vertical speed {}", v.x);
    assert!(
        (v.z - goal.speed_mps).abs() < 0.01,
        "horizontal speed {}",
        v.z
    );
}

#[test]
fn val_guidance_names_the_propellant_a_target_out_of_reach_needs() {
    // 6,000 m/s needs more than the stage's 5,000 kg: guidance flies the optimal law to
    // depletion and reports what it lacked, the analytic problem's burn beyond it.
    let goal = Goal {
        height_m: 120_000.0,
        speed_mps: 6_000.0,
    };
    let (_, _, tf) = linear_tangent_solution(goal);
    let needed_kg = mass_flow_kg_s() * tf - PROPELLANT_KG;
    assert!(needed_kg > 0.0);
    let (_, f) = guided(goal);
    let report = f.guidance.as_ref().expect("a guidance report");
    assert!(!report.cut_off_on_target);
    assert!(
        f.events
            .iter()
            .any(|e| matches!(e.kind, EventKind::Burnout { .. })),
        "the stage burns to depletion"
    );
    let shortfall = report.shortfall_kg();
    println!("shortfall: guidance {shortfall:.3} kg, analytic {needed_kg:.3} kg");
    assert!(
        (shortfall - needed_kg).abs() < 1e-3 * needed_kg,
        "{shortfall} vs {needed_kg}"
    );
}

#[test]
fn guidance_that_finds_no_steering_stops_the_flight_with_its_reason() {
    // 3,000 km at 100 m/s: no steering of this stage gets there; 20,000 m/s: the burn
    // would take more than the whole vehicle. Each is a status with its reason, at once.
    for (goal, why) in [
        (
            Goal {
                height_m: 3_000e3,
                speed_mps: 100.0,
            },
            "no converged steering",
        ),
        (
            Goal {
                height_m: 120e3,
                speed_mps: 20_000.0,
            },
            "out of reach",
        ),
    ] {
        let (_, f) = guided(goal);
        let FlightStatus::GuidanceFailed { reason } = &f.status else {
            panic!("{:?}", f.status)
        };
        println!("{reason}");
        assert!(reason.contains(why), "{reason}");
        assert!(reason.contains("steering phase 1"), "{reason}");
        assert!(!f.status.ended_as_planned());
        assert_eq!(
            f.rows.last().unwrap().t_s,
            0.0,
            "stopped where guidance failed"
        );
    }
}

/// The refusal of the fixture with `extra` (TOML keys) added to its law, as `source`.
fn refusal_with_law_keys(extra: &str, source: &str) -> String {
    let text = std::fs::read_to_string(fixture("flat_guided.toml"))
        .unwrap()
        .replace(
            "speed_mps = 4000.0 }",
            &format!("speed_mps = 4000.0, {extra} }}"),
        );
    let message = Mission::from_toml_str(&text, source, FileSource::Embedded)
        .unwrap_err()
        .to_string();
    println!("{message}");
    assert!(message.contains(source), "{message}");
    message
}

#[test]
fn a_guided_ignition_of_a_liquid_top_stage_is_refused_by_key() {
    let message = refusal_with_law_keys("top_ignition = \"guided\"", "liquid.toml");
    assert!(
        message.contains("flight.steering[0].law.top_ignition"),
        "{message}"
    );
    assert!(message.contains("not solid"), "{message}");
}

#[test]
fn a_node_without_an_inclination_is_refused_by_key() {
    let message = refusal_with_law_keys("node_deg = 30.0", "node.toml");
    assert!(
        message.contains("flight.steering[0].law.node_deg"),
        "{message}"
    );
    assert!(message.contains("inclination_deg"), "{message}");
}
