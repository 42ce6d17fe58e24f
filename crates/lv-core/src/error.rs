//! Error types of lv-core.

use thiserror::Error;

/// An environment model was asked for a state it does not define.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EnvironmentError {
    /// The US Standard Atmosphere 1976 starts at −5 km geometric altitude; below that it
    /// is undefined and lvs refuses rather than clamping silently.
    #[error("altitude {alt_m} m is below the US Standard Atmosphere 1976 lower limit of -5000 m")]
    AltitudeBelowAtmosphere {
        /// The requested geometric altitude, m.
        alt_m: f64,
    },
    /// A tabulated atmosphere starts at its first row; below it lvs refuses rather than
    /// extrapolating.
    #[error("altitude {alt_m} m is below the atmosphere table's first row at {bottom_m} m")]
    AltitudeBelowTable {
        /// The requested altitude, m.
        alt_m: f64,
        /// The table's first altitude, m.
        bottom_m: f64,
    },
    /// A NaN or infinite input.
    #[error("{quantity} is not a finite number (got {value})")]
    NonFinite {
        /// What the input was.
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The gravity model was evaluated at the Earth's centre.
    #[error("gravity is undefined at the Earth's centre (|r| = 0)")]
    AtEarthCentre,
}

/// A mission file that cannot be read or that fails validation.
///
/// The message names the source (file path or `<embedded>`), the key path of the bad
/// value inside the file, and the reason: `missions/x.toml: launch.latitude_deg: must be
/// within [-90, 90], got 123`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{source_name}: {key_path}: {reason}")]
pub struct MissionError {
    /// The file the mission came from.
    pub source_name: String,
    /// Dotted key path of the offending value (`launch.latitude_deg`), or `<file>` when
    /// the error is not about one key (I/O, TOML syntax).
    pub key_path: String,
    /// Why the value was rejected.
    pub reason: String,
}

/// A model built from invalid values (a negative mass, a non-monotonic table…). The
/// mission loader wraps it with the file and key path.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{reason}")]
pub struct ModelError {
    /// Why the model cannot be built.
    pub reason: String,
}

impl ModelError {
    /// A model error with this reason.
    pub fn new(reason: impl Into<String>) -> Self {
        Self {
            reason: reason.into(),
        }
    }
}

/// A flight that cannot go on.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FlightError {
    /// An environment model refused the state (e.g. below the atmosphere's range).
    #[error("at t = {t_s} s: {source}")]
    Environment {
        /// Mission time, s.
        t_s: f64,
        /// The model's error.
        source: EnvironmentError,
    },
    /// The state became NaN or infinite.
    #[error("at t = {t_s} s: the state is no longer finite")]
    NonFinite {
        /// Mission time, s.
        t_s: f64,
    },
    /// The inertia tensor could not be inverted.
    #[error("at t = {t_s} s: singular inertia tensor")]
    SingularInertia {
        /// Mission time, s.
        t_s: f64,
    },
    /// The adaptive integrator could not take a step within its tolerance.
    #[error("integrator.relative_tolerance: {reason}")]
    Integrator {
        /// Why (where, and the step and error reached).
        reason: String,
    },
}
