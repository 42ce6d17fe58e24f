//! lv-sens: sensitivity studies on lvs missions.
//!
//! Parts with one job each:
//! - the case generators, [`cases`] (one-at-a-time grids) and [`monte_carlo`] (samples
//!   drawn from the mission's dispersions), turn a nominal mission and parameter changes
//!   into numbered cases, case 0 being the nominal;
//! - [`executor`]: runs cases on a rayon pool, each case building its own perturbed
//!   mission from the document (it never reaches into the integrator), a failing case
//!   becoming a record with its status rather than an abort;
//! - [`flight_output`]: one flight's trajectory rows and summary record, as `lvs run`
//!   writes them and Python returns them;
//! - [`mission_file`]: a mission written where it will fly (table paths relocated);
//! - [`record`]: one record per case, emitted in case order whatever the thread count, and
//!   its typed CSV row; [`table`]: those rows written with the `csv` crate, the column
//!   names taken from the row types;
//! - [`targeting`]: a bounded Levenberg–Marquardt solver on finite differences, and
//!   [`problem`]: a mission's targeting problem (free fields, bounds, goals on the
//!   insertion) solved with it, one flight per evaluation (`lvs target`), and
//!   [`retarget`]: a study's cases each flown open loop and then re-targeted
//!   (`lvs sweep --retarget`);
//! - [`optimize`]: a mission's optimization problem (objective, goals, limits, free fields)
//!   solved by direct shooting with an interior point NLP solver (`lvs optimize`)., and
//!   [`reoptimize`]: a study's cases each flown open loop and then optimized again, the
//!   change of the optimum per unit of the parameter its exchange ratio
//!   (`lvs sweep --optimize`).

#![warn(missing_docs)]

pub mod cases;
pub mod executor;
pub mod flight_output;
pub mod mission_file;
pub mod monte_carlo;
#[cfg(feature = "optimize")]
pub mod optimize;
pub mod problem;
pub mod record;
#[cfg(feature = "optimize")]
pub mod reoptimize;
pub mod retarget;
pub mod table;
pub mod targeting;

pub use cases::{oat_cases, Case, CaseSource};
pub use executor::{
    run_case, run_cases, run_cases_against_nominal, run_cases_with, CaseRunner, ExecutorError,
    ExecutorOptions, FlightHook, Hooks, OpenLoop,
};
pub use monte_carlo::MonteCarlo;
pub use problem::{Overrides, TargetingProblem};
pub use record::{CaseRecord, InsertionRecord};
