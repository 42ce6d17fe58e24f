//! Exchange ratios (`lvs sweep --optimize`) against the rocket equation, in the limit where
//! it holds exactly: vacuum, no gravity, from rest, the thrust along one inertial line
//! (`tests/fixtures/two_stage_vacuum.toml`). There the speed at burnout is
//! v = Σ c_k ln(m0_k / mf_k), so the largest payload that reaches v* solves one equation,
//! and its partials follow from the implicit function theorem:
//!   ∂m_pl/∂x = −(∂v/∂x) / (∂v/∂m_pl),
//!   ∂v/∂m_pl = Σ_k c_k (1/m0_k − 1/mf_k)                (the payload rides every stage),
//!   ∂v/∂m_inert,1 = c_1 (1/m0_1 − 1/mf_1)               (stage 1's inert mass rides stage 1),
//!   ∂v/∂m_inert,2 = ∂v/∂m_pl                             (the top stage's is payload),
//!   ∂v/∂(Isp_k %) = c_k ln(m0_k / mf_k) / 100.
//! Each case is optimized again from the nominal optimum by the study's own runner, and the
//! ratio is the slope through the ±h cases (their central difference).

use lv_core::dynamics::Dof;
use lv_core::mission::MissionDocument;
use lv_core::params::Parameter;
use lv_sens::cases::oat_cases;
use lv_sens::optimize::{optimize, problem_of, Outcome};
use lv_sens::reoptimize::{fitted_ratio, Reoptimize, ReoptimizeStatus};
use lv_sens::CaseRunner;
use std::path::Path;

const G0_MPS2: f64 = 9.80665;
/// The fixture's stages: gross mass, propellant, Isp (kg, kg, s).
const STAGES: [(f64, f64, f64); 2] = [(20_000.0, 17_000.0, 300.0), (5_000.0, 4_400.0, 340.0)];
/// The speed goal, m/s.
const V_GOAL_MPS: f64 = 8_000.0;

/// Each stage's mass at ignition and at burnout with payload `m_pl`, kg.
fn stage_masses(m_pl: f64) -> [(f64, f64); 2] {
    let [(g1, p1, _), (g2, p2, _)] = STAGES;
    let m0_2 = g2 + m_pl;
    let m0_1 = g1 + m0_2;
    [(m0_1, m0_1 - p1), (m0_2, m0_2 - p2)]
}

fn burnout_speed_mps(m_pl: f64) -> f64 {
    stage_masses(m_pl)
        .iter()
        .zip(STAGES)
        .map(|((m0, mf), (_, _, isp))| G0_MPS2 * isp * (m0 / mf).ln())
        .sum()
}

/// ∂v/∂m_pl, m/s per kg.
fn dv_dpayload(m_pl: f64) -> f64 {
    stage_masses(m_pl)
        .iter()
        .zip(STAGES)
        .map(|((m0, mf), (_, _, isp))| G0_MPS2 * isp * (1.0 / m0 - 1.0 / mf))
        .sum()
}

/// The payload that reaches the goal, by Newton's method on the closed form.
fn analytic_payload_kg() -> f64 {
    let mut m = 500.0;
    for _ in 0..50 {
        m -= (burnout_speed_mps(m) - V_GOAL_MPS) / dv_dpayload(m);
    }
    assert!((burnout_speed_mps(m) - V_GOAL_MPS).abs() < 1e-9);
    m
}

#[test]
fn val_payload_exchange_ratios_match_the_rocket_equation_partials() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/two_stage_vacuum.toml");
    let doc = MissionDocument::from_file(&path).unwrap();
    let problem = problem_of(&doc, None).unwrap();
    let nominal = optimize(&doc, &problem, Dof::Three).unwrap();
    assert!(
        matches!(nominal.outcome, Outcome::Optimal | Outcome::Acceptable),
        "{}",
        nominal.solver_status
    );
    let m_pl = analytic_payload_kg();
    let optimum = nominal.point.objective.unwrap();
    // The goal is met to 1e-5 m/s (a hundredth of its tolerance), which is 4e-6 kg here.
    assert!(
        (optimum - m_pl).abs() < 1e-4,
        "optimum payload {optimum} kg, the rocket equation's {m_pl} kg"
    );

    let [(m0_1, mf_1), (m0_2, mf_2)] = stage_masses(m_pl);
    let c = STAGES.map(|(_, _, isp)| G0_MPS2 * isp);
    let d_pl = dv_dpayload(m_pl);
    let expected = [
        (
            "stage1_inert_mass",
            10.0,
            -c[0] * (1.0 / m0_1 - 1.0 / mf_1) / d_pl,
        ),
        ("stage2_inert_mass", 10.0, -1.0),
        ("stage1_isp", 0.5, -c[0] * (m0_1 / mf_1).ln() / 100.0 / d_pl),
        ("stage2_isp", 0.5, -c[1] * (m0_2 / mf_2).ln() / 100.0 / d_pl),
    ];
    let runner = Reoptimize {
        problem: &problem,
        nominal: &nominal,
        dof: Dof::Three,
        impacts: &[],
    };
    for (name, h, analytic) in expected {
        let param = Parameter::parse(name).unwrap();
        let cases = oat_cases(&[(param, vec![-h, h])]);
        let mut points = vec![(0.0, optimum)];
        for case in &cases[1..] {
            let (record, _) = runner.run(&nominal.document, case, Dof::Three);
            let r = &record.reoptimized;
            assert!(
                matches!(
                    r.status,
                    ReoptimizeStatus::Solved(Outcome::Optimal | Outcome::Acceptable)
                ),
                "{name} {:?}: {:?} {}",
                case.changes,
                r.status,
                r.reason
            );
            let delta = case.changes[0].1;
            let value = r.optimum.expect("an optimum");
            // The row's own ratio is its one-sided difference from the nominal.
            let one_sided = r.exchange_ratio.unwrap();
            assert!(
                ((value - optimum) / delta - one_sided).abs() < 1e-12 * one_sided.abs().max(1.0)
            );
            points.push((delta, value));
        }
        let ratio = fitted_ratio(&points).unwrap();
        // Central differences of a smooth function at these steps are exact to about
        // (h/m)^2 ~ 1e-5 of the ratio; each optimum carries 4e-6 kg of the goal's miss.
        assert!(
            (ratio - analytic).abs() <= 1e-4 * analytic.abs() + 1e-5,
            "{name}: {ratio} kg per unit from the optimizations, {analytic} from the rocket equation"
        );
        println!("{name}: {ratio:.6} (rocket equation {analytic:.6}) kg per unit");
    }
}
