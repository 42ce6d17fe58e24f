//! A mission's optimization problem (`[optimization]`, `lvs optimize`) solved by direct
//! shooting: every evaluation is one flight of the mission with the free fields set, and the
//! nonlinear program over the free fields is solved with `ripopt`, a primal-dual interior
//! point method (Ipopt's algorithm) with an L-BFGS Hessian.
//!
//! The program, in scaled variables u = x / scale:
//! - objective: the objective quantity over its magnitude at the start, negated when it is
//!   maximized;
//! - one equality per goal: the miss over its tolerance, = 0;
//! - one inequality per limit: the flight's largest value over the limit, ≤ 1.
//!
//! Derivatives are central differences of whole flights, the free parameters stepped by
//! [`Optimization::relative_step`] of their scale, flown in parallel (each flight is
//! independent, so the result does not depend on the thread count). Events are located on
//! the integrator's dense output and a fixed-step grid does not move when a steering node
//! does, so the outputs are smooth in the steering and the differences are not noisy; free
//! event times move the grid and need the larger steps the targeting uses.

use crate::record::InsertionRecord;
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::model::{Objective, Optimization};
use rayon::prelude::*;
use ripopt::{NlpProblem, SolveStatus, SolverOptions};
use std::cell::RefCell;
use std::collections::HashMap;
use std::time::Instant;

/// What one flight gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Free values, in the fields' units.
    pub x: Vec<f64>,
    /// The objective quantity (kg or s; [`Objective::quantity`]), when the flight reached
    /// insertion.
    pub objective: Option<f64>,
    /// Each goal's miss (measured − wanted), in its unit.
    pub misses: Vec<f64>,
    /// Each limit's value on this flight, in its unit.
    pub limit_values: Vec<f64>,
    /// The insertion.
    pub insertion: Option<InsertionRecord>,
    /// The flight's status name (`orbit`, `suborbital`, …).
    pub status: String,
}

impl Point {
    /// The largest violation, in units of each goal's tolerance and each limit's value
    /// (≤ 1 for goals and ≤ 0 for limits where everything is met); infinite without an
    /// insertion.
    pub fn violation(&self, problem: &Optimization) -> f64 {
        if self.objective.is_none() {
            return f64::INFINITY;
        }
        let goals = self
            .misses
            .iter()
            .zip(&problem.goals)
            .map(|(m, g)| m.abs() / g.tolerance - 1.0);
        let limits = self
            .limit_values
            .iter()
            .zip(&problem.limits)
            .map(|(v, l)| v / l.max - 1.0);
        goals
            .chain(limits)
            .fold(f64::NEG_INFINITY, f64::max)
            .max(-1.0)
    }

    /// Whether every goal is within its tolerance and every limit holds.
    pub fn meets(&self, problem: &Optimization) -> bool {
        self.violation(problem) <= 0.0
    }
}

/// How an optimization ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The solver converged to its tolerance (KKT conditions met).
    Optimal,
    /// It converged to the relaxed ("acceptable") tolerances.
    Acceptable,
    /// The flight budget ran out first.
    BudgetExhausted,
    /// The goals and limits could not be met (locally infeasible).
    Infeasible,
    /// The solver stopped otherwise (iteration limit, numerical trouble).
    Stopped,
}

impl Outcome {
    /// Whether the solver converged (optimal, or to its acceptable level).
    pub fn converged(self) -> bool {
        matches!(self, Self::Optimal | Self::Acceptable)
    }

    /// The name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Optimal => "optimal",
            Self::Acceptable => "acceptable",
            Self::BudgetExhausted => "budget_exhausted",
            Self::Infeasible => "infeasible",
            Self::Stopped => "stopped",
        }
    }
}

/// The result of an optimization: the solver's last point, flown, or the best point met
/// before it when the solver's own ended elsewhere.
#[derive(Debug, Clone)]
pub struct Optimized {
    /// How it ended.
    pub outcome: Outcome,
    /// The solver's status, as it names it.
    pub solver_status: String,
    /// The fallback algorithm the solver switched to when its interior point method
    /// failed, if it did.
    pub solver_fallback: Option<String>,
    /// The point reported (flown; [`Point::meets`] says whether it is feasible).
    pub point: Point,
    /// The start, flown.
    pub start: Point,
    /// The mission with the point's values.
    pub document: MissionDocument,
    /// Solver iterations.
    pub iterations: usize,
    /// Flights flown, finite differences included.
    pub flights: usize,
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Scaled dual infeasibility at the end (the KKT stationarity residual,
    /// ‖∇f + Jᵀλ − z‖∞ in the scaled program).
    pub kkt_dual_infeasibility: f64,
    /// Scaled primal infeasibility at the end (largest constraint violation, in tolerances).
    pub kkt_primal_infeasibility: f64,
    /// Complementarity at the end.
    pub kkt_complementarity: f64,
    /// Each goal's multiplier as a sensitivity: the change of the optimum objective (its
    /// unit) per unit increase of the goal's wanted value.
    pub goal_sensitivities: Vec<f64>,
}

/// What went wrong before the solver could start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    /// The start could not be flown or set up.
    #[error("{0}")]
    Setup(String),
}

/// The flights of one optimization, cached by their free values.
struct Shooting<'a> {
    doc: &'a MissionDocument,
    problem: &'a Optimization,
    dof: Dof,
    /// The scaled program's start.
    u0: Vec<f64>,
    /// Magnitude the objective is divided by.
    objective_scale: f64,
    state: RefCell<State>,
}

/// Gradient of the scaled objective and Jacobian of the scaled constraints (rows:
/// constraints) at one point.
type Derivatives = (Vec<f64>, Vec<Vec<f64>>);

#[derive(Default)]
struct State {
    points: HashMap<Vec<u64>, Point>,
    /// Gradient of the scaled objective and Jacobian (rows: constraints) at a point.
    derivatives: HashMap<Vec<u64>, Derivatives>,
    flights: usize,
    /// The feasible point with the best objective, in flight order.
    best: Option<Point>,
    exhausted: bool,
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// The mission at `x`, flown, and what the problem reads from it.
pub fn evaluate(
    doc: &MissionDocument,
    problem: &Optimization,
    dof: Dof,
    x: &[f64],
) -> Result<(Point, Flight), String> {
    let mut d = doc.clone();
    for (f, v) in problem.free.iter().zip(x) {
        d.set_value(&f.path, *v).map_err(|e| e.to_string())?;
    }
    let mission = d.build().map_err(|e| e.to_string())?;
    let flight = fly(&mission, FlightOptions { dof });
    let point = read_point(problem, x, &flight, &mission.earth_rotation);
    Ok((point, flight))
}

fn read_point(
    problem: &Optimization,
    x: &[f64],
    flight: &Flight,
    earth: &lv_core::frames::EarthRotation,
) -> Point {
    let insertion = InsertionRecord::from_flight(flight);
    let status = flight.status.name().to_string();
    let Some(ins) = flight.insertion.as_ref() else {
        return Point {
            x: x.to_vec(),
            objective: None,
            misses: Vec::new(),
            limit_values: Vec::new(),
            insertion,
            status,
        };
    };
    let final_mass = mass_at(flight, ins.t_s);
    let objective = match problem.objective {
        Objective::MaxFinalMass => final_mass,
        Objective::MaxPayload => problem.payload_index().map(|k| x[k]),
        Objective::MinPropellant => {
            let liftoff = flight.rows.first().map(|r| r.diagnostics.mass.mass_kg);
            let dropped: f64 = flight
                .dropped
                .iter()
                .filter(|b| b.t_s <= ins.t_s)
                .map(|b| b.mass_kg)
                .sum();
            liftoff.zip(final_mass).map(|(m0, mf)| m0 - mf - dropped)
        }
        Objective::MinTime => Some(ins.t_s),
    };
    let misses = problem
        .goals
        .iter()
        .map(|g| g.quantity.miss(ins.goal_measure(g.quantity), g.value))
        .collect();
    let limit_values = problem
        .limits
        .iter()
        .map(|l| flight.largest(l.quantity, earth))
        .collect();
    Point {
        x: x.to_vec(),
        objective,
        misses,
        limit_values,
        insertion,
        status,
    }
}

/// The vehicle's mass at mission time `t_s` (the last row at that time: the insertion row).
fn mass_at(flight: &Flight, t_s: f64) -> Option<f64> {
    flight
        .rows
        .iter()
        .rev()
        .find(|r| r.t_s == t_s)
        .map(|r| r.diagnostics.mass.mass_kg)
}

impl Shooting<'_> {
    fn n_constraints(&self) -> usize {
        self.problem.goals.len() + self.problem.limits.len()
    }

    /// Fly the points not flown yet (in parallel), in order; None once the budget is spent.
    fn points(&self, xs: &[Vec<f64>]) -> Option<Vec<Point>> {
        let missing: Vec<&Vec<f64>> = {
            let s = self.state.borrow();
            let mut seen = std::collections::HashSet::new();
            xs.iter()
                .filter(|x| !s.points.contains_key(&bits(x)) && seen.insert(bits(x)))
                .collect()
        };
        {
            let mut s = self.state.borrow_mut();
            if s.flights + missing.len() > self.problem.max_flights {
                s.exhausted = true;
                return None;
            }
            s.flights += missing.len();
        }
        let (doc, problem, dof) = (self.doc, self.problem, self.dof);
        let flown: Vec<Point> = missing
            .par_iter()
            .map(|x| match evaluate(doc, problem, dof, x) {
                Ok((p, _)) => p,
                Err(e) => Point {
                    x: x.to_vec(),
                    objective: None,
                    misses: Vec::new(),
                    limit_values: Vec::new(),
                    insertion: None,
                    status: e,
                },
            })
            .collect();
        let mut s = self.state.borrow_mut();
        for p in flown {
            let better = p.meets(self.problem)
                && s.best.as_ref().is_none_or(|b| {
                    let (pb, bb) = (p.objective.unwrap(), b.objective.unwrap());
                    if self.problem.objective.maximizes() {
                        pb > bb
                    } else {
                        pb < bb
                    }
                });
            if better {
                s.best = Some(p.clone());
            }
            s.points.insert(bits(&p.x), p);
        }
        Some(xs.iter().map(|x| s.points[&bits(x)].clone()).collect())
    }

    fn scaled_objective(&self, p: &Point) -> Option<f64> {
        let sign = if self.problem.objective.maximizes() {
            -1.0
        } else {
            1.0
        };
        p.objective.map(|v| sign * v / self.objective_scale)
    }

    fn scaled_constraints(&self, p: &Point) -> Option<Vec<f64>> {
        p.objective?;
        let goals = p
            .misses
            .iter()
            .zip(&self.problem.goals)
            .map(|(m, g)| m / g.tolerance);
        let limits = p
            .limit_values
            .iter()
            .zip(&self.problem.limits)
            .map(|(v, l)| v / l.max);
        Some(goals.chain(limits).collect())
    }

    /// Central differences of the scaled objective and constraints at `u`.
    fn derivatives(&self, u: &[f64]) -> Option<Derivatives> {
        if let Some(d) = self.state.borrow().derivatives.get(&bits(u)) {
            return Some(d.clone());
        }
        let h = self.problem.relative_step;
        let n = u.len();
        let mut xs = Vec::with_capacity(2 * n);
        for i in 0..n {
            for sign in [1.0, -1.0] {
                let mut v = u.to_vec();
                v[i] += sign * h;
                xs.push(field_values(self.problem, &v));
            }
        }
        let pts = self.points(&xs)?;
        let m = self.n_constraints();
        let mut grad = vec![0.0; n];
        let mut jac = vec![vec![0.0; n]; m];
        for i in 0..n {
            let (p, q) = (&pts[2 * i], &pts[2 * i + 1]);
            let (fp, fq) = (self.scaled_objective(p)?, self.scaled_objective(q)?);
            grad[i] = (fp - fq) / (2.0 * h);
            let (cp, cq) = (self.scaled_constraints(p)?, self.scaled_constraints(q)?);
            for j in 0..m {
                jac[j][i] = (cp[j] - cq[j]) / (2.0 * h);
            }
        }
        let d = (grad, jac);
        self.state
            .borrow_mut()
            .derivatives
            .insert(bits(u), d.clone());
        Some(d)
    }

    fn point(&self, u: &[f64]) -> Option<Point> {
        self.points(&[field_values(self.problem, u)])
            .and_then(|mut v| v.pop())
    }
}

impl NlpProblem for Shooting<'_> {
    fn num_variables(&self) -> usize {
        self.problem.free.len()
    }

    fn num_constraints(&self) -> usize {
        self.n_constraints()
    }

    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64]) {
        for (i, f) in self.problem.free.iter().enumerate() {
            x_l[i] = f.lower / f.scale;
            x_u[i] = f.upper / f.scale;
        }
    }

    fn constraint_bounds(&self, g_l: &mut [f64], g_u: &mut [f64]) {
        let k = self.problem.goals.len();
        for j in 0..k {
            g_l[j] = 0.0;
            g_u[j] = 0.0;
        }
        for j in k..self.n_constraints() {
            g_l[j] = f64::NEG_INFINITY;
            g_u[j] = 1.0;
        }
    }

    fn initial_point(&self, x0: &mut [f64]) {
        x0.copy_from_slice(&self.u0);
    }

    fn objective(&self, x: &[f64], _new_x: bool, obj: &mut f64) -> bool {
        match self.point(x).and_then(|p| self.scaled_objective(&p)) {
            Some(v) => {
                *obj = v;
                true
            }
            None => false,
        }
    }

    fn gradient(&self, x: &[f64], _new_x: bool, grad: &mut [f64]) -> bool {
        match self.derivatives(x) {
            Some((g, _)) => {
                grad.copy_from_slice(&g);
                true
            }
            None => false,
        }
    }

    fn constraints(&self, x: &[f64], _new_x: bool, g: &mut [f64]) -> bool {
        match self.point(x).and_then(|p| self.scaled_constraints(&p)) {
            Some(v) => {
                g.copy_from_slice(&v);
                true
            }
            None => false,
        }
    }

    fn jacobian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        let (m, n) = (self.n_constraints(), self.num_variables());
        let rows = (0..m).flat_map(|j| std::iter::repeat_n(j, n)).collect();
        let cols = (0..m).flat_map(|_| 0..n).collect();
        (rows, cols)
    }

    fn jacobian_values(&self, x: &[f64], _new_x: bool, vals: &mut [f64]) -> bool {
        match self.derivatives(x) {
            Some((_, jac)) => {
                for (dst, src) in vals.iter_mut().zip(jac.iter().flatten()) {
                    *dst = *src;
                }
                true
            }
            None => false,
        }
    }

    fn hessian_structure(&self) -> (Vec<usize>, Vec<usize>) {
        (Vec::new(), Vec::new())
    }

    fn hessian_values(&self, _: &[f64], _: bool, _: f64, _: &[f64], _: &mut [f64]) -> bool {
        // The solver is run with its L-BFGS approximation; no exact Hessian exists.
        false
    }
}

/// Optimizes `doc` under `problem`, flying `dof`, starting from the file's values of the free
/// fields (clamped to their bounds).
pub fn optimize(
    doc: &MissionDocument,
    problem: &Optimization,
    dof: Dof,
) -> Result<Optimized, OptimizeError> {
    let started = Instant::now();
    let x0: Vec<f64> = problem
        .free
        .iter()
        .map(|f| f.start.clamp(f.lower, f.upper))
        .collect();
    let (start, _) = evaluate(doc, problem, dof, &x0).map_err(OptimizeError::Setup)?;
    let objective_scale = start.objective.map_or(1.0, |v| v.abs().max(1.0));
    let shooting = Shooting {
        doc,
        problem,
        dof,
        u0: x0
            .iter()
            .zip(&problem.free)
            .map(|(x, f)| x / f.scale)
            .collect(),
        objective_scale,
        state: RefCell::new(State::default()),
    };
    {
        let mut s = shooting.state.borrow_mut();
        s.flights = 1;
        if start.meets(problem) {
            s.best = Some(start.clone());
        }
        s.points.insert(bits(&x0), start.clone());
    }
    let options = SolverOptions {
        tol: problem.tolerance,
        hessian_approximation_lbfgs: true,
        print_level: 0,
        // The goals are met to a hundredth of their tolerances.
        constr_viol_tol: 1e-2,
        // A tiny primal step ends the solve only when the multipliers no longer move
        // either: started at (or next to) a case's optimum, as `lvs sweep --optimize`
        // starts each case, the primal step is tiny from the first iteration while the
        // multipliers still converge, and Ipopt's default (1e-2) stopped there with the
        // dual infeasibility at 1e-5 (tests/val_exchange_ratios.rs).
        tiny_step_y_tol: 0.0,
        max_iter: problem.max_flights,
        ..SolverOptions::default()
    };
    let result = ripopt::solve(&shooting, &options);
    let state = shooting.state.into_inner();
    let x_end = field_values(problem, &result.x);
    let end = state.points.get(&bits(&x_end)).cloned();
    let outcome = if state.exhausted {
        Outcome::BudgetExhausted
    } else {
        match result.status {
            SolveStatus::Optimal => Outcome::Optimal,
            SolveStatus::Acceptable => Outcome::Acceptable,
            SolveStatus::Infeasible | SolveStatus::LocalInfeasibility => Outcome::Infeasible,
            _ => Outcome::Stopped,
        }
    };
    // The solver's point when it was flown and is no worse than the best feasible flight;
    // else the best feasible flight; else the solver's point (flown now) or the start.
    let point = match (end, state.best) {
        (Some(e), Some(b)) if !e.meets(problem) => b,
        (Some(e), _) => e,
        (None, Some(b)) => b,
        (None, None) => evaluate(doc, problem, dof, &x_end)
            .map(|(p, _)| p)
            .unwrap_or_else(|_| start.clone()),
    };
    let mut document = doc.clone();
    for (f, v) in problem.free.iter().zip(&point.x) {
        document
            .set_value(&f.path, *v)
            .map_err(|e| OptimizeError::Setup(e.to_string()))?;
    }
    let sign = if problem.objective.maximizes() {
        -1.0
    } else {
        1.0
    };
    // The change of the scaled optimum per unit of a goal's scaled constraint is its
    // multiplier λ as ripopt returns it; the goal's wanted value enters the constraint as
    // −value/tolerance. (Checked against re-optimizing with a changed goal in
    // tests/val_optimize_delta3.rs.)
    let goal_sensitivities = problem
        .goals
        .iter()
        .zip(&result.constraint_multipliers)
        .map(|(g, l)| -sign * l * objective_scale / g.tolerance)
        .collect();
    Ok(Optimized {
        outcome,
        solver_status: format!("{:?}", result.status),
        solver_fallback: result.diagnostics.fallback_used.clone(),
        point,
        start,
        document,
        iterations: result.iterations,
        flights: state.flights,
        wall_time_s: started.elapsed().as_secs_f64(),
        kkt_dual_infeasibility: result.diagnostics.final_dual_inf,
        kkt_primal_infeasibility: result.diagnostics.final_primal_inf,
        kkt_complementarity: result.diagnostics.final_compl,
        goal_sensitivities,
    })
}

/// The free fields' values (their units) at the scaled program's variables `u`.
fn field_values(problem: &Optimization, u: &[f64]) -> Vec<f64> {
    u.iter()
        .zip(&problem.free)
        .map(|(u, f)| u * f.scale)
        .collect()
}

/// The optimization problem of `doc`: its `[optimization]`, with `max_flights` in place of
/// the file's when given. A mission without the section is bad input at `optimization`.
pub fn problem_of(
    doc: &MissionDocument,
    max_flights: Option<usize>,
) -> Result<Optimization, lv_core::MissionError> {
    let mission = doc.build()?;
    let mut problem = mission.optimization.ok_or_else(|| lv_core::MissionError {
        source_name: doc.source_name.clone(),
        key_path: "optimization".into(),
        reason: "the mission has no [optimization] section (objective, free, bounds, goals)".into(),
    })?;
    if let Some(n) = max_flights {
        let least = 2 * problem.free.len() + 2;
        if n < least {
            return Err(lv_core::MissionError {
                source_name: doc.source_name.clone(),
                key_path: "--max-flights".into(),
                reason: format!(
                    "{n} flights cannot take one step with {} free fields (at least {least})",
                    problem.free.len()
                ),
            });
        }
        problem.max_flights = n;
    }
    Ok(problem)
}

/// First word of the note lines `lvs optimize` writes (earlier ones are replaced).
const NOTE_WORD: &str = "lvs-optimize:";

impl Optimized {
    /// The tuned mission as TOML: `doc`'s text with the point's values in place, a comment
    /// beside each free value that ends its line saying where it started, and a note
    /// before `[optimization]` saying how they were found and whether every goal and limit
    /// is met (a point that is not is marked NOT MET); `how` is the command.
    pub fn tuned_text(
        &self,
        problem: &Optimization,
        how: &str,
    ) -> Result<String, lv_core::MissionError> {
        use lv_core::model::short_number;
        use lv_core::params::KeyPath;
        let comments: Vec<(KeyPath, String)> = problem
            .free
            .iter()
            .zip(&self.start.x)
            .map(|(f, s)| (f.path.clone(), format!("lvs optimize (from {s})")))
            .collect();
        let met = self.point.meets(problem);
        let mut lines = vec![
            format!("{NOTE_WORD} the free values below were found by `{how}`"),
            format!(
                "{NOTE_WORD} ({}: {} flights, {} iterations, KKT dual infeasibility {:.2e});",
                self.outcome.name(),
                self.flights,
                self.iterations,
                self.kkt_dual_infeasibility
            ),
            format!(
                "{NOTE_WORD} {} = {} (start {}){}",
                problem.objective.quantity(),
                self.point.objective.map_or("none".into(), short_number),
                self.start.objective.map_or("none".into(), short_number),
                if met {
                    "; every goal and limit met:"
                } else {
                    "; NOT MET (the best point found):"
                }
            ),
        ];
        for (g, m) in problem.goals.iter().zip(&self.point.misses) {
            lines.push(format!(
                "{NOTE_WORD}   {} miss {} (tolerance {})",
                g.quantity.name(),
                short_number(*m),
                short_number(g.tolerance)
            ));
        }
        for (l, v) in problem.limits.iter().zip(&self.point.limit_values) {
            lines.push(format!(
                "{NOTE_WORD}   {} = {} (limit {})",
                l.quantity.name(),
                short_number(*v),
                short_number(l.max)
            ));
        }
        let key = KeyPath::parse("optimization").expect("a valid key path");
        self.document.to_toml_text(&comments, Some((&key, &lines)))
    }
}
