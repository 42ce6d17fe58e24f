//! A mission's targeting problem: the free parameters with their bounds and the goals on the
//! insertion, from `[targeting]` (or given on the command line; the loader,
//! [`MissionDocument::targeting_problem`], checks both), and the flights that evaluate it
//! with the [`crate::targeting`] solver.
//!
//! A free parameter is a field of the mission file (a named parameter stands for its field:
//! `stage4_ignition` is `flight.ignition[2].time_s` under a clock rule); its values and
//! bounds are the field's own, in the file's unit. A goal is an insertion quantity with a
//! wanted value and a tolerance; the value defaults to the `[target]` one.

use crate::record::InsertionRecord;
use crate::targeting::{solve, FreeParameter, Goal, Solution, SolverOptions, TargetingError};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::model::{short_number, FreeSpec, GoalQuantity, GoalRequest, GoalSpec};
use lv_core::params::{KeyPath, Parameter};
use lv_core::MissionError;

/// Finite-difference step as a fraction of each free parameter's scale. A change of an
/// event time moves the fixed-step integration grid behind it, which puts about 1 m of
/// noise on the insertion altitude; with 1 % of a 1 s scale (10 ms) that noise is about
/// 1 % of the derivative, where 0.1 % (1 ms) gave derivatives of the wrong sign.
pub const FD_RELATIVE_STEP: f64 = 1e-2;

/// What the command line puts in place of the mission's `[targeting]` lists.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// `--free`.
    pub free: Option<Vec<String>>,
    /// `--goal`.
    pub goals: Option<Vec<GoalRequest>>,
}

/// How the freedom left by the goals is used, for the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freedom {
    /// As many goals as free parameters: the goals fix the solution.
    Square,
    /// More goals than free parameters: the sum of squared misses over tolerances is
    /// minimized.
    LeastSquares,
    /// Fewer goals: of the parameters that meet them, those nearest the start (in units of
    /// each one's scale) are taken.
    SmallestChange,
}

impl Freedom {
    /// A sentence for the report.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Square => "as many goals as free parameters: the goals fix the solution",
            Self::LeastSquares => {
                "more goals than free parameters: least squares of the misses over their tolerances"
            }
            Self::SmallestChange => {
                "fewer goals than free parameters: cost = the change from the starting values \
                 (in units of each parameter's scale), made as small as the goals allow"
            }
        }
    }
}

/// A checked targeting problem.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetingProblem {
    /// Free parameters.
    pub free: Vec<FreeSpec>,
    /// Goals.
    pub goals: Vec<GoalSpec>,
    /// Most flights.
    pub max_flights: usize,
    /// Model flown.
    pub dof: Dof,
}

/// What one flight of a targeting run gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The free parameters' values.
    pub x: Vec<f64>,
    /// The insertion, when the flight reached one.
    pub insertion: Option<InsertionRecord>,
}

/// A targeting run that met its goals.
#[derive(Debug, Clone)]
pub struct Targeted {
    /// The solver's result.
    pub solution: Solution,
    /// The mission with the solution's values.
    pub document: MissionDocument,
    /// The insertion there.
    pub insertion: InsertionRecord,
    /// Every flight, in order (the first is the mission as given).
    pub evaluations: Vec<Evaluation>,
    /// Whether every goal is met (false for the best point of a run that failed,
    /// [`NotTargeted::best_point`]).
    pub met: bool,
}

/// A targeting run that did not.
#[derive(Debug, Clone)]
pub struct NotTargeted {
    /// Why.
    pub error: Box<TargetingError>,
    /// Every flight, in order.
    pub evaluations: Vec<Evaluation>,
}

impl TargetingProblem {
    /// The problem of `doc`: `[targeting]` with the command line's lists in place of its own.
    /// Errors name the key path (`targeting.bounds.stage4_ignition`, or `--free` / `--goal`
    /// for what came from the command line).
    pub fn from_document(
        doc: &MissionDocument,
        overrides: &Overrides,
        dof: Dof,
    ) -> Result<Self, MissionError> {
        let mission = doc.build()?;
        let t = doc.targeting_problem(
            &mission,
            overrides.free.as_deref(),
            overrides.goals.as_deref(),
        )?;
        Ok(Self {
            free: t.free,
            goals: t.goals,
            max_flights: t.max_flights,
            dof,
        })
    }

    /// How the freedom left by the goals is used.
    pub fn freedom(&self) -> Freedom {
        use std::cmp::Ordering::*;
        match self.goals.len().cmp(&self.free.len()) {
            Equal => Freedom::Square,
            Greater => Freedom::LeastSquares,
            Less => Freedom::SmallestChange,
        }
    }

    /// `doc` with the free parameters at `x`.
    pub fn with_values(&self, doc: &MissionDocument, x: &[f64]) -> Result<MissionDocument, String> {
        let mut d = doc.clone();
        for (f, v) in self.free.iter().zip(x) {
            d.set_value(&f.path, *v).map_err(|e| e.to_string())?;
        }
        Ok(d)
    }

    /// Re-targets `doc`, starting from its own values of the free parameters (clamped to
    /// their bounds). Each evaluation is one flight.
    pub fn solve(&self, doc: &MissionDocument) -> Result<Targeted, NotTargeted> {
        self.solve_observed(doc, |_| {})
    }

    /// [`TargetingProblem::solve`], handing each flight to `observe` once it is evaluated
    /// (the first is `doc` as given, when its free values are within their bounds).
    pub fn solve_observed(
        &self,
        doc: &MissionDocument,
        mut observe: impl FnMut(Flight),
    ) -> Result<Targeted, NotTargeted> {
        let mut evaluations = Vec::new();
        let mut free = Vec::with_capacity(self.free.len());
        for f in &self.free {
            let start = Parameter::Path(f.path.clone())
                .nominal(&doc.value)
                .map_err(|e| NotTargeted {
                    error: Box::new(TargetingError::Setup(e.to_string())),
                    evaluations: Vec::new(),
                })?;
            free.push(FreeParameter {
                name: f.name.clone(),
                start,
                lower: f.lower,
                upper: f.upper,
                scale: f.scale,
            });
        }
        let goals: Vec<Goal> = self
            .goals
            .iter()
            .map(|g| Goal {
                name: g.quantity.name().to_string(),
                tolerance: g.tolerance,
            })
            .collect();
        let options = SolverOptions {
            max_evaluations: self.max_flights,
            relative_step: FD_RELATIVE_STEP,
        };
        let result = solve(&free, &goals, options, |x| {
            let d = self.with_values(doc, x)?;
            let m = d.build().map_err(|e| e.to_string())?;
            let f = fly(&m, FlightOptions { dof: self.dof });
            evaluations.push(Evaluation {
                x: x.to_vec(),
                insertion: InsertionRecord::from_flight(&f),
            });
            let residuals = match f.insertion.as_ref() {
                Some(i) => Ok(self
                    .goals
                    .iter()
                    .map(|g| g.quantity.miss(i.goal_measure(g.quantity), g.value))
                    .collect()),
                None => Err(format!(
                    "the flight ended without insertion (status {})",
                    f.status.name()
                )),
            };
            observe(f);
            residuals
        });
        match result {
            Ok(solution) => {
                let insertion = evaluations
                    .iter()
                    .rev()
                    .find(|e| e.x == solution.x)
                    .and_then(|e| e.insertion)
                    .expect("the solution was flown and reached insertion");
                let document = self
                    .with_values(doc, &solution.x)
                    .expect("the solution's values were applied before");
                Ok(Targeted {
                    solution,
                    document,
                    insertion,
                    evaluations,
                    met: true,
                })
            }
            Err(error) => Err(NotTargeted {
                error: Box::new(error),
                evaluations,
            }),
        }
    }
}

impl NotTargeted {
    /// The best point of a search that stopped short of its goals (within the bounds, the
    /// budget or the steps it could take), as a [`Targeted`] marked not met: its values,
    /// the mission with them, and its insertion. None when the search failed otherwise
    /// (a flight without insertion, a bad setup).
    pub fn best_point(
        &self,
        problem: &TargetingProblem,
        doc: &MissionDocument,
    ) -> Option<Targeted> {
        let TargetingError::NotMet {
            best,
            evaluations,
            iterations,
            ..
        } = self.error.as_ref()
        else {
            return None;
        };
        let insertion = self
            .evaluations
            .iter()
            .rev()
            .find(|e| e.x == *best)
            .and_then(|e| e.insertion)?;
        let document = problem.with_values(doc, best).ok()?;
        // The goals' misses at the best point, as the search measured them.
        let residuals = iterations
            .iter()
            .rev()
            .find(|it| it.x == *best)
            .map(|it| it.residuals.clone())
            .unwrap_or_default();
        Some(Targeted {
            solution: Solution {
                x: best.clone(),
                residuals,
                evaluations: *evaluations,
                iterations: iterations.clone(),
            },
            document,
            insertion,
            evaluations: self.evaluations.clone(),
            met: false,
        })
    }
}

impl Targeted {
    /// The tuned mission as TOML: `doc`'s text with the solution's values (and any other
    /// changes `doc` carries) in place, a comment beside each free value saying where it
    /// started, and a note before `[targeting]` saying how they were found; `how` is the
    /// command that found them, for the note.
    pub fn tuned_text(
        &self,
        problem: &TargetingProblem,
        how: &str,
    ) -> Result<String, MissionError> {
        let start = &self.solution.iterations[0].x;
        let flights = self.solution.evaluations;
        let comments: Vec<(KeyPath, String)> = problem
            .free
            .iter()
            .zip(start)
            .map(|(f, s)| (f.path.clone(), format!("lvs target (from {s})")))
            .collect();
        let mut lines = vec![
            format!("{NOTE_WORD} the free values below were found by `{how}`"),
            format!(
                "{NOTE_WORD} ({} flights, {}){}; from the start values:",
                flights,
                problem.dof,
                if self.met {
                    ""
                } else {
                    ", NOT MET: the best point found, missing a goal"
                }
            ),
        ];
        for ((f, s), x) in problem.free.iter().zip(start).zip(&self.solution.x) {
            lines.push(format!("{NOTE_WORD}   {} = {s} -> {x}", f.path));
        }
        lines.push(format!("{NOTE_WORD} insertion against the goals:"));
        let values = insertion_values(&self.insertion);
        for g in &problem.goals {
            lines.push(format!(
                "{NOTE_WORD}   {} = {} (goal {})",
                g.quantity.name(),
                short_number(values(g.quantity)),
                g.wanted()
            ));
        }
        let targeting = KeyPath::parse("targeting").expect("a valid key path");
        self.document
            .to_toml_text(&comments, Some((&targeting, &lines)))
    }
}

/// First word of the note lines `lvs target` writes (earlier ones are replaced).
const NOTE_WORD: &str = "lvs-target:";

/// The goal quantities of an insertion record (the eccentricity as e, not e·cos ν).
pub fn insertion_values(i: &InsertionRecord) -> impl Fn(GoalQuantity) -> f64 + '_ {
    move |q| match q {
        GoalQuantity::AltGeodeticM => i.alt_geodetic_m,
        GoalQuantity::RadialAltM => i.radial_alt_m,
        GoalQuantity::MeanAltM => i.mean_alt_m,
        GoalQuantity::VInertialMps => i.v_inertial_mps,
        GoalQuantity::GammaInertialDeg => i.gamma_inertial_deg,
        GoalQuantity::InclinationDeg => i.inclination_deg,
        GoalQuantity::Ecc => i.ecc,
        GoalQuantity::PerigeeAltM => i.perigee_alt_m,
        GoalQuantity::ApogeeAltM => i.apogee_alt_m,
        GoalQuantity::SemiMajorAxisM => i.semi_major_axis_m,
        GoalQuantity::Eccentricity => i.ecc,
        GoalQuantity::RaanDeg => i.raan_deg,
        GoalQuantity::ArgPerigeeDeg => i.arg_perigee_deg,
    }
}
