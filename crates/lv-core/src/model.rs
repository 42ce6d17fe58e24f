//! The validated runtime model of a mission: what the physics (guidance, control,
//! dynamics, the flight sequencer) reads. It sits below the physics and knows nothing of
//! the file format; [`crate::mission`] reads a file's TOML into its serde mirror and builds
//! these types from it, so that a [`Mission`] cannot be invalid.

use crate::environment::{AtmosphereModel, GravityModel, WindModel};
use crate::frames::{EarthRotation, Epoch, Geodetic, PlanetShape, Vector3};
use crate::params::{Dispersion, Parameter};
use crate::vehicle::numbered;
use crate::vehicle::Vehicle;
use serde::Deserialize;

mod optimization;
mod targeting;
pub use optimization::{
    Objective, Optimization, PathLimit, PathQuantity, DEFAULT_MAX_OPTIMIZATION_FLIGHTS,
    DEFAULT_OPTIMIZATION_STEP, DEFAULT_OPTIMIZATION_TOLERANCE, PAYLOAD_MASS_FIELD,
};
pub use targeting::{
    short_number, FreeSpec, GoalQuantity, GoalRequest, GoalSpec, Targeting, DEFAULT_MAX_FLIGHTS,
};

/// The frame body rates are measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyRateFrame {
    /// Inertial space.
    Inertial,
    /// The local NED frame (which turns with the Earth and with the transport rate).
    Ned,
}

/// Integration method.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorMethod {
    /// Fixed-step classical Runge–Kutta (the paper's).
    #[default]
    Rk4,
    /// Embedded adaptive Runge–Kutta with error control.
    Adaptive,
}

/// The target orbit and its accuracy band.
///
/// Orbit altitudes are measured above the planet's equatorial radius (WGS-84's by
/// default), as launch providers quote them: `mean_altitude_m` is the semi-major axis less
/// that radius, so a circular target's is its radius less the equatorial radius (a
/// geodetic altitude would vary by kilometres around a polar orbit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// The radius altitudes are above, m.
    pub reference_radius_m: f64,
    /// Mean altitude a − R_eq, m.
    pub mean_altitude_m: f64,
    /// Inertial velocity at insertion, m/s.
    pub velocity_mps: f64,
    /// Inclination, rad.
    pub inclination_rad: f64,
    /// Eccentricity.
    pub eccentricity: f64,
    /// ± orbit altitude (perigee and apogee each), m.
    pub altitude_tolerance_m: f64,
    /// ± inclination, rad.
    pub inclination_tolerance_rad: f64,
}

impl Target {
    /// Semi-major axis, m.
    pub fn semi_major_axis_m(&self) -> f64 {
        self.mean_altitude_m + self.reference_radius_m
    }

    /// Perigee altitude above the equatorial radius, m.
    pub fn perigee_altitude_m(&self) -> f64 {
        self.semi_major_axis_m() * (1.0 - self.eccentricity) - self.reference_radius_m
    }

    /// Apogee altitude above the equatorial radius, m.
    pub fn apogee_altitude_m(&self) -> f64 {
        self.semi_major_axis_m() * (1.0 + self.eccentricity) - self.reference_radius_m
    }

    /// The verdict on an orbit: within the injection accuracy limits when the flight
    /// reached orbit (`reached_orbit`: status `orbit`), its perigee and apogee altitudes
    /// (m, above the equatorial radius) are each within ± the altitude tolerance of the
    /// target's, and its inclination (rad) within ± the inclination tolerance.
    pub fn within_limits(
        &self,
        reached_orbit: bool,
        perigee_alt_m: f64,
        apogee_alt_m: f64,
        inclination_rad: f64,
    ) -> bool {
        reached_orbit
            && (perigee_alt_m - self.perigee_altitude_m()).abs() <= self.altitude_tolerance_m
            && (apogee_alt_m - self.apogee_altitude_m()).abs() <= self.altitude_tolerance_m
            && (inclination_rad - self.inclination_rad).abs() <= self.inclination_tolerance_rad
    }
}

/// The pitch-over manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pitchover {
    /// Start, s after lift-off.
    pub start_s: f64,
    /// End, s after lift-off.
    pub end_s: f64,
    /// Manoeuvre angle, rad.
    pub angle_rad: f64,
}

/// When the fairing goes: the first condition met.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FairingJettison {
    /// Time after lift-off, s.
    pub time_s: Option<f64>,
    /// Altitude, m.
    pub altitude_m: Option<f64>,
    /// Dynamic pressure below which (after max-q), Pa.
    pub qbar_below_pa: Option<f64>,
}

/// An attitude law (angles in rad).
#[derive(Debug, Clone, PartialEq)]
pub enum SteeringLaw {
    /// Zero angle of attack and sideslip.
    GravityTurn,
    /// Hold the attitude held at the phase start.
    InertialHold,
    /// Pitch above the local horizontal against time.
    PitchProgram {
        /// Times after lift-off, s (increasing).
        time_s: Vec<f64>,
        /// Pitch, rad.
        pitch_rad: Vec<f64>,
    },
    /// Local horizontal plus an offset.
    LocalHorizontal {
        /// Pitch offset, rad.
        pitch_offset_rad: f64,
    },
    /// Pitch and yaw against time in the launch inertial frame (the launch site's NED
    /// frame at lift-off, fixed in ECI), interpolated linearly: a continuous attitude made
    /// for optimization.
    InertialProgram {
        /// Times (mission times for a phase on the clock, times since its start for one
        /// keyed to an event), s (increasing).
        time_s: Vec<f64>,
        /// Elevation of the body x axis above the launch horizontal plane, rad.
        pitch_rad: Vec<f64>,
        /// Azimuth of the body x axis from the launch north toward east, rad.
        yaw_rad: Vec<f64>,
        /// Whether the attitude commanded at the phase start is a first node before the
        /// table's (a command continuous into the phase).
        from_current_attitude: bool,
    },
    /// tan θ = (a + b τ) / (c + d τ), τ the time since the phase start, θ the elevation of
    /// the body x axis in the launch inertial frame, at a fixed azimuth there.
    BilinearTangent {
        /// a (dimensionless).
        a: f64,
        /// b, 1/s.
        b_per_s: f64,
        /// c (dimensionless).
        c: f64,
        /// d, 1/s.
        d_per_s: f64,
        /// Azimuth of the body x axis from the launch north toward east, rad.
        yaw_rad: f64,
    },
    /// Closed-loop guidance to a target at the top stage's cutoff, solved again every
    /// cycle ([`crate::closed_loop`]).
    ClosedLoop(crate::closed_loop::ClosedLoopLaw),
}

/// A steering phase.
#[derive(Debug, Clone, PartialEq)]
pub struct SteeringPhase {
    /// When it starts.
    pub start: PhaseStart,
    /// Law (a pitch program's times are mission times for a phase on the clock, times
    /// since its start for one keyed to an event).
    pub law: SteeringLaw,
}

/// When a steering phase starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PhaseStart {
    /// At a mission time, s after lift-off.
    Clock {
        /// Time, s.
        time_s: f64,
    },
    /// At an offset after a stage's event.
    AfterEvent {
        /// The event.
        event: StageEvent,
        /// Its stage.
        stage: crate::vehicle::StageNumber,
        /// Delay after it, s (≥ 0).
        offset_s: f64,
        /// Which of the stage's burns, from 1 (later burns are restarts; separation has
        /// only 1).
        burn: u32,
    },
    /// Once the geodetic altitude climbs through `m`, m.
    Altitude {
        /// Altitude, m.
        m: f64,
    },
    /// Once the dynamic pressure falls below `pa` after max-q, Pa.
    QbarBelow {
        /// Dynamic pressure, Pa.
        pa: f64,
    },
}

/// A stage's event that a steering phase can be keyed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StageEvent {
    /// The stage lights.
    Ignition,
    /// Its burn ends: burnout, or a cutoff on a condition.
    Burnout,
    /// It separates, at the ignition of the stage above.
    Separation,
}

impl PhaseStart {
    /// The start time when it is on the clock, s.
    pub fn clock_time_s(&self) -> Option<f64> {
        match *self {
            Self::Clock { time_s } => Some(time_s),
            Self::AfterEvent { .. } | Self::Altitude { .. } | Self::QbarBelow { .. } => None,
        }
    }
}

impl std::fmt::Display for PhaseStart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Clock { time_s } => write!(f, "at {time_s} s"),
            Self::Altitude { m } => write!(f, "at {:.3} km altitude", m / 1e3),
            Self::QbarBelow { pa } => write!(f, "once q falls below {pa} Pa after max-q"),
            Self::AfterEvent {
                event,
                stage,
                offset_s,
                burn,
            } => {
                let name = match event {
                    StageEvent::Ignition => "ignition",
                    StageEvent::Burnout => "burnout",
                    StageEvent::Separation => "separation",
                };
                if burn > 1 {
                    write!(f, "{offset_s} s after stage {stage} burn {burn} {name}")
                } else {
                    write!(f, "{offset_s} s after stage {stage} {name}")
                }
            }
        }
    }
}

/// The flight plan.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightPlan {
    /// Launch azimuth, rad from north (0 for a flight from an initial state without one).
    pub azimuth_rad: f64,
    /// Inclination the pitch-program and local-horizontal steering aim at, rad (`None`: the
    /// target's; without either they hold the launch azimuth).
    pub steering_inclination_rad: Option<f64>,
    /// Pitch-over, if any.
    pub pitchover: Option<Pitchover>,
    /// The motion at t = 0 when the flight starts in the air; `None`: on the pad.
    pub initial_state: Option<InitialState>,
    /// Time at which the flight ends (status `ended`), s.
    pub end_time_s: Option<f64>,
    /// Ignition rule of each stage from stage 1 (lift-off: clock 0 s); see
    /// [`FlightPlan::ignition_of`].
    pub ignition: Vec<IgnitionRule>,
    /// Stage 1 has an ignition of its own, after a drop (s from the release, 0 included):
    /// a flight that starts in the air with `[[flight.ignition]] stage = 1`. Otherwise
    /// stage 1 burns from t = 0 with no ignition event.
    pub stage1_dropped: bool,
    /// Fairing jettison.
    pub fairing_jettison: Option<FairingJettison>,
    /// Steering phases by start time.
    pub steering: Vec<SteeringPhase>,
    /// The top stage's later burns, in order (its first burn is its ignition); the
    /// insertion is at the end of the last.
    pub restarts: Vec<Restart>,
    /// For each stage, the delay after its burn's end at which it separates, s, when that
    /// comes before the ignition of the stage above (`None`: it separates at that
    /// ignition); one entry per stage, the top stage's `None`.
    pub separation_after_burnout_s: Vec<Option<f64>>,
    /// Whether the closed-loop phases fly.
    pub guidance_loop: GuidanceLoop,
}

/// Whether a flight plan's closed-loop steering phases fly (`flight.guidance_loop`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GuidanceLoop {
    /// They fly.
    #[default]
    Closed,
    /// They are not flown: the open-loop phases fly in their place.
    Open,
}

/// A later burn of the top stage (a liquid one): when it lights after the previous
/// burn's end, and what ends it (depletion of the usable propellant left, a time, a
/// condition; the first met).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Restart {
    /// When it lights.
    pub rule: RestartRule,
    /// Burn length, s after its ignition.
    pub cutoff_time_s: Option<f64>,
    /// Cutoff on a condition of the flight.
    pub cutoff_condition: Option<crate::vehicle::CutoffCondition>,
}

/// When a restart lights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RestartRule {
    /// After a coast of `coast_s` from the end of the previous burn, s.
    AfterCutoff {
        /// Coast, s.
        coast_s: f64,
    },
    /// At an offset from the apogee predicted from the osculating orbit, s (negative
    /// before the apogee).
    Apogee {
        /// Offset, s.
        offset_s: f64,
    },
}

impl FlightPlan {
    /// The ignition rule of stage `n`, if the vehicle has it.
    pub fn ignition_of(&self, n: crate::vehicle::StageNumber) -> Option<&IgnitionRule> {
        self.ignition.get(n.index())
    }

    /// Each stage's ignition rule with its stage number, from stage 1.
    pub fn ignitions(&self) -> impl Iterator<Item = (crate::vehicle::StageNumber, &IgnitionRule)> {
        numbered(&self.ignition)
    }
}

/// The motion at the launch point at t = 0, for a flight that starts in the air.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// Earth-relative velocity in NED, m/s.
    pub v_ned_mps: Vector3,
    /// Attitude relative to NED.
    pub euler_ned: crate::frames::Euler321,
    /// Body rates, body axes, rad/s, relative to `body_rate_frame`.
    pub w_body_rad_s: Vector3,
    /// What the body rates are relative to.
    pub body_rate_frame: BodyRateFrame,
}

/// The variable-mass terms of the rotational equations: jet damping
/// −ṁ (r_e²/2 · p, l² q, l² r) and −k (dJ/dt) ω, while a motor burns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariableMassTerms {
    /// Jet damping on.
    pub jet_damping: bool,
    /// k, from 0 (the rigid body of the paper's Eq. 2) to 1.
    pub inertia_rate_factor: f64,
}

impl VariableMassTerms {
    /// Neither term.
    pub fn any(&self) -> bool {
        self.jet_damping || self.inertia_rate_factor != 0.0
    }
}

/// When a stage ignites.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IgnitionRule {
    /// At a mission time, s after lift-off.
    Clock {
        /// Ignition time, s.
        time_s: f64,
    },
    /// At an offset from the apogee predicted from the osculating orbit, s (negative
    /// before the apogee).
    Apogee {
        /// Offset, s.
        offset_s: f64,
    },
    /// After a coast of `delay_s` from the burnout of the stage below, s.
    AfterBurnout {
        /// Coast, s.
        delay_s: f64,
    },
}

impl IgnitionRule {
    /// The ignition time when it is fixed in advance, s.
    pub fn clock_time_s(&self) -> Option<f64> {
        match *self {
            Self::Clock { time_s } => Some(time_s),
            Self::Apogee { .. } | Self::AfterBurnout { .. } => None,
        }
    }
}

impl FlightPlan {
    /// Ignition times fixed in advance, per stage (`None` for an event-triggered one), s.
    pub fn clock_ignition_s(&self) -> Vec<Option<f64>> {
        self.ignition
            .iter()
            .map(IgnitionRule::clock_time_s)
            .collect()
    }
}

/// Integrator settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorSettings {
    /// Method of 6DOF flight under power or in the atmosphere.
    pub method: IntegratorMethod,
    /// Method of 6DOF flight unpowered above 120 km.
    pub coast_method: IntegratorMethod,
    /// Method of the 3DOF model, its coasts included.
    pub method_3dof: IntegratorMethod,
    /// Step (RK4) or initial step (adaptive) of 6DOF flight under power or in the
    /// atmosphere, s.
    pub step_s: f64,
    /// Adaptive relative tolerance of the 3DOF model.
    pub relative_tolerance: f64,
    /// Adaptive relative tolerance of 6DOF flight.
    pub relative_tolerance_6dof: f64,
    /// Longest flight, s.
    pub max_time_s: f64,
    /// Step in unpowered flight above the sensible atmosphere, s.
    pub coast_step_s: f64,
    /// Step of the 3DOF model, s.
    pub step_3dof_s: f64,
    /// Most integration steps of one flight.
    pub max_steps: u64,
    /// Trajectory output interval, s.
    pub output_interval_s: f64,
}

/// Most trajectory rows at the output interval one flight may write (`integrator.max_time_s`
/// over `output.interval_s`), so that a run's output stays bounded.
pub const MAX_OUTPUT_ROWS: f64 = 1e6;
/// Largest `integrator.max_steps`.
pub const MAX_STEPS_LIMIT: u64 = 1_000_000_000;
/// Longest flight, s (`integrator.max_time_s`): 100 days.
pub const MAX_TIME_LIMIT_S: f64 = 8.64e6;

/// The 6DOF attitude autopilot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotSettings {
    /// ωn, rad/s.
    pub bandwidth_rad_s: f64,
    /// ζ.
    pub damping_ratio: f64,
    /// Actuator time constant, s.
    pub actuator_time_constant_s: f64,
}

/// A parameter of the mission's study set with its default sweep range.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRange {
    /// The parameter.
    pub param: Parameter,
    /// Smallest change.
    pub from: f64,
    /// Largest change.
    pub to: f64,
    /// Number of points.
    pub steps: usize,
}

/// A validated mission: every model in it is usable as is.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    /// Mission name.
    pub name: String,
    /// Launch pad.
    pub launch_site: Geodetic,
    /// Lift-off epoch (UT1).
    pub epoch: Epoch,
    /// The planet's shape: what altitude, latitude and NED mean.
    pub shape: PlanetShape,
    /// Earth rotation with the epoch's rotation angle at t = 0 (its rate settable).
    pub earth_rotation: EarthRotation,
    /// Gravity model.
    pub gravity: GravityModel,
    /// Atmosphere model.
    pub atmosphere: AtmosphereModel,
    /// Wind (calm unless the file has `[environment.wind]`).
    pub wind: WindModel,
    /// Target orbit, if any.
    pub target: Option<Target>,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The flight plan.
    pub flight: FlightPlan,
    /// Integrator and output settings.
    pub integrator: IntegratorSettings,
    /// Autopilot gains.
    pub autopilot: AutopilotSettings,
    /// Variable-mass terms in the rotational equations (6DOF).
    pub variable_mass_terms: VariableMassTerms,
    /// The inertial navigation system's errors, which closed-loop guidance navigates by
    /// (all zero: perfect navigation).
    pub navigation: crate::navigation::NavigationErrors,
    /// The study set (what `lvs sweep --all` sweeps, in order), each parameter with its
    /// default range (the file's, else the parameter's own: the paper's Table 4 for its
    /// eleven).
    pub sensitivity: Vec<SweepRange>,
    /// Monte Carlo dispersions from `[dispersions]`, in the file's (alphabetical) order.
    pub dispersions: Vec<Dispersion>,
    /// Values marked as estimates in `[estimates]`: key path and reasoning.
    pub estimates: Vec<(String, String)>,
    /// `[targeting]`, when the file has it.
    pub targeting: Option<Targeting>,
    /// `[optimization]`, when the file has it.
    pub optimization: Option<Optimization>,
}
