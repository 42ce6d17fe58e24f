//! `lvs optimize` on Minotaur-I's maximum payload to the reference orbit
//! (`missions/minotaur1_sso_max_payload.toml`): the reference mission's vehicle, pitch-over
//! and lower-stage timeline, the upper stages steered continuously, the payload, the
//! steering nodes and the stage-4 ignition free, max q and max q·α limited.
//!
//! Checked:
//! - the optimum carries more than the reference mission's 302 kg (which meets the same
//!   orbit with a steering that is not optimal: a 36° attitude step at stage-2 ignition)
//!   and less than the highest published capability to that orbit, 340 kg to 740 km SSO
//!   (`../shared/minotaur-sources.md`: 310 kg in the User's Guide, up to 340 kg elsewhere);
//! - the tuned mission flown again by itself meets every goal and limit (acceptance 3):
//!   the circular 741.3 km orbit at 98.3° within the [optimization] tolerances, the
//!   flight's max q and max q·α within the limits (95 kPa, 200 kPa·deg).

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::model::GoalQuantity;
use lv_sens::optimize::{optimize, problem_of, Outcome};
use std::path::Path;

/// The reference mission's payload, kg (the paper's, Sec. 3).
const REFERENCE_PAYLOAD_KG: f64 = 302.0;
/// The highest published capability to a 740 km SSO from Vandenberg, kg.
const PUBLISHED_HIGHEST_KG: f64 = 340.0;

#[test]
fn val_minotaur_maximum_payload_beats_the_reference_and_the_tuned_mission_flies_on_target() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/minotaur1_sso_max_payload.toml");
    let doc = MissionDocument::from_file(&path).unwrap();
    let problem = problem_of(&doc, None).unwrap();
    let r = optimize(&doc, &problem, Dof::Three).unwrap();
    assert!(
        matches!(r.outcome, Outcome::Optimal | Outcome::Acceptable),
        "{} after {} flights",
        r.solver_status,
        r.flights
    );
    let payload = r.point.objective.unwrap();
    assert!(
        payload > REFERENCE_PAYLOAD_KG && payload < PUBLISHED_HIGHEST_KG,
        "optimum payload {payload} kg"
    );
    println!(
        "optimum payload {payload:.4} kg, {} flights, {} iterations",
        r.flights, r.iterations
    );

    // The tuned mission, built and flown on its own.
    let tuned = r.document.build().unwrap();
    let f = fly(&tuned, FlightOptions { dof: Dof::Three });
    let written = lv_core::params::KeyPath::parse("vehicle.payload.mass_kg")
        .unwrap()
        .get(&r.document.value)
        .and_then(|v| v.as_float());
    assert_eq!(written, Some(payload));
    let ins = f.insertion.as_ref().expect("an insertion");
    for g in &problem.goals {
        let miss = g.quantity.miss(ins.goal_measure(g.quantity), g.value);
        assert!(
            miss.abs() <= g.tolerance,
            "{}: miss {miss} (tolerance {})",
            g.quantity.name(),
            g.tolerance
        );
    }
    assert!(problem
        .goals
        .iter()
        .any(|g| g.quantity == GoalQuantity::RadialAltM && (g.value - 741_300.0).abs() < 1e-6));
    for (l, v) in problem.limits.iter().zip(&r.point.limit_values) {
        let flown = f.largest(l.quantity, &tuned.earth_rotation);
        assert_eq!(
            flown,
            *v,
            "{}: the re-flight is the optimizer's flight",
            l.quantity.name()
        );
        assert!(
            flown <= l.max,
            "{} = {flown} (limit {})",
            l.quantity.name(),
            l.max
        );
    }
    assert_eq!(problem.limits.len(), 2, "max q and max q alpha");
}
