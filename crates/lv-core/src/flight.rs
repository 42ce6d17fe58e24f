//! The flight sequencer: phases, events and staging, from lift-off to insertion.
//!
//! It steps the equations of motion ([`crate::dynamics`]) with the integrator of
//! [`crate::integrate`] (fixed-step RK4, the paper's method, or adaptive Dormand–Prince),
//! landing every step boundary exactly on scheduled events (ignitions, separations,
//! burnouts, pitch-over, steering changes, timed fairing jettison, output times) and
//! locating condition events (lift-off, fairing jettison by altitude or dynamic pressure,
//! apogee, apogee-relative ignition, impact) on the dense output of the step where their
//! sign changes. The sequencer keeps the schedule, the conditions and the recording.

use crate::dynamics::{
    absolute_tolerance, Diagnostics, Dof, PhaseContext, RigidBodyState, StateVector, STATE_LEN,
    TVC_STATES,
};
use crate::error::FlightError;
use crate::frames::{
    dcm_from_quat, euler321_from_dcm, flight_path_angle_rad, heading_rad, quat_from_dcm,
    quat_from_euler321, total_angle_of_attack_rad, EarthRotation, Euler321, Geodetic, Vector3,
};
use crate::guidance::{Guidance, GuidanceMode, GuidancePhase};
use crate::integrate::{
    locate_crossing, step_adaptive, step_fixed, AdaptiveStep, Method, OdeSystem, Point, Step,
    StepError, StepOptions,
};
use crate::model::{
    BodyRateFrame, GoalQuantity, IgnitionRule, IntegratorMethod, Mission, PhaseStart, RestartRule,
    StageEvent, SteeringLaw,
};
use crate::orbit::OrbitalElements;
use crate::saturation::ActuatorModes;
use crate::vehicle::{CutoffCondition, StageNumber, G0_M_S2};

/// How the flight ended.
#[derive(Debug, Clone, PartialEq)]
pub enum FlightStatus {
    /// Insertion with perigee above 100 km.
    Orbit,
    /// Insertion, but the perigee is below 100 km.
    Suborbital,
    /// The vehicle reached the ground before insertion.
    Impact,
    /// The flight reached `flight.end_time_s` (a check case, a dropped stage).
    Ended,
    /// The simulation could not continue.
    Diverged {
        /// Why.
        reason: String,
    },
    /// Closed-loop guidance found no steering to its target (at its first cycle, or in
    /// several cycles running): the flight stops there rather than fly on without it.
    GuidanceFailed {
        /// Why.
        reason: String,
    },
}

impl FlightStatus {
    /// Whether the flight ended as its plan says (at insertion, orbital or not, or at
    /// `flight.end_time_s`): false for `impact` and `diverged` (`lvs run`'s exit code 3).
    pub fn ended_as_planned(&self) -> bool {
        !matches!(
            self,
            Self::Impact | Self::Diverged { .. } | Self::GuidanceFailed { .. }
        )
    }

    /// Short name (`orbit`, `suborbital`, `impact`, `ended`, `diverged`,
    /// `guidance_failed`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Orbit => "orbit",
            Self::Suborbital => "suborbital",
            Self::Impact => "impact",
            Self::Ended => "ended",
            Self::Diverged { .. } => "diverged",
            Self::GuidanceFailed { .. } => "guidance_failed",
        }
    }

    /// Why the flight stopped early (`diverged`, `guidance_failed`).
    pub fn reason(&self) -> Option<&str> {
        match self {
            Self::Diverged { reason } | Self::GuidanceFailed { reason } => Some(reason),
            _ => None,
        }
    }
}

/// What happened at an event, with its data; stage and phase numbers are 1-based, as in
/// the outputs. [`std::fmt::Display`] gives the name `summary.json` and the terminal show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventKind {
    /// The thrust exceeded the weight on the pad (`liftoff`).
    Liftoff,
    /// The pitch-over manoeuvre began (`pitchover_start`).
    PitchoverStart,
    /// The pitch-over manoeuvre ended (`pitchover_end`).
    PitchoverEnd,
    /// A `[[flight.steering]]` phase began (`steering_phase_N`).
    SteeringPhase {
        /// Phase number, from 1.
        phase: usize,
    },
    /// A stage ignited (`stageN_ignition`).
    Ignition {
        /// The stage.
        stage: StageNumber,
    },
    /// A stage separated (`stageN_separation`, or `stageN_separation_with_X_kg_unburnt`
    /// when it still held propellant).
    Separation {
        /// The stage.
        stage: StageNumber,
        /// Propellant it took with it, kg.
        unburnt_kg: f64,
    },
    /// A stage's motor burnt out (`stageN_burnout`).
    Burnout {
        /// The stage.
        stage: StageNumber,
    },
    /// A stage's engines cut off on their condition (`stageN_cutoff_with_X_kg_left`).
    Cutoff {
        /// The stage.
        stage: StageNumber,
        /// Propellant left on board, kg.
        propellant_left_kg: f64,
    },
    /// The top stage relit for a later burn (`stageN_burnB_ignition`, B from 2).
    Restart {
        /// The stage.
        stage: StageNumber,
        /// The burn, from 2.
        burn: u32,
    },
    /// A later burn ended at depletion or its cutoff time (`stageN_burnB_burnout`).
    RestartBurnout {
        /// The stage.
        stage: StageNumber,
        /// The burn, from 2.
        burn: u32,
    },
    /// A later burn cut off on its condition (`stageN_burnB_cutoff_with_X_kg_left`).
    RestartCutoff {
        /// The stage.
        stage: StageNumber,
        /// The burn, from 2.
        burn: u32,
        /// Propellant left on board, kg.
        propellant_left_kg: f64,
    },
    /// A booster group ignited (`boosterN_ignition`, N from 1 in the file's order).
    BoosterIgnition {
        /// The group, from 1.
        group: usize,
    },
    /// A booster group burnt out (`boosterN_burnout`).
    BoosterBurnout {
        /// The group, from 1.
        group: usize,
    },
    /// A booster group was jettisoned (`boosterN_jettison`).
    BoosterJettison {
        /// The group, from 1.
        group: usize,
    },
    /// The fairing was jettisoned (`fairing_jettison`).
    FairingJettison,
    /// The radial velocity changed sign from up to down (`apogee`).
    Apogee,
    /// The vehicle reached the ground (`impact`).
    Impact,
    /// The last stage burnt out: the insertion record (`insertion`).
    Insertion,
    /// The flight reached `flight.end_time_s` (`end`).
    End,
}

impl std::fmt::Display for EventKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Liftoff => f.write_str("liftoff"),
            Self::PitchoverStart => f.write_str("pitchover_start"),
            Self::PitchoverEnd => f.write_str("pitchover_end"),
            Self::SteeringPhase { phase } => write!(f, "steering_phase_{phase}"),
            Self::Ignition { stage } => write!(f, "stage{stage}_ignition"),
            Self::Separation { stage, unburnt_kg } if unburnt_kg > 1e-6 => {
                write!(f, "stage{stage}_separation_with_{unburnt_kg:.1}_kg_unburnt")
            }
            Self::Separation { stage, .. } => write!(f, "stage{stage}_separation"),
            Self::Burnout { stage } => write!(f, "stage{stage}_burnout"),
            Self::Cutoff {
                stage,
                propellant_left_kg,
            } => write!(
                f,
                "stage{stage}_cutoff_with_{propellant_left_kg:.1}_kg_left"
            ),
            Self::Restart { stage, burn } => write!(f, "stage{stage}_burn{burn}_ignition"),
            Self::RestartBurnout { stage, burn } => write!(f, "stage{stage}_burn{burn}_burnout"),
            Self::RestartCutoff {
                stage,
                burn,
                propellant_left_kg,
            } => write!(
                f,
                "stage{stage}_burn{burn}_cutoff_with_{propellant_left_kg:.1}_kg_left"
            ),
            Self::BoosterIgnition { group } => write!(f, "booster{group}_ignition"),
            Self::BoosterBurnout { group } => write!(f, "booster{group}_burnout"),
            Self::BoosterJettison { group } => write!(f, "booster{group}_jettison"),
            Self::FairingJettison => f.write_str("fairing_jettison"),
            Self::Apogee => f.write_str("apogee"),
            Self::Impact => f.write_str("impact"),
            Self::Insertion => f.write_str("insertion"),
            Self::End => f.write_str("end"),
        }
    }
}

/// One event of the timeline.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightEvent {
    /// What happened.
    pub kind: EventKind,
    /// Mission time, s.
    pub t_s: f64,
    /// Geodetic altitude, m.
    pub alt_geodetic_m: f64,
    /// Earth-relative speed, m/s.
    pub v_rel_mps: f64,
    /// Inertial speed, m/s.
    pub v_inertial_mps: f64,
}

impl FlightEvent {
    /// The event's name in the outputs (`stage2_ignition`, …).
    pub fn name(&self) -> String {
        self.kind.to_string()
    }
}

/// A body that left the vehicle (a spent stage at its separation, the fairing at its
/// jettison), with the state it left with: what [`crate::impact`] flies to the ground.
#[derive(Debug, Clone, PartialEq)]
pub struct DroppedBody {
    /// Its name in the outputs: `stage1`, `stage2`, …, `fairing`, `booster1` (one booster of
    /// group 1), ….
    pub name: String,
    /// Mission time of the separation, s.
    pub t_s: f64,
    /// Position, ECEF, m.
    pub r_ecef: Vector3,
    /// Earth-relative velocity, ECEF, m/s.
    pub v_ecef: Vector3,
    /// Mass, kg (a stage's with the propellant it still holds).
    pub mass_kg: f64,
    /// Length, m.
    pub length_m: f64,
    /// Diameter, m.
    pub diameter_m: f64,
    /// Its drag alone.
    pub drag: crate::vehicle::DragOnly,
}

/// One trajectory sample, in SI and rad (the CSV writer converts at the edge).
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryRow {
    /// Mission time, s.
    pub t_s: f64,
    /// The guidance law in force.
    pub phase: GuidancePhase,
    /// The bottom stage.
    pub stage: StageNumber,
    /// State.
    pub state: RigidBodyState,
    /// Geodetic position (WGS-84).
    pub geodetic: Geodetic,
    /// Derived quantities.
    pub diagnostics: Diagnostics,
    /// Inertial velocity expressed in ECEF axes (v + ω × r), m/s.
    pub v_inertial_ecef: Vector3,
    /// Flight-path angle of the Earth-relative velocity, rad.
    pub gamma_rel_rad: f64,
    /// Flight-path angle of the inertial velocity, rad.
    pub gamma_inertial_rad: f64,
    /// Heading of the Earth-relative velocity, rad.
    pub heading_rad: f64,
    /// Attitude relative to NED.
    pub euler_ned: Euler321,
}

/// What a flight knows of a trajectory row as it makes it: everything of the
/// [`TrajectoryRow`] but what follows from these fields ([`TrajectoryRow::of_state`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RowState {
    /// Mission time, s.
    pub t_s: f64,
    /// The guidance law in force.
    pub phase: GuidancePhase,
    /// The bottom stage.
    pub stage: StageNumber,
    /// State.
    pub state: RigidBodyState,
    /// Derived quantities.
    pub diagnostics: Diagnostics,
}

impl TrajectoryRow {
    /// The row of `r` flown in `mission`: its geodetic position on the mission's shape,
    /// inertial velocity (ECEF axes, the mission's Earth rotation), flight-path angles,
    /// heading and Euler angles relative to NED.
    pub fn of_state(r: RowState, mission: &Mission) -> Self {
        let RowState {
            t_s,
            phase,
            stage,
            state: s,
            diagnostics: d,
        } = r;
        let c_ned = d.dcm_ned_from_ecef;
        let v_inertial_ecef = mission.earth_rotation.v_inertial_ecef(&s.r_ecef, &s.v_ecef);
        let v_ned = c_ned * s.v_ecef;
        // C_body_ned = C_body_ecef · C_ned_ecefᵀ (no quaternion of the NED frame).
        let c_body_ned = dcm_from_quat(&d.q_body_from_ecef) * c_ned.transpose();
        TrajectoryRow {
            t_s,
            phase,
            stage,
            geodetic: mission.shape.ecef_to_geodetic(&s.r_ecef),
            state: s,
            diagnostics: d,
            v_inertial_ecef,
            gamma_rel_rad: flight_path_angle_rad(&v_ned),
            gamma_inertial_rad: flight_path_angle_rad(&(c_ned * v_inertial_ecef)),
            heading_rad: heading_rad(&v_ned),
            euler_ned: euler321_from_dcm(&c_body_ned),
        }
    }
}

/// The state at insertion (final-stage burnout).
#[derive(Debug, Clone, PartialEq)]
pub struct Insertion {
    /// Mission time, s.
    pub t_s: f64,
    /// Geodetic altitude, m.
    pub alt_geodetic_m: f64,
    /// Radius less the WGS-84 equatorial radius, m.
    pub radial_alt_m: f64,
    /// Inertial speed, m/s.
    pub v_inertial_mps: f64,
    /// Inertial flight-path angle, rad.
    pub gamma_inertial_rad: f64,
    /// Osculating elements.
    pub elements: OrbitalElements,
}

impl Insertion {
    /// A goal quantity here, in its unit (the eccentricity as e).
    pub fn goal_value(&self, q: GoalQuantity) -> f64 {
        match q {
            GoalQuantity::AltGeodeticM => self.alt_geodetic_m,
            GoalQuantity::RadialAltM => self.radial_alt_m,
            GoalQuantity::MeanAltM => self.elements.mean_altitude_m(),
            GoalQuantity::VInertialMps => self.v_inertial_mps,
            GoalQuantity::GammaInertialDeg => self.gamma_inertial_rad.to_degrees(),
            GoalQuantity::InclinationDeg => self.elements.inclination_rad.to_degrees(),
            GoalQuantity::Ecc => self.elements.eccentricity,
            GoalQuantity::PerigeeAltM => self.elements.perigee_altitude_m(),
            GoalQuantity::ApogeeAltM => self.elements.apogee_altitude_m(),
            GoalQuantity::SemiMajorAxisM => self.elements.semi_major_axis_m,
            GoalQuantity::Eccentricity => self.elements.eccentricity,
            GoalQuantity::RaanDeg => self.elements.raan_rad.to_degrees(),
            GoalQuantity::ArgPerigeeDeg => self.elements.arg_perigee_rad.to_degrees(),
        }
    }

    /// The value a goal on `q` is compared with: [`Insertion::goal_value`], except the
    /// eccentricity, measured as e·cos ν, its component along the insertion radius. That is
    /// smooth where e is not (at e = 0), and a goal e₀ > 0 means insertion at the perigee of
    /// an orbit of eccentricity e₀. With the flight-path angle also a goal (which drives
    /// e·sin ν), both vanish only at e = 0.
    pub fn goal_measure(&self, q: GoalQuantity) -> f64 {
        match q {
            GoalQuantity::Ecc => self.elements.eccentricity * self.elements.true_anomaly_rad.cos(),
            _ => self.goal_value(q),
        }
    }
}

/// A flown trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// Samples at the output interval and at every event.
    pub rows: Vec<TrajectoryRow>,
    /// Timeline.
    pub events: Vec<FlightEvent>,
    /// Insertion record, when the last stage burnt out.
    pub insertion: Option<Insertion>,
    /// Outcome.
    pub status: FlightStatus,
    /// Largest dynamic pressure, Pa, and when, s.
    pub max_qbar: (f64, f64),
    /// Largest axial acceleration, g0, and when, s.
    pub max_axial_accel_g: (f64, f64),
    /// Largest q̄·α_t (dynamic pressure times total angle of attack), Pa·deg, and when, s:
    /// q̄ times α_t in degrees, as a trajectory row's `qalpha_pa_deg` is, so that a row at
    /// the maximum shows the same bits and none shows more.
    pub max_qalpha_pa_deg: (f64, f64),
    /// Steps that ended with Mach, α or β outside the aero table.
    pub aero_outside_table_count: usize,
    /// The flight time those steps cover, s (step lengths differ, so this is the measure to
    /// compare between integrations).
    pub aero_outside_table_s: f64,
    /// Adaptive steps taken at the shortest step with the error still above
    /// `integrator.relative_tolerance` (across a discontinuity no event lands on).
    pub steps_above_tolerance: usize,
    /// Whether the vehicle has fins (its rows then carry their deflections in the outputs).
    pub has_fins: bool,
    /// What left the vehicle, in order.
    pub dropped: Vec<DroppedBody>,
    /// The planet it flew over (what the outputs' impact points need).
    pub planet: crate::iip::Planet,
    /// What closed-loop guidance did, when a phase flew it.
    pub guidance: Option<crate::closed_loop::GuidanceReport>,
}

impl Flight {
    /// The flight's largest value of `quantity`, in its unit (an optimization's limit).
    pub fn largest(&self, quantity: crate::model::PathQuantity, earth: &EarthRotation) -> f64 {
        use crate::model::PathQuantity;
        match quantity {
            PathQuantity::MaxQbarPa => self.max_qbar.0,
            PathQuantity::MaxQalphaPaDeg => self.max_qalpha_pa_deg.0,
            PathQuantity::MaxAxialAccelG => self.max_axial_accel_g.0,
            PathQuantity::MaxAttitudeRateDegS => {
                self.max_attitude_rate_under_thrust(earth).0.to_degrees()
            }
        }
    }

    /// The largest rate of the attitude flown (the command, in 3DOF) in inertial space while
    /// thrust acts, rad/s, and when (the later row's time), s: the rotation angle between
    /// consecutive rows that both have thrust, over their time step. Rows at one time (a
    /// law's step at an event) are not a rate and are left out; (0, 0) without two such
    /// rows. At the output interval this is each interval's mean rate, so a
    /// piecewise-linear program's is its steepest segment's.
    pub fn max_attitude_rate_under_thrust(&self, earth: &EarthRotation) -> (f64, f64) {
        let inertial = |r: &TrajectoryRow| {
            r.diagnostics.q_body_from_ecef * quat_from_dcm(&earth.dcm_ecef_from_eci(r.t_s))
        };
        self.rows
            .windows(2)
            .filter(|w| {
                w[1].t_s > w[0].t_s
                    && w[0].diagnostics.thrust_n > 0.0
                    && w[1].diagnostics.thrust_n > 0.0
            })
            .map(|w| {
                let angle = inertial(&w[0]).angle_to(&inertial(&w[1]));
                (angle / (w[1].t_s - w[0].t_s), w[1].t_s)
            })
            .fold((0.0, 0.0), |best, r| if r.0 > best.0 { r } else { best })
    }
}

/// Options of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightOptions {
    /// Model.
    pub dof: Dof,
}

#[derive(Debug, Clone, PartialEq)]
enum Scheduled {
    PitchoverStart,
    PitchoverEnd,
    Steering(usize),
    Ignition(usize),
    Burnout(usize),
    BoosterIgnition(usize),
    BoosterBurnout(usize),
    BoosterJettison(usize),
    FairingTime,
    /// The top stage's next burn.
    Restart,
    /// Stage k separates (after its burnout, before the stage above lights).
    Separation(usize),
    /// The next closed-loop guidance cycle.
    GuidanceCycle,
    /// Stage k lights where closed-loop guidance chose (before its planned ignition).
    GuidedIgnition(usize),
    End,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Condition {
    Liftoff,
    FairingAltitude(f64),
    FairingQbar(f64),
    Apogee,
    Impact,
    /// Ignition of stage k at an offset (s) from the predicted apogee.
    ApogeeIgnition(usize, f64),
    /// Cutoff of the burning stage k on a condition.
    Cutoff(usize, CutoffCondition),
    /// The top stage's next burn at an offset (s) from the predicted apogee.
    ApogeeRestart(f64),
    /// Steering phase i starts as the altitude climbs through its value, m.
    SteeringAltitude(usize, f64),
    /// Steering phase i starts as the dynamic pressure falls below its value after max-q, Pa.
    SteeringQbar(usize, f64),
    /// Closed-loop guidance cuts stage k off as the energy v²/2 + V reaches its value, J/kg.
    GuidedCutoff(usize, f64),
    /// An actuator's deflection or slew rate reaches or leaves its limit (6DOF): no event
    /// of the flight's, only the end of a step, so that the next one flies the new mode.
    ActuatorLimit,
}

/// Flies a mission from the pad to final-stage burnout (or impact, or the time limit).
pub fn fly(mission: &Mission, options: FlightOptions) -> Flight {
    fly_inner(mission, options, None)
}

/// [`fly`], handing each trajectory row to `take_row` as it is made (in time order)
/// instead of keeping it: the flight returned has no [`Flight::rows`]. Each is handed as
/// its [`RowState`], its [`TrajectoryRow::of_state`] the row [`fly`] keeps. A writer can
/// complete the rows and turn them into text while the flight goes on, and give them back
/// afterwards (`lv_sens::flight_output::fly_writing_trajectory`).
pub fn fly_handing_rows(
    mission: &Mission,
    options: FlightOptions,
    take_row: &mut dyn FnMut(RowState),
) -> Flight {
    fly_inner(mission, options, Some(take_row))
}

fn fly_inner(
    mission: &Mission,
    options: FlightOptions,
    take_row: Option<&mut dyn FnMut(RowState)>,
) -> Flight {
    // Each borrow shortened to the flight's (a trait object's bound coerces; inside an
    // Option it does not).
    let take_row = take_row.map(|take| take as &mut dyn FnMut(RowState));
    let mut sim = Simulation::new(mission, options, take_row);
    match sim.run() {
        Ok(()) => {}
        Err(e) => {
            sim.status = Some(FlightStatus::Diverged {
                reason: e.to_string(),
            })
        }
    }
    sim.finish()
}

/// Most rows reserved before a flight (about 6 MB): a longer one grows its list as it goes.
const MOST_ROWS_RESERVED: f64 = 10_000.0;

/// The rows a flight of `mission` is expected to write: one per output interval up to its
/// end time (its time limit without one), and some for its events; reserved at once so
/// that the list is not copied as it grows.
pub fn expected_rows(mission: &Mission) -> usize {
    let end_s = mission
        .flight
        .end_time_s
        .unwrap_or(mission.integrator.max_time_s);
    let rows = end_s / mission.integrator.output_interval_s + 64.0;
    // A float-to-integer cast saturates (and gives 0 for NaN).
    rows.min(MOST_ROWS_RESERVED) as usize
}

struct Simulation<'m> {
    mission: &'m Mission,
    options: FlightOptions,
    /// Takes each row instead of `rows` ([`fly_handing_rows`]).
    take_row: Option<&'m mut dyn FnMut(RowState)>,
    guidance: Guidance,
    t_s: f64,
    x: StateVector,
    mode: GuidanceMode,
    /// The latest steering phase that started during the pitch-over: it takes over when the
    /// manoeuvre ends, so that a pitch-over is never cut short.
    deferred_steering: Option<usize>,
    bottom: usize,
    active: Option<usize>,
    fairing_on: bool,
    on_pad: bool,
    schedule: Vec<(f64, Scheduled)>,
    rows: Vec<TrajectoryRow>,
    dropped: Vec<DroppedBody>,
    events: Vec<FlightEvent>,
    insertion: Option<Insertion>,
    status: Option<FlightStatus>,
    max_qbar: (f64, f64),
    max_axial: (f64, f64),
    max_qalpha: (f64, f64),
    past_max_q: bool,
    aero_outside: usize,
    /// The length of the steps that ended outside the aerodynamic tables, s.
    aero_outside_s: f64,
    /// See [`Flight::steps_above_tolerance`].
    steps_above_tolerance: usize,
    /// Next trial step of the adaptive method, s.
    adaptive_h: f64,
    /// The last step was adaptive (a regime entered adaptively starts from its own step).
    stepping_adaptively: bool,
    /// Tolerances and limits of the adaptive method's steps.
    adaptive_options: StepOptions<STATE_LEN>,
    /// Mass properties of the attached parts other than the active stage.
    fixed_mass: crate::vehicle::MassProperties,
    /// The same with the active stage's inert part (see [`PhaseContext`]).
    fixed_and_active_inert: crate::vehicle::MassProperties,
    /// The active stage has not burnt out yet.
    active_burning: bool,
    /// Ignition time of each stage, s (infinite until an event-triggered one fires).
    ignition_s: Vec<f64>,
    /// Time of each stage's cutoff on a condition, s (infinite until then).
    shutdown_s: Vec<f64>,
    /// Each booster group's state.
    boosters: Vec<crate::dynamics::BoosterState>,
    /// The insertion's status while the flight coasts on to `flight.end_time_s`.
    insertion_status: Option<FlightStatus>,
    /// The top stage's restarts done (its burn is one more).
    restarts_done: usize,
    /// The top stage's burn when it is a restart.
    restart_burn: Option<crate::vehicle::RestartBurn>,
    /// Steering phases started on a condition (altitude, dynamic pressure) already.
    condition_phase_fired: Vec<bool>,
    /// The closed-loop guidance phase in force.
    closed_loop: Option<ClosedLoopRun>,
    /// What closed-loop guidance did.
    guidance_report: Option<crate::closed_loop::GuidanceReport>,
    /// The navigation error now (none: perfect navigation).
    navigation: Option<crate::navigation::NavigationError>,
    /// The modes the actuators' limits are held in for the current step.
    actuators: ActuatorModes,
}

/// A closed-loop guidance phase under way.
#[derive(Debug, Clone)]
struct ClosedLoopRun {
    law: crate::closed_loop::ClosedLoopLaw,
    memory: crate::closed_loop::SolverMemory,
    last: Option<crate::closed_loop::Solution>,
    /// Cycles running without a solution.
    failures_running: u32,
    /// The energy the top stage cuts off at, once the last solution is held.
    cutoff_energy_j_kg: Option<f64>,
}

/// Cycles running without a solution after which a guided flight stops.
const MAX_FAILED_GUIDANCE_CYCLES: u32 = 5;

/// Longest step the adaptive method may take, s.
const ADAPTIVE_MAX_STEP_S: f64 = 10.0;
/// Shortest step the adaptive method may shrink to before the flight ends `diverged`, s.
pub const ADAPTIVE_MIN_STEP_S: f64 = 1e-6;
/// Most attempts at one adaptive step.
const ADAPTIVE_MAX_ATTEMPTS: u32 = 50;
/// Above every total angle of attack in degrees (α_t ≤ π rad, whose conversion may round
/// up to 180° and an ulp): q̄ times it bounds q̄·α_t, deg.
const QALPHA_GATE_DEG: f64 = 181.0;
/// Width of the bracket a condition event's time is located to, s.
const EVENT_TIME_TOLERANCE_S: f64 = 1e-9;

/// The state, derivative and diagnostics of the flight at one instant.
type FlightPoint = Point<STATE_LEN, Diagnostics>;

/// The dense output of `step` at `t_s`, with the dynamics' post-step hook (the attitude
/// quaternion at unit length) and its derivative.
fn dense_point(
    ctx: &PhaseContext,
    step: &Step<STATE_LEN, Diagnostics>,
    t_s: f64,
) -> Result<FlightPoint, FlightError> {
    let mut y = step.interpolate(t_s);
    ctx.post_step(&mut y);
    Point::at(ctx, t_s, y)
}

impl From<StepError<FlightError>> for FlightError {
    fn from(e: StepError<FlightError>) -> Self {
        match e {
            StepError::System(e) => e,
            other => FlightError::Integrator {
                reason: other.to_string(),
            },
        }
    }
}

impl<'m> Simulation<'m> {
    fn new(
        mission: &'m Mission,
        options: FlightOptions,
        take_row: Option<&'m mut dyn FnMut(RowState)>,
    ) -> Self {
        let guidance = Guidance::new(mission);
        let state = initial_state(mission);
        let f = &mission.flight;
        let rtol = match options.dof {
            Dof::Three => mission.integrator.relative_tolerance,
            Dof::Six => mission.integrator.relative_tolerance_6dof,
        };
        // Equal times are handled in this order (the sort below is stable): staging, then
        // the fairing, then guidance changes.
        let ignition_s = crate::dynamics::clock_ignition_s(mission);
        // Stage 1 burns from 0 s, or lights after the drop of a flight that starts in the
        // air (at its ignition event, even after a drop of 0 s).
        let dropped = f.stage1_dropped;
        // Burnouts are scheduled at ignition, stage 1's here unless it ignites later (a
        // stage without a motor has none).
        let mut schedule: Vec<(f64, Scheduled)> = mission.vehicle.stages[0]
            .propulsion
            .nominal_burn_time_s()
            .filter(|_| !dropped)
            .map(|t| (t, Scheduled::Burnout(0)))
            .into_iter()
            .collect();
        if let Some(t) = f.end_time_s {
            schedule.push((t, Scheduled::End));
        }
        for (g, group) in mission.vehicle.boosters.iter().enumerate() {
            schedule.push((group.ignition_s, Scheduled::BoosterIgnition(g)));
            schedule.push((group.burnout_s(), Scheduled::BoosterBurnout(g)));
            schedule.push((group.jettison_s(), Scheduled::BoosterJettison(g)));
        }
        for (k, t) in ignition_s.iter().enumerate().skip(usize::from(!dropped)) {
            if t.is_finite() {
                schedule.push((*t, Scheduled::Ignition(k)));
            }
        }
        if let Some(t) = f.fairing_jettison.and_then(|j| j.time_s) {
            schedule.push((t, Scheduled::FairingTime));
        }
        if let Some(p) = f.pitchover {
            schedule.push((p.start_s, Scheduled::PitchoverStart));
            schedule.push((p.end_s, Scheduled::PitchoverEnd));
        }
        // Phases keyed to an event are scheduled when it happens.
        schedule.extend(
            f.steering
                .iter()
                .enumerate()
                .filter_map(|(i, p)| Some((p.start.clock_time_s()?, Scheduled::Steering(i)))),
        );
        schedule.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mode = match mission.flight.initial_state {
            None => GuidanceMode::Vertical,
            // In the air: hold the initial attitude (with whatever effectors there are).
            Some(_) => guidance.mode_for(
                &SteeringLaw::InertialHold,
                0.0,
                0.0,
                &state.q_body_from_ecef,
            ),
        };
        let mut sim = Self {
            mission,
            options,
            rows: match take_row {
                Some(_) => Vec::new(),
                None => Vec::with_capacity(expected_rows(mission)),
            },
            take_row,
            guidance,
            t_s: 0.0,
            x: state.pack(),
            mode,
            deferred_steering: None,
            bottom: 0,
            active: (!dropped).then_some(0),
            fairing_on: mission.vehicle.fairing.is_some(),
            on_pad: mission.flight.initial_state.is_none(),
            schedule,
            dropped: Vec::new(),
            events: Vec::new(),
            insertion: None,
            status: None,
            max_qbar: (0.0, 0.0),
            max_axial: (0.0, 0.0),
            max_qalpha: (0.0, 0.0),
            past_max_q: false,
            aero_outside: 0,
            aero_outside_s: 0.0,
            steps_above_tolerance: 0,
            adaptive_h: mission.integrator.step_s,
            stepping_adaptively: false,
            adaptive_options: StepOptions {
                relative_tolerance: rtol,
                absolute_tolerance: absolute_tolerance(rtol),
                min_step_s: ADAPTIVE_MIN_STEP_S,
                max_step_s: ADAPTIVE_MAX_STEP_S,
                max_attempts: ADAPTIVE_MAX_ATTEMPTS,
                accept_at_min_step: true,
            },
            fixed_mass: crate::vehicle::MassProperties::zero(),
            fixed_and_active_inert: crate::vehicle::MassProperties::zero(),
            active_burning: !dropped,
            shutdown_s: vec![f64::INFINITY; mission.vehicle.stages.len()],
            boosters: vec![
                crate::dynamics::BoosterState {
                    attached: true,
                    burning: true,
                };
                mission.vehicle.boosters.len()
            ],
            ignition_s,
            insertion_status: None,
            restarts_done: 0,
            restart_burn: None,
            condition_phase_fired: vec![false; mission.flight.steering.len()],
            closed_loop: None,
            guidance_report: None,
            navigation: None,
            actuators: ActuatorModes::FREE,
        };
        // The navigation frame is aligned where and when the flight starts.
        if !mission.navigation.is_perfect() {
            let r = Vector3::new(sim.x[0], sim.x[1], sim.x[2]);
            let (_, dcm_ned_from_ecef) = mission.shape.altitude_and_ned(&r);
            let dcm_eci_from_ned =
                mission.earth_rotation.dcm_eci_from_ecef(0.0) * dcm_ned_from_ecef.transpose();
            sim.navigation = Some(crate::navigation::NavigationError::at_alignment(
                &mission.navigation,
                &dcm_eci_from_ned,
            ));
        }
        sim.refresh_fixed_mass();
        sim
    }

    /// The next time (s) after now where the equations' right-hand side has a corner: a
    /// node of the burning stage's thrust curve or of the steering law.
    fn next_corner_s(&self) -> f64 {
        let thrust = match self.active {
            Some(k) if self.active_burning => self.mission.vehicle.stages[k]
                .propulsion
                .next_corner_s(self.ignition_s[k], self.t_s),
            _ => f64::INFINITY,
        };
        thrust.min(self.mode.next_corner_s(self.t_s))
    }

    fn context(&self) -> PhaseContext<'_> {
        PhaseContext {
            mission: self.mission,
            guidance: &self.guidance,
            mode: &self.mode,
            dof: self.options.dof,
            bottom_stage: self.bottom,
            active_stage: self.active,
            active_burning: self.active_burning,
            fairing_on: self.fairing_on,
            on_pad: self.on_pad,
            fixed_mass: self.fixed_mass,
            fixed_and_active_inert: self.fixed_and_active_inert,
            ignition_s: &self.ignition_s,
            shutdown_s: &self.shutdown_s,
            boosters: &self.boosters,
            restart: self.restart_burn,
            actuators: self.actuators,
            settled_propellant: self.active.and_then(|k| {
                crate::dynamics::settled_propellant(
                    &self.mission.vehicle.stages[k],
                    self.ignition_s[k],
                    self.shutdown_s[k],
                    self.restart_burn.as_ref(),
                )
            }),
            row_quantities: true,
        }
    }

    /// Recomputes the constant part of the mass properties after staging or jettison.
    fn refresh_fixed_mass(&mut self) {
        let context = PhaseContext::new(
            self.mission,
            &self.guidance,
            &self.mode,
            self.options.dof,
            self.bottom,
            self.active,
            self.fairing_on,
            self.on_pad,
            &self.ignition_s,
            &self.shutdown_s,
            &self.boosters,
        );
        self.fixed_mass = context.fixed_mass;
        self.fixed_and_active_inert = context.fixed_and_active_inert;
    }

    /// The condition events watched in the current configuration.
    fn conditions(&self) -> [Option<Condition>; 10] {
        if self.on_pad {
            let mut only = [None; 10];
            only[0] = Some(Condition::Liftoff);
            return only;
        }
        // The burning stage's cutoff condition, if it has one.
        let cutoff = self.active.filter(|_| self.active_burning).and_then(|k| {
            self.burn_cutoff_condition(k)
                .map(|c| Condition::Cutoff(k, c))
        });
        // The next stage up, when it ignites at an offset from apogee (once the bottom
        // stage has lit: not during a drop).
        // The stage to light next: the bottom one once the stage below it has separated on
        // its own (or stage 1 during a drop, which lights on the clock), else the one above.
        let next = if self.ignition_s[self.bottom].is_finite() {
            StageNumber::of_index(self.bottom).above()
        } else {
            StageNumber::of_index(self.bottom)
        };
        let apogee_ignition = match self.mission.flight.ignition_of(next) {
            Some(IgnitionRule::Apogee { offset_s })
                if !self.ignition_s[next.index()].is_finite() =>
            {
                Some(Condition::ApogeeIgnition(next.index(), *offset_s))
            }
            _ => self.pending_restart().and_then(|r| match r.rule {
                RestartRule::Apogee { offset_s } => Some(Condition::ApogeeRestart(offset_s)),
                RestartRule::AfterCutoff { .. } => None,
            }),
        };
        let jettison = self
            .mission
            .flight
            .fairing_jettison
            .filter(|_| self.fairing_on);
        [
            jettison
                .and_then(|j| j.altitude_m)
                .map(Condition::FairingAltitude),
            jettison
                .and_then(|j| j.qbar_below_pa)
                .filter(|_| self.past_max_q)
                .map(Condition::FairingQbar),
            Some(Condition::Apogee),
            Some(Condition::Impact),
            apogee_ignition,
            cutoff,
            self.next_steering_condition(false),
            self.next_steering_condition(true),
            self.guided_cutoff(),
            (self.options.dof == Dof::Six).then_some(Condition::ActuatorLimit),
        ]
    }

    /// The guided cutoff of the burning top stage, once guidance holds its last solution.
    fn guided_cutoff(&self) -> Option<Condition> {
        let energy = self.closed_loop.as_ref()?.cutoff_energy_j_kg?;
        let k = self.active.filter(|_| self.active_burning)?;
        self.mission
            .vehicle
            .is_last(StageNumber::of_index(k))
            .then_some(Condition::GuidedCutoff(k, energy))
    }

    /// Specific mechanical energy v²/2 + V (inertial speed, the gravity model's
    /// potential), J/kg, at `x` with altitude `alt_m`: what guided cutoff watches.
    fn mechanical_energy_j_kg(&self, x: &StateVector, alt_m: f64) -> f64 {
        let r = Vector3::new(x[0], x[1], x[2]);
        let v_ecef = Vector3::new(x[3], x[4], x[5]);
        let v_inertial = self.mission.earth_rotation.v_inertial_ecef(&r, &v_ecef);
        0.5 * v_inertial.norm_squared() + self.mission.gravity.potential_j_kg(&r, alt_m)
    }

    /// The mechanical energy as navigation knows it, J/kg: guided cutoff's measure (the
    /// true one when navigation is perfect; `alt_m` is the true state's altitude).
    fn navigated_energy_j_kg(&self, x: &StateVector, alt_m: f64) -> f64 {
        if self.navigation.is_none() {
            return self.mechanical_energy_j_kg(x, alt_m);
        }
        let nav = self.navigated(x);
        let r = Vector3::new(nav[0], nav[1], nav[2]);
        self.mechanical_energy_j_kg(&nav, self.mission.shape.altitude_and_ned(&r).0)
    }

    /// The state `x` (now, ECEF) as navigation knows it: the navigation error added.
    fn navigated(&self, x: &StateVector) -> StateVector {
        let Some(nav) = &self.navigation else {
            return *x;
        };
        let rotation = &self.mission.earth_rotation;
        let (r_eci, v_eci) = rotation.ecef_to_eci(
            self.t_s,
            &Vector3::new(x[0], x[1], x[2]),
            &Vector3::new(x[3], x[4], x[5]),
        );
        let (r, v) =
            rotation.eci_to_ecef(self.t_s, &(r_eci + nav.dr_eci_m), &(v_eci + nav.dv_eci_mps));
        let mut y = *x;
        y.fixed_rows_mut::<3>(0).copy_from(&r);
        y.fixed_rows_mut::<3>(3).copy_from(&v);
        y
    }

    /// Advances the navigation error over the step from `p0` to `p1` (not while the
    /// vehicle stands on the pad: the system is aligned at lift-off).
    fn advance_navigation(&mut self, p0: &FlightPoint, p1: &FlightPoint) {
        if self.on_pad {
            return;
        }
        let Some(nav) = self.navigation.as_mut() else {
            return;
        };
        let rotation = &self.mission.earth_rotation;
        let sample = |p: &FlightPoint| {
            let dcm_eci_from_ecef = rotation.dcm_eci_from_ecef(p.t_s);
            crate::navigation::ImuSample {
                r_eci_m: dcm_eci_from_ecef * Vector3::new(p.y[0], p.y[1], p.y[2]),
                dcm_eci_from_body: dcm_eci_from_ecef
                    * crate::frames::dcm_from_quat(&p.aux.q_body_from_ecef).transpose(),
                specific_force_body_mps2: p.aux.specific_force_body,
            }
        };
        nav.advance(
            &self.mission.navigation,
            self.mission.gravity.mu_m3_s2(),
            &sample(p0),
            &sample(p1),
            p1.t_s - p0.t_s,
        );
    }

    /// The steering phase on an altitude (`qbar`: on a dynamic pressure after max-q) that
    /// comes next: the lowest altitude (the highest pressure) not yet reached.
    fn next_steering_condition(&self, qbar: bool) -> Option<Condition> {
        let pending = self
            .mission
            .flight
            .steering
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.condition_phase_fired[*i]);
        if qbar {
            if !self.past_max_q {
                return None;
            }
            pending
                .filter_map(|(i, p)| match p.start {
                    PhaseStart::QbarBelow { pa } => Some((i, pa)),
                    _ => None,
                })
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, pa)| Condition::SteeringQbar(i, pa))
        } else {
            pending
                .filter_map(|(i, p)| match p.start {
                    PhaseStart::Altitude { m } => Some((i, m)),
                    _ => None,
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, m)| Condition::SteeringAltitude(i, m))
        }
    }

    /// Gravitational parameter of the two-body orbit used for orbital quantities, m³/s²:
    /// the gravity model's, else (no gravity, uniform gravity) WGS-84's.
    fn mu_m3_s2(&self) -> f64 {
        self.mission
            .gravity
            .mu_m3_s2()
            .unwrap_or(crate::frames::wgs84::GM_M3_S2)
    }

    /// Time since the osculating apogee and the period, s (see
    /// [`crate::orbit::time_since_apoapsis_s`]).
    fn apogee_timing(&self, x: &StateVector) -> Option<(f64, f64)> {
        let r = Vector3::new(x[0], x[1], x[2]);
        let v_ecef = Vector3::new(x[3], x[4], x[5]);
        let v_inertial = self.mission.earth_rotation.v_inertial_ecef(&r, &v_ecef);
        crate::orbit::time_since_apoapsis_s(&r, &v_inertial, self.mu_m3_s2())
    }

    /// The condition's function: an event when it goes from negative to ≥ 0.
    fn condition_value(&self, c: Condition, x: &StateVector, d: &Diagnostics) -> f64 {
        match c {
            Condition::Liftoff => d.thrust_minus_weight_n,
            Condition::FairingAltitude(a) => d.alt_geodetic_m - a,
            Condition::FairingQbar(q) | Condition::SteeringQbar(_, q) => q - d.qbar_pa,
            Condition::SteeringAltitude(_, a) => d.alt_geodetic_m - a,
            // Radial velocity (Earth-relative and inertial are the same: ω × r ⊥ r).
            Condition::Apogee => -(x[0] * x[3] + x[1] * x[4] + x[2] * x[5]),
            Condition::Impact => -d.alt_geodetic_m,
            // Unbound or circular: no apogee to wait for.
            Condition::ApogeeIgnition(_, offset_s) | Condition::ApogeeRestart(offset_s) => self
                .apogee_timing(x)
                .map_or(-1.0, |(since, _)| since - offset_s),
            Condition::Cutoff(_, c) => self.cutoff_value(c, x),
            Condition::GuidedCutoff(_, e) => self.navigated_energy_j_kg(x, d.alt_geodetic_m) - e,
            Condition::ActuatorLimit => self.actuators.switch_value(&d.actuator_demand),
        }
    }

    /// A cutoff condition's function: negative until it is reached.
    fn cutoff_value(&self, c: CutoffCondition, x: &StateVector) -> f64 {
        let r = Vector3::new(x[0], x[1], x[2]);
        let v_ecef = Vector3::new(x[3], x[4], x[5]);
        let v_inertial = self.mission.earth_rotation.v_inertial_ecef(&r, &v_ecef);
        let mu = self.mu_m3_s2();
        let energy = 0.5 * v_inertial.norm_squared() - mu / r.norm();
        // h² and e from the angular momentum: e² = 1 + 2 E h²/μ².
        let h2_and_e = || {
            let h2 = r.cross(&v_inertial).norm_squared();
            (h2, (1.0 + 2.0 * energy * h2 / (mu * mu)).max(0.0).sqrt())
        };
        match c {
            CutoffCondition::InertialVelocity { mps } => v_inertial.norm() - mps,
            CutoffCondition::OrbitalEnergy { j_kg } => energy - j_kg,
            CutoffCondition::ApogeeAltitude { m } => {
                // r_a = a (1 + e). Unbound (E ≥ 0): the apogee is beyond any altitude.
                if energy >= 0.0 {
                    return f64::INFINITY;
                }
                let a = -mu / (2.0 * energy);
                let (_, e) = h2_and_e();
                a * (1.0 + e) - self.mission.shape.equatorial_radius_m() - m
            }
            CutoffCondition::PerigeeAltitude { m } => {
                // r_p = h²/(μ (1 + e)), finite for any orbit; it grows through a
                // circularization burn.
                let (h2, e) = h2_and_e();
                h2 / (mu * (1.0 + e)) - self.mission.shape.equatorial_radius_m() - m
            }
        }
    }

    /// Whether a sign change of the condition's function is a real crossing: the time since
    /// apogee also jumps (by one period) at perigee, which is no ignition.
    fn crosses(&self, c: Condition, g0: f64, g1: f64, x1: &StateVector) -> bool {
        if !(g0 < 0.0 && g1 >= 0.0) {
            return false;
        }
        match c {
            Condition::ApogeeIgnition(..) | Condition::ApogeeRestart(_) => self
                .apogee_timing(x1)
                .is_some_and(|(_, period)| g1 - g0 < 0.25 * period),
            _ => true,
        }
    }

    fn run(&mut self) -> Result<(), FlightError> {
        let interval = self.mission.integrator.output_interval_s;
        let max_time = self.mission.integrator.max_time_s;
        let max_steps = self.mission.integrator.max_steps;
        let mut outputs_done = 0_u64;
        let mut steps = 0_u64;
        // Lift-off at t = 0 when the thrust already exceeds the weight (derived again: the
        // state no longer stands on the pad).
        let mut current = Point::at(&self.context(), 0.0, self.x)?;
        if self.on_pad && current.aux.thrust_minus_weight_n > 0.0 {
            self.on_pad = false;
            self.record_event(EventKind::Liftoff);
            current = Point::at(&self.context(), 0.0, self.x)?;
        }
        // What is scheduled at t = 0 (a ground-lit booster group, a steering phase from
        // 0 s, stage 1 lit after a drop of 0 s) happens before the first step: the start
        // gets the row after those events, preceded by the row before them where the two
        // differ.
        let due_at_start = self.take_due();
        if !due_at_start.is_empty() {
            let before = self.row_with(current.aux)?;
            for s in due_at_start {
                self.apply_scheduled(s);
            }
            self.refresh_fixed_mass();
            current = Point::at(&self.context(), self.t_s, self.x)?;
            if before != self.row_with(current.aux)? {
                self.add_row(before);
            }
        }
        let first = self.row_with(current.aux)?;
        self.add_row(first);
        outputs_done += 1;
        let mut next_output = outputs_done as f64 * interval;
        // The dense-output rows of one adaptive step (a buffer kept across steps: no
        // allocation per step).
        let mut inside: Vec<FlightPoint> = Vec::new();
        while self.status.is_none() {
            if steps >= max_steps {
                self.status = Some(FlightStatus::Diverged {
                    reason: format!(
                        "took integrator.max_steps = {max_steps} steps by {} s, before the \
                         flight ended",
                        self.t_s
                    ),
                });
                break;
            }
            steps += 1;
            // The actuators' limit modes for the step, from the demand where it starts: a
            // change (a switch located at the last step's end, or a jump in the demand at
            // an event) means deriving the start again under the new modes.
            let modes = self.actuators.next(&current.aux.actuator_demand);
            if modes != self.actuators {
                self.actuators = modes;
                current = Point::at(&self.context(), self.t_s, self.x)?;
            }
            let ctx = self.context();
            let d = &current.aux;
            let coasting = d.thrust_n <= 0.0 && d.alt_geodetic_m > 120_000.0;
            let integ = &self.mission.integrator;
            // Each regime's method and step (the fixed one, or the adaptive one's first).
            let (method, h_regime) = match (self.options.dof, coasting) {
                (Dof::Three, false) => (integ.method_3dof, integ.step_3dof_s),
                (Dof::Three, true) => {
                    (integ.method_3dof, integ.step_3dof_s.max(integ.coast_step_s))
                }
                (Dof::Six, false) => (integ.method, integ.step_s),
                (Dof::Six, true) => (integ.coast_method, integ.coast_step_s),
            };
            let adaptive = method == IntegratorMethod::Adaptive;
            let h_nominal = match (adaptive, self.stepping_adaptively) {
                (true, true) => self.adaptive_h,
                _ => h_regime,
            };
            let next_event = self
                .schedule
                .iter()
                .map(|e| e.0)
                .find(|&te| te > self.t_s)
                .unwrap_or(f64::INFINITY);
            // The step ends exactly on the nearest boundary when one is within reach. Fixed
            // steps land on the output times too; adaptive ones take the length their error
            // allows and the rows between come from their dense output.
            let boundary = if adaptive {
                // And on the corners of the thrust curve and of the steering law, which an
                // error-controlled step would otherwise find by rejection.
                next_event.min(self.next_corner_s()).min(max_time)
            } else {
                next_event.min(next_output).min(max_time)
            };
            let remaining = boundary - self.t_s;
            let (h, mut lands_on) = if remaining <= h_nominal * (1.0 + 1e-9) {
                (remaining, Some(boundary))
            } else if adaptive && remaining < 2.0 * h_nominal {
                // Two equal steps to the boundary rather than a full one and a sliver.
                (0.5 * remaining, None)
            } else {
                (h_nominal, None)
            };
            let mut next_adaptive_h = if adaptive { h_nominal } else { self.adaptive_h };
            let mut above_tolerance = false;
            // A step's end short of every boundary makes no row (unless an event or an
            // output time falls on it by chance: `row_at` derives it again), and with no
            // navigation only the step's checks read it. Above the air those need no angle
            // once the largest q̄·α_t so far exceeds what an out-of-air q̄ could give.
            let out_of_air_qalpha_max = QALPHA_GATE_DEG * crate::dynamics::AIR_QBAR_MIN_PA;
            let step_ctx = PhaseContext {
                row_quantities: lands_on.is_some()
                    || self.navigation.is_some()
                    || self.max_qalpha.0 < out_of_air_qalpha_max,
                ..ctx.clone()
            };
            let mut step = match method {
                IntegratorMethod::Rk4 => step_fixed(&step_ctx, Method::Rk4, &current, h)?,
                IntegratorMethod::Adaptive => {
                    let AdaptiveStep { step, report } = step_adaptive(
                        &step_ctx,
                        Method::DormandPrince54,
                        &current,
                        h,
                        &self.adaptive_options,
                    )?;
                    // A step cut short to land on a boundary keeps the trial step for the
                    // next one; a step the error shortened starts from the proposal.
                    next_adaptive_h = if lands_on.is_some() && report.attempts == 1 {
                        report.h_next_s.max(h_nominal)
                    } else {
                        report.h_next_s
                    };
                    if report.attempts > 1 {
                        lands_on = None;
                    }
                    above_tolerance = !report.tolerance_met;
                    step
                }
            };
            // Condition events: the earliest sign change within the step, located on the
            // step's dense output; the state there is the interpolated one.
            let mut fired: Option<(Condition, f64)> = None;
            for &c in self.conditions().iter().flatten() {
                let g0 = self.condition_value(c, &current.y, &current.aux);
                let g1 = self.condition_value(c, &step.end.y, &step.end.aux);
                if !self.crosses(c, g0, g1, &step.end.y) {
                    continue;
                }
                let crossing = locate_crossing(
                    |t_s| {
                        let p = dense_point(&ctx, &step, t_s)?;
                        Ok::<_, FlightError>(self.condition_value(c, &p.y, &p.aux))
                    },
                    (step.t0_s, g0),
                    (step.t1_s(), g1),
                    EVENT_TIME_TOLERANCE_S,
                )?;
                let t_event = crossing.t_at_or_above_s;
                let earliest = match fired {
                    None => true,
                    Some((_, t_first)) => t_event < t_first,
                };
                if earliest {
                    fired = Some((c, t_event));
                }
            }
            let step_end_s = step.t1_s();
            // Output times inside the step, before where it ends (its end or the event):
            // rows on the dense output, each with the derivative's diagnostics at its own
            // (interpolated) state.
            let t_end_s = match fired {
                Some((_, t_event)) if t_event < step_end_s => t_event,
                _ => lands_on.unwrap_or(step_end_s),
            };
            inside.clear();
            while adaptive && next_output < t_end_s {
                inside.push(dense_point(&ctx, &step, next_output)?);
                outputs_done += 1;
                next_output = outputs_done as f64 * interval;
            }
            // The step's end becomes the event's point where one fires inside it (the end is
            // kept in place, not moved: it is most of a kilobyte).
            let fired = match fired {
                Some((c, t_event)) if t_event < step.t1_s() => {
                    lands_on = Some(t_event);
                    step.end = dense_point(&ctx, &step, t_event)?;
                    Some(c)
                }
                other => other.map(|(c, _)| c),
            };
            let end = &mut step.end;
            if end.y.iter().any(|v| !v.is_finite()) {
                return Err(FlightError::NonFinite { t_s: end.t_s });
            }
            // Conditions that crossed by the event too (the apogee and an ignition at 0 s
            // from it): they happen with it, after it, in the watch list's order.
            let simultaneous: Vec<Condition> = match fired {
                Some(first) => self
                    .conditions()
                    .iter()
                    .flatten()
                    .copied()
                    .filter(|&c| c != first)
                    .filter(|&c| {
                        let g0 = self.condition_value(c, &current.y, &current.aux);
                        let g1 = self.condition_value(c, &end.y, &end.aux);
                        self.crosses(c, g0, g1, &end.y)
                    })
                    .collect(),
                None => Vec::new(),
            };
            for p in inside.drain(..) {
                self.track_extremes(p.t_s, &p.aux, None);
                let row = self.row_at(p.t_s, &p.y, p.aux)?;
                self.add_row(row);
            }
            self.adaptive_h = next_adaptive_h;
            self.stepping_adaptively = adaptive;
            self.steps_above_tolerance += usize::from(above_tolerance);
            self.t_s = lands_on.unwrap_or(step_end_s);
            end.t_s = self.t_s;
            self.x = end.y;
            self.advance_navigation(&current, end);
            self.track_extremes(self.t_s, &end.aux, Some(self.t_s - current.t_s));
            let output_due = self.t_s == next_output;
            if output_due {
                outputs_done += 1;
                next_output = outputs_done as f64 * interval;
            }
            let due = self.take_due();
            if fired.is_none() && due.is_empty() {
                if output_due {
                    let row = self.row_with(end.aux)?;
                    self.add_row(row);
                }
                current = step.end;
            } else {
                // The state arriving, under the configuration before the events.
                let arriving = self.row_with(end.aux)?;
                let events_before = self.events.len();
                if let Some(c) = fired {
                    self.apply_condition(c);
                }
                for c in simultaneous {
                    self.apply_condition(c);
                }
                for s in due {
                    self.apply_scheduled(s);
                }
                // Events change the configuration (mass, thrust, law): derive again.
                self.refresh_fixed_mass();
                current = Point::at(&self.context(), self.t_s, self.x)?;
                self.track_extremes(self.t_s, &current.aux, None);
                // An event time gets the row just after its events, preceded by the
                // arriving row where the two differ (a step in mass or thrust).
                if self.events.len() > events_before || output_due {
                    let after = self.row_with(current.aux)?;
                    if arriving != after {
                        self.add_row(arriving);
                    }
                    self.add_row(after);
                }
            }
            if self.status.is_none() && self.t_s >= max_time {
                self.status = Some(FlightStatus::Diverged {
                    reason: format!(
                        "reached integrator.max_time_s = {max_time} s before insertion"
                    ),
                });
            }
        }
        Ok(())
    }

    /// Keeps the largest dynamic pressure and axial acceleration, at `t_s`; at a step's end
    /// (`step_s`, its length) counts the aerodynamic-table misses and the flight time they
    /// stand for (once per step, not again for the state after an event).
    fn track_extremes(&mut self, t_s: f64, d: &Diagnostics, step_s: Option<f64>) {
        if d.qbar_pa > self.max_qbar.0 {
            self.max_qbar = (d.qbar_pa, t_s);
        } else if d.qbar_pa < 0.9 * self.max_qbar.0 {
            self.past_max_q = true;
        }
        let axial = d.specific_force_body.x / G0_M_S2;
        if axial > self.max_axial.0 {
            self.max_axial = (axial, t_s);
        }
        // α_t ≤ 180°: a step whose q̄·180° cannot beat the largest so far needs no angle.
        if d.qbar_pa * QALPHA_GATE_DEG > self.max_qalpha.0 {
            // A row's expression (q̄ times α_t in degrees), the same bits.
            let qalpha =
                d.qbar_pa * total_angle_of_attack_rad(d.alpha_rad, d.beta_rad).to_degrees();
            if qalpha > self.max_qalpha.0 {
                self.max_qalpha = (qalpha, t_s);
            }
        }
        if let Some(h) = step_s.filter(|_| d.aero_outside_table) {
            self.aero_outside += 1;
            self.aero_outside_s += h;
        }
    }

    fn apply_condition(&mut self, c: Condition) {
        match c {
            Condition::Liftoff => {
                self.on_pad = false;
                self.record_event(EventKind::Liftoff);
            }
            Condition::FairingAltitude(_) | Condition::FairingQbar(_) => self.jettison_fairing(),
            Condition::Apogee => self.record_event(EventKind::Apogee),
            Condition::Impact => {
                self.record_event(EventKind::Impact);
                self.status = Some(FlightStatus::Impact);
            }
            Condition::ApogeeIgnition(k, _) => self.ignite(k),
            Condition::Cutoff(k, _) => self.cut_off(k),
            Condition::GuidedCutoff(k, _) => {
                if let Some(r) = self.guidance_report.as_mut() {
                    r.cut_off_on_target = true;
                }
                self.cut_off(k);
            }
            Condition::ApogeeRestart(_) => self.restart(),
            Condition::SteeringAltitude(i, _) | Condition::SteeringQbar(i, _) => {
                self.condition_phase_fired[i] = true;
                self.apply_scheduled(Scheduled::Steering(i));
            }
            // The next step's start chooses the new modes.
            Condition::ActuatorLimit => {}
        }
    }

    /// Stage k's burn ended now (`event`: its burnout, or its cutoff on a condition): the
    /// insertion if it is the top stage, and the stage above's ignition if that waits on
    /// this burnout.
    fn engine_stopped(&mut self, k: usize, event: EventKind) {
        if self.active == Some(k) {
            self.active_burning = false;
        }
        let stage = StageNumber::of_index(k);
        self.record_event(event);
        self.steering_after(StageEvent::Burnout, k);
        if self.mission.vehicle.is_last(stage) {
            // Closed-loop guidance ends with the top stage's burn.
            if self.closed_loop.take().is_some() {
                self.close_guidance_report(k);
            }
            self.schedule
                .retain(|e| !matches!(e.1, Scheduled::GuidanceCycle));
            // A later burn to come, or the insertion.
            match self.pending_restart().map(|r| r.rule) {
                None => self.insert(),
                Some(RestartRule::AfterCutoff { coast_s: 0.0 }) => self.restart(),
                Some(RestartRule::AfterCutoff { coast_s }) => {
                    let t = self.t_s + coast_s;
                    let at = self.schedule.partition_point(|e| e.0 < t);
                    self.schedule.insert(at, (t, Scheduled::Restart));
                }
                // Watched as a condition.
                Some(RestartRule::Apogee { .. }) => {}
            }
            return;
        }
        // It may separate before the stage above lights.
        match self.mission.flight.separation_after_burnout_s[k] {
            Some(0.0) => self.separate(k),
            Some(d) => {
                let t = self.t_s + d;
                let at = self.schedule.partition_point(|e| e.0 < t);
                self.schedule.insert(at, (t, Scheduled::Separation(k)));
            }
            None => {}
        }
        // The stage above may ignite after a coast from this burnout.
        let above = stage.above();
        if let Some(IgnitionRule::AfterBurnout { delay_s }) = self.mission.flight.ignition_of(above)
        {
            if *delay_s == 0.0 {
                self.ignite(above.index());
            } else {
                let t = self.t_s + delay_s;
                let at = self.schedule.partition_point(|e| e.0 < t);
                self.schedule
                    .insert(at, (t, Scheduled::Ignition(above.index())));
            }
        }
    }

    /// The guidance report's end: the navigation error and the margin (a liquid top stage's
    /// propellant left where guidance cut it off; a solid's as its first solution within
    /// reach found it; the shortfall, negative, where the margin ran out).
    fn close_guidance_report(&mut self, k: usize) {
        let left_kg = self.propellant_left_kg(k);
        let navigation = self.navigation;
        if let Some(r) = self.guidance_report.as_mut() {
            r.navigation_error = navigation;
            // A margin that ran out is the shortfall at the end, whatever the start found.
            let ran_out = !r.cut_off_on_target && r.shortfall_kg() > 0.0;
            if r.propellant_margin_kg.is_none() || ran_out {
                let liquid_cut_off = self.mission.vehicle.stages[k].propulsion.solid().is_none()
                    && r.cut_off_on_target;
                r.propellant_margin_kg = Some(if liquid_cut_off {
                    left_kg
                } else {
                    -r.shortfall_kg()
                });
            }
        }
    }

    /// Stage k's engines cut off now on their condition: the propellant left stays on
    /// board and the planned burnout no longer comes.
    fn cut_off(&mut self, k: usize) {
        self.shutdown_s[k] = self.t_s;
        self.schedule
            .retain(|e| !matches!(e.1, Scheduled::Burnout(j) if j == k));
        let left_kg = self.propellant_left_kg(k);
        let stage = StageNumber::of_index(k);
        let event = match self.burn_of(k) {
            1 => EventKind::Cutoff {
                stage,
                propellant_left_kg: left_kg,
            },
            burn => EventKind::RestartCutoff {
                stage,
                burn,
                propellant_left_kg: left_kg,
            },
        };
        self.engine_stopped(k, event);
    }

    /// Propellant stage k holds now, kg.
    fn propellant_left_kg(&self, k: usize) -> f64 {
        let restart = self.restart_burn.filter(|_| self.active == Some(k));
        crate::dynamics::stage_propellant_kg(
            &self.mission.vehicle.stages[k],
            self.t_s.min(self.shutdown_s[k]) - self.ignition_s[k],
            restart.as_ref(),
        )
    }

    /// Which burn of stage k is (or was last) under way, from 1.
    fn burn_of(&self, k: usize) -> u32 {
        if self.mission.vehicle.is_last(StageNumber::of_index(k)) {
            1 + self.restarts_done as u32
        } else {
            1
        }
    }

    /// The condition that ends stage k's current burn, if any.
    fn burn_cutoff_condition(&self, k: usize) -> Option<CutoffCondition> {
        match self.burn_of(k) {
            1 => {
                self.mission.vehicle.stages[k]
                    .propulsion
                    .liquid()?
                    .cutoff_condition
            }
            burn => self.mission.flight.restarts[burn as usize - 2].cutoff_condition,
        }
    }

    /// The top stage's next restart, once its current burn has ended.
    fn pending_restart(&self) -> Option<&crate::model::Restart> {
        let top = self.mission.vehicle.stages.len() - 1;
        if self.active != Some(top) || self.active_burning {
            return None;
        }
        self.mission.flight.restarts.get(self.restarts_done)
    }

    /// Relights the top stage now for its next burn: the propellant its burns used so far
    /// is carried on, and the burn's end (depletion of what is left, or its cutoff time)
    /// is scheduled. With no usable propellant left the burn ends as it starts.
    fn restart(&mut self) {
        let Some(plan) = self.pending_restart().copied() else {
            return;
        };
        let k = self.mission.vehicle.stages.len() - 1;
        let Some(engine) = self.mission.vehicle.stages[k].propulsion.liquid() else {
            return;
        };
        let burned_kg = engine.propellant_mass_kg - self.propellant_left_kg(k);
        self.restarts_done += 1;
        let stage = StageNumber::of_index(k);
        let burn = self.burn_of(k);
        self.record_event(EventKind::Restart { stage, burn });
        let Some(r) = engine.restart(burned_kg, plan.cutoff_time_s) else {
            self.active_burning = false;
            self.engine_stopped(k, EventKind::RestartBurnout { stage, burn });
            return;
        };
        self.ignition_s[k] = self.t_s;
        self.shutdown_s[k] = f64::INFINITY;
        self.restart_burn = Some(r);
        self.active_burning = true;
        self.centre_nozzle();
        let end = self.t_s + r.duration_s;
        let at = self.schedule.partition_point(|e| e.0 < end);
        self.schedule.insert(at, (end, Scheduled::Burnout(k)));
        self.steering_after(StageEvent::Ignition, k);
        let met = plan
            .cutoff_condition
            .is_some_and(|c| self.cutoff_value(c, &self.x) >= 0.0);
        if met {
            self.cut_off(k);
        }
    }

    /// Ignites stage k now: the stage below separates (with what propellant it has left),
    /// pending burnouts of the stages below are dropped, and k's burnout is scheduled.
    /// Stage 1 ignites here only after a drop, with nothing below it.
    fn ignite(&mut self, k: usize) {
        // The stage below goes now, unless it has already (stage 1 after a drop has none);
        // what is keyed to its separation starts after the ignition's event.
        let below = self.bottom;
        let separated_now = k > 0 && below < k && self.detach(below);
        self.ignition_s[k] = self.t_s;
        self.bottom = k;
        self.active = Some(k);
        self.active_burning = true;
        self.centre_nozzle();
        self.schedule
            .retain(|e| !matches!(e.1, Scheduled::Burnout(j) if j < k));
        if let Some(burn) = self.mission.vehicle.stages[k]
            .propulsion
            .nominal_burn_time_s()
        {
            let burnout = self.t_s + burn;
            // Before anything else at the same time: staging first.
            let at = self.schedule.partition_point(|e| e.0 < burnout);
            self.schedule.insert(at, (burnout, Scheduled::Burnout(k)));
        }
        self.record_event(EventKind::Ignition {
            stage: StageNumber::of_index(k),
        });
        if separated_now {
            self.steering_after(StageEvent::Separation, below);
        }
        self.steering_after(StageEvent::Ignition, k);
        // A cutoff condition already met at ignition ends the burn at once (the events
        // watch for crossings, which it will not make).
        let met = self.mission.vehicle.stages[k]
            .propulsion
            .liquid()
            .and_then(|e| e.cutoff_condition)
            .is_some_and(|c| self.cutoff_value(c, &self.x) >= 0.0);
        if met {
            self.cut_off(k);
        }
    }

    /// A burn starts with its nozzle centred: the actuators hold it at null while it does
    /// not burn. (The deflection a burn ends with is the autopilot's reach for authority
    /// as the thrust tails off to nothing, no position to light the next engine at.)
    fn centre_nozzle(&mut self) {
        self.x.as_mut_slice()[TVC_STATES].fill(0.0);
    }

    /// Stage k separates now (its scheduled separation after burnout), with what steering
    /// is keyed to it.
    fn separate(&mut self, k: usize) {
        if self.detach(k) {
            self.steering_after(StageEvent::Separation, k);
        }
    }

    /// Stage k leaves the stack now, with the propellant it still holds (and the boosters
    /// still on stage 1): the stack's bottom is the stage above, unlit until its ignition.
    /// Whether it did: a stage that has already gone, or the top one, stays as it is.
    fn detach(&mut self, k: usize) -> bool {
        if self.bottom != k || self.mission.vehicle.is_last(StageNumber::of_index(k)) {
            return false;
        }
        if k == 0 {
            for b in &mut self.boosters {
                b.attached = false;
            }
        }
        let unburnt = self.propellant_left_kg(k);
        let stage = &self.mission.vehicle.stages[k];
        let (mass, size, drag) = (
            stage.mass_properties(unburnt).mass_kg,
            (stage.length_m, stage.diameter_m),
            stage.spent_drag,
        );
        self.drop_body(format!("stage{}", k + 1), mass, size, drag);
        self.bottom = k + 1;
        // Its fins leave with it: the next stage's (if any) start undeflected.
        self.x.as_mut_slice()[crate::dynamics::FIN_STATES].fill(0.0);
        if self.active == Some(k) {
            self.active = None;
            self.active_burning = false;
        }
        self.record_event(EventKind::Separation {
            stage: StageNumber::of_index(k),
            unburnt_kg: unburnt,
        });
        true
    }

    /// Removes and returns what the schedule has due by now, in its order.
    fn take_due(&mut self) -> Vec<Scheduled> {
        let due = self
            .schedule
            .iter()
            .filter(|e| e.0 <= self.t_s)
            .map(|e| e.1.clone())
            .collect();
        self.schedule.retain(|e| e.0 > self.t_s);
        due
    }

    /// Enters steering phase `i`; a pitch program of a phase keyed to an event counts its
    /// times from now.
    fn start_steering(&mut self, i: usize) {
        // Closed-loop guidance steers to the top stage's burnout: a phase due while it
        // guides is not flown.
        if self.closed_loop.is_some() {
            return;
        }
        let phase = &self.mission.flight.steering[i];
        // Flown open loop (`flight.guidance_loop = "open"`): the closed-loop phase is not
        // flown, the phase before it flies on.
        if matches!(phase.law, SteeringLaw::ClosedLoop(_))
            && self.mission.flight.guidance_loop == crate::model::GuidanceLoop::Open
        {
            return;
        }
        // The attitude flown now: the 6DOF state's, or in 3DOF the law's command (the
        // 3DOF state carries no attitude of its own).
        let q = crate::dynamics::derivative(&self.context(), self.t_s, &self.x).map_or(
            RigidBodyState::unpack(&self.x).q_body_from_ecef,
            |(_, d)| d.q_body_from_ecef,
        );
        let phase = &self.mission.flight.steering[i];
        let origin_s = match phase.start {
            PhaseStart::Clock { .. } => 0.0,
            PhaseStart::AfterEvent { .. }
            | PhaseStart::Altitude { .. }
            | PhaseStart::QbarBelow { .. } => self.t_s,
        };
        self.mode = self.guidance.mode_for(&phase.law, self.t_s, origin_s, &q);
        self.record_event(EventKind::SteeringPhase { phase: i + 1 });
        self.schedule
            .retain(|e| !matches!(e.1, Scheduled::GuidanceCycle));
        self.closed_loop = match &phase.law {
            SteeringLaw::ClosedLoop(law) => Some(ClosedLoopRun {
                law: *law,
                memory: Default::default(),
                last: None,
                failures_running: 0,
                cutoff_energy_j_kg: None,
            }),
            _ => None,
        };
        if self.closed_loop.is_some() {
            self.guidance_report = Some(crate::closed_loop::GuidanceReport {
                phase: i + 1,
                cycles: 0,
                failed_cycles: 0,
                predictions: 0,
                last: None,
                cut_off_on_target: false,
                propellant_margin_kg: None,
                navigation_error: None,
            });
            self.guidance_cycle();
        }
    }

    /// The flight ahead as the guidance predicts it: the burning stage's rest, the coasts
    /// and the burns of the stages above, the top stage's burn last (its planned end: its
    /// propellant's).
    fn arcs_ahead(
        &self,
        step_s: f64,
    ) -> Result<Vec<crate::closed_loop::Arc<'m>>, crate::closed_loop::GuidanceError> {
        use crate::closed_loop::{Arc, GuidanceError};
        let stages = &self.mission.vehicle.stages;
        let arc = |start_s: f64, end_s: f64, burn, mass_at_start_kg| Arc {
            start_s,
            end_s,
            burn,
            mass_at_start_kg,
            steps: (((end_s - start_s) / step_s).ceil() as usize).max(2),
        };
        let mut arcs = Vec::new();
        let mut t = self.t_s;
        let next = match self.active {
            Some(k) if self.active_burning => {
                let p = &stages[k].propulsion;
                let ignition = self.ignition_s[k];
                let end = ignition + p.nominal_burn_time_s().unwrap_or(0.0);
                arcs.push(arc(t, end.max(t), Some((p, ignition)), None));
                t = end.max(t);
                k + 1
            }
            Some(k) => k + 1,
            None => self.bottom + usize::from(self.ignition_s[self.bottom].is_finite()),
        };
        for (j, stage) in stages.iter().enumerate().skip(next) {
            let scheduled = self.schedule.iter().find_map(|e| match e.1 {
                Scheduled::Ignition(i) if i == j => Some(e.0),
                _ => None,
            });
            let rule = self.mission.flight.ignition_of(StageNumber::of_index(j));
            let ignition = match (scheduled, rule) {
                (Some(s), _) => s,
                (None, Some(IgnitionRule::Clock { time_s })) => time_s.max(t),
                (None, Some(IgnitionRule::AfterBurnout { delay_s })) => t + delay_s,
                (None, Some(IgnitionRule::Apogee { .. })) => {
                    return Err(GuidanceError::Unsupported(format!(
                        "stage {} lights at an offset from apogee, which the guidance's prediction does not model yet",
                        j + 1
                    )))
                }
                (None, None) => break,
            };
            if ignition > t {
                arcs.push(arc(t, ignition, None, None));
            }
            let p = &stage.propulsion;
            let end = ignition + p.nominal_burn_time_s().unwrap_or(0.0);
            let mass = self.mission.vehicle.mass_above_kg(j - 1, self.fairing_on);
            arcs.push(arc(ignition, end, Some((p, ignition)), Some(mass)));
            t = end;
        }
        let top = stages.len() - 1;
        let last_is_top = arcs
            .last()
            .and_then(|a| a.burn)
            .is_some_and(|(p, _)| std::ptr::eq(p, &stages[top].propulsion));
        if !last_is_top {
            return Err(GuidanceError::Unsupported(
                "the top stage's burn is over: nothing is left to guide".into(),
            ));
        }
        Ok(arcs)
    }

    /// One guidance cycle: solve from the state now, fly the solution until the next cycle
    /// (or hold it to the cutoff); without a solution fly the last one on, and stop the
    /// flight (`guidance_failed`) at the first cycle or after several failing running.
    fn guidance_cycle(&mut self) {
        use crate::closed_loop::{
            Geometry, IgnitionWindow, Model, Problem, TopIgnition, TopStageEnd, Unknowns,
        };
        let Some(run) = self.closed_loop.clone() else {
            return;
        };
        let law = run.law;
        let mission = self.mission;
        // A cycle at an event (a phase keyed to an ignition) comes before the flight's own
        // refresh after it: the mass must be the stack's as it is now.
        self.refresh_fixed_mass();
        // Guidance sees the navigated state: the true one plus the navigation error (ECI).
        let (r_true_eci, v_true_eci) = mission.earth_rotation.ecef_to_eci(
            self.t_s,
            &Vector3::new(self.x[0], self.x[1], self.x[2]),
            &Vector3::new(self.x[3], self.x[4], self.x[5]),
        );
        let (r_eci, v_eci) = match &self.navigation {
            Some(nav) => (r_true_eci + nav.dr_eci_m, v_true_eci + nav.dv_eci_mps),
            None => (r_true_eci, v_true_eci),
        };
        let point = crate::dynamics::derivative(&self.context(), self.t_s, &self.x);
        let solved = self.arcs_ahead(law.predictor_step_s).and_then(|mut arcs| {
            let mass_kg = point
                .as_ref()
                .map(|(_, d)| d.mass.mass_kg)
                .map_err(|e| crate::closed_loop::GuidanceError::Unsupported(e.to_string()))?;
            let geometry = if mission.shape.has_orbits() {
                Geometry::Round {
                    reference_radius_m: mission.shape.equatorial_radius_m(),
                }
            } else {
                Geometry::Flat {
                    up_eci: mission.earth_rotation.dcm_eci_from_ecef(self.t_s) * Vector3::x(),
                }
            };
            let last = arcs.last().expect("arcs_ahead ends on the top stage");
            let last_available_s = last.end_s - last.start_s;
            let top_end = match last.burn.and_then(|(p, _)| p.solid()) {
                Some(_) => TopStageEnd::Depletion,
                None => TopStageEnd::Cutoff,
            };
            // Where guidance chooses the top stage's ignition (not lit yet, after a coast):
            // between the coast's start and the planned ignition.
            let n = arcs.len();
            let ignition_window =
                (law.top_ignition == TopIgnition::Guided && n >= 2 && arcs[n - 2].burn.is_none())
                    .then(|| IgnitionWindow {
                        earliest_s: arcs[n - 2].start_s,
                        latest_s: arcs[n - 1].start_s,
                    });
            let mut problem = Problem {
                model: Model {
                    gravity: &mission.gravity,
                    uniform_down_eci: -geometry.up(&r_eci),
                },
                geometry,
                target: law.target,
                launch_plane: self.guidance.launch_plane(),
                arcs: Vec::new(),
                ignition_window,
                last_available_s,
                top_end,
                now_s: self.t_s,
                r_eci,
                v_eci,
                mass_kg,
            };
            let last_start_s = last.start_s;
            let z0 = match run.last {
                Some(prev) => {
                    let dt = self.t_s - prev.steering.t_ref_s;
                    let s = &prev.steering;
                    let lv = s.lambda_v_eci - s.lambda_r_eci * dt;
                    let (lv, lr) = (lv / lv.norm(), s.lambda_r_eci / lv.norm());
                    Unknowns::from_column_slice(&[
                        lv.x,
                        lv.y,
                        lv.z,
                        lr.x,
                        lr.y,
                        lr.z,
                        // The burn's length (from the ignition guidance chose, or the planned).
                        prev.cutoff_s - prev.ignition_s.unwrap_or(last_start_s),
                    ])
                }
                None => {
                    problem.arcs.clone_from(&arcs);
                    let GuidanceMode::ClosedLoop { steering } = &self.mode else {
                        unreachable!("a closed-loop cycle flies the closed-loop mode")
                    };
                    problem.first_guess(&steering.lambda_v_eci)
                }
            };
            // The top stage's burn in steps of its guessed length.
            let last = arcs.last_mut().expect("arcs_ahead ends on the top stage");
            last.steps = ((z0[6].max(0.0) / law.predictor_step_s).ceil() as usize).max(2);
            problem.arcs = arcs;
            let mut memory = run.memory.clone();
            let solution = problem.solve(&z0, &mut memory)?;
            Ok((solution, memory))
        });
        let report = self
            .guidance_report
            .as_mut()
            .expect("a closed-loop phase has its report");
        match solved {
            Ok((solution, memory)) => {
                report.cycles += 1;
                report.predictions += u64::from(solution.predictions);
                report.last = Some(solution);
                // A solid top stage's margin as guidance first finds it.
                if report.propellant_margin_kg.is_none() {
                    report.propellant_margin_kg = solution.spare_propellant_kg;
                }
                // The command is flown in the navigation frame.
                self.mode = GuidanceMode::ClosedLoop {
                    steering: self.flown_steering(&solution.steering),
                };
                // The top stage lights where guidance chose, or as planned.
                self.schedule
                    .retain(|e| !matches!(e.1, Scheduled::GuidedIgnition(_)));
                if let Some(t) = solution.ignition_s {
                    let top = self.mission.vehicle.stages.len() - 1;
                    let t = t.max(self.t_s);
                    let at = self.schedule.partition_point(|e| e.0 <= t);
                    self.schedule
                        .insert(at, (t, Scheduled::GuidedIgnition(top)));
                }
                let top_burning = self
                    .active
                    .filter(|_| self.active_burning)
                    .is_some_and(|k| self.mission.vehicle.is_last(StageNumber::of_index(k)));
                let holding = top_burning && solution.cutoff_s - self.t_s <= law.hold_s;
                let run = self.closed_loop.as_mut().expect("checked above");
                run.memory = memory;
                run.last = Some(solution);
                run.failures_running = 0;
                let solid_top = self
                    .active
                    .is_some_and(|k| self.mission.vehicle.stages[k].propulsion.solid().is_some());
                if holding && solid_top {
                    // A solid motor burns out where it will: the last solution is flown to
                    // it, on target if that solution is within reach (to a millisecond of
                    // burn: at the optimum, the edge of reach, it may lack a few grams).
                    if let Some(r) = self.guidance_report.as_mut() {
                        let tolerance_s = crate::closed_loop::SOLID_REACH_TOLERANCE_S;
                        r.cut_off_on_target = solution.shortfall_s <= tolerance_s
                            && solution.surplus_s <= tolerance_s;
                    }
                } else if holding {
                    run.cutoff_energy_j_kg = Some(solution.terminal_energy_j_kg);
                    let alt = self.context_altitude_m();
                    if self.navigated_energy_j_kg(&self.x, alt) >= solution.terminal_energy_j_kg {
                        let k = self.active.expect("the top stage burns");
                        if let Some(r) = self.guidance_report.as_mut() {
                            r.cut_off_on_target = true;
                        }
                        self.cut_off(k);
                    }
                } else {
                    // The next cycle, or the guided ignition if it comes before the cycle
                    // after (the cycle then follows it at once, solving for the burn): no
                    // cycle chooses an ignition a fraction of a second ahead.
                    let next = self.t_s + law.cycle_s;
                    let next = match solution.ignition_s {
                        Some(t) if t > self.t_s && t < next + 0.5 * law.cycle_s => t,
                        _ => next,
                    };
                    self.schedule_guidance_cycle(next);
                }
            }
            Err(e) => {
                report.failed_cycles += 1;
                let run = self.closed_loop.as_mut().expect("checked above");
                run.failures_running += 1;
                run.memory = Default::default();
                if run.last.is_none() || run.failures_running >= MAX_FAILED_GUIDANCE_CYCLES {
                    let phase = report.phase;
                    self.status = Some(FlightStatus::GuidanceFailed {
                        reason: format!(
                            "closed-loop guidance (steering phase {phase}) at {:.3} s: {e}",
                            self.t_s
                        ),
                    });
                } else {
                    self.schedule_guidance_cycle(self.t_s + law.cycle_s);
                }
            }
        }
    }

    /// Guidance's steering (in the navigation frame) as it truly points: turned back by the
    /// navigation frame's attitude error.
    fn flown_steering(&self, s: &crate::closed_loop::Steering) -> crate::closed_loop::Steering {
        let Some(nav) = &self.navigation else {
            return *s;
        };
        crate::closed_loop::Steering {
            lambda_v_eci: nav.truly(&s.lambda_v_eci),
            lambda_r_eci: nav.truly(&s.lambda_r_eci),
            ..*s
        }
    }

    /// The altitude of the state now, m.
    fn context_altitude_m(&self) -> f64 {
        let r = Vector3::new(self.x[0], self.x[1], self.x[2]);
        self.mission.shape.altitude_and_ned(&r).0
    }

    fn schedule_guidance_cycle(&mut self, t: f64) {
        let at = self.schedule.partition_point(|e| e.0 <= t);
        self.schedule.insert(at, (t, Scheduled::GuidanceCycle));
    }

    /// Steering phases keyed to stage `k`'s `event`, which happened now: each starts after
    /// its offset (at once for none, after anything else due now).
    fn steering_after(&mut self, event: StageEvent, k: usize) {
        let stage = StageNumber::of_index(k);
        let burn_now = match event {
            StageEvent::Separation => 1,
            StageEvent::Ignition | StageEvent::Burnout => self.burn_of(k),
        };
        let keyed: Vec<(usize, f64)> = self
            .mission
            .flight
            .steering
            .iter()
            .enumerate()
            .filter_map(|(i, p)| match p.start {
                PhaseStart::AfterEvent {
                    event: e,
                    stage: s,
                    offset_s,
                    burn,
                } if e == event && s == stage && burn == burn_now => Some((i, offset_s)),
                _ => None,
            })
            .collect();
        for (i, offset_s) in keyed {
            if offset_s == 0.0 {
                self.apply_scheduled(Scheduled::Steering(i));
            } else {
                let t = self.t_s + offset_s;
                let at = self.schedule.partition_point(|e| e.0 <= t);
                self.schedule.insert(at, (t, Scheduled::Steering(i)));
            }
        }
    }

    fn apply_scheduled(&mut self, s: Scheduled) {
        match s {
            Scheduled::PitchoverStart => {
                self.mode = GuidanceMode::Pitchover;
                self.record_event(EventKind::PitchoverStart);
            }
            Scheduled::PitchoverEnd => {
                if self.mode == GuidanceMode::Pitchover {
                    self.mode = GuidanceMode::GravityTurn;
                }
                self.record_event(EventKind::PitchoverEnd);
                if let Some(i) = self.deferred_steering.take() {
                    self.start_steering(i);
                }
            }
            Scheduled::Steering(i) if self.mode == GuidanceMode::Pitchover => {
                self.deferred_steering = Some(i);
            }
            Scheduled::Steering(i) => self.start_steering(i),
            Scheduled::Ignition(k) => self.ignite(k),
            Scheduled::GuidedIgnition(k) => {
                // Instead of the planned ignition.
                self.schedule
                    .retain(|e| !matches!(e.1, Scheduled::Ignition(j) if j == k));
                self.ignite(k);
            }
            Scheduled::Burnout(k) => {
                let stage = StageNumber::of_index(k);
                let event = match self.burn_of(k) {
                    1 => EventKind::Burnout { stage },
                    burn => EventKind::RestartBurnout { stage, burn },
                };
                self.engine_stopped(k, event);
            }
            Scheduled::Restart => self.restart(),
            Scheduled::GuidanceCycle => {
                if self.closed_loop.is_some() {
                    self.guidance_cycle();
                }
            }
            Scheduled::Separation(k) => self.separate(k),
            Scheduled::BoosterIgnition(g) => {
                self.record_event(EventKind::BoosterIgnition { group: g + 1 })
            }
            Scheduled::BoosterBurnout(g) => {
                self.boosters[g].burning = false;
                self.record_event(EventKind::BoosterBurnout { group: g + 1 });
            }
            Scheduled::BoosterJettison(g) => {
                if self.boosters[g].attached && self.bottom == 0 {
                    self.boosters[g].attached = false;
                    // One of the group's boosters, for all of them: they leave together
                    // from (nearly) the same point (their spread is not modelled).
                    let b = &self.mission.vehicle.boosters[g];
                    let mass = b.mass_kg(self.t_s) / f64::from(b.count);
                    let (size, drag) = ((b.length_m, b.diameter_m), b.spent_drag);
                    self.drop_body(format!("booster{}", g + 1), mass, size, drag);
                    self.record_event(EventKind::BoosterJettison { group: g + 1 });
                }
            }
            Scheduled::End => {
                self.record_event(EventKind::End);
                self.status = Some(self.insertion_status.take().unwrap_or(FlightStatus::Ended));
            }
            Scheduled::FairingTime => {
                if self.fairing_on {
                    self.jettison_fairing();
                }
            }
        }
    }

    fn insert(&mut self) {
        let shape = self.mission.shape;
        if !shape.has_orbits() {
            // Over a plane there is no orbit to insert into: the flight goes on to its
            // impact or its end time.
            return;
        }
        let s = RigidBodyState::unpack(&self.x);
        let (r_eci, v_eci) = self
            .mission
            .earth_rotation
            .ecef_to_eci(self.t_s, &s.r_ecef, &s.v_ecef);
        let elements = OrbitalElements::from_state(
            &r_eci,
            &v_eci,
            self.mu_m3_s2(),
            shape.equatorial_radius_m(),
        );
        self.insertion = Some(Insertion {
            t_s: self.t_s,
            alt_geodetic_m: shape.ecef_to_geodetic(&s.r_ecef).alt_m,
            radial_alt_m: s.r_ecef.norm() - shape.equatorial_radius_m(),
            v_inertial_mps: v_eci.norm(),
            gamma_inertial_rad: (r_eci.dot(&v_eci) / (r_eci.norm() * v_eci.norm()))
                .clamp(-1.0, 1.0)
                .asin(),
            elements,
        });
        self.record_event(EventKind::Insertion);
        let status = if elements.perigee_altitude_m() > 100_000.0 {
            FlightStatus::Orbit
        } else {
            FlightStatus::Suborbital
        };
        // With an end time the flight coasts on to it and keeps this status.
        match self.mission.flight.end_time_s {
            None => self.status = Some(status),
            Some(_) => self.insertion_status = Some(status),
        }
    }

    /// A row from diagnostics already computed at the current state.
    fn row_with(&self, d: Diagnostics) -> Result<RowState, FlightError> {
        self.row_at(self.t_s, &self.x, d)
    }

    /// The row of state `x` at `t_s` (s) within the current step, with its diagnostics
    /// (derived again, the same bits, where they were computed for a step's checks alone:
    /// [`Diagnostics::row_ready`]).
    fn row_at(&self, t_s: f64, x: &StateVector, d: Diagnostics) -> Result<RowState, FlightError> {
        let diagnostics = if d.row_ready {
            d
        } else {
            crate::dynamics::derivative(&self.context(), t_s, x)?.1
        };
        Ok(RowState {
            t_s,
            phase: self.mode.phase(),
            stage: StageNumber::of_index(self.bottom),
            state: RigidBodyState::unpack(x),
            diagnostics,
        })
    }

    /// Records a body leaving now with mass `mass_kg`, its size and drag.
    fn drop_body(
        &mut self,
        name: String,
        mass_kg: f64,
        size_m: (f64, f64),
        drag: crate::vehicle::DragOnly,
    ) {
        let s = RigidBodyState::unpack(&self.x);
        self.dropped.push(DroppedBody {
            name,
            t_s: self.t_s,
            r_ecef: s.r_ecef,
            v_ecef: s.v_ecef,
            mass_kg,
            length_m: size_m.0,
            diameter_m: size_m.1,
            drag,
        });
    }

    /// The fairing leaves now.
    fn jettison_fairing(&mut self) {
        self.fairing_on = false;
        if let Some(f) = &self.mission.vehicle.fairing {
            let (mass, size, drag) = (
                f.properties.mass_kg,
                (f.length_m, f.diameter_m),
                f.spent_drag,
            );
            self.drop_body("fairing".into(), mass, size, drag);
        }
        self.record_event(EventKind::FairingJettison);
    }

    /// Adds `row` to the trajectory (or hands it over: [`fly_handing_rows`]).
    fn add_row(&mut self, row: RowState) {
        match &mut self.take_row {
            Some(take) => take(row),
            None => self.rows.push(TrajectoryRow::of_state(row, self.mission)),
        }
    }

    /// Adds an event to the timeline (its trajectory row is written by the main loop,
    /// after every event at this time has been applied).
    fn record_event(&mut self, kind: EventKind) {
        let s = RigidBodyState::unpack(&self.x);
        let earth = &self.mission.earth_rotation;
        let v_inertial_ecef = earth.v_inertial_ecef(&s.r_ecef, &s.v_ecef);
        self.events.push(FlightEvent {
            kind,
            t_s: self.t_s,
            alt_geodetic_m: self.mission.shape.ecef_to_geodetic(&s.r_ecef).alt_m,
            v_rel_mps: s.v_ecef.norm(),
            v_inertial_mps: v_inertial_ecef.norm(),
        });
    }

    fn finish(self) -> Flight {
        Flight {
            rows: self.rows,
            events: self.events,
            insertion: self.insertion,
            status: self.status.unwrap_or(FlightStatus::Diverged {
                reason: "stopped without a status".into(),
            }),
            max_qbar: self.max_qbar,
            max_axial_accel_g: self.max_axial,
            max_qalpha_pa_deg: self.max_qalpha,
            aero_outside_table_count: self.aero_outside,
            aero_outside_table_s: self.aero_outside_s,
            steps_above_tolerance: self.steps_above_tolerance,
            has_fins: self.mission.vehicle.has_fins(),
            dropped: self.dropped,
            planet: crate::iip::Planet::of(self.mission),
            guidance: self.guidance_report,
        }
    }
}

/// The state at t = 0: standing on the pad, vertical and headed on the launch azimuth,
/// turning with the Earth; or the mission's initial state at the launch point.
fn initial_state(mission: &Mission) -> RigidBodyState {
    let site = &mission.launch_site;
    let shape = mission.shape;
    let c_ned_ecef = shape.dcm_ned_from_ecef(site.lat_rad, site.lon_rad);
    let q_ned_ecef = quat_from_dcm(&c_ned_ecef);
    let omega_ecef = mission.earth_rotation.omega_ecef();
    let (v_ned, euler) = match &mission.flight.initial_state {
        Some(i) => (i.v_ned_mps, i.euler_ned),
        None => (
            Vector3::zeros(),
            Euler321 {
                yaw_rad: mission.flight.azimuth_rad,
                pitch_rad: std::f64::consts::FRAC_PI_2,
                roll_rad: 0.0,
            },
        ),
    };
    let q_body_ned = quat_from_euler321(&euler);
    let q0 = q_body_ned * q_ned_ecef;
    let c_body_ecef = dcm_from_quat(&q0);
    let w_body_rad_s = match &mission.flight.initial_state {
        None => c_body_ecef * omega_ecef,
        Some(i) => match i.body_rate_frame {
            BodyRateFrame::Inertial => i.w_body_rad_s,
            // ω_body/i = ω_body/ned + ω_ned/ecef + ω_ecef/i, all in body axes.
            BodyRateFrame::Ned => {
                i.w_body_rad_s
                    + dcm_from_quat(&q_body_ned) * shape.transport_rate_ned_rad_s(site, &v_ned)
                    + c_body_ecef * omega_ecef
            }
        },
    };
    RigidBodyState {
        r_ecef: shape.geodetic_to_ecef(site),
        v_ecef: c_ned_ecef.transpose() * v_ned,
        q_body_from_ecef: q0,
        w_body_rad_s,
        tvc_rad: [0.0, 0.0],
        fin_rad: [0.0; 3],
    }
}
