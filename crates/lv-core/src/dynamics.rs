//! Equations of motion (the paper's Eqs. 1–4): translation in ECEF with the Coriolis and
//! centripetal terms of Eq. 3, rotation by Euler's equation (Eq. 2) with the inertia of the
//! moment, attitude as the quaternion `q_body_from_ecef`. The 3DOF mode shares the
//! translational model and flies the guidance attitude exactly.
//!
//! The state is a flat vector (see [`RigidBodyState`]); mass is not integrated because a
//! solid motor's burned propellant is known in closed form at every instant.
//! Jet damping and the dJ/dt term are the options of `[dynamics]` (see
//! [`crate::model::VariableMassTerms`]).

use crate::control::{attitude_error_body, effector_command, FinAuthority};
use crate::environment::{dynamic_pressure_pa, mach_number};
use crate::error::FlightError;
use crate::frames::{
    angle_of_attack_rad, dcm_from_quat, sideslip_rad, Matrix3, Quaternion, Vector3,
};
use crate::guidance::{Guidance, GuidanceMode};
use crate::integrate::{OdeSystem, Point};
use crate::model::Mission;
use crate::saturation::{ActuatorDemand, ActuatorModes, Limited};
use crate::vehicle::{Aerodynamics, MassProperties, RestartBurn};
use nalgebra::SVector;

/// Length of the state vector.
pub const STATE_LEN: usize = 18;
/// Where the nozzle deflections (pitch, yaw) sit in the state vector.
pub const TVC_STATES: std::ops::Range<usize> = 13..15;
/// Where the fin deflections (pitch, yaw, roll) sit in the state vector.
pub const FIN_STATES: std::ops::Range<usize> = 15..18;
/// The state as the integrator sees it.
pub type StateVector = SVector<f64, STATE_LEN>;

/// Degrees of freedom of the model; its serde name is [`Dof::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Dof {
    /// Point mass; attitude follows the guidance command exactly.
    #[serde(rename = "3dof")]
    Three,
    /// Rigid body with attitude dynamics and the autopilot.
    #[serde(rename = "6dof")]
    Six,
}

impl Dof {
    /// The model of `count` degrees of freedom (`--dof 3`, `dof=6`); the reason otherwise.
    pub fn from_count(count: u8) -> Result<Self, String> {
        match count {
            3 => Ok(Self::Three),
            6 => Ok(Self::Six),
            other => Err(format!("must be 3 or 6, got {other}")),
        }
    }

    /// The name outputs use: `3dof` or `6dof` (`summary.json`'s `dof`, reports).
    pub fn name(self) -> &'static str {
        match self {
            Self::Three => "3dof",
            Self::Six => "6dof",
        }
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The state, unpacked: indices 0–2 `r_ecef` (m), 3–5 `v_ecef` (m/s, Earth-relative),
/// 6–9 `q_body_from_ecef` (w, x, y, z), 10–12 body rate relative to inertial space in body
/// axes (rad/s), 13–14 nozzle deflection (pitch, yaw; rad), 15–17 fin deflection (pitch,
/// yaw, roll; rad; zero without fins).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBodyState {
    /// Position, ECEF, m.
    pub r_ecef: Vector3,
    /// Earth-relative velocity, ECEF, m/s.
    pub v_ecef: Vector3,
    /// Attitude.
    pub q_body_from_ecef: Quaternion,
    /// Body rate relative to inertial space, body axes, rad/s.
    pub w_body_rad_s: Vector3,
    /// Nozzle deflection (pitch, yaw), rad.
    pub tvc_rad: [f64; 2],
    /// Fin deflection (pitch, yaw, roll channels), rad.
    pub fin_rad: [f64; 3],
}

impl RigidBodyState {
    /// Packs into the integrator's vector.
    pub fn pack(&self) -> StateVector {
        let q = self.q_body_from_ecef.quaternion();
        let mut x = StateVector::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.r_ecef);
        x.fixed_rows_mut::<3>(3).copy_from(&self.v_ecef);
        x[6] = q.w;
        x[7] = q.i;
        x[8] = q.j;
        x[9] = q.k;
        x.fixed_rows_mut::<3>(10).copy_from(&self.w_body_rad_s);
        x.as_mut_slice()[TVC_STATES].copy_from_slice(&self.tvc_rad);
        x.as_mut_slice()[FIN_STATES].copy_from_slice(&self.fin_rad);
        x
    }

    /// Unpacks, normalizing the quaternion.
    pub fn unpack(x: &StateVector) -> Self {
        Self {
            r_ecef: x.fixed_rows::<3>(0).into_owned(),
            v_ecef: x.fixed_rows::<3>(3).into_owned(),
            q_body_from_ecef: Quaternion::new_normalize(nalgebra::Quaternion::new(
                x[6], x[7], x[8], x[9],
            )),
            w_body_rad_s: x.fixed_rows::<3>(10).into_owned(),
            tvc_rad: [x[TVC_STATES.start], x[TVC_STATES.start + 1]],
            fin_rad: [
                x[FIN_STATES.start],
                x[FIN_STATES.start + 1],
                x[FIN_STATES.start + 2],
            ],
        }
    }
}

/// What stays fixed over one phase of flight.
#[derive(Debug, Clone)]
pub struct PhaseContext<'a> {
    /// The mission.
    pub mission: &'a Mission,
    /// Guidance.
    pub guidance: &'a Guidance,
    /// The law in force.
    pub mode: &'a GuidanceMode,
    /// Model.
    pub dof: Dof,
    /// Lowest attached stage (zero-based).
    pub bottom_stage: usize,
    /// The stage burning or burnt out but still attached, if any ignited.
    pub active_stage: Option<usize>,
    /// Whether the active stage is still burning. Set false by the burnout event, so that a
    /// step starting at burnout sees no thrust even where the thrust curve ends with a
    /// step (a flat shape): the discontinuity belongs to the event, not to the integrator.
    pub active_burning: bool,
    /// Fairing still on.
    pub fairing_on: bool,
    /// Still held on the pad.
    pub on_pad: bool,
    /// Mass properties of everything attached except the active stage (see
    /// [`PhaseContext::new`]).
    pub fixed_mass: MassProperties,
    /// [`PhaseContext::fixed_mass`] with the active stage's inert part where its mass model
    /// keeps one apart ([`crate::vehicle::Stage::inert_properties`]); `fixed_mass` itself
    /// otherwise.
    pub fixed_and_active_inert: MassProperties,
    /// Ignition time of each stage, s (infinite while an event-triggered one has not
    /// fired); one entry per stage.
    pub ignition_s: &'a [f64],
    /// Time of each stage's cutoff on a condition, s (infinite until then: its burn ends
    /// as planned); one entry per stage. The propellant left at a cutoff stays on board.
    pub shutdown_s: &'a [f64],
    /// Whether each booster group is attached (on stage 1) and burning (before its
    /// burnout event); one entry per group.
    pub boosters: &'a [BoosterState],
    /// The active stage's burn when it is a restart (its ignition is `ignition_s`, its
    /// cutoff on a condition `shutdown_s`); `None` in a first burn.
    pub restart: Option<RestartBurn>,
    /// How the actuators' deflection and slew-rate limits are flown:
    /// [`ActuatorModes::CLAMPED`] unless the caller locates their switches (as a flight
    /// does).
    pub actuators: ActuatorModes,
    /// The active stage's propellant from where it can no longer change on (its burn
    /// over, or cut off; [`settled_propellant`]): taken once for the phase rather than at
    /// every evaluation of its coast. `None` without an active stage, or in a restart
    /// not cut off.
    pub settled_propellant: Option<SettledPropellant>,
    /// Whether [`derivative`]'s diagnostics must hold everything a trajectory row reads
    /// (true unless the caller clears it). Cleared, a point mass that nothing steers above
    /// the air (q̄ ≤ 1 mPa, no aerodynamic force) gets only what its rate computes: its
    /// attitude, angles and Mach number are left out ([`Diagnostics::row_ready`]). A flight
    /// clears it for a step's end that no row and no navigation reads.
    pub row_quantities: bool,
}

/// A booster group's state in a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoosterState {
    /// Still on the vehicle.
    pub attached: bool,
    /// Not burnt out yet (its thrust counts).
    pub burning: bool,
}

impl<'a> PhaseContext<'a> {
    /// The context of one phase; precomputes the mass properties of the parts whose mass
    /// does not change in it (payload, fairing, the stages above the active one, full).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        mission: &'a Mission,
        guidance: &'a Guidance,
        mode: &'a GuidanceMode,
        dof: Dof,
        bottom_stage: usize,
        active_stage: Option<usize>,
        fairing_on: bool,
        on_pad: bool,
        ignition_s: &'a [f64],
        shutdown_s: &'a [f64],
        boosters: &'a [BoosterState],
    ) -> Self {
        let v = &mission.vehicle;
        let mut parts = vec![v.payload];
        if fairing_on {
            if let Some(f) = &v.fairing {
                parts.push(f.properties);
            }
        }
        // Not burning in this phase: full if above the active stage.
        let remaining = propellant_remaining(mission, ignition_s, shutdown_s, 0.0);
        for (i, s) in v.stages.iter().enumerate().skip(bottom_stage) {
            if Some(i) != active_stage {
                parts.push(s.mass_properties(remaining[i]));
            }
        }
        let fixed_mass = MassProperties::combine(&parts);
        let fixed_and_active_inert = active_stage
            .and_then(|k| v.stages[k].inert_properties())
            .map_or(fixed_mass, |inert| fixed_mass.with(&inert));
        Self {
            mission,
            guidance,
            mode,
            dof,
            bottom_stage,
            active_stage,
            active_burning: active_stage.is_some(),
            fairing_on,
            on_pad,
            fixed_mass,
            fixed_and_active_inert,
            ignition_s,
            shutdown_s,
            boosters,
            restart: None,
            actuators: ActuatorModes::CLAMPED,
            settled_propellant: active_stage
                .and_then(|k| settled_propellant(&v.stages[k], ignition_s[k], shutdown_s[k], None)),
            row_quantities: true,
        }
    }
}

/// A stage's propellant once it stops changing ([`settled_propellant`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettledPropellant {
    /// Time since the burn's ignition (as [`core_stack_mass`] takes it: the time, at most
    /// the cutoff, less the ignition), s, from which the propellant is `kg`.
    pub since_s: f64,
    /// Propellant on board from then on, kg ([`stage_propellant_kg`]'s value).
    pub kg: f64,
}

/// Where the propellant of `stage` (ignited at `ignition_s`, cut off at `cutoff_s`,
/// infinite if not; a later burn with `restart`) stops changing: from the end of its nominal
/// burn (a first burn: the motor's and the engine's burned mass are constant past it) or its
/// cutoff, whichever comes first, with the value [`stage_propellant_kg`] gives from there on
/// (the same bits). `None` for a stage not ignited yet, a stage without a motor, or a restart
/// not cut off (its end depends on its schedule).
pub fn settled_propellant(
    stage: &crate::vehicle::Stage,
    ignition_s: f64,
    cutoff_s: f64,
    restart: Option<&RestartBurn>,
) -> Option<SettledPropellant> {
    let cutoff_since_s = cutoff_s - ignition_s;
    let since_s = match restart {
        None => stage.propulsion.nominal_burn_time_s()?.min(cutoff_since_s),
        Some(_) => cutoff_since_s,
    };
    since_s.is_finite().then(|| SettledPropellant {
        since_s,
        kg: stage_propellant_kg(stage, since_s, restart),
    })
}

/// The equations of motion as the integrator sees them: the derivative with its
/// [`Diagnostics`], and the attitude quaternion (entries 6–9) scaled back to unit length
/// after every step so that it cannot drift.
impl OdeSystem<STATE_LEN> for PhaseContext<'_> {
    type Aux = Diagnostics;
    type Error = FlightError;

    fn derivative(
        &self,
        t_s: f64,
        y: &StateVector,
    ) -> Result<(StateVector, Diagnostics), FlightError> {
        derivative(self, t_s, y)
    }

    /// [`derivative`] without building its [`Diagnostics`] (the equations inlined, so that
    /// what only the diagnostics need is not computed and nothing is copied out).
    ///
    /// A point mass that nothing steers takes a shorter way, [`unsteered_point`].
    fn rate(&self, t_s: f64, y: &StateVector) -> Result<StateVector, FlightError> {
        let r_ecef: Vector3 = y.fixed_rows::<3>(0).into_owned();
        let geodetic = self.mission.shape.altitude_and_ned(&r_ecef);
        if let Some(p) = unsteered_point(self, t_s, y, &geodetic)? {
            return Ok(p.dx);
        }
        match evaluate::<false>(self, t_s, y, geodetic) {
            Ok((dx, _)) => Ok(dx),
            Err(e) => Err(e),
        }
    }

    fn point(
        &self,
        t_s: f64,
        y: StateVector,
    ) -> Result<Point<STATE_LEN, Diagnostics>, FlightError> {
        point(self, t_s, y)
    }

    fn post_step(&self, y: &mut StateVector) {
        let n = (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]).sqrt();
        for i in 6..10 {
            y[i] /= n;
        }
    }
}

/// Absolute tolerance of each state component for the adaptive method at relative
/// tolerance `rtol`: 10⁶·rtol m of position, 10³·rtol m/s of velocity, rtol of the
/// quaternion, rad/s and rad (1 mm, 1 µm/s and 10⁻⁹ at the default 10⁻⁹).
pub fn absolute_tolerance(rtol: f64) -> StateVector {
    StateVector::from_fn(|i, _| match i {
        0..=2 => 1e6 * rtol,
        3..=5 => 1e3 * rtol,
        _ => rtol,
    })
}

/// Everything computed with the derivative, for output and events.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// Height above the WGS-84 ellipsoid, m (latitude and longitude, which the equations
    /// of motion do not need, are a trajectory row's).
    pub alt_geodetic_m: f64,
    /// The NED frame there.
    pub dcm_ned_from_ecef: Matrix3,
    /// The wind (the air's velocity relative to the Earth), NED, m/s.
    pub wind_ned_mps: Vector3,
    /// Speed relative to the air, m/s.
    pub airspeed_mps: f64,
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub qbar_pa: f64,
    /// Angle of attack of the air-relative velocity, rad.
    pub alpha_rad: f64,
    /// Sideslip of the air-relative velocity, rad.
    pub beta_rad: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Vehicle mass properties.
    pub mass: MassProperties,
    /// Non-gravitational acceleration (thrust + aero), body axes, m/s².
    pub specific_force_body: Vector3,
    /// Attitude flown (the command in 3DOF).
    pub q_body_from_ecef: Quaternion,
    /// Nozzle deflection, rad.
    pub tvc_rad: [f64; 2],
    /// Fin deflection (pitch, yaw, roll channels), rad.
    pub fin_rad: [f64; 3],
    /// Whether the aero lookup fell outside its table.
    pub aero_outside_table: bool,
    /// Weight g0-scaled check on the pad: thrust minus weight, N.
    pub thrust_minus_weight_n: f64,
    /// The actuator deflections and rates the autopilot demands, before their limits
    /// (6DOF).
    pub actuator_demand: ActuatorDemand,
    /// Whether everything a trajectory row reads is here. False only where the context
    /// did not ask for it ([`PhaseContext::row_quantities`]) and a point mass that nothing
    /// steers was above the air: `mach`, `alpha_rad`, `beta_rad` and `q_body_from_ecef` are
    /// then NaN, and every other quantity has the bits the full evaluation gives it.
    pub row_ready: bool,
}

/// The ignition times known before flight, one per stage: each clock ignition's time, s,
/// and infinity for the event-triggered ones.
pub fn clock_ignition_s(mission: &Mission) -> Vec<f64> {
    mission
        .flight
        .clock_ignition_s()
        .into_iter()
        .map(|t| t.unwrap_or(f64::INFINITY))
        .collect()
}

/// Propellant remaining in each stage at `t_s`, kg, with stage i ignited at
/// `ignition_s[i]` s (infinite: not yet) and cut off at `shutdown_s[i]` (infinite: its
/// burn ends as planned); one entry per stage.
pub fn propellant_remaining(
    mission: &Mission,
    ignition_s: &[f64],
    shutdown_s: &[f64],
    t_s: f64,
) -> Vec<f64> {
    mission
        .vehicle
        .stages
        .iter()
        .zip(ignition_s.iter().zip(shutdown_s))
        .map(|(s, (t_ign, t_cut))| stage_propellant_kg(s, t_s.min(*t_cut) - t_ign, None))
        .collect()
}

/// Propellant a stage holds `since_s` after its current burn's ignition (none burnt
/// before it), kg: its first burn's, or with `restart` a later burn's, with what the
/// earlier burns used.
pub fn stage_propellant_kg(
    stage: &crate::vehicle::Stage,
    since_s: f64,
    restart: Option<&RestartBurn>,
) -> f64 {
    let p = &stage.propulsion;
    match (restart, p.liquid()) {
        (Some(r), Some(engine)) => {
            engine.propellant_mass_kg - engine.restart_burned_kg(r, since_s.max(0.0))
        }
        _ => p.propellant_mass_kg() - p.propellant_burned_kg(since_s.max(0.0)),
    }
}

/// Mass properties of the attached stack at `t_s`: only the active stage's propellant
/// changes within a phase, so everything else comes from [`PhaseContext::fixed_mass`].
///
/// The 3DOF model needs only the mass: it gets the total mass with the centre of mass and
/// inertia of the constant parts (unused by its equations).
fn stack_mass(ctx: &PhaseContext, t_s: f64) -> MassProperties {
    let core = core_stack_mass(ctx, t_s);
    let groups = &ctx.mission.vehicle.boosters;
    if groups.is_empty() || ctx.bottom_stage != 0 {
        return core;
    }
    // The attached booster groups, on stage 1 (added one at a time: no allocation in the
    // derivative).
    let attached = groups
        .iter()
        .zip(ctx.boosters)
        .filter(|(_, state)| state.attached)
        .map(|(g, _)| g);
    match ctx.dof {
        Dof::Six => attached.fold(core, |total, g| {
            MassProperties::combine(&[total, g.mass_properties(t_s)])
        }),
        Dof::Three => MassProperties {
            mass_kg: attached.fold(core.mass_kg, |m, g| m + g.mass_kg(t_s)),
            ..core
        },
    }
}

/// [`stack_mass`] without the boosters.
fn core_stack_mass(ctx: &PhaseContext, t_s: f64) -> MassProperties {
    match ctx.active_stage {
        Some(k) => {
            let stage = &ctx.mission.vehicle.stages[k];
            let since = t_s.min(ctx.shutdown_s[k]) - ctx.ignition_s[k];
            let remaining = match ctx.settled_propellant {
                Some(settled) if since >= settled.since_s => settled.kg,
                _ => stage_propellant_kg(stage, since, ctx.restart.as_ref()),
            };
            match ctx.dof {
                Dof::Six => stage.mass_properties_with(&ctx.fixed_and_active_inert, remaining),
                Dof::Three => MassProperties {
                    mass_kg: ctx.fixed_mass.mass_kg + stage.inert_mass_kg() + remaining,
                    ..ctx.fixed_mass
                },
            }
        }
        None => ctx.fixed_mass,
    }
}

/// Jet-damping moment, body axes, N·m, for propellant flow `mdot_kg_s` leaving a nozzle
/// exit `lever_m` aft of the cg with exit radius² `exit_radius2_m2`, at body rate `w`:
/// −ṁ (r_e²/2 · p, l² q, l² r). It always opposes the rotation.
pub fn jet_damping_moment(
    mdot_kg_s: f64,
    lever_m: f64,
    exit_radius2_m2: f64,
    w: &Vector3,
) -> Vector3 {
    -mdot_kg_s
        * Vector3::new(
            0.5 * exit_radius2_m2 * w.x,
            lever_m * lever_m * w.y,
            lever_m * lever_m * w.z,
        )
}

/// dJ/dt of the stack at `t_s`, kg·m²/s: a central difference over ±1 ms, one-sided where
/// that would reach across the start or end of a burn (an ignition, a burnout), where J's
/// rate steps.
fn inertia_rate(ctx: &PhaseContext, t_s: f64) -> Matrix3 {
    let dt = 1e-3;
    // The burns' ends in force now (iterated, not collected: this runs in the derivative).
    let stage_edges = ctx.active_stage.into_iter().flat_map(|k| {
        let p = &ctx.mission.vehicle.stages[k].propulsion;
        let length_s = match ctx.restart {
            Some(r) => r.duration_s,
            None => p.nominal_burn_time_s().unwrap_or(0.0),
        };
        let end = ctx.shutdown_s[k].min(ctx.ignition_s[k] + length_s);
        [ctx.ignition_s[k], end]
    });
    let booster_edges = ctx
        .mission
        .vehicle
        .boosters
        .iter()
        .zip(ctx.boosters)
        .filter(|(_, state)| ctx.bottom_stage == 0 && state.attached)
        .flat_map(|(b, _)| [b.ignition_s, b.burnout_s()]);
    // An edge just behind (at `t_s` included: an ignition now) makes the difference
    // forward, one just ahead backward.
    let edges = stage_edges.chain(booster_edges);
    let (before, after) = edges.fold((t_s - dt, t_s + dt), |(lo, hi), e| {
        if e > lo && e <= t_s {
            (t_s, hi)
        } else if e > t_s && e < hi {
            (lo, t_s)
        } else {
            (lo, hi)
        }
    });
    let (lo, hi) = if after > before {
        (before, after)
    } else {
        (t_s - dt, t_s + dt)
    };
    (stack_mass(ctx, hi).inertia_cg_kg_m2 - stack_mass(ctx, lo).inertia_cg_kg_m2) / (hi - lo)
}

/// Jet-damping moment of a burning booster group, body axes, N·m, at `t_s` with the stack's
/// cg at station `x_cg_m` and body rate `w`: its nozzles exit at the stage-1 nozzle exit
/// plane (station 0), on a ring of radius R about the axis, so
/// −ṁ ((r_e²/2 + R²) p, (l² + R²/2) q, (l² + R²/2) r) with ṁ the group's flow and r_e²
/// one exit's area over π.
pub fn booster_jet_damping_moment(
    b: &crate::vehicle::BoosterGroup,
    t_s: f64,
    x_cg_m: f64,
    w: &Vector3,
) -> Vector3 {
    let count = f64::from(b.count);
    let mdot = count * b.propulsion.mass_flow_kg_s(t_s - b.ignition_s);
    let exit_r2 = b.propulsion.nozzle_exit_area_m2() / std::f64::consts::PI;
    let ring_r2 = b.radius_m * b.radius_m;
    let lever2 = x_cg_m * x_cg_m;
    -mdot
        * Vector3::new(
            (0.5 * exit_r2 + ring_r2) * w.x,
            (lever2 + 0.5 * ring_r2) * w.y,
            (lever2 + 0.5 * ring_r2) * w.z,
        )
}

/// The state derivative at (`t_s`, `x`) and the quantities computed on the way.
pub fn derivative(
    ctx: &PhaseContext,
    t_s: f64,
    x: &StateVector,
) -> Result<(StateVector, Diagnostics), FlightError> {
    let p = point(ctx, t_s, *x)?;
    Ok((p.dy, p.aux))
}

/// [`derivative`] with its state, as the integrator's [`Point`]: built where the caller
/// keeps it (its diagnostics are half a kilobyte, a step's end is one).
pub fn point(
    ctx: &PhaseContext,
    t_s: f64,
    y: StateVector,
) -> Result<Point<STATE_LEN, Diagnostics>, FlightError> {
    let r_ecef: Vector3 = y.fixed_rows::<3>(0).into_owned();
    let geodetic = ctx.mission.shape.altitude_and_ned(&r_ecef);
    if !ctx.row_quantities {
        if let Some(p) = unsteered_point(ctx, t_s, &y, &geodetic)? {
            if p.qbar_pa <= AIR_QBAR_MIN_PA {
                let (dy, aux) = above_the_air(p, geodetic);
                return Ok(Point { t_s, y, dy, aux });
            }
        }
    }
    let (dy, aux) = evaluate::<true>(ctx, t_s, &y, geodetic)?;
    Ok(Point { t_s, y, dy, aux })
}

/// The diagnostics of a point mass that nothing steers above the air (no aerodynamic
/// force) from its rate's quantities alone: [`evaluate`]'s bits, without the attitude, the
/// angles and the Mach number (NaN, `row_ready` false), which no step's check reads there.
fn above_the_air(
    p: UnsteeredPoint,
    (alt_geodetic_m, c_ned_ecef): (f64, Matrix3),
) -> (StateVector, Diagnostics) {
    let thrust_n = 0.0;
    // Evaluate's sum of a zero aerodynamic force and the thrust along the axis, the same
    // signs of zero.
    let f_thrust_body = Vector3::new(thrust_n, thrust_n * -0.0, thrust_n * 0.0);
    let unknown = f64::NAN;
    let diagnostics = Diagnostics {
        alt_geodetic_m,
        dcm_ned_from_ecef: c_ned_ecef,
        wind_ned_mps: p.wind_ned_mps,
        airspeed_mps: p.airspeed_mps,
        mach: unknown,
        qbar_pa: p.qbar_pa,
        alpha_rad: unknown,
        beta_rad: unknown,
        thrust_n,
        mass: p.mass,
        specific_force_body: (Vector3::zeros() + f_thrust_body) / p.mass.mass_kg,
        q_body_from_ecef: Quaternion::new_unchecked(nalgebra::Quaternion::new(
            unknown, unknown, unknown, unknown,
        )),
        tvc_rad: [0.0, 0.0],
        fin_rad: [0.0; 3],
        aero_outside_table: false,
        thrust_minus_weight_n: thrust_n - p.mass.mass_kg * p.g_ecef.norm(),
        actuator_demand: ActuatorDemand::NONE,
        row_ready: false,
    };
    (p.dx, diagnostics)
}

/// Whether anything may thrust in the phase: the active stage before its burnout event,
/// or a burning booster group on stage 1. When not, the thrust is zero.
fn may_thrust(ctx: &PhaseContext) -> bool {
    (ctx.active_stage.is_some() && ctx.active_burning)
        || (ctx.bottom_stage == 0
            && !ctx.mission.vehicle.boosters.is_empty()
            && ctx.boosters.iter().any(|b| b.attached && b.burning))
}

/// Whether the state is a point mass that nothing steers: 3DOF, off the pad, nothing
/// thrusting. Its acceleration then needs an attitude only for a coefficient table in the
/// air ([`unsteered_acceleration_ecef`]).
fn unsteered(ctx: &PhaseContext) -> bool {
    ctx.dof == Dof::Three && !ctx.on_pad && !may_thrust(ctx)
}

/// Dynamic pressure below which a body is out of the air, Pa: its aerodynamic force and
/// moment are taken as zero (under 10 mN on Minotaur-I, above about 400 km on an ascent) and
/// no coefficient is looked up. A flight's step checks rely on it too
/// ([`PhaseContext::row_quantities`]).
pub const AIR_QBAR_MIN_PA: f64 = 1e-3;

/// The non-gravitational acceleration of a point mass that nothing steers, ECEF, m/s²: its
/// drag alone (along the air-relative velocity `v_air_ecef`, m/s, whatever the attitude;
/// nothing below 1 mPa of dynamic pressure `qbar_pa`), for a body of `mass_kg`. `None`
/// where the force depends on the attitude: a coefficient table in the air.
fn unsteered_acceleration_ecef(
    aero: Option<&Aerodynamics>,
    qbar_pa: f64,
    v_air_ecef: &Vector3,
    mass_kg: f64,
) -> Option<Vector3> {
    match aero {
        _ if qbar_pa <= AIR_QBAR_MIN_PA => Some(Vector3::zeros()),
        None => Some(Vector3::zeros()),
        // The drag's direction is the velocity's in any axes.
        Some(Aerodynamics::Drag(drag)) => {
            Some(drag.force_body_n(qbar_pa, v_air_ecef, mass_kg) / mass_kg)
        }
        Some(Aerodynamics::Table(_)) => None,
    }
}

/// ECEF acceleration from the non-gravitational one `a_nongrav_ecef` and gravity `g`
/// (m/s²), with the centripetal and Coriolis terms of the turning frame at `r_ecef`,
/// `v_ecef`: one expression for the two ways a point-mass rate is reached.
#[inline(always)]
fn ecef_acceleration(
    a_nongrav_ecef: &Vector3,
    g: &Vector3,
    omega_e: &Vector3,
    r_ecef: &Vector3,
    v_ecef: &Vector3,
) -> Vector3 {
    a_nongrav_ecef + g - omega_e.cross(&omega_e.cross(r_ecef)) - 2.0 * omega_e.cross(v_ecef)
}

/// A point mass that nothing steers ([`unsteered`]): its rate and what was computed on
/// the way.
struct UnsteeredPoint {
    dx: StateVector,
    /// The air-relative speed, m/s, and dynamic pressure, Pa.
    airspeed_mps: f64,
    qbar_pa: f64,
    wind_ned_mps: Vector3,
    mass: MassProperties,
    /// Gravity, ECEF, m/s².
    g_ecef: Vector3,
}

/// The rate of a point mass that nothing steers ([`unsteered`]), without the attitude
/// command, the body axes or any air data but the density: the same bits as
/// [`evaluate`]'s. `None` where it needs an attitude (a coefficient table in the air) or
/// the state is not such a point mass: the full equations then.
#[inline(always)]
fn unsteered_point(
    ctx: &PhaseContext,
    t_s: f64,
    x: &StateVector,
    (alt_geodetic_m, c_ned_ecef): &(f64, Matrix3),
) -> Result<Option<UnsteeredPoint>, FlightError> {
    if !unsteered(ctx) {
        return Ok(None);
    }
    let m = ctx.mission;
    let r_ecef: Vector3 = x.fixed_rows::<3>(0).into_owned();
    let v_ecef: Vector3 = x.fixed_rows::<3>(3).into_owned();
    let density = m
        .atmosphere
        .density_kg_m3(*alt_geodetic_m)
        .map_err(|e| FlightError::Environment { t_s, source: e })?;
    let (wind_ned_mps, v_air_ecef) = if m.wind.is_calm() {
        (Vector3::zeros(), v_ecef)
    } else {
        let w = m.wind.velocity_ned_mps(*alt_geodetic_m);
        (w, v_ecef - c_ned_ecef.tr_mul(&w))
    };
    let airspeed_mps = v_air_ecef.norm();
    let qbar_pa = dynamic_pressure_pa(density, airspeed_mps);
    let aero = m.vehicle.stages[ctx.bottom_stage].aero_at(0.0);
    let mass = stack_mass(ctx, t_s);
    let Some(a_nongrav) = unsteered_acceleration_ecef(aero, qbar_pa, &v_air_ecef, mass.mass_kg)
    else {
        return Ok(None);
    };
    let g_ecef = m
        .gravity
        .acceleration_ecef(&r_ecef, &c_ned_ecef.row(2).transpose())
        .map_err(|e| FlightError::Environment { t_s, source: e })?;
    let omega_e = m.earth_rotation.omega_ecef();
    let mut dx = StateVector::zeros();
    dx.fixed_rows_mut::<3>(0).copy_from(&v_ecef);
    dx.fixed_rows_mut::<3>(3).copy_from(&ecef_acceleration(
        &a_nongrav, &g_ecef, &omega_e, &r_ecef, &v_ecef,
    ));
    Ok(Some(UnsteeredPoint {
        dx,
        airspeed_mps,
        qbar_pa,
        wind_ned_mps,
        mass,
        g_ecef,
    }))
}

/// The equations of motion, inlined into [`derivative`] and into the integrator's
/// [`OdeSystem::rate`]. Without `DIAGNOSTICS` (the rate alone) what only the diagnostics
/// need is not computed: their 3DOF attitude quaternion is then the identity.
#[inline(always)]
fn evaluate<const DIAGNOSTICS: bool>(
    ctx: &PhaseContext,
    t_s: f64,
    x: &StateVector,
    (alt_geodetic_m, c_ned_ecef): (f64, Matrix3),
) -> Result<(StateVector, Diagnostics), FlightError> {
    let m = ctx.mission;
    let r_ecef: Vector3 = x.fixed_rows::<3>(0).into_owned();
    let v_ecef: Vector3 = x.fixed_rows::<3>(3).into_owned();
    // The attitude, rates and nozzle of the state are the 6DOF model's alone.
    let rigid = match ctx.dof {
        Dof::Six => Some(RigidBodyState::unpack(x)),
        Dof::Three => None,
    };
    let air = m
        .atmosphere
        .state_at(alt_geodetic_m)
        .map_err(|e| FlightError::Environment { t_s, source: e })?;
    let mass = stack_mass(ctx, t_s);
    let omega_e = m.earth_rotation.omega_ecef();

    // Thrust of the active stage at the ambient pressure.
    let (thrust_n, x_nozzle_m, limits) = match ctx.active_stage {
        Some(k) => {
            let stage = &m.vehicle.stages[k];
            let since = t_s - ctx.ignition_s[k];
            let thrust = match (ctx.active_burning, ctx.restart, stage.propulsion.liquid()) {
                (false, ..) => 0.0,
                (true, Some(r), Some(engine)) => {
                    engine.restart_thrust_n(&r, since, air.pressure_pa)
                }
                (true, ..) => stage.propulsion.thrust_n(since, air.pressure_pa),
            };
            (thrust, stage.x_aft_m, stage.control)
        }
        None => (0.0, 0.0, m.vehicle.stages[ctx.bottom_stage].control),
    };
    // The attached boosters' thrust, along the axis.
    let thrust_n = if m.vehicle.boosters.is_empty() || ctx.bottom_stage != 0 {
        thrust_n
    } else {
        thrust_n
            + m.vehicle
                .boosters
                .iter()
                .zip(ctx.boosters)
                .filter(|(_, s)| s.attached && s.burning)
                .map(|(g, _)| g.thrust_n(t_s, air.pressure_pa))
                .sum::<f64>()
    };
    let g = m
        .gravity
        .acceleration_ecef(&r_ecef, &c_ned_ecef.row(2).transpose())
        .map_err(|e| FlightError::Environment { t_s, source: e })?;
    let weight_n = mass.mass_kg * g.norm();

    // The air moves with the Earth plus the wind: the air-relative velocity is the
    // Earth-relative one less the wind.
    let (wind_ned_mps, v_air_ecef) = if m.wind.is_calm() {
        (Vector3::zeros(), v_ecef)
    } else {
        let w = m.wind.velocity_ned_mps(alt_geodetic_m);
        (w, v_ecef - c_ned_ecef.tr_mul(&w))
    };
    let command = ctx.guidance.command(
        ctx.mode,
        t_s,
        &r_ecef,
        &v_ecef,
        &v_air_ecef,
        &c_ned_ecef,
        thrust_n / mass.mass_kg,
    );
    // The attitude flown: the state's in 6DOF, the command in 3DOF (as the DCM its law
    // built, or from its quaternion).
    let c_body_ecef = match &rigid {
        Some(s) => dcm_from_quat(&s.q_body_from_ecef),
        None => command.dcm(),
    };
    let q_flown = match &rigid {
        Some(s) => s.q_body_from_ecef,
        None if DIAGNOSTICS => command.quat(),
        None => Quaternion::identity(),
    };
    let v_air_body = c_body_ecef * v_air_ecef;
    // A point mass that nothing steers: its drag from the ECEF air velocity, as
    // [`unsteered_point`] has it (the same bits); its attitude is the diagnostics' alone.
    let unsteered_drag = if unsteered(ctx) {
        let speed = v_air_ecef.norm();
        let qbar_pa = dynamic_pressure_pa(air.density_kg_m3, speed);
        let aero = m.vehicle.stages[ctx.bottom_stage].aero_at(thrust_n);
        unsteered_acceleration_ecef(aero, qbar_pa, &v_air_ecef, mass.mass_kg).map(|a| (a, speed))
    } else {
        None
    };
    let speed = unsteered_drag.map_or_else(|| v_air_body.norm(), |(_, speed)| speed);
    let mach = mach_number(speed, air.speed_of_sound_m_s);
    let qbar_pa = dynamic_pressure_pa(air.density_kg_m3, speed);
    // Below 1 mPa of dynamic pressure (above about 400 km on an ascent) the aerodynamic
    // force is under 10 mN and the table lookup is skipped.
    let aero = m.vehicle.stages[ctx.bottom_stage].aero_at(thrust_n);
    let fins_flown = rigid.is_some() && m.vehicle.stages[ctx.bottom_stage].fins.is_some();
    // The angles only where something reads them: the diagnostics, a coefficient table or
    // fins in the air (not a drag-only body, or a coast above the air: their arc tangent
    // and arc sine are a tenth of such a rate).
    let angles_read = DIAGNOSTICS
        || (qbar_pa > AIR_QBAR_MIN_PA
            && (fins_flown || matches!(aero, Some(Aerodynamics::Table(_)))));
    let (alpha_rad, beta_rad) = if speed > 1e-6 && angles_read {
        (angle_of_attack_rad(&v_air_body), sideslip_rad(&v_air_body))
    } else {
        (0.0, 0.0)
    };
    let (f_aero_body, m_aero_body, outside_table) = match aero {
        Some(aero) if qbar_pa > AIR_QBAR_MIN_PA => {
            let loads = aero.loads(mach, alpha_rad, beta_rad, qbar_pa, &v_air_body, &mass);
            (
                loads.force_body_n,
                loads.moment_body_nm,
                loads.outside_table,
            )
        }
        _ => (Vector3::zeros(), Vector3::zeros(), false),
    };
    // The fins of the bottom stage (6DOF only: the 3DOF attitude needs no moment), at the
    // state's deflection; their derivatives looked up once for the loads and the autopilot.
    let fins = rigid
        .and(m.vehicle.stages[ctx.bottom_stage].fins.as_ref())
        .filter(|_| qbar_pa > AIR_QBAR_MIN_PA)
        .map(|f| (f, f.condition(mach, alpha_rad, beta_rad)));
    let fin_rad = rigid.map_or([0.0; 3], |s| s.fin_rad);
    let (f_aero_body, m_aero_body, outside_table) = match &fins {
        Some((f, c)) => {
            let (force, moment) = f.loads(c, qbar_pa, fin_rad, &mass.cg_body_m);
            (
                f_aero_body + force,
                m_aero_body + moment,
                outside_table || c.outside_table,
            )
        }
        None => (f_aero_body, m_aero_body, outside_table),
    };

    let tvc_rad = rigid.map_or([0.0, 0.0], |s| s.tvc_rad);
    let f_thrust_body = if tvc_rad == [0.0, 0.0] {
        // The general form's bits (sin 0 = 0, cos 0 = 1, the signs of zero kept) without
        // its sines.
        Vector3::new(thrust_n, thrust_n * -0.0, thrust_n * 0.0)
    } else {
        let (sp, cp) = crate::math::sin_cos(tvc_rad[0]);
        let (sy, cy) = crate::math::sin_cos(tvc_rad[1]);
        thrust_n * Vector3::new(cp * cy, -sy, sp * cy)
    };
    let lever_body = Vector3::new(x_nozzle_m, 0.0, 0.0) - mass.cg_body_m;
    let m_thrust_body = lever_body.cross(&f_thrust_body);

    let specific_force_body = (f_aero_body + f_thrust_body) / mass.mass_kg;
    let mut diagnostics = Diagnostics {
        alt_geodetic_m,
        dcm_ned_from_ecef: c_ned_ecef,
        wind_ned_mps,
        airspeed_mps: speed,
        mach,
        qbar_pa,
        alpha_rad,
        beta_rad,
        thrust_n,
        mass,
        specific_force_body,
        q_body_from_ecef: q_flown,
        tvc_rad,
        fin_rad,
        aero_outside_table: outside_table && qbar_pa > 1.0,
        thrust_minus_weight_n: thrust_n - weight_n,
        actuator_demand: ActuatorDemand::NONE,
        row_ready: true,
    };
    let mut dx = StateVector::zeros();
    if ctx.on_pad {
        return Ok((dx, diagnostics));
    }
    let a_nongrav_ecef = match unsteered_drag {
        Some((a, _)) => a,
        None => c_body_ecef.transpose() * specific_force_body,
    };
    let a_ecef = ecef_acceleration(&a_nongrav_ecef, &g, &omega_e, &r_ecef, &v_ecef);
    dx.fixed_rows_mut::<3>(0).copy_from(&v_ecef);
    dx.fixed_rows_mut::<3>(3).copy_from(&a_ecef);
    if let Some(s) = rigid {
        // In 6DOF the attitude flown is the state's, so `c_body_ecef` is its DCM.
        let w_rel = s.w_body_rad_s - c_body_ecef * omega_e;
        // The autopilot damps the rate relative to the command's, where the law gives one.
        let w_error = match ctx.guidance.command_rate_ecef(ctx.mode, t_s) {
            Some(w_cmd_ecef) => w_rel - c_body_ecef * w_cmd_ecef,
            None => w_rel,
        };
        let j: &Matrix3 = &mass.inertia_cg_kg_m2;
        let authority = fins.map(|(f, c)| FinAuthority {
            moment_per_rad: f.moment_per_rad(&c, qbar_pa, &mass.cg_body_m),
            max_rad: f.max_rad,
        });
        let cmd = effector_command(
            &m.autopilot,
            &limits,
            &ctx.actuators,
            authority.as_ref(),
            &attitude_error_body(&command.quat(), &s.q_body_from_ecef),
            &w_error,
            j,
            thrust_n,
            mass.cg_body_m.x - x_nozzle_m,
        );
        let w = s.w_body_rad_s;
        let mut moment = m_aero_body + m_thrust_body + cmd.rcs_torque_nm;
        // Rotary damping, from the rates relative to the (Earth-fixed) air.
        if let Some(table) = aero
            .and_then(Aerodynamics::table)
            .filter(|_| qbar_pa > AIR_QBAR_MIN_PA)
        {
            moment += table.damping_moment(qbar_pa, speed, &w_rel);
        }
        let vm = m.variable_mass_terms;
        if vm.any() && thrust_n > 0.0 {
            // Jet damping and the rate of change of inertia (variable-mass rigid body):
            // M_jd = −ṁ (r_e²/2 · p, l² q, l² r) with l the nozzle-exit distance aft of the
            // cg and r_e the exit radius (a cluster's engines as one nozzle of their total
            // exit area); a booster group's ring of nozzles at radius R adds R² to the roll
            // term and R²/2 to the others (−ṁ ρ × (ω × ρ) averaged around the ring); and
            // −k (dJ/dt) ω with dJ/dt by central difference, while anything burns.
            let burning_core = ctx
                .active_stage
                .filter(|_| ctx.active_burning)
                .map(|k| (k, &m.vehicle.stages[k]))
                .filter(|(_, s)| !matches!(s.propulsion, crate::vehicle::Propulsion::None));
            if vm.jet_damping {
                if let Some((k, stage)) = burning_core {
                    let since = t_s.min(ctx.shutdown_s[k]) - ctx.ignition_s[k];
                    let mdot = match (ctx.restart, stage.propulsion.liquid()) {
                        (Some(r), Some(engine)) => engine.restart_mass_flow_kg_s(&r, since),
                        _ => stage.propulsion.mass_flow_kg_s(since),
                    };
                    let exit_r2 = stage.propulsion.nozzle_exit_area_m2() / std::f64::consts::PI;
                    moment += jet_damping_moment(mdot, mass.cg_body_m.x - x_nozzle_m, exit_r2, &w);
                }
                if ctx.bottom_stage == 0 {
                    for (b, state) in m.vehicle.boosters.iter().zip(ctx.boosters) {
                        if state.attached && state.burning {
                            moment += booster_jet_damping_moment(b, t_s, mass.cg_body_m.x, &w);
                        }
                    }
                }
            }
            let j_dot = inertia_rate(ctx, t_s);
            moment -= vm.inertia_rate_factor * (j_dot * w);
        }
        let j_inv = j
            .try_inverse()
            .ok_or(FlightError::SingularInertia { t_s })?;
        let w_dot = j_inv * (moment - w.cross(&(j * w)));
        let q = s.q_body_from_ecef.quaternion();
        let q_dot = nalgebra::Quaternion::from_parts(0.0, w_rel) * q * -0.5;
        dx[6] = q_dot.w;
        dx[7] = q_dot.i;
        dx[8] = q_dot.j;
        dx[9] = q_dot.k;
        dx.fixed_rows_mut::<3>(10).copy_from(&w_dot);
        // The actuators move towards their command through a first-order lag, at most at
        // their slew rate (each limit in the mode the context holds). A channel that
        // cannot move (a zero rate limit: no TVC) holds its deflection.
        let tau = m.autopilot.actuator_time_constant_s;
        let demand = &mut diagnostics.actuator_demand;
        if thrust_n > 0.0 && limits.tvc_rate_max_rad_s > 0.0 {
            let max = limits.tvc_rate_max_rad_s;
            demand.tvc_deflection = cmd.tvc_demand;
            for k in 0..2 {
                let rate = (cmd.tvc_rad[k] - s.tvc_rad[k]) / tau;
                demand.tvc_rate[k] = Limited { value: rate, max };
                dx[TVC_STATES.start + k] = ctx.actuators.tvc_rate[k].apply(rate, max);
            }
        }
        // The fins (commanded zero where they have no authority) while their stage is the
        // bottom one.
        if let Some(f) = m.vehicle.stages[ctx.bottom_stage]
            .fins
            .as_ref()
            .filter(|f| f.rate_max_rad_s > 0.0)
        {
            let max = f.rate_max_rad_s;
            demand.fin_deflection = cmd.fin_demand;
            for k in 0..3 {
                let rate = (cmd.fin_rad[k] - s.fin_rad[k]) / tau;
                demand.fin_rate[k] = Limited { value: rate, max };
                dx[FIN_STATES.start + k] = ctx.actuators.fin_rate[k].apply(rate, max);
            }
        }
    }
    Ok((dx, diagnostics))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Minotaur-I's first stage burnt out and still attached, in 3DOF at `alt_m` moving
    /// horizontally at 7.6 km/s: the derivative with and without the row quantities.
    fn coasting_derivatives(
        alt_m: f64,
    ) -> ((StateVector, Diagnostics), (StateVector, Diagnostics)) {
        let m = Mission::default_mission().unwrap();
        let guidance = Guidance::new(&m);
        let mode = GuidanceMode::GravityTurn;
        let ignition_s = clock_ignition_s(&m);
        let shutdown_s = vec![f64::INFINITY; ignition_s.len()];
        let mut ctx = PhaseContext::new(
            &m,
            &guidance,
            &mode,
            Dof::Three,
            0,
            Some(0),
            true,
            false,
            &ignition_s,
            &shutdown_s,
            &[],
        );
        ctx.active_burning = false;
        let r_ecef = crate::frames::geodetic_to_ecef(&crate::frames::Geodetic::from_degrees(
            34.6, -120.6, alt_m,
        ));
        let v_ecef = Vector3::z().cross(&r_ecef).normalize() * 7600.0;
        let mut x = StateVector::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&r_ecef);
        x.fixed_rows_mut::<3>(3).copy_from(&v_ecef);
        x[6] = 1.0;
        let t_s = 200.0;
        let full = derivative(&ctx, t_s, &x).unwrap();
        let checks_only = PhaseContext {
            row_quantities: false,
            ..ctx.clone()
        };
        (full, derivative(&checks_only, t_s, &x).unwrap())
    }

    #[test]
    fn the_settled_propellant_is_the_propellant_of_every_later_time_bit_for_bit() {
        let m = Mission::default_mission().unwrap();
        let ignition_s = clock_ignition_s(&m);
        for (k, stage) in m.vehicle.stages.iter().enumerate() {
            let ign = ignition_s[k];
            let burn_s = stage.propulsion.nominal_burn_time_s().unwrap();
            // Burnt out as planned, and cut off a third of the way through.
            for cutoff_s in [f64::INFINITY, ign + burn_s / 3.0] {
                let settled = settled_propellant(stage, ign, cutoff_s, None).unwrap();
                for dt_s in [0.0, 1e-9, 0.37, 12.5, 3.0e3] {
                    let t_s = ign + settled.since_s + dt_s;
                    let since = t_s.min(cutoff_s) - ign;
                    assert!(since >= settled.since_s);
                    assert_eq!(
                        stage_propellant_kg(stage, since, None).to_bits(),
                        settled.kg.to_bits(),
                        "stage {k}, cutoff {cutoff_s} s, {dt_s} s on"
                    );
                }
                // Before it, the propellant still changes: the settled value is not used.
                let before = settled.since_s * 0.5;
                assert!(stage_propellant_kg(stage, before, None) > settled.kg);
            }
        }
        // Not ignited (an infinite ignition time): no time since it reaches a settled value.
        let stage = &m.vehicle.stages[0];
        if let Some(s) = settled_propellant(stage, f64::INFINITY, f64::INFINITY, None) {
            let since = 500.0_f64.min(f64::INFINITY) - f64::INFINITY;
            assert!(
                since.partial_cmp(&s.since_s) != Some(std::cmp::Ordering::Greater)
                    && since != s.since_s,
                "{since} against {}",
                s.since_s
            );
        }
    }

    #[test]
    fn above_the_air_a_steps_checks_get_the_full_evaluations_bits() {
        let ((dx, full), (dx_checks, checks)) = coasting_derivatives(400_000.0);
        assert!(full.row_ready && !checks.row_ready);
        assert!(full.qbar_pa <= AIR_QBAR_MIN_PA && full.mach.is_finite());
        assert_eq!(dx.map(f64::to_bits), dx_checks.map(f64::to_bits));
        // Only the row quantities are left out (NaN); everything else is the same.
        assert!(checks.mach.is_nan() && checks.alpha_rad.is_nan() && checks.beta_rad.is_nan());
        assert!(checks.q_body_from_ecef.w.is_nan());
        let completed = Diagnostics {
            mach: full.mach,
            alpha_rad: full.alpha_rad,
            beta_rad: full.beta_rad,
            q_body_from_ecef: full.q_body_from_ecef,
            row_ready: true,
            ..checks
        };
        assert_eq!(completed, full);
        assert_eq!(
            completed.specific_force_body.map(f64::to_bits),
            full.specific_force_body.map(f64::to_bits)
        );
    }

    #[test]
    fn in_the_air_a_steps_checks_get_every_quantity() {
        let ((dx, full), (dx_checks, checks)) = coasting_derivatives(60_000.0);
        assert!(full.qbar_pa > AIR_QBAR_MIN_PA);
        assert_eq!(dx, dx_checks);
        assert_eq!(checks, full);
        assert!(checks.row_ready);
    }

    #[test]
    fn jet_damping_opposes_every_rotation_and_scales_with_the_lever_squared() {
        let w = Vector3::new(0.2, -0.1, 0.05);
        let m = jet_damping_moment(300.0, 6.0, 0.2, &w);
        assert!(m.dot(&w) < 0.0);
        assert!((m.y - (-300.0 * 36.0 * -0.1)).abs() < 1e-9);
        assert!((m.x - (-300.0 * 0.1 * 0.2)).abs() < 1e-9);
        let m2 = jet_damping_moment(300.0, 12.0, 0.2, &w);
        assert!((m2.z / m.z - 4.0).abs() < 1e-12);
    }
}
