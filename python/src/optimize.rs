//! `optimize`: a mission's `[optimization]` solved as `lvs optimize` solves it (direct
//! shooting through ripopt), with the GIL released.

use crate::errors::{from_mission, lvs_error};
use crate::mission::{parse_dof, Mission};
use lv_sens::optimize::{optimize as solve, problem_of};
use pyo3::prelude::*;
use serde::Serialize;

/// One goal at the reported point.
#[derive(Serialize)]
struct GoalReport {
    quantity: &'static str,
    value: f64,
    tolerance: f64,
    miss: Option<f64>,
    /// d(optimum objective) / d(goal value), the objective's unit per the goal's.
    sensitivity: f64,
}

/// One limit at the reported point.
#[derive(Serialize)]
struct LimitReport {
    quantity: &'static str,
    max: f64,
    value: Option<f64>,
}

/// One free field, start and optimum, in its unit.
#[derive(Serialize)]
struct FreeReport {
    path: String,
    start: f64,
    optimum: f64,
}

/// What `lvs optimize` prints, as data.
#[derive(Serialize)]
struct Report {
    outcome: &'static str,
    solver_status: String,
    solver_fallback: Option<String>,
    /// Every goal within its tolerance and every limit held at the reported point.
    met: bool,
    /// The solver ended optimal or acceptable.
    converged: bool,
    objective: &'static str,
    optimum: Option<f64>,
    start: Option<f64>,
    flights: usize,
    iterations: usize,
    wall_time_s: f64,
    kkt_dual_infeasibility: f64,
    kkt_primal_infeasibility: f64,
    kkt_complementarity: f64,
    goals: Vec<GoalReport>,
    limits: Vec<LimitReport>,
    free: Vec<FreeReport>,
}

/// Optimizes `mission` under its `[optimization]` section, flying `dof` (3 or 6), with at
/// most `max_flights` flights (default: the section's). Returns the tuned mission (the
/// reported point's values; the best point found when it does not meet the goals) and the
/// report as JSON text. A mission without the section is bad input at `optimization`.
#[pyfunction]
#[pyo3(signature = (mission, dof = 3, max_flights = None))]
pub fn optimize(
    py: Python<'_>,
    mission: &Mission,
    dof: u8,
    max_flights: Option<usize>,
) -> PyResult<(Mission, String)> {
    let dof = parse_dof(dof)?;
    let problem = problem_of(&mission.doc, max_flights).map_err(from_mission)?;
    let r = py
        .allow_threads(|| solve(&mission.doc, &problem, dof))
        .map_err(lvs_error)?;
    let report = Report {
        outcome: r.outcome.name(),
        solver_status: r.solver_status.clone(),
        solver_fallback: r.solver_fallback.clone(),
        met: r.point.meets(&problem),
        converged: r.outcome.converged(),
        objective: problem.objective.quantity(),
        optimum: r.point.objective,
        start: r.start.objective,
        flights: r.flights,
        iterations: r.iterations,
        wall_time_s: r.wall_time_s,
        kkt_dual_infeasibility: r.kkt_dual_infeasibility,
        kkt_primal_infeasibility: r.kkt_primal_infeasibility,
        kkt_complementarity: r.kkt_complementarity,
        goals: problem
            .goals
            .iter()
            .enumerate()
            .map(|(k, g)| GoalReport {
                quantity: g.quantity.name(),
                value: g.value,
                tolerance: g.tolerance,
                miss: r.point.misses.get(k).copied(),
                sensitivity: r.goal_sensitivities.get(k).copied().unwrap_or(f64::NAN),
            })
            .collect(),
        limits: problem
            .limits
            .iter()
            .enumerate()
            .map(|(k, l)| LimitReport {
                quantity: l.quantity.name(),
                max: l.max,
                value: r.point.limit_values.get(k).copied(),
            })
            .collect(),
        free: problem
            .free
            .iter()
            .zip(r.start.x.iter().zip(&r.point.x))
            .map(|(f, (s, o))| FreeReport {
                path: f.path.to_string(),
                start: *s,
                optimum: *o,
            })
            .collect(),
    };
    let text = serde_json::to_string(&report).map_err(lvs_error)?;
    Ok((Mission::checked(r.document)?, text))
}
