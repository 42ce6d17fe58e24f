//! `[optimization]` as a validated model: what `lvs optimize` makes best (the objective),
//! what it must meet (goals on the insertion, limits along the flight) and what it may
//! change (free fields with bounds).

use super::{FreeSpec, GoalSpec};

/// What the optimization makes best.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Maximize the mass at insertion (payload, last stage's inert mass and its unburnt
    /// propellant), kg.
    MaxFinalMass,
    /// Maximize the payload mass, kg (`vehicle.payload.mass_kg` must be free).
    MaxPayload,
    /// Minimize the propellant burnt from lift-off to insertion, kg.
    MinPropellant,
    /// Minimize the insertion time, s.
    MinTime,
}

impl Objective {
    /// Every objective, in the order the documentation lists them.
    pub const ALL: [Self; 4] = [
        Self::MaxFinalMass,
        Self::MaxPayload,
        Self::MinPropellant,
        Self::MinTime,
    ];

    /// The name in `[optimization] objective`.
    pub fn name(self) -> &'static str {
        match self {
            Self::MaxFinalMass => "max_final_mass",
            Self::MaxPayload => "max_payload",
            Self::MinPropellant => "min_propellant",
            Self::MinTime => "min_time",
        }
    }

    /// The objective of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.name() == name)
    }

    /// Whether larger is better.
    pub fn maximizes(self) -> bool {
        matches!(self, Self::MaxFinalMass | Self::MaxPayload)
    }

    /// The quantity's name and unit in reports: `final_mass_kg`.
    pub fn quantity(self) -> &'static str {
        match self {
            Self::MaxFinalMass => "final_mass_kg",
            Self::MaxPayload => "payload_mass_kg",
            Self::MinPropellant => "propellant_burnt_kg",
            Self::MinTime => "insertion_time_s",
        }
    }
}

/// A quantity limited along the whole flight (its largest value over the flight).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathQuantity {
    /// Largest dynamic pressure, Pa.
    MaxQbarPa,
    /// Largest dynamic pressure times total angle of attack, Pa·deg.
    MaxQalphaPaDeg,
    /// Largest axial (thrust less drag along the body) acceleration, g0.
    MaxAxialAccelG,
    /// Largest rate of the attitude in inertial space under thrust, deg/s
    /// ([`crate::flight::Flight::max_attitude_rate_under_thrust`]).
    MaxAttitudeRateDegS,
}

impl PathQuantity {
    /// Every quantity.
    pub const ALL: [Self; 4] = [
        Self::MaxQbarPa,
        Self::MaxQalphaPaDeg,
        Self::MaxAxialAccelG,
        Self::MaxAttitudeRateDegS,
    ];

    /// The key under `[optimization.limits]`.
    pub fn name(self) -> &'static str {
        match self {
            Self::MaxQbarPa => "max_qbar_pa",
            Self::MaxQalphaPaDeg => "max_qalpha_pa_deg",
            Self::MaxAxialAccelG => "max_axial_accel_g",
            Self::MaxAttitudeRateDegS => "max_attitude_rate_deg_s",
        }
    }

    /// The quantity of a key.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }
}

/// One limit: the flight's largest value of `quantity` may not exceed `max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathLimit {
    /// What.
    pub quantity: PathQuantity,
    /// Largest allowed value, in the quantity's unit.
    pub max: f64,
}

/// The checked `[optimization]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimization {
    /// What is made best.
    pub objective: Objective,
    /// The free fields with their bounds (an array field given whole stands for each of
    /// its entries, `pitch_deg[0]`, `pitch_deg[1]`, …).
    pub free: Vec<FreeSpec>,
    /// Goals on the insertion, each met within its tolerance.
    pub goals: Vec<GoalSpec>,
    /// Limits along the flight.
    pub limits: Vec<PathLimit>,
    /// Most flights one optimization may use (finite differences included).
    pub max_flights: usize,
    /// Central-difference step, as a fraction of each free parameter's scale.
    pub relative_step: f64,
    /// Convergence tolerance on the scaled KKT conditions (the solver's `tol`).
    pub tolerance: f64,
}

/// The field a `max_payload` optimization frees and maximizes.
pub const PAYLOAD_MASS_FIELD: &str = "vehicle.payload.mass_kg";

impl Optimization {
    /// Where the payload mass ([`PAYLOAD_MASS_FIELD`]) is among the free fields.
    pub fn payload_index(&self) -> Option<usize> {
        self.free
            .iter()
            .position(|f| f.path.to_string() == PAYLOAD_MASS_FIELD)
    }
}

/// Flights an optimization may use when `[optimization] max_flights` is not given.
pub const DEFAULT_MAX_OPTIMIZATION_FLIGHTS: usize = 20_000;
/// Central-difference step as a fraction of a free parameter's scale, by default.
pub const DEFAULT_OPTIMIZATION_STEP: f64 = 1e-3;
/// Convergence tolerance of the KKT conditions, by default.
pub const DEFAULT_OPTIMIZATION_TOLERANCE: f64 = 1e-6;
