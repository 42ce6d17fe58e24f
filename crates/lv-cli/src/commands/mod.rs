//! One module per subcommand.

pub mod atmosphere;
pub mod check;
pub mod mc;
pub mod params;
pub mod run;
pub mod site;
pub mod study;
pub mod sweep;

use lv_core::mission::{MissionDocument, DEFAULT_MISSION_NAME};
use lv_core::MissionError;
use std::path::Path;

/// The mission document named on the command line, or the embedded default.
pub fn load_document(path: Option<&Path>) -> Result<MissionDocument, MissionError> {
    match path {
        Some(p) => MissionDocument::from_file(p),
        None => MissionDocument::default_mission(),
    }
}

/// How a mission is named in output.
pub fn source_label(path: Option<&Path>) -> String {
    path.map(|p| p.display().to_string())
        .unwrap_or_else(|| DEFAULT_MISSION_NAME.to_string())
}
