//! Where the pieces fall: every body that leaves the vehicle (a spent stage at its
//! separation, the fairing at its jettison) flown from its separation state to the ground,
//! a 3DOF point mass with its own drag, over the mission's planet, gravity, atmosphere and
//! wind.
//!
//! Each body's flight is an lvs flight of its own: a mission whose one stage is the body
//! (unpowered, drag only), starting in the air at the separation point with the Earth
//! turned to the separation time, ending at the ground (or after [`MAX_FALL_S`]).

use crate::dynamics::Dof;
use crate::flight::{fly, DroppedBody, Flight, FlightOptions, FlightStatus};
use crate::frames::{Euler321, Geodetic, Matrix3, Vector3};
use crate::iip::{instantaneous_impact_point, ImpactPoint, Planet};
use crate::model::{
    BodyRateFrame, FlightPlan, IgnitionRule, InitialState, IntegratorMethod, Mission,
};
use crate::vehicle::{
    Aerodynamics, ControlLimits, MassProperties, Propulsion, Stage, StageMassModel, Vehicle,
};

/// Longest fall flown, s: a body still up after three hours is taken to stay up (its arc
/// is an orbit, or it is so high that the ground does not matter).
pub const MAX_FALL_S: f64 = 10_800.0;

/// How a body's fall ended.
#[derive(Debug, Clone, PartialEq)]
pub enum FallStatus {
    /// It reached the ground.
    Impact,
    /// Still up after [`MAX_FALL_S`].
    StaysUp,
    /// The flight could not continue (the reason).
    Diverged(String),
}

impl FallStatus {
    /// Short name in the outputs: `impact`, `stays_up`, `diverged`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Impact => "impact",
            Self::StaysUp => "stays_up",
            Self::Diverged(_) => "diverged",
        }
    }

    /// Why the fall could not go on, for a diverged one (the flight's error text).
    pub fn reason(&self) -> Option<&str> {
        match self {
            Self::Diverged(reason) => Some(reason),
            Self::Impact | Self::StaysUp => None,
        }
    }
}

/// One body's fall: where it separated, and where and when it came down.
#[derive(Debug, Clone, PartialEq)]
pub struct Fall {
    /// The body (`stage1`, `fairing`).
    pub body: String,
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Mission time of the separation, s.
    pub separation_t_s: f64,
    /// How the fall ended.
    pub status: FallStatus,
    /// Mission time of the impact, s (the fall's end otherwise).
    pub end_t_s: f64,
    /// The fall's end point: the impact point on the ground (height zero) when it came
    /// down.
    pub end: Geodetic,
    /// Earth-relative speed at the end, m/s.
    pub end_v_rel_mps: f64,
    /// The vacuum impact point of the separation state (its IIP), if its arc has one.
    pub iip_at_separation: Option<ImpactPoint>,
    /// The fall's own flight (its rows and events, times from the separation).
    pub flight: Flight,
}

impl Fall {
    /// The fall's flight in the mission's time (its rows, events and peaks shifted by the
    /// separation time) over the mission's planet, so that its trajectory file reads like
    /// the vehicle's: the same clock, the same Earth angle at each time.
    pub fn flight_in_mission_time(&self, mission: &Mission) -> Flight {
        let dt = self.separation_t_s;
        let mut f = self.flight.clone();
        for r in &mut f.rows {
            r.t_s += dt;
        }
        for e in &mut f.events {
            e.t_s += dt;
        }
        for peak in [
            &mut f.max_qbar,
            &mut f.max_axial_accel_g,
            &mut f.max_qalpha_pa_deg,
        ] {
            peak.1 += dt;
        }
        f.planet = Planet::of(mission);
        f
    }
}

/// Which rows a fall's flight keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FallRows {
    /// Its start, its events and its end: all an impact point needs (a study's columns,
    /// `impacts.csv`).
    Ends,
    /// A row at every output interval of the mission as well (`lvs run
    /// --fall-trajectories`).
    EveryInterval,
}

/// The mission that flies `body` on its own from its separation, keeping `rows`.
pub fn fall_mission(mission: &Mission, body: &DroppedBody, rows: FallRows) -> Mission {
    let shape = mission.shape;
    let site = shape.ecef_to_geodetic(&body.r_ecef);
    let c_ned_ecef = shape.dcm_ned_from_ecef(site.lat_rad, site.lon_rad);
    let mut earth_rotation = mission.earth_rotation;
    earth_rotation.angle_at_epoch_rad = mission.earth_rotation.angle_rad(body.t_s);
    let mut epoch = mission.epoch;
    epoch.jd_fraction += body.t_s / 86_400.0;
    let length_m = body.length_m.max(0.1);
    let stage = Stage {
        name: body.name.clone(),
        length_m,
        diameter_m: body.diameter_m,
        x_aft_m: 0.0,
        gross_mass_kg: body.mass_kg,
        propulsion: Propulsion::None,
        // A point mass in 3DOF: the inertia only has to be that of a body.
        mass_model: StageMassModel::Rigid(MassProperties {
            mass_kg: body.mass_kg,
            cg_body_m: Vector3::new(0.5 * length_m, 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::identity() * body.mass_kg * length_m * length_m / 12.0,
        }),
        aero: Some(Aerodynamics::Drag(body.drag)),
        aero_power_off: None,
        control: ControlLimits::none(),
        fins: None,
        spent_drag: body.drag,
        quoted_thrust_n: None,
    };
    let mut integrator = mission.integrator;
    // Error-controlled steps whatever the ascent's method: a light body's drag decelerates
    // it on time scales no fixed step chosen for the ascent resolves.
    integrator.method_3dof = IntegratorMethod::Adaptive;
    integrator.max_time_s = integrator.max_time_s.max(MAX_FALL_S + 60.0);
    if rows == FallRows::Ends {
        // No output interval falls inside the fall: rows at its start, events and end.
        integrator.output_interval_s = integrator.max_time_s;
    }
    Mission {
        name: format!("{}: {} falling", mission.name, body.name),
        launch_site: site,
        epoch,
        shape,
        earth_rotation,
        gravity: mission.gravity,
        atmosphere: mission.atmosphere.clone(),
        wind: mission.wind.clone(),
        target: None,
        vehicle: Vehicle {
            stages: vec![stage],
            payload: MassProperties::zero(),
            fairing: None,
            boosters: Vec::new(),
        },
        flight: FlightPlan {
            azimuth_rad: 0.0,
            steering_inclination_rad: None,
            pitchover: None,
            initial_state: Some(InitialState {
                v_ned_mps: c_ned_ecef * body.v_ecef,
                euler_ned: Euler321 {
                    yaw_rad: 0.0,
                    pitch_rad: 0.0,
                    roll_rad: 0.0,
                },
                w_body_rad_s: Vector3::zeros(),
                body_rate_frame: BodyRateFrame::Ned,
            }),
            end_time_s: Some(MAX_FALL_S),
            ignition: vec![IgnitionRule::Clock { time_s: 0.0 }],
            stage1_dropped: false,
            fairing_jettison: None,
            steering: Vec::new(),
            restarts: Vec::new(),
            guidance_loop: Default::default(),
            separation_after_burnout_s: vec![None],
        },
        integrator,
        autopilot: mission.autopilot,
        variable_mass_terms: mission.variable_mass_terms,
        // A falling body is not guided.
        navigation: Default::default(),
        sensitivity: Vec::new(),
        dispersions: Vec::new(),
        estimates: Vec::new(),
        targeting: None,
        optimization: None,
    }
}

/// Flies `body` from its separation to the ground, keeping `rows` of its flight.
pub fn fall(mission: &Mission, body: &DroppedBody, rows: FallRows) -> Fall {
    let m = fall_mission(mission, body, rows);
    let flight = fly(&m, FlightOptions { dof: Dof::Three });
    let status = match &flight.status {
        FlightStatus::Impact => FallStatus::Impact,
        FlightStatus::Diverged { reason } => FallStatus::Diverged(reason.clone()),
        _ => FallStatus::StaysUp,
    };
    let last = flight.rows.last();
    let (end_t_s, mut end, end_v_rel_mps) = match last {
        Some(r) => (body.t_s + r.t_s, r.geodetic, r.state.v_ecef.norm()),
        None => (body.t_s, m.launch_site, body.v_ecef.norm()),
    };
    if status == FallStatus::Impact {
        end.alt_m = 0.0;
    }
    Fall {
        body: body.name.clone(),
        mass_kg: body.mass_kg,
        separation_t_s: body.t_s,
        status,
        end_t_s,
        end,
        end_v_rel_mps,
        iip_at_separation: instantaneous_impact_point(
            &Planet::of(mission),
            body.t_s,
            &body.r_ecef,
            &body.v_ecef,
        ),
        flight,
    }
}

/// The names of the bodies a flight of `mission` can drop, in a fixed order (one booster
/// of each group, `booster1`…; the stages below the last, bottom up; then the fairing): the
/// bodies a study's impact columns are kept for, whether or not a case's flight got as far
/// as dropping each.
pub fn droppable_bodies(mission: &Mission) -> Vec<String> {
    let vehicle = &mission.vehicle;
    let boosters = (0..vehicle.boosters.len()).map(|g| format!("booster{}", g + 1));
    let stages = (0..vehicle.stages.len().saturating_sub(1)).map(|k| format!("stage{}", k + 1));
    let fairing = vehicle.fairing.as_ref().map(|_| "fairing".to_string());
    boosters.chain(stages).chain(fairing).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_diverged_fall_gives_a_reason() {
        let why = "the integrator gave up at 12 s";
        assert_eq!(FallStatus::Diverged(why.into()).reason(), Some(why));
        assert_eq!(FallStatus::Impact.reason(), None);
        assert_eq!(FallStatus::StaysUp.reason(), None);
    }
}
