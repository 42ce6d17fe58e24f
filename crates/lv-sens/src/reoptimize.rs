//! Re-optimized cases (`lvs sweep --optimize`): each case is flown as given (the open-loop
//! miss) and then optimized again under the mission's `[optimization]`, starting from the
//! nominal optimum with the case's change applied. The change of the optimum from the
//! nominal's, per unit of the swept parameter, is the exchange ratio a design team keeps:
//! kg of payload per kg of a stage's inert mass, per % of its Isp, per s of an ignition.

use crate::cases::Case;
use crate::executor::{case_document, case_record, invalid, CaseRunner};
use crate::optimize::{optimize, problem_of, Optimized, Outcome};
use crate::record::{
    insertion_columns, sweep_row, CaseRecord, InsertionCells, InsertionRecord, SweepRow,
};
use crate::table::{header, Num};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use lv_core::model::Optimization;
use serde::{Serialize, Serializer};

/// How the re-optimization of a case ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReoptimizeStatus {
    /// The solver ended; its outcome says how.
    Solved(Outcome),
    /// The case's optimization could not start (its start could not be flown or set up).
    Failed,
    /// The case itself could not be built, so nothing was flown.
    NotRun,
}

/// Its name, as in the `optimize_status` column.
impl Serialize for ReoptimizeStatus {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl ReoptimizeStatus {
    /// The name in `sweep.csv`: the solver's outcome (`optimal`, `acceptable`,
    /// `budget_exhausted`, `infeasible`, `stopped`), `failed` or `not_run`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Solved(o) => o.name(),
            Self::Failed => "failed",
            Self::NotRun => "not_run",
        }
    }
}

/// What re-optimizing one case gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Reoptimized {
    /// How it ended.
    pub status: ReoptimizeStatus,
    /// Flights the optimization used, finite differences included.
    pub flights: usize,
    /// Solver iterations.
    pub iterations: usize,
    /// The optimum objective (its unit, [`lv_core::model::Objective::quantity`]) when the
    /// solver converged (optimal or acceptable) to a point that meets every goal and limit;
    /// else none: a best point that misses is no optimum.
    pub optimum: Option<f64>,
    /// The optimum less the nominal's.
    pub d_optimum: Option<f64>,
    /// `d_optimum` over the case's change of the swept parameter: the exchange ratio, in
    /// the objective's unit per the parameter's unit (none for the nominal case and for
    /// a case of several changes).
    pub exchange_ratio: Option<f64>,
    /// The solver's scaled KKT dual infeasibility at the end (NaN when it did not run).
    pub kkt_dual_infeasibility: f64,
    /// The free fields' values at the reported point less the nominal optimum's, in their
    /// units, in the problem's order (NaN when there is none).
    pub changes: Vec<f64>,
    /// The insertion at the reported point.
    pub insertion: Option<InsertionRecord>,
    /// Why there is no optimum, when there is none.
    pub reason: String,
}

/// One case of a re-optimized study.
#[derive(Debug, Clone, PartialEq)]
pub struct ReoptimizeRecord {
    /// The case as given (open loop, with the nominal optimum's free values).
    pub open_loop: CaseRecord,
    /// The case re-optimized.
    pub reoptimized: Reoptimized,
}

impl AsRef<CaseRecord> for ReoptimizeRecord {
    fn as_ref(&self) -> &CaseRecord {
        &self.open_loop
    }
}

/// Runs each case open loop, then optimizes it again under `problem`. The study's document
/// is the nominal optimum (`nominal.document`), so each case starts from the optimum's free
/// values with its own change applied.
#[derive(Debug, Clone)]
pub struct Reoptimize<'a> {
    /// The problem, made from the nominal mission (its flight budget is each case's).
    pub problem: &'a Optimization,
    /// The nominal optimum: the objective's reference and the free values' reference.
    pub nominal: &'a Optimized,
    /// The model flown.
    pub dof: Dof,
    /// The bodies whose falls are flown from the case as given (empty: none).
    pub impacts: &'a [String],
}

impl Reoptimized {
    /// A case with no optimization to report (`status` failed or not run), `n` free fields.
    fn none(status: ReoptimizeStatus, n: usize, reason: String) -> Self {
        Self {
            status,
            flights: 0,
            iterations: 0,
            optimum: None,
            d_optimum: None,
            exchange_ratio: None,
            kkt_dual_infeasibility: f64::NAN,
            changes: vec![f64::NAN; n],
            insertion: None,
            reason,
        }
    }
}

impl Reoptimize<'_> {
    fn not_run(&self, open_loop: CaseRecord, reason: String) -> ReoptimizeRecord {
        ReoptimizeRecord {
            reoptimized: Reoptimized::none(
                ReoptimizeStatus::NotRun,
                self.problem.free.len(),
                reason,
            ),
            open_loop,
        }
    }

    /// What the optimization of one case gave, against the nominal optimum.
    fn reoptimized(&self, case: &Case, result: Result<Optimized, String>) -> Reoptimized {
        let o = match result {
            Ok(o) => o,
            Err(reason) => {
                return Reoptimized::none(ReoptimizeStatus::Failed, self.problem.free.len(), reason)
            }
        };
        let converged = o.outcome.converged();
        let met = o.point.meets(self.problem);
        let optimum = o.point.objective.filter(|_| converged && met);
        let reference = self.nominal.point.objective;
        let d_optimum = optimum.zip(reference).map(|(v, r)| v - r);
        let exchange_ratio = match case.changes.as_slice() {
            [(_, delta)] if *delta != 0.0 => d_optimum.map(|d| d / delta),
            _ => None,
        };
        let reason = match (converged, met) {
            (true, true) => String::new(),
            (_, false) => format!(
                "the best point misses a goal or limit ({}; largest violation {:.3e} in tolerances)",
                o.outcome.name(),
                o.point.violation(self.problem)
            ),
            (false, true) => format!("the solver did not converge ({})", o.solver_status),
        };
        Reoptimized {
            status: ReoptimizeStatus::Solved(o.outcome),
            flights: o.flights,
            iterations: o.iterations,
            optimum,
            d_optimum,
            exchange_ratio,
            kkt_dual_infeasibility: o.kkt_dual_infeasibility,
            changes: o
                .point
                .x
                .iter()
                .zip(&self.nominal.point.x)
                .map(|(v, s)| v - s)
                .collect(),
            insertion: o.point.insertion,
            reason,
        }
    }
}

impl CaseRunner for Reoptimize<'_> {
    type Record = ReoptimizeRecord;

    /// Flies with `self.dof` (which the study sets from the same `--dof`).
    fn run(
        &self,
        doc: &MissionDocument,
        case: &Case,
        _dof: Dof,
    ) -> (ReoptimizeRecord, Option<Flight>) {
        let (d, values) = match case_document(doc, case) {
            Ok(dv) => dv,
            Err(record) => {
                let reason = record.reason.clone();
                return (self.not_run(*record, reason), None);
            }
        };
        let mission = match d.build() {
            Ok(m) => m,
            Err(e) => {
                let reason = e.to_string();
                return (self.not_run(invalid(case, reason.clone()), reason), None);
            }
        };
        let flight = fly(&mission, FlightOptions { dof: self.dof });
        let mut open_loop = case_record(case, values, &flight, mission.target);
        open_loop.impacts = crate::record::BodyImpact::all(&mission, &flight, self.impacts);
        // The case's own problem: the same section, its free fields starting from the
        // case's values (the nominal optimum's, or the change where the swept field is free).
        let result = problem_of(&d, Some(self.problem.max_flights))
            .map_err(|e| e.to_string())
            .and_then(|p| optimize(&d, &p, self.dof).map_err(|e| e.to_string()));
        (
            ReoptimizeRecord {
                reoptimized: self.reoptimized(case, result),
                open_loop,
            },
            Some(flight),
        )
    }
}

/// The first columns a re-optimized row adds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
struct ReoptimizeHead {
    optimize_status: ReoptimizeStatus,
    optimize_flights: usize,
    optimize_iterations: usize,
}

/// The optimum's columns: named after the objective's quantity in [`reoptimize_columns`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
struct OptimumCells {
    optimum: Num,
    d_optimum: Num,
    exchange_ratio: Num,
    kkt_dual_infeasibility: Num,
}

/// The last column a re-optimized row adds.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct ReoptimizeReason {
    optimize_reason: String,
}

/// The cells a re-optimized row adds after its open-loop row (empty cells where there is no
/// value).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReoptimizeCells(
    ReoptimizeHead,
    OptimumCells,
    Vec<Num>,
    InsertionCells,
    ReoptimizeReason,
);

/// The cells of `r`.
pub fn reoptimize_cells(r: &Reoptimized) -> ReoptimizeCells {
    let num = |v: Option<f64>| Num(v.unwrap_or(f64::NAN));
    ReoptimizeCells(
        ReoptimizeHead {
            optimize_status: r.status,
            optimize_flights: r.flights,
            optimize_iterations: r.iterations,
        },
        OptimumCells {
            optimum: num(r.optimum),
            d_optimum: num(r.d_optimum),
            exchange_ratio: num(r.exchange_ratio),
            kkt_dual_infeasibility: Num(r.kkt_dual_infeasibility),
        },
        r.changes.iter().copied().map(Num).collect(),
        InsertionCells::of(r.insertion.as_ref()),
        ReoptimizeReason {
            optimize_reason: r.reason.clone(),
        },
    )
}

/// The columns a re-optimized study adds after `base` (the open-loop columns of
/// `sweep.csv`): `optimize_status`, `optimize_flights`, `optimize_iterations`, the optimum
/// as `optimum_<quantity>` (`optimum_payload_mass_kg`), its change from the nominal's as
/// `d_optimum_<quantity>`, `exchange_ratio` (that change per unit of the swept parameter),
/// `kkt_dual_infeasibility`, one `change_<key path>` column per free field (from the
/// nominal optimum), the optimized insertion as `optimized_<column>` and `optimize_reason`.
pub fn reoptimize_columns(base: Vec<String>, problem: &Optimization) -> Vec<String> {
    let head = header(&ReoptimizeHead {
        optimize_status: ReoptimizeStatus::NotRun,
        optimize_flights: 0,
        optimize_iterations: 0,
    });
    let quantity = problem.objective.quantity();
    let optimum = header(&OptimumCells {
        optimum: Num(0.0),
        d_optimum: Num(0.0),
        exchange_ratio: Num(0.0),
        kkt_dual_infeasibility: Num(0.0),
    })
    .into_iter()
    .map(|c| match c.as_str() {
        "optimum" | "d_optimum" => format!("{c}_{quantity}"),
        _ => c,
    });
    let changes = problem.free.iter().map(|f| format!("change_{}", f.path));
    let insertion = insertion_columns()
        .into_iter()
        .map(|c| format!("optimized_{c}"));
    let reason = header(&ReoptimizeReason {
        optimize_reason: String::new(),
    });
    base.into_iter()
        .chain(head)
        .chain(optimum)
        .chain(changes)
        .chain(insertion)
        .chain(reason)
        .collect()
}

/// A re-optimized study's row: the open-loop row, then the re-optimization's cells.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReoptimizeRow(pub SweepRow, pub ReoptimizeCells);

/// One row of a re-optimized `sweep.csv`.
pub fn reoptimize_row(
    r: &ReoptimizeRecord,
    nominal: Option<&InsertionRecord>,
    n_bodies: usize,
) -> ReoptimizeRow {
    ReoptimizeRow(
        sweep_row(&r.open_loop, nominal, n_bodies),
        reoptimize_cells(&r.reoptimized),
    )
}

/// The exchange ratio of one swept parameter from its cases: the least-squares slope of
/// the optimum against the change, through every case of the parameter that has an optimum
/// and the nominal (change 0). With one case each side at ±h it is the central difference
/// (P(+h) − P(−h)) / 2h. None with fewer than two points.
pub fn fitted_ratio(points: &[(f64, f64)]) -> Option<f64> {
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let mean_x = points.iter().map(|p| p.0).sum::<f64>() / n;
    let mean_y = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mean_x) * (p.1 - mean_y)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fitted_ratio_of_a_symmetric_pair_is_the_central_difference() {
        let r = fitted_ratio(&[(-2.0, 10.0), (0.0, 11.0), (2.0, 14.0)]).unwrap();
        assert!((r - 1.0).abs() < 1e-15, "{r}");
        assert_eq!(fitted_ratio(&[(0.0, 1.0)]), None);
        assert_eq!(fitted_ratio(&[(1.0, 1.0), (1.0, 2.0)]), None);
    }
}
