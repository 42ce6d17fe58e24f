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

/// The guided fixture aimed at its `[target]` with the node fixed at `node_deg`.
fn guided_to_node(node_deg: f64) -> Flight {
    let mut value = common::vacuum_two_stage_closed_loop();
    let stages = value["vehicle"]["stage"].as_array_mut().unwrap();
    let engine = stages[1]["engine"].as_table_mut().unwrap();
    assert!(engine.remove("cutoff").is_some());
    let law = value["flight"]["steering"].as_array_mut().unwrap()[0]["law"]
        .as_table_mut()
        .unwrap();
    // [target]'s perigee, as the law aims at without these: 400 km, circular, 10°.
    law.insert("altitude_km".into(), 400.0.into());
    law.insert("speed_mps".into(), 7668.560943331511.into());
    law.insert("inclination_deg".into(), 10.0.into());
    law.insert("node_deg".into(), node_deg.into());
    let text = toml::to_string(&value).unwrap();
    let m = MissionDocument::from_toml_str(&text, "node.toml", FileSource::Embedded)
        .unwrap()
        .build()
        .unwrap();
    fly(&m, FlightOptions { dof: Dof::Three })
}

#[test]
fn val_a_fixed_node_is_reached_and_costs_quadratically_away_from_the_free_optimum() {
    // With the node free, the node transversality makes the node the one that costs least:
    // fixing the node there gives the same flight, and away from it the cost of turning the
    // plane grows as the square of the offset (a stationary minimum: 4 times at twice the
    // offset). Every node is reached.
    let free = fly(
        &guided_document().build().unwrap(),
        FlightOptions { dof: Dof::Three },
    );
    let free_ins = describe("node free", &free);
    let node_deg = free_ins.elements.raan_rad.to_degrees();
    let m_free = mass_at_insertion_kg(&free);
    let mut cost_kg = Vec::new();
    for (offset_deg, what) in [
        (0.0, "node fixed at the free one"),
        (0.5, "node 0.5° on"),
        (1.0, "node 1° on"),
    ] {
        let f = guided_to_node(node_deg + offset_deg);
        assert!(f.status.ended_as_planned(), "{what}: {:?}", f.status);
        let report = f.guidance.as_ref().expect("a guidance report");
        assert!(report.cut_off_on_target, "{what}");
        assert_eq!(report.failed_cycles, 0, "{what}");
        let ins = describe(what, &f);
        let e = &ins.elements;
        let m = mass_at_insertion_kg(&f);
        println!(
            "{what}: node {:.6}° (aimed {:.6}°), {:.3} kg ({:+.3} kg)",
            e.raan_rad.to_degrees(),
            node_deg + offset_deg,
            m,
            m - m_free
        );
        assert!(
            (e.raan_rad.to_degrees() - (node_deg + offset_deg)).abs() < 0.01,
            "{what}: node"
        );
        assert!(
            (e.inclination_rad.to_degrees() - 10.0).abs() < 0.01,
            "{what}: inclination"
        );
        assert!((e.perigee_altitude_m() - 400e3).abs() < 100.0, "{what}");
        assert!((e.apogee_altitude_m() - 400e3).abs() < 100.0, "{what}");
        if offset_deg == 0.0 {
            assert!(rel(m, m_free) < 1e-6, "{what}: {m} vs {m_free} kg");
        } else {
            assert!(m < m_free, "{what}: a plane turn costs propellant");
            cost_kg.push(m_free - m);
        }
    }
    let ratio = cost_kg[1] / cost_kg[0];
    println!("cost at 1° / cost at 0.5°: {ratio:.3}");
    assert!((ratio - 4.0).abs() < 0.4, "not quadratic: {ratio}");
}
