//! lv-core: the physics of lvs.
//!
//! Everything inside is SI (m, s, kg, N, rad, K, Pa); degrees and kilometres appear only
//! at the edges (mission files, printed output) and then in the field name. Frames are
//! named in identifiers (`r_ecef`, `v_ned`, `dcm_ned_from_ecef`); [`frames`] owns every
//! rotation in the project.
//!
//! Data flows one way: a mission file ([`mission::MissionConfig`], serde) is checked by
//! [`mission::MissionDocument::build`] into the validated runtime model ([`model::Mission`],
//! also `mission::Mission`), which is all the physics reads.

#![warn(missing_docs)]

pub mod closed_loop;
pub mod control;
pub mod dynamics;
pub mod environment;
pub mod error;
pub mod flight;
pub mod frames;
pub mod guidance;
pub mod iip;
pub mod impact;
pub mod integrate;
pub mod math;
pub mod mission;
pub mod model;
pub mod navigation;
pub mod orbit;
pub mod params;
pub mod saturation;
pub mod vehicle;

pub use error::{EnvironmentError, FlightError, MissionError, ModelError};
