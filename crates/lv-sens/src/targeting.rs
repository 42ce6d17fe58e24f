//! A bounded Levenberg–Marquardt solver on finite-difference sensitivities, for targeting:
//! find free parameters within bounds so that every goal residual is within its tolerance.
//!
//! The solver sees only a residual function (one flight per call in lvs), so its cost is
//! counted in evaluations. Unlike quantities are made comparable by scaling: parameters by
//! a typical size (`scale`), residuals by their tolerances, so that "converged" means
//! every |residual| ≤ its tolerance and the least-squares cost is Σ (r/tol)². Steps are
//! projected onto the bounds; a derivative at an upper bound is taken backwards. After each
//! accepted step the Jacobian is updated by Broyden's rank-one formula rather than flown
//! again; it is recomputed by finite differences only when a step on the updated one fails.
//!
//! Written here rather than taken from a crate: `argmin` has no Levenberg–Marquardt, and
//! the `levenberg-marquardt` crate (a MINPACK port) has no bounds and no per-iteration
//! report; both are needed to say which goal was missed and by how much.

use nalgebra::{DMatrix, DVector};

/// One free parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// Name, for reports.
    pub name: String,
    /// Starting value.
    pub start: f64,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Typical size of a change (the finite-difference step is 1e-3 of it).
    pub scale: f64,
}

/// One goal: a residual (value − target, in the goal's unit) and its tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    /// Name, for reports.
    pub name: String,
    /// Largest acceptable |residual|, in the residual's unit.
    pub tolerance: f64,
}

/// Limits of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// Most residual evaluations (flights), finite differences included.
    pub max_evaluations: usize,
    /// Finite-difference step as a fraction of each parameter's scale.
    pub relative_step: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        Self {
            max_evaluations: 60,
            relative_step: 1e-3,
        }
    }
}

/// What one iteration did.
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    /// Evaluations used so far.
    pub evaluations: usize,
    /// Parameters after the iteration.
    pub x: Vec<f64>,
    /// Residuals there, in the goals' units.
    pub residuals: Vec<f64>,
    /// Largest |residual| / tolerance.
    pub worst_ratio: f64,
    /// Size of the accepted step in scaled units (0 when no step was accepted).
    pub step: f64,
    /// Levenberg–Marquardt damping after the iteration.
    pub damping: f64,
}

/// A solve that met every goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The parameters.
    pub x: Vec<f64>,
    /// The residuals there.
    pub residuals: Vec<f64>,
    /// Evaluations used.
    pub evaluations: usize,
    /// The iterations, in order (the first is the starting point).
    pub iterations: Vec<Iteration>,
}

/// Why a solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TargetingError {
    /// The goals could not all be met; the best point found is reported.
    #[error(
        "goal {goal} not met: residual {residual:.6e} against a tolerance of {tolerance:e} \
         (best point after {evaluations} evaluations: {best:?}); {reason}"
    )]
    NotMet {
        /// The goal farthest outside its tolerance at the best point.
        goal: String,
        /// Its residual there.
        residual: f64,
        /// Its tolerance.
        tolerance: f64,
        /// The best parameters found.
        best: Vec<f64>,
        /// Evaluations used.
        evaluations: usize,
        /// Why the search stopped.
        reason: String,
        /// The iterations.
        iterations: Vec<Iteration>,
    },
    /// The residual function failed (a flight that did not reach insertion, say).
    #[error("evaluation {evaluation} at {x:?} failed: {reason}")]
    Evaluation {
        /// Evaluation number.
        evaluation: usize,
        /// Where.
        x: Vec<f64>,
        /// Why.
        reason: String,
    },
    /// The problem itself is malformed.
    #[error("{0}")]
    Setup(String),
}

/// Solves `residuals(x) ≈ 0` for the free parameters within their bounds.
pub fn solve(
    free: &[FreeParameter],
    goals: &[Goal],
    options: SolverOptions,
    mut residuals: impl FnMut(&[f64]) -> Result<Vec<f64>, String>,
) -> Result<Solution, TargetingError> {
    check_setup(free, goals)?;
    let n = free.len();
    let scale: Vec<f64> = free.iter().map(|p| p.scale).collect();
    let tol: Vec<f64> = goals.iter().map(|g| g.tolerance).collect();
    let mut evaluations = 0;
    let mut evaluate = |x: &[f64], evaluations: &mut usize| -> Result<Vec<f64>, TargetingError> {
        *evaluations += 1;
        let r = residuals(x).map_err(|reason| TargetingError::Evaluation {
            evaluation: *evaluations,
            x: x.to_vec(),
            reason,
        })?;
        if r.len() != goals.len() || r.iter().any(|v| !v.is_finite()) {
            return Err(TargetingError::Evaluation {
                evaluation: *evaluations,
                x: x.to_vec(),
                reason: format!("expected {} finite residuals, got {r:?}", goals.len()),
            });
        }
        Ok(r)
    };
    let normalized =
        |r: &[f64]| DVector::from_iterator(r.len(), r.iter().zip(&tol).map(|(v, t)| v / t));
    let worst = |r: &[f64]| {
        r.iter()
            .zip(&tol)
            .map(|(v, t)| (v / t).abs())
            .fold(0.0, f64::max)
    };

    let mut x: Vec<f64> = free
        .iter()
        .map(|p| p.start.clamp(p.lower, p.upper))
        .collect();
    let mut r = evaluate(&x, &mut evaluations)?;
    let mut damping = 1e-3;
    let mut iterations = vec![Iteration {
        evaluations,
        x: x.clone(),
        residuals: r.clone(),
        worst_ratio: worst(&r),
        step: 0.0,
        damping,
    }];
    let stop =
        |reason: &str, x: &[f64], r: &[f64], evaluations: usize, iterations: Vec<Iteration>| {
            let (k, _) = r
                .iter()
                .zip(&tol)
                .map(|(v, t)| (v / t).abs())
                .enumerate()
                .fold(
                    (0, -1.0),
                    |best, (k, v)| if v > best.1 { (k, v) } else { best },
                );
            TargetingError::NotMet {
                goal: goals[k].name.clone(),
                residual: r[k],
                tolerance: tol[k],
                best: x.to_vec(),
                evaluations,
                reason: reason.to_string(),
                iterations,
            }
        };
    // The Jacobian of the normalized residuals against the scaled parameters, and whether
    // it comes from finite differences at the current point (else from Broyden updates).
    let mut jacobian: Option<(DMatrix<f64>, bool)> = None;
    loop {
        if worst(&r) <= 1.0 {
            return Ok(Solution {
                x,
                residuals: r,
                evaluations,
                iterations,
            });
        }
        let f = normalized(&r);
        let (mut jac, fresh) = match jacobian.take() {
            Some(j) => j,
            None => {
                if evaluations + n + 1 > options.max_evaluations {
                    return Err(stop(
                        "the evaluation budget ran out",
                        &x,
                        &r,
                        evaluations,
                        iterations,
                    ));
                }
                let mut jac = DMatrix::zeros(goals.len(), n);
                for j in 0..n {
                    let h = options.relative_step * scale[j];
                    let backwards = x[j] + h > free[j].upper;
                    let mut xh = x.clone();
                    xh[j] += if backwards { -h } else { h };
                    let rh = evaluate(&xh, &mut evaluations)?;
                    let column = (normalized(&rh) - &f)
                        / if backwards {
                            -options.relative_step
                        } else {
                            options.relative_step
                        };
                    jac.set_column(j, &column);
                }
                (jac, true)
            }
        };
        let cost = f.norm_squared();
        // Damped steps from this Jacobian until one lowers the cost. A step that fails on
        // an updated Jacobian sends the search back to finite differences first.
        let mut accepted = false;
        let mut refresh = false;
        while evaluations < options.max_evaluations {
            let Some(delta) = damped_step(&jac, &f, damping) else {
                damping *= 10.0;
                if damping > 1e8 {
                    break;
                }
                continue;
            };
            let trial: Vec<f64> = (0..n)
                .map(|i| (x[i] + delta[i] * scale[i]).clamp(free[i].lower, free[i].upper))
                .collect();
            let taken = DVector::from_iterator(n, (0..n).map(|i| (trial[i] - x[i]) / scale[i]));
            let step = taken.norm();
            if step < 1e-12 {
                break;
            }
            let rt = evaluate(&trial, &mut evaluations)?;
            let ft = normalized(&rt);
            if ft.norm_squared() < cost {
                damping = (damping / 3.0).max(1e-9);
                // Broyden's update: the Jacobian that explains the step just taken.
                let miss = &ft - &f - &jac * &taken;
                jac += miss * taken.transpose() / (step * step);
                jacobian = Some((jac, false));
                x = trial;
                r = rt;
                iterations.push(Iteration {
                    evaluations,
                    x: x.clone(),
                    residuals: r.clone(),
                    worst_ratio: worst(&r),
                    step,
                    damping,
                });
                accepted = true;
                break;
            }
            if !fresh {
                refresh = true;
                break;
            }
            damping *= 4.0;
            if damping > 1e8 {
                break;
            }
        }
        if !accepted && !refresh {
            let reason = if evaluations >= options.max_evaluations {
                "the evaluation budget ran out"
            } else {
                "no step lowers the misses further (a minimum of the least-squares cost, or a bound)"
            };
            return Err(stop(reason, &x, &r, evaluations, iterations));
        }
    }
}

/// The Levenberg–Marquardt step for normalized residuals `f` and Jacobian `jac` (against
/// scaled parameters) with damping `damping`. With at least as many goals as parameters it
/// solves (JᵀJ + λ diag JᵀJ) δ = −Jᵀf (least squares); with fewer goals it takes the
/// smallest step that meets the linearized goals, δ = −Jᵀ (JJᵀ + λ c I)⁻¹ f, so the
/// remaining freedom is spent on changing the parameters as little as possible.
///
/// The dual form's damping is a multiple of the identity (c = the mean of diag JJᵀ), not
/// of diag JJᵀ: Jᵀ(JJᵀ + μI)⁻¹ = (JᵀJ + μI)⁻¹Jᵀ, so every damped step is a descent
/// direction of the misses and a large λ tends to a short steepest-descent step. Damping
/// by diag JJᵀ weights the goals unequally, and with rows of unlike size (a flight-path
/// angle row 30 times the eccentricity row) its steps could raise the misses however
/// short they were.
fn damped_step(jac: &DMatrix<f64>, f: &DVector<f64>, damping: f64) -> Option<DVector<f64>> {
    if jac.nrows() >= jac.ncols() {
        let mut a = jac.transpose() * jac;
        for i in 0..a.nrows() {
            a[(i, i)] += damping * a[(i, i)].max(1e-12);
        }
        a.lu().solve(&(-(jac.transpose() * f)))
    } else {
        let mut a = jac * jac.transpose();
        let mean_diagonal = (a.trace() / a.nrows() as f64).max(1e-12);
        for i in 0..a.nrows() {
            a[(i, i)] += damping * mean_diagonal;
        }
        a.lu().solve(&(-f)).map(|y| jac.transpose() * y)
    }
}

fn check_setup(free: &[FreeParameter], goals: &[Goal]) -> Result<(), TargetingError> {
    if free.is_empty() || goals.is_empty() {
        return Err(TargetingError::Setup(
            "need at least one free parameter and one goal".into(),
        ));
    }
    for p in free {
        if !(p.lower.is_finite() && p.upper.is_finite() && p.lower < p.upper) {
            return Err(TargetingError::Setup(format!(
                "{}: needs finite bounds lower < upper, got [{}, {}]",
                p.name, p.lower, p.upper
            )));
        }
        if !(p.scale.is_finite() && p.scale > 0.0) {
            return Err(TargetingError::Setup(format!(
                "{}: scale must be > 0, got {}",
                p.name, p.scale
            )));
        }
    }
    for g in goals {
        if !(g.tolerance.is_finite() && g.tolerance > 0.0) {
            return Err(TargetingError::Setup(format!(
                "{}: tolerance must be > 0, got {}",
                g.name, g.tolerance
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn free(name: &str, start: f64, lower: f64, upper: f64) -> FreeParameter {
        FreeParameter {
            name: name.into(),
            start,
            lower,
            upper,
            scale: 1.0,
        }
    }

    fn goal(name: &str, tolerance: f64) -> Goal {
        Goal {
            name: name.into(),
            tolerance,
        }
    }

    #[test]
    fn every_damped_minimum_norm_step_lowers_the_misses_to_first_order() {
        // Two nearly parallel goal rows of unlike size (a flight-path angle and an
        // eccentricity, say): damping by diag JJᵀ gives, for large damping, a direction
        // along which the misses grow (fᵀ JJᵀ diag(JJᵀ)⁻¹ f < 0 for this f). The step must be
        // a descent direction of |f|² at every damping.
        let jac = DMatrix::from_row_slice(2, 3, &[1.0, 0.1, 0.0, 30.0, 0.0, 1.0]);
        let f = DVector::from_column_slice(&[1.0, -1.0]);
        let gradient = jac.transpose() * &f;
        for damping in [0.0, 1e-3, 1.0, 1e3, 1e6] {
            let step = damped_step(&jac, &f, damping).unwrap();
            assert!(
                step.dot(&gradient) < 0.0,
                "damping {damping}: step {step} is not a descent direction"
            );
        }
        // With no damping it meets the linearized goals exactly, with the smallest norm.
        let step = damped_step(&jac, &f, 0.0).unwrap();
        assert!((&jac * &step + &f).norm() < 1e-12);
    }

    #[test]
    fn finds_a_known_root_of_himmelblaus_equations() {
        // x² + y − 11 = 0 and x + y² − 7 = 0 have the root (3, 2) in [0, 5]².
        let s = solve(
            &[free("x", 1.0, 0.0, 5.0), free("y", 1.0, 0.0, 5.0)],
            &[goal("a", 1e-9), goal("b", 1e-9)],
            SolverOptions::default(),
            |x| Ok(vec![x[0] * x[0] + x[1] - 11.0, x[0] + x[1] * x[1] - 7.0]),
        )
        .unwrap();
        assert!(
            (s.x[0] - 3.0).abs() < 1e-8 && (s.x[1] - 2.0).abs() < 1e-8,
            "{:?}",
            s.x
        );
        assert!(s.evaluations <= 60);
        assert!(s
            .iterations
            .windows(2)
            .all(|w| w[1].worst_ratio < w[0].worst_ratio));
        assert_eq!(s.iterations.last().unwrap().evaluations, s.evaluations);
    }

    #[test]
    fn bounds_are_respected_and_an_unreachable_goal_names_itself() {
        // x − 10 = 0 with x ≤ 5: the best it can do is the bound, 5 short.
        let e = solve(
            &[free("x", 1.0, 0.0, 5.0)],
            &[goal("altitude", 0.1)],
            SolverOptions::default(),
            |x| {
                assert!(
                    (0.0..=5.0).contains(&x[0]),
                    "evaluated outside the bounds: {x:?}"
                );
                Ok(vec![x[0] - 10.0])
            },
        )
        .unwrap_err();
        match &e {
            TargetingError::NotMet {
                goal,
                residual,
                best,
                ..
            } => {
                assert_eq!(goal, "altitude");
                assert_eq!(best, &vec![5.0]);
                assert!((residual + 5.0).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().starts_with("goal altitude not met"), "{e}");
    }

    #[test]
    fn a_goal_no_parameter_can_meet_stops_at_the_least_squares_minimum() {
        // x² + 1 is never 0: the search ends near x = 0 with a miss of 1.
        let e = solve(
            &[free("x", 2.0, -5.0, 5.0)],
            &[goal("g", 1e-3)],
            SolverOptions::default(),
            |x| Ok(vec![x[0] * x[0] + 1.0]),
        )
        .unwrap_err();
        let TargetingError::NotMet { best, residual, .. } = e else {
            panic!("{e:?}")
        };
        assert!(best[0].abs() < 1e-3, "{best:?}");
        assert!((residual - 1.0).abs() < 1e-6);
    }

    #[test]
    fn more_goals_than_parameters_is_least_squares() {
        // One parameter, three consistent goals (x = 2 meets all), unlike scales.
        let s = solve(
            &[FreeParameter {
                scale: 10.0,
                ..free("x", 0.0, -100.0, 100.0)
            }],
            &[goal("m", 1e-6), goal("km", 1e-9), goal("deg", 1e-4)],
            SolverOptions::default(),
            |x| Ok(vec![1000.0 * (x[0] - 2.0), x[0] - 2.0, 57.3 * (x[0] - 2.0)]),
        )
        .unwrap();
        assert!((s.x[0] - 2.0).abs() < 1e-9, "{:?}", s.x);
    }

    #[test]
    fn fewer_goals_than_parameters_take_the_smallest_change() {
        // x + 2y = 5 from (0, 0): of the line of solutions, (1, 2) is the nearest.
        let s = solve(
            &[free("x", 0.0, -10.0, 10.0), free("y", 0.0, -10.0, 10.0)],
            &[goal("g", 1e-9)],
            SolverOptions::default(),
            |x| Ok(vec![x[0] + 2.0 * x[1] - 5.0]),
        )
        .unwrap();
        assert!(
            (s.x[0] - 1.0).abs() < 1e-6 && (s.x[1] - 2.0).abs() < 1e-6,
            "{:?}",
            s.x
        );
    }

    #[test]
    fn failing_evaluations_and_bad_setups_are_errors() {
        let e = solve(
            &[free("x", 0.0, -1.0, 1.0)],
            &[goal("g", 1.0)],
            SolverOptions::default(),
            |_| Err("impact".into()),
        )
        .unwrap_err();
        assert!(
            matches!(e, TargetingError::Evaluation { evaluation: 1, .. }),
            "{e:?}"
        );
        let e = solve(
            &[free("x", 0.0, 1.0, -1.0)],
            &[goal("g", 1.0)],
            SolverOptions::default(),
            |x| Ok(vec![x[0]]),
        )
        .unwrap_err();
        assert!(e.to_string().contains("lower < upper"), "{e}");
    }
}
