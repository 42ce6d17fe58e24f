//! One module per subcommand.

pub mod atmosphere;
pub mod check;
pub mod export;
pub mod mc;
pub mod optimize;
pub mod params;
pub mod plot;
pub mod run;
pub mod site;
pub mod study;
pub mod sweep;
pub mod target;
pub mod verify;

use lv_core::mission::{MissionDocument, DEFAULT_MISSION_NAME};
use lv_core::MissionError;
use std::path::Path;

/// `--dof N`: the model of N degrees of freedom (clap reports a bad value, exit code 2).
pub fn parse_dof(text: &str) -> Result<lv_core::dynamics::Dof, String> {
    let count: u8 = text
        .parse()
        .map_err(|_| format!("must be 3 or 6, got {text}"))?;
    lv_core::dynamics::Dof::from_count(count)
}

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

/// The ignition rules of stages 2 and up, and stage 1's after a drop, for printing:
/// `stage 1: clock 5 s (after the drop); stage 2: clock 62 s; …`.
pub fn ignition_rules(m: &lv_core::mission::Mission) -> String {
    use lv_core::mission::IgnitionRule;
    use lv_core::vehicle::StageNumber;
    m.flight
        .ignitions()
        .filter(|(stage, _)| *stage != StageNumber::FIRST || m.flight.stage1_dropped)
        .map(|(stage, rule)| {
            let line = match *rule {
                IgnitionRule::Clock { time_s } if stage == StageNumber::FIRST => {
                    format!("stage 1: clock {time_s} s (after the drop)")
                }
                IgnitionRule::Clock { time_s } => format!("stage {stage}: clock {time_s} s"),
                IgnitionRule::Apogee { offset_s } => {
                    format!("stage {stage}: apogee {offset_s:+.3} s")
                }
                IgnitionRule::AfterBurnout { delay_s } => match stage.below() {
                    Some(below) => {
                        format!("stage {stage}: {delay_s} s after stage {below} burnout")
                    }
                    None => format!("stage {stage}: {delay_s} s after burnout"),
                },
            };
            let top = m.vehicle.is_last(stage);
            let closed = m.flight.guidance_loop == lv_core::model::GuidanceLoop::Closed;
            let guided = closed
                && m.flight.steering.iter().any(|p| {
                    matches!(p.law, lv_core::mission::SteeringLaw::ClosedLoop(l)
                    if l.top_ignition == lv_core::closed_loop::TopIgnition::Guided)
                });
            let line = if top && guided {
                format!("{line} at the latest (guidance may light it earlier)")
            } else {
                line
            };
            let separation = stage.below().and_then(|below| {
                Some((below, m.flight.separation_after_burnout_s[below.index()]?))
            });
            match separation {
                Some((below, d)) => {
                    format!("{line} (stage {below} separates {d} s after its burnout)")
                }
                None => line,
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}
