//! Closed-loop guidance against `lvs optimize` on the same problem: a vacuum two-stage
//! ascent to a 400 km circular orbit inclined 10°, from a state above the atmosphere
//! (`tests/fixtures/vacuum_two_stage.toml`).
//!
//! The optimizer's answer is a direct method's: the thrust direction as pitch and yaw nodes
//! every 20 s, stage 2 cut off at the orbit's energy, the altitude, flight-path angle and
//! inclination at cutoff as goals, the mass at cutoff the objective. Guidance solves the
//! necessary conditions of the same problem in flight, every second, from the state flown.
//! Neither knows the other: the comparison is of two methods on one optimum.

mod common;

use common::{fixture, mass_at_insertion_kg, rel};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions, Insertion};
use lv_core::mission::{FileSource, MissionDocument};
use lv_sens::optimize::{optimize, problem_of, Outcome};

/// The fixture with its steering replaced by closed-loop guidance aimed at `[target]`, the
/// stage-2 energy cutoff (guidance cuts off) and `[optimization]` left out.
fn guided_document() -> MissionDocument {
    let mut value = common::vacuum_two_stage_closed_loop();
    let stages = value["vehicle"]["stage"].as_array_mut().unwrap();
    let engine = stages[1]["engine"].as_table_mut().unwrap();
    assert!(engine.remove("cutoff").is_some());
    let guided = toml::to_string(&value).unwrap();
    MissionDocument::from_toml_str(&guided, "vacuum_two_stage.toml", FileSource::Embedded).unwrap()
}

fn describe(what: &str, f: &Flight) -> Insertion {
    let ins = f.insertion.clone().expect("an insertion");
    println!(
        "{what}: cutoff {:.3} s, {:.3} kg; {:.3} x {:.3} m, {:.6} m/s, γ {:.2e}°, i {:.8}°",
        ins.t_s,
        mass_at_insertion_kg(f),
        ins.elements.perigee_altitude_m(),
        ins.elements.apogee_altitude_m(),
        ins.v_inertial_mps,
        ins.gamma_inertial_rad.to_degrees(),
        ins.elements.inclination_rad.to_degrees(),
    );
    ins
}

#[test]
fn val_guidance_cuts_off_within_0p3_percent_of_the_optimum_mass_on_the_same_orbit() {
    let guided = guided_document().build().unwrap();
    let g = fly(&guided, FlightOptions { dof: Dof::Three });
    assert!(g.status.ended_as_planned(), "{:?}", g.status);
    let report = g.guidance.as_ref().expect("a guidance report");
    assert!(report.cut_off_on_target, "guidance cut off on the target");
    assert_eq!(report.failed_cycles, 0);
    let g_ins = describe("guidance", &g);
    let m_guided = mass_at_insertion_kg(&g);

    let doc = MissionDocument::from_file(&fixture("vacuum_two_stage.toml")).unwrap();
    let problem = problem_of(&doc, None).unwrap();
    assert_eq!(problem.free.len(), 34, "17 pitch and 17 yaw nodes");
    let r = optimize(&doc, &problem, Dof::Three).unwrap();
    assert_eq!(r.outcome, Outcome::Optimal, "{}", r.solver_status);
    assert!(r.point.meets(&problem), "misses {:?}", r.point.misses);
    let m_optimum = r.point.objective.unwrap();
    let tuned = fly(
        &r.document.build().unwrap(),
        FlightOptions { dof: Dof::Three },
    );
    assert_eq!(mass_at_insertion_kg(&tuned), m_optimum);
    let o_ins = describe("optimum", &tuned);

    println!(
        "mass: guidance {m_guided:.4} kg, optimum {m_optimum:.4} kg ({:+.2e} relative)",
        (m_guided - m_optimum) / m_optimum
    );
    assert!(
        rel(m_guided, m_optimum) <= 3e-3,
        "guidance's {m_guided} kg against the optimum's {m_optimum} kg"
    );

    // The same orbit: perigee and apogee within 100 m, the speed within 0.1 m/s and the
    // inclination within 0.01°, of each other and of the target.
    let target = (400_000.0, 7_668.560943331511, 10.0);
    for (what, ins) in [("guidance", &g_ins), ("optimum", &o_ins)] {
        let e = &ins.elements;
        for alt in [e.perigee_altitude_m(), e.apogee_altitude_m()] {
            assert!((alt - target.0).abs() <= 100.0, "{what}: altitude {alt} m");
        }
        let v = ins.v_inertial_mps;
        assert!((v - target.1).abs() <= 0.1, "{what}: speed {v} m/s");
        let i = e.inclination_rad.to_degrees();
        assert!((i - target.2).abs() <= 0.01, "{what}: inclination {i}°");
    }
    let (ge, oe) = (&g_ins.elements, &o_ins.elements);
    assert!((ge.perigee_altitude_m() - oe.perigee_altitude_m()).abs() <= 100.0);
    assert!((ge.apogee_altitude_m() - oe.apogee_altitude_m()).abs() <= 100.0);
    assert!((g_ins.v_inertial_mps - o_ins.v_inertial_mps).abs() <= 0.1);
    assert!((ge.inclination_rad - oe.inclination_rad).abs().to_degrees() <= 0.01);
}
