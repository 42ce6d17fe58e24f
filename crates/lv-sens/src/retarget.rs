//! Re-targeted cases: each case is flown as given (the open-loop miss a sensitivity study
//! reports) and then re-targeted with the mission's targeting problem, which says whether
//! the target can still be reached by the free parameters within their bounds, and at what
//! change of them. The open-loop flight is the search's first flight, not an extra one.

use crate::cases::Case;
use crate::executor::{case_document, case_record, invalid, CaseRunner};
use crate::problem::TargetingProblem;
use crate::record::{
    insertion_columns, sweep_row, CaseRecord, InsertionCells, InsertionRecord, SweepRow,
};
use crate::table::{header, Num};
use crate::targeting::TargetingError;
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::params::Parameter;
use serde::{Serialize, Serializer};

/// How the re-targeting of a case ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RetargetStatus {
    /// Every goal within its tolerance.
    Met,
    /// The search stopped short of a goal (budget, bounds, or no better step); the best
    /// point found is reported.
    NotMet,
    /// A flight of the search failed to reach insertion, or the problem does not apply.
    Failed,
    /// The case itself could not be built, so nothing was flown.
    NotRun,
}

/// Its name, as in the `retarget_status` column.
impl Serialize for RetargetStatus {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl RetargetStatus {
    /// The name in `sweep.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Met => "met",
            Self::NotMet => "not_met",
            Self::Failed => "failed",
            Self::NotRun => "not_run",
        }
    }
}

/// What re-targeting one case gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Retargeted {
    /// How it ended.
    pub status: RetargetStatus,
    /// Flights the search used (the first is the case as given).
    pub flights: usize,
    /// The free parameters' values at the result (the best point when not met; NaN when
    /// there is none), in their fields' units, in the problem's order.
    pub values: Vec<f64>,
    /// The same, minus the nominal mission's values: what re-targeting the case costs.
    pub changes: Vec<f64>,
    /// The insertion at the result (the best point when not met).
    pub insertion: Option<InsertionRecord>,
    /// Why, when not met.
    pub reason: String,
}

/// One case of a re-targeted study.
#[derive(Debug, Clone, PartialEq)]
pub struct RetargetRecord {
    /// The case as given (open loop).
    pub open_loop: CaseRecord,
    /// The case re-targeted.
    pub retargeted: Retargeted,
}

impl AsRef<CaseRecord> for RetargetRecord {
    fn as_ref(&self) -> &CaseRecord {
        &self.open_loop
    }
}

/// Runs each case open loop, then re-targets it with `problem`, whose free parameters'
/// starting values (`FreeSpec::start`) are the nominal's: the reported changes are from
/// the nominal, also when the swept parameter is itself free.
#[derive(Debug, Clone)]
pub struct Retarget<'a> {
    /// The problem, made from the nominal mission.
    pub problem: &'a TargetingProblem,
    /// The bodies whose falls are flown from the case as given (empty: none).
    pub impacts: &'a [String],
}

impl CaseRunner for Retarget<'_> {
    type Record = RetargetRecord;

    /// Flies with the problem's model (`TargetingProblem::dof`, which the study sets from
    /// the same `--dof`).
    fn run(
        &self,
        doc: &MissionDocument,
        case: &Case,
        _dof: Dof,
    ) -> (RetargetRecord, Option<Flight>) {
        let problem = self.problem;
        let n = problem.free.len();
        let not_run = |open_loop: CaseRecord| RetargetRecord {
            retargeted: Retargeted {
                status: RetargetStatus::NotRun,
                flights: 0,
                values: vec![f64::NAN; n],
                changes: vec![f64::NAN; n],
                insertion: None,
                reason: "the case could not be built".into(),
            },
            open_loop,
        };
        let (d, values) = match case_document(doc, case) {
            Ok(dv) => dv,
            Err(record) => return (not_run(*record), None),
        };
        let mission = match d.build() {
            Ok(m) => m,
            Err(e) => return (not_run(invalid(case, e.to_string())), None),
        };
        // The search's first flight is the case as given when its free values are within
        // their bounds (the search starts there); otherwise the case is flown on its own.
        let starts_as_given = problem.free.iter().all(|f| {
            Parameter::Path(f.path.clone())
                .nominal(&d.value)
                .is_ok_and(|v| (f.lower..=f.upper).contains(&v))
        });
        let mut first: Option<Flight> = None;
        let result = problem.solve_observed(&d, |f| {
            if first.is_none() && starts_as_given {
                first = Some(f);
            }
        });
        let open_loop_flight =
            first.unwrap_or_else(|| fly(&mission, FlightOptions { dof: problem.dof }));
        let mut open_loop = case_record(case, values, &open_loop_flight, mission.target);
        open_loop.impacts =
            crate::record::BodyImpact::all(&mission, &open_loop_flight, self.impacts);
        let nominal: Vec<f64> = problem.free.iter().map(|f| f.start).collect();
        let changes = |x: &[f64]| x.iter().zip(&nominal).map(|(v, s)| v - s).collect();
        let retargeted = match result {
            Ok(t) => Retargeted {
                status: RetargetStatus::Met,
                flights: t.solution.evaluations,
                changes: changes(&t.solution.x),
                values: t.solution.x,
                insertion: Some(t.insertion),
                reason: String::new(),
            },
            Err(failure) => {
                let flights = failure.evaluations.len();
                match *failure.error {
                    TargetingError::NotMet {
                        goal,
                        residual,
                        tolerance,
                        best,
                        reason,
                        ..
                    } => Retargeted {
                        status: RetargetStatus::NotMet,
                        flights,
                        insertion: failure
                            .evaluations
                            .iter()
                            .rev()
                            .find(|e| e.x == best)
                            .and_then(|e| e.insertion),
                        changes: changes(&best),
                        values: best,
                        reason: format!(
                            "goal {goal} missed by {residual:.4e} (tolerance {tolerance:e}); {reason}"
                        ),
                    },
                    other => Retargeted {
                        status: RetargetStatus::Failed,
                        flights,
                        values: vec![f64::NAN; n],
                        changes: vec![f64::NAN; n],
                        insertion: None,
                        reason: other.to_string(),
                    },
                }
            }
        };
        (
            RetargetRecord {
                open_loop,
                retargeted,
            },
            Some(open_loop_flight),
        )
    }
}

/// The first columns a re-targeted row adds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
struct RetargetHead {
    retarget_status: RetargetStatus,
    retarget_flights: usize,
}

/// The last column a re-targeted row adds.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct RetargetReason {
    retarget_reason: String,
}

/// The cells a re-targeted row adds after its open-loop row: `retarget_status`,
/// `retarget_flights`, the change of each free parameter from the nominal (in the problem's
/// order), the re-targeted insertion and `retarget_reason` (empty cells where there is no
/// value).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RetargetCells(RetargetHead, Vec<Num>, InsertionCells, RetargetReason);

/// The cells of `t`.
pub fn retarget_cells(t: &Retargeted) -> RetargetCells {
    RetargetCells(
        RetargetHead {
            retarget_status: t.status,
            retarget_flights: t.flights,
        },
        t.changes.iter().copied().map(Num).collect(),
        InsertionCells::of(t.insertion.as_ref()),
        RetargetReason {
            retarget_reason: t.reason.clone(),
        },
    )
}

/// The columns a re-targeted study adds after `base` (the open-loop columns of `sweep.csv`
/// or `mc.csv`): `retarget_status`, `retarget_flights`, one `change_<key path>` column per
/// free parameter (its change from the nominal, in the field's unit), the re-targeted
/// insertion as `retargeted_<column>` and `retarget_reason`.
pub fn retarget_columns(base: Vec<String>, problem: &TargetingProblem) -> Vec<String> {
    let head = header(&RetargetHead {
        retarget_status: RetargetStatus::NotRun,
        retarget_flights: 0,
    });
    let changes = problem.free.iter().map(|f| format!("change_{}", f.path));
    let insertion = insertion_columns()
        .into_iter()
        .map(|c| format!("retargeted_{c}"));
    let reason = header(&RetargetReason {
        retarget_reason: String::new(),
    });
    base.into_iter()
        .chain(head)
        .chain(changes)
        .chain(insertion)
        .chain(reason)
        .collect()
}

/// A re-targeted study's row: the open-loop row `B` (of `sweep.csv` or `mc.csv`), then the
/// re-targeting's cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RetargetRow<B>(pub B, pub RetargetCells);

/// One row of a re-targeted `sweep.csv`.
pub fn retarget_row(
    r: &RetargetRecord,
    nominal: Option<&InsertionRecord>,
    n_bodies: usize,
) -> RetargetRow<SweepRow> {
    RetargetRow(
        sweep_row(&r.open_loop, nominal, n_bodies),
        retarget_cells(&r.retargeted),
    )
}
