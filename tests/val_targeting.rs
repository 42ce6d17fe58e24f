//! The targeting solver on the real problem: the Minotaur-I mission with its stage-4
//! ignition 5 s late and its stage-4 attitude 1° low is brought back to the target
//! mean orbit altitude and a zero inertial flight-path angle by changing those two values.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::params::KeyPath;
use lv_sens::targeting::{solve, FreeParameter, Goal, SolverOptions};

const IGNITION: &str = "flight.ignition[2].time_s";
const OFFSET: &str = "flight.steering[2].law.pitch_offset_deg";

fn value(doc: &MissionDocument, path: &str) -> f64 {
    KeyPath::parse(path)
        .unwrap()
        .get(&doc.value)
        .and_then(|v| v.as_float())
        .unwrap()
}

#[test]
fn val_solver_retargets_a_detuned_minotaur_upper_stage() {
    let nominal = MissionDocument::default_mission().unwrap();
    let (t0, o0) = (value(&nominal, IGNITION), value(&nominal, OFFSET));
    let target_alt_m = nominal.build().unwrap().target.unwrap().mean_altitude_m;
    let free = [
        FreeParameter {
            name: IGNITION.into(),
            start: t0 + 5.0,
            lower: t0 - 30.0,
            upper: t0 + 30.0,
            scale: 1.0,
        },
        FreeParameter {
            name: OFFSET.into(),
            start: o0 - 1.0,
            lower: -20.0,
            upper: 10.0,
            scale: 1.0,
        },
    ];
    let goals = [
        Goal {
            name: "mean_alt_m".into(),
            tolerance: 100.0,
        },
        Goal {
            name: "gamma_inertial_deg".into(),
            tolerance: 0.01,
        },
    ];
    let solution = solve(&free, &goals, SolverOptions::default(), |x| {
        let mut doc = nominal.clone();
        for (path, v) in [IGNITION, OFFSET].iter().zip(x) {
            doc.set_value(&KeyPath::parse(path).unwrap(), *v)
                .map_err(|e| e.to_string())?;
        }
        let m = doc.build().map_err(|e| e.to_string())?;
        let f = fly(&m, FlightOptions { dof: Dof::Six });
        let i = f.insertion.ok_or_else(|| f.status.name().to_string())?;
        Ok(vec![
            i.elements.mean_altitude_m() - target_alt_m,
            i.gamma_inertial_rad.to_degrees(),
        ])
    })
    .unwrap();
    println!(
        "retargeted in {} flights: ignition {:.4} s (nominal {t0}), offset {:.4} deg (nominal {o0})",
        solution.evaluations, solution.x[0], solution.x[1]
    );
    // The detuned start misses by far more than the tolerances.
    let start = &solution.iterations[0];
    assert!(start.worst_ratio > 10.0, "{:?}", start.residuals);
    assert!(
        solution.evaluations < 30,
        "{} flights",
        solution.evaluations
    );
    assert!(solution.residuals[0].abs() <= 100.0 && solution.residuals[1].abs() <= 0.01);
    // Later ignition and higher attitude trade against each other along a valley of
    // solutions (the tuned nominal is one): the solution found lies inside the bounds.
    assert!(solution
        .x
        .iter()
        .zip(&free)
        .all(|(x, p)| (p.lower..=p.upper).contains(x)));
}

/// The committed nominal is what `lvs target` makes from the detuned start of
/// `tests/fixtures/minotaur1_detuned_start.txt` (as `scripts/retarget_nominal.sh` runs it),
/// byte for byte, and that run meets the targeting issue's acceptance.
#[test]
fn val_the_nominal_mission_is_what_targeting_makes_from_a_detuned_start() {
    use lv_sens::problem::{Overrides, TargetingProblem};
    let path = std::path::Path::new("missions/minotaur1_sso.toml");
    let committed = std::fs::read_to_string(path).unwrap();
    let sets: Vec<String> = std::fs::read_to_string("tests/fixtures/minotaur1_detuned_start.txt")
        .unwrap()
        .lines()
        .filter(|l| !l.is_empty())
        .map(String::from)
        .collect();
    let mut doc = MissionDocument::from_file(path).unwrap();
    for s in &sets {
        let (path, v) = s.split_once('=').unwrap();
        doc.set_value(&KeyPath::parse(path).unwrap(), v.parse().unwrap())
            .unwrap();
    }
    let problem = TargetingProblem::from_document(&doc, &Overrides::default(), Dof::Six).unwrap();
    let targeted = problem.solve(&doc).unwrap();
    // The start is far off: stage-3 final pitch 2.1° high and stage-4 ignition 1.6 s early.
    let first = &targeted.solution.iterations[0];
    assert!(first.worst_ratio > 100.0, "{:?}", first.residuals);
    let i = targeted.insertion;
    println!(
        "{} flights: mean alt {} m, gamma {} deg, ecc {}, i {} deg",
        targeted.solution.evaluations, i.mean_alt_m, i.gamma_inertial_deg, i.ecc, i.inclination_deg
    );
    assert!(targeted.solution.evaluations < 30);
    assert!((i.mean_alt_m - 741_300.0).abs() <= 100.0);
    assert!(i.gamma_inertial_deg.abs() <= 0.01);
    assert!(i.ecc < 0.001);
    assert!((i.inclination_deg - 98.3).abs() <= 0.01);
    let how = format!(
        "lvs target missions/minotaur1_sso.toml{}",
        sets.iter()
            .map(|s| format!(" --set {s}"))
            .collect::<String>()
    );
    let text = targeted.tuned_text(&problem, &how).unwrap();
    assert!(
        text == committed,
        "missions/minotaur1_sso.toml is not what targeting makes: run `bash scripts/retarget_nominal.sh`"
    );
}
