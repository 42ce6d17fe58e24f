//! The errors that end a command and the exit code each one gives.
//!
//! | code | meaning |
//! |---:|---|
//! | 0 | done as planned (also when stdout is closed early, e.g. `\| head`) |
//! | 1 | a goal not met: `lvs target` stopped without meeting its goals, or `lvs optimize` without meeting its goals and limits or without converging |
//! | 2 | bad input: the mission file, a table it names, an argument; nothing is written |
//! | 3 | a flight ended in `impact` before its plan ended, `diverged` or `guidance_failed`; its outputs are written |
//! | 4 | any other failure (an output that could not be written, for example) |

use lv_core::MissionError;
use std::io;
use std::process::ExitCode;

/// The exit-code table, as `lvs --help` prints it.
pub const EXIT_CODES_HELP: &str = "\
Exit codes:
  0  done as planned (also when stdout is closed early, e.g. | head)
  1  a goal not met: lvs target stopped without meeting its goals, or lvs optimize
     without meeting its goals and limits or without converging
  2  bad input: the mission file, a table it names, an argument; nothing is written
  3  a flight ended in impact before its plan ended, diverged or guidance_failed; its outputs are written
  4  any other failure (an output that could not be written, for example)";

/// Input the user can fix: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// A targeting run that did not meet its goals: exit code 1.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct GoalNotMet(pub String);

/// A flight that ended in `impact` before its plan ended, `diverged` or `guidance_failed`, after its outputs
/// were written: exit code 3.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct FlightEndedEarly(pub String);

/// Whether `e` is, wraps or carries as context an error of type `T`.
fn has<T: std::error::Error + Send + Sync + 'static>(e: &anyhow::Error) -> bool {
    e.downcast_ref::<T>().is_some() || e.chain().any(|c| c.is::<T>())
}

/// The exit code of a command's result (see the table above).
pub fn exit_code(result: &anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(e) => ExitCode::SUCCESS,
        Err(e) if has::<MissionError>(e) || has::<BadInput>(e) => ExitCode::from(2),
        Err(e) if has::<GoalNotMet>(e) => ExitCode::from(1),
        Err(e) if has::<FlightEndedEarly>(e) => ExitCode::from(3),
        Err(_) => ExitCode::from(4),
    }
}

/// Whether the error is a closed standard output, which is not reported.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain()
        .filter_map(|c| c.downcast_ref::<io::Error>())
        .any(|io| io.kind() == io::ErrorKind::BrokenPipe)
}
