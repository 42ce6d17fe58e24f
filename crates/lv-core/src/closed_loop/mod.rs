//! Closed-loop ascent guidance (`law = { type = "closed_loop" }`): every guidance cycle,
//! from the state the vehicle navigates, the steering to the target with the most mass left
//! is solved again, and the top stage's engine cuts off when the energy predicted at the
//! target is reached.
//!
//! The steering is the optimal one of a vacuum flight, found by shooting on its necessary
//! conditions (Pontryagin; Bryson & Ho, *Applied Optimal Control*, §2.7; Lawden's primer
//! vector): thrust along λ_v, with λ_v' = −λ_r and λ_r' = −G λ_v, G the gravity gradient.
//! In uniform gravity G = 0, λ_v is linear in time and tan θ is linear in time: the
//! linear-tangent law, which the Saturn IGM and the Shuttle's PEG approximate in closed
//! form. Here it is solved by Newton's method on the [`predictor`]'s integration instead of
//! closed forms, so it holds over several stages with coasts and in the planet's gravity.
//!
//! The unknowns are λ_v and λ_r now and the top stage's burn length (7); the equations,
//! at cutoff (7):
//! - |λ_v| = 1 now (the costates' scale is free);
//! - height, radial velocity (the flight-path angle) and speed on the target;
//! - the plane: an inclination, with the node free (λ·δx = 0 for a turn of the final state
//!   about the planet's axis), or a plane fixed at lift-off (r·n and v·n);
//! - the along-track position free (λ·δx = 0 for a turn of the final state about its own
//!   orbit normal; over a plane, for a shift along the track).
//!
//! Between cycles the vehicle flies λ_v − λ_r (t − t_ref) from the cycle's solution.

pub mod predictor;

use crate::frames::Vector3;
use nalgebra::{SMatrix, SVector};
pub use predictor::{beyond_propellant_kg, Arc, Model, Predicted};

/// What the guided flight aims at, at the top stage's cutoff.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceTarget {
    /// Height at cutoff, m: |r| less the reference radius on a round planet (as orbit
    /// altitudes are), the height above a plane.
    pub altitude_m: f64,
    /// Inertial speed at cutoff, m/s.
    pub speed_mps: f64,
    /// Flight-path angle of the inertial velocity above the local horizontal, rad.
    pub flight_path_rad: f64,
    /// The plane of the trajectory at cutoff.
    pub plane: TargetPlane,
}

/// The plane guidance steers into.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TargetPlane {
    /// An orbit of this inclination (rad), its node free: round planets.
    Inclination {
        /// Inclination, rad.
        inclination_rad: f64,
    },
    /// The plane fixed in inertial space at lift-off that holds the launch site's vertical
    /// and the launch azimuth.
    Launch,
    /// An orbit plane of given inclination and node (round planets): through the planet's
    /// centre, its normal fixed in ECI.
    Fixed {
        /// The plane's unit normal (the orbit's angular momentum direction), ECI.
        normal_eci: Vector3,
    },
}

impl TargetPlane {
    /// The plane of inclination `inclination_rad` and right ascension of the ascending
    /// node `node_rad` (in lvs's ECI, as [`crate::orbit::OrbitalElements::raan_rad`]): its
    /// normal ĥ = (sin Ω sin i, −cos Ω sin i, cos i).
    pub fn fixed(inclination_rad: f64, node_rad: f64) -> Self {
        let (si, ci) = inclination_rad.sin_cos();
        let (so, co) = node_rad.sin_cos();
        Self::Fixed {
            normal_eci: Vector3::new(so * si, -co * si, ci),
        }
    }
}

/// A closed-loop guidance phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedLoopLaw {
    /// Time between guidance solutions, s.
    pub cycle_s: f64,
    /// Once the top stage's predicted time to cutoff is below this, s, the last solution is
    /// flown to the cutoff without solving again.
    pub hold_s: f64,
    /// Longest RK4 step of the prediction, s.
    pub predictor_step_s: f64,
    /// The target.
    pub target: GuidanceTarget,
    /// When a solid top stage lights.
    pub top_ignition: TopIgnition,
}

/// When a solid top stage after a coast lights, under closed-loop guidance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TopIgnition {
    /// When the flight plan says.
    #[default]
    Planned,
    /// No later than planned, and earlier (down to the burnout of the stage below) where the
    /// energy to spare allows: guidance lights the motor at the time from which the optimal
    /// steering's burn to the target is the motor's whole burn, so that the spare energy is
    /// spent on the way (a burn started before the coast's apogee costs more) rather than by
    /// steering off the optimum.
    Guided,
}

/// The times between which guidance may light the top stage ([`TopIgnition::Guided`]),
/// s (mission time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IgnitionWindow {
    /// The earliest: the stage below's burnout, or now.
    pub earliest_s: f64,
    /// The latest: the planned ignition.
    pub latest_s: f64,
}

/// How height and the vertical are measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Geometry {
    /// A round planet: height |r| − R, up along r.
    Round {
        /// R, m.
        reference_radius_m: f64,
    },
    /// A plane (the flat shape's frame, which does not turn): height r·up, up the plane's
    /// normal (the flat frame's x axis, in ECI).
    Flat {
        /// The plane's up, unit, ECI.
        up_eci: Vector3,
    },
}

impl Geometry {
    /// Height of `r_eci`, m.
    pub fn height_m(&self, r_eci: &Vector3) -> f64 {
        match *self {
            Self::Round { reference_radius_m } => r_eci.norm() - reference_radius_m,
            Self::Flat { up_eci } => r_eci.dot(&up_eci),
        }
    }

    /// The unit up at `r_eci`.
    pub fn up(&self, r_eci: &Vector3) -> Vector3 {
        match *self {
            Self::Round { .. } => r_eci.normalize(),
            Self::Flat { up_eci } => up_eci,
        }
    }
}

/// A plane fixed in ECI: its unit normal and r·n on it, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedPlane {
    /// Unit normal, ECI.
    pub normal_eci: Vector3,
    /// r·n of the plane's points, m.
    pub offset_m: f64,
}

/// The law flown between cycles: thrust along λ_v − λ_r (t − t_ref), ECI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steering {
    /// The solution's time, s.
    pub t_ref_s: f64,
    /// λ_v at `t_ref_s`, ECI (unit).
    pub lambda_v_eci: Vector3,
    /// λ_r at `t_ref_s`, ECI, 1/s.
    pub lambda_r_eci: Vector3,
}

impl Steering {
    /// The unit thrust direction at `t_s`, ECI.
    pub fn direction_eci(&self, t_s: f64) -> Vector3 {
        (self.lambda_v_eci - self.lambda_r_eci * (t_s - self.t_ref_s)).normalize()
    }

    /// The angular velocity at `t_s` at which the thrust direction turns, ECI axes, rad/s:
    /// u × u' for u = λ/|λ|, λ = λ_v − λ_r (t − t_ref), λ' = −λ_r (perpendicular to u).
    pub fn turn_rate_eci(&self, t_s: f64) -> Vector3 {
        let lambda = self.lambda_v_eci - self.lambda_r_eci * (t_s - self.t_ref_s);
        let n = lambda.norm();
        if n == 0.0 {
            return Vector3::zeros();
        }
        let u = lambda / n;
        // u' = (λ' − u (u·λ')) / |λ|, and u × u (u·λ') = 0.
        -u.cross(&self.lambda_r_eci) / n
    }
}

/// One guidance problem: from now, over the arcs ahead, to the target.
#[derive(Debug, Clone)]
pub struct Problem<'m> {
    /// The prediction's model.
    pub model: Model<'m>,
    /// Height and vertical.
    pub geometry: Geometry,
    /// The target.
    pub target: GuidanceTarget,
    /// The launch plane ([`TargetPlane::Launch`]).
    pub launch_plane: FixedPlane,
    /// The arcs ahead; the last is the top stage's burn, whose length is an unknown.
    pub arcs: Vec<Arc<'m>>,
    /// Where guidance chooses a solid top stage's ignition: the window, the arc before the
    /// top stage's burn being the coast to it (its planned ignition, the window's latest).
    pub ignition_window: Option<IgnitionWindow>,
    /// The top stage's burn length its propellant allows, from the last arc's start, s.
    pub last_available_s: f64,
    /// How the top stage's burn ends.
    pub top_end: TopStageEnd,
    /// Now, s.
    pub now_s: f64,
    /// Position now, ECI, m.
    pub r_eci: Vector3,
    /// Inertial velocity now, ECI, m/s.
    pub v_eci: Vector3,
    /// Mass now, kg.
    pub mass_kg: f64,
}

/// How the top stage's burn ends, which sets the last unknown's equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TopStageEnd {
    /// Its engine cuts off where guidance says (a liquid stage): the burn length is free
    /// and the along-track transversality makes the steering optimal.
    Cutoff,
    /// It burns to depletion (a solid motor): within reach, the burn length is what the
    /// propellant gives and the steering reaches the target without the along-track
    /// transversality (the energy to spare is spent by steering off the optimum); out of
    /// reach, the optimal law is flown and the burn it lacks is the shortfall.
    Depletion,
}

/// Which set of equations a Newton solve works on: the last equation is the along-track
/// transversality (free burn) or the burn length fixed at this many seconds; or the
/// transversality with the burn the motor's whole and its ignition the last unknown (its
/// delay after the window's earliest, s).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Equations {
    Optimal,
    Burn(f64),
    Ignition,
}

/// The work of one guidance solve, over all its Newton solves.
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    iterations: u32,
    predictions: u32,
    /// See [`Solution::spare_propellant_kg`].
    spare_propellant_kg: Option<f64>,
    /// See [`Solution::surplus_s`].
    surplus_s: f64,
    /// See [`Solution::ignition_s`].
    ignition_s: Option<f64>,
}

/// A converged solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// The law to fly.
    pub steering: Steering,
    /// The top stage's cutoff, s (mission time).
    pub cutoff_s: f64,
    /// The predicted state at cutoff.
    pub terminal: Predicted,
    /// Specific mechanical energy at cutoff, v²/2 + V (the gravity model's potential), J/kg:
    /// the engine cuts off when the flight reaches it.
    pub terminal_energy_j_kg: f64,
    /// Burn beyond what the propellant allows, s (0: within reach).
    pub shortfall_s: f64,
    /// The propellant that beyond-reach burn would take, kg.
    pub shortfall_kg: f64,
    /// A solid top stage within reach: what the optimal burn to the target leaves of its
    /// propellant, kg, where this cycle solved the optimal burn (the first cycle, and
    /// wherever the held burn's branch was lost); `None` otherwise.
    pub spare_propellant_kg: Option<f64>,
    /// A solid top stage's burn beyond the solution's cutoff, s: 0 on the held burn (the
    /// steering spends the energy to spare); where no held burn was found near the fold
    /// (the optimum's burn within a few milliseconds of the motor's), the optimal law is
    /// the solution and this is the burn it leaves over, whose energy the flight cannot
    /// spend.
    pub surplus_s: f64,
    /// Where guidance chose the top stage's ignition ([`TopIgnition::Guided`], before it
    /// lit): the time to light it, s (mission time); `None`: as planned.
    pub ignition_s: Option<f64>,
    /// Newton iterations.
    pub iterations: u32,
    /// Predictions flown.
    pub predictions: u32,
}

/// Why guidance found no solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GuidanceError {
    /// Newton's method did not converge.
    #[error("no converged steering after {iterations} iterations: {worst}")]
    NoConvergence {
        /// Iterations taken.
        iterations: u32,
        /// The equation furthest from its tolerance, with its value.
        worst: String,
    },
    /// The target needs more propellant than the top stage has by over half the mass left
    /// at its depletion: too far out of reach for a shortfall to mean anything.
    #[error("the target is out of reach: it needs {shortfall_kg:.1} kg of propellant more than the top stage has, over half the {burnout_mass_kg:.1} kg left at its depletion")]
    BeyondVehicle {
        /// The propellant lacking, kg.
        shortfall_kg: f64,
        /// The mass at the top stage's depletion, kg.
        burnout_mass_kg: f64,
    },
    /// The flight ahead cannot be predicted.
    #[error("{0}")]
    Unsupported(String),
}

/// The solver's memory between cycles: the last Jacobian (scaled), for Broyden updates,
/// and whether it was of a burn fixed at depletion.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SolverMemory {
    jacobian: Option<SMatrix<f64, 7, 7>>,
    depletion: bool,
    /// The last cycle found no held burn in the fold's band and flew the optimal law.
    fold_band: bool,
    /// The last cycle chose the top stage's ignition: this time, s.
    ignition_s: Option<f64>,
}

/// The unknowns: λ_v (3), λ_r (3), the last arc's length (s).
pub type Unknowns = SVector<f64, 7>;

/// The equations' tolerances, in their units (a solution has every |F_i| below its own).
const TOLERANCE: [f64; 7] = [
    1e-10, // |λ_v|² − 1
    1e-2,  // height, m
    1e-4,  // radial velocity, m/s
    1e-4,  // speed, m/s
    1e-9,  // ĥ·ẑ − cos i; or r·n − c, m (scaled below)
    1e-9,  // node transversality (dimensionless); or v·n, m/s (scaled below)
    1e-9,  // along-track transversality (dimensionless)
];
const NAMES: [&str; 7] = [
    "|λ_v| − 1",
    "height (m)",
    "radial velocity (m/s)",
    "speed (m/s)",
    "plane",
    "plane (transversality or v·n)",
    "along-track transversality",
];
/// The tolerance of a fixed burn length, s.
const BURN_TOLERANCE_S: f64 = 1e-6;
/// Most Newton iterations in one solve.
const MAX_ITERATIONS: u32 = 40;
/// A solid top stage's burn to depletion counts as at the target's edge of reach when the
/// optimal burn to the target differs from the motor's by at most this much, s: lacking
/// it, the flight is on target (a few grams short); sparing it, the optimal law is flown.
pub const SOLID_REACH_TOLERANCE_S: f64 = 1e-3;
/// The fold's band, s of burn to spare: closer to the edge of reach than this, Newton may
/// find no held burn (the equations are near-singular), and the optimal law is flown with
/// its burn to spare ([`Solution::surplus_s`]) rather than the flight failing. 10 ms is
/// under 1 m/s of a Minotaur-I fourth stage's speed.
const FOLD_BAND_S: f64 = 1e-2;
/// Starts off the fold of a solid top stage's burn to depletion, as turns of the thrust (rad)
/// per square root of the fraction of the burn to spare.
const FOLD_STEPS: [f64; 4] = [0.5, 1.0, 2.0, 4.0];

impl Problem<'_> {
    /// The start of the last arc (the top stage's burn), s.
    fn last_start_s(&self) -> f64 {
        self.arcs.last().map_or(self.now_s, |a| a.start_s)
    }

    /// The top stage's burn length at `z` under `eq`, s.
    fn burn_s(&self, z: &Unknowns, eq: Equations) -> f64 {
        match eq {
            Equations::Ignition => self.last_available_s,
            Equations::Optimal | Equations::Burn(_) => z[6],
        }
    }

    /// The top stage's ignition at `z` under `eq`, s: the planned one, or the window's
    /// earliest plus the delay `z[6]`.
    fn ignition_at_s(&self, z: &Unknowns, eq: Equations) -> f64 {
        match (eq, self.ignition_window) {
            (Equations::Ignition, Some(w)) => w.earliest_s + z[6].max(0.0),
            _ => self.last_start_s(),
        }
    }

    /// Flies the unknowns `z` of `eq`: the cutoff state.
    fn predict(&self, z: &Unknowns, eq: Equations) -> Predicted {
        let start = Predicted {
            r_eci: self.r_eci,
            v_eci: self.v_eci,
            mass_kg: self.mass_kg,
            lambda_v_eci: Vector3::new(z[0], z[1], z[2]),
            lambda_r_eci: Vector3::new(z[3], z[4], z[5]),
        };
        if eq != Equations::Ignition {
            let last_end = self.last_start_s() + z[6].max(0.0);
            return self.model.fly(&start, self.now_s, &self.arcs, last_end);
        }
        // The coast to the top stage ends at the ignition tried, and the motor's whole burn
        // follows; the coast keeps its steps (the end state smooth in the ignition).
        let ignition_s = self.ignition_at_s(z, eq);
        let mut arcs = self.arcs.clone();
        let n = arcs.len();
        arcs[n - 2].end_s = ignition_s;
        let end_s = ignition_s + self.last_available_s;
        let top = &mut arcs[n - 1];
        top.start_s = ignition_s;
        top.end_s = end_s;
        top.burn = top.burn.map(|(p, _)| (p, ignition_s));
        self.model.fly(&start, self.now_s, &arcs, end_s)
    }

    /// The equations at `z`, each divided by its tolerance, and the cutoff state.
    fn residuals(&self, z: &Unknowns, eq: Equations) -> (SVector<f64, 7>, Predicted) {
        let p = self.predict(z, eq);
        let t = &self.target;
        let (r, v) = (p.r_eci, p.v_eci);
        let up = self.geometry.up(&r);
        let lv = Vector3::new(z[0], z[1], z[2]);
        let (lr_f, lv_f) = (p.lambda_r_eci, p.lambda_v_eci);
        let speed = v.norm();
        // λ·δx over a variation of the final state, made dimensionless.
        let t_scale = self.burn_s(z, eq).abs().max(10.0);
        let transversality = |dr: Vector3, dv: Vector3| {
            (lr_f.dot(&dr) + lv_f.dot(&dv))
                / (lr_f.norm() * dr.norm() + lv_f.norm() * (dv.norm() + dr.norm() / t_scale))
                    .max(1e-300)
        };
        let mut f = SVector::<f64, 7>::zeros();
        f[0] = lv.norm_squared() - 1.0;
        f[1] = self.geometry.height_m(&r) - t.altitude_m;
        f[2] = v.dot(&up) - t.speed_mps * t.flight_path_rad.sin();
        f[3] = speed - t.speed_mps;
        let h = r.cross(&v);
        match t.plane {
            TargetPlane::Inclination { inclination_rad } => {
                let z_axis = Vector3::z();
                f[4] = h.z / h.norm() - inclination_rad.cos();
                f[5] = transversality(z_axis.cross(&r), z_axis.cross(&v));
            }
            TargetPlane::Launch | TargetPlane::Fixed { .. } => {
                let (n, offset_m) = match t.plane {
                    TargetPlane::Fixed { normal_eci } => (normal_eci, 0.0),
                    _ => (self.launch_plane.normal_eci, self.launch_plane.offset_m),
                };
                // In metres and m/s, to the tolerances of height and speed.
                f[4] = (r.dot(&n) - offset_m) * (TOLERANCE[4] / TOLERANCE[1]);
                f[5] = v.dot(&n) * (TOLERANCE[5] / TOLERANCE[3]);
            }
        }
        f[6] = match (eq, self.geometry) {
            (Equations::Burn(burn_s), _) => (z[6] - burn_s) * (TOLERANCE[6] / BURN_TOLERANCE_S),
            (Equations::Optimal | Equations::Ignition, Geometry::Round { .. }) => {
                let n = h.normalize();
                transversality(n.cross(&r), n.cross(&v))
            }
            (Equations::Optimal | Equations::Ignition, Geometry::Flat { .. }) => {
                let n = match t.plane {
                    TargetPlane::Launch => self.launch_plane.normal_eci,
                    TargetPlane::Fixed { normal_eci } => normal_eci,
                    TargetPlane::Inclination { .. } => h.normalize(),
                };
                transversality(up.cross(&n).normalize(), Vector3::zeros())
            }
        };
        for i in 0..7 {
            f[i] /= TOLERANCE[i];
        }
        (f, p)
    }

    /// A first guess without an earlier solution: thrust along the velocity still to be
    /// gained (plus the gravity loss), λ_r = 0, the burn length from the rocket equation.
    pub fn first_guess(&self, thrust_direction_eci: &Vector3) -> Unknowns {
        let t = &self.target;
        let up = self.geometry.up(&self.r_eci);
        let n = match t.plane {
            TargetPlane::Launch => self.launch_plane.normal_eci,
            TargetPlane::Fixed { normal_eci } => normal_eci,
            TargetPlane::Inclination { .. } => {
                let h = self.r_eci.cross(&self.v_eci);
                if h.norm() > 0.0 {
                    h.normalize()
                } else {
                    self.launch_plane.normal_eci
                }
            }
        };
        let along = n.cross(&up).normalize();
        let along = if along.dot(&self.v_eci) < 0.0 {
            -along
        } else {
            along
        };
        let v_target =
            t.speed_mps * (t.flight_path_rad.cos() * along + t.flight_path_rad.sin() * up);
        let dv = v_target - self.v_eci;
        let available = self.last_available_s.max(1.0);
        let burn_s = match self.arcs.last().and_then(|a| a.burn) {
            Some((p, ignition_s)) if self.arcs.len() == 1 => {
                let tau = self.now_s - ignition_s;
                let (f, mdot) = (p.thrust_n(tau, 0.0), p.mass_flow_kg_s(tau));
                if f > 0.0 && mdot > 0.0 {
                    let c = f / mdot;
                    self.mass_kg / mdot * (1.0 - (-dv.norm() / c).exp())
                } else {
                    available
                }
            }
            _ => 0.9 * available,
        };
        let g = self
            .model
            .gravity
            .acceleration_ecef(&self.r_eci, &self.model.uniform_down_eci)
            .map_or(0.0, |g| g.norm());
        let aim = dv + up * (0.5 * g * burn_s);
        let lv = if aim.norm() > 1e-6 {
            aim.normalize()
        } else {
            thrust_direction_eci.normalize()
        };
        Unknowns::from_column_slice(&[lv.x, lv.y, lv.z, 0.0, 0.0, 0.0, burn_s])
    }

    /// The steering from `z0` (a guess or the last cycle's solution), with the solver's
    /// `memory` from the last cycle.
    pub fn solve(
        &self,
        z0: &Unknowns,
        memory: &mut SolverMemory,
    ) -> Result<Solution, GuidanceError> {
        let mut tally = Tally::default();
        let (z, p) = match self.top_end {
            TopStageEnd::Cutoff => self.newton(z0, memory, Equations::Optimal, &mut tally)?,
            TopStageEnd::Depletion => self.solve_to_depletion(z0, memory, &mut tally)?,
        };
        self.finish(&z, &p, tally)
    }

    /// A solid top stage: the last cycle's branch first (at depletion, within reach);
    /// otherwise the optimal burn, and if it is shorter than the propellant's, on from it
    /// to the burn at depletion through intermediate burn lengths.
    fn solve_to_depletion(
        &self,
        z0: &Unknowns,
        memory: &mut SolverMemory,
        tally: &mut Tally,
    ) -> Result<(Unknowns, Predicted), GuidanceError> {
        let available_s = self.last_available_s;
        // The last cycle's ignition, solved again from its solution (with the last
        // Jacobian, then a fresh one): once the flight is shaped for an early ignition the
        // planned one may be out of reach, so the branch is not given up lightly.
        if let (Some(w), Some(t)) = (self.ignition_window, memory.ignition_s) {
            let mut start = *z0;
            start[6] = (t - w.earliest_s).max(0.0);
            if let Ok(done) = self.newton_ignition(&start, memory, tally) {
                return Ok(done);
            }
            let mut fresh = SolverMemory::default();
            if let Ok(done) = self.newton_ignition(&start, &mut fresh, tally) {
                *memory = fresh;
                return Ok(done);
            }
        }
        if memory.depletion {
            if let Ok(done) = self.newton(z0, memory, Equations::Burn(available_s), tally) {
                return Ok(done);
            }
        }
        let fold_band = memory.fold_band;
        *memory = SolverMemory::default();
        let (z, p) = self.newton(z0, memory, Equations::Optimal, tally)?;
        if z[6] >= available_s {
            return Ok((z, p));
        }
        // Within reach with energy to spare, which steering off the optimum spends. The
        // optimum is where the target is on the edge of what a burn of its length reaches,
        // so there the equations of the longer burn are singular (a fold: the steering
        // needed moves as the square root of the energy to spare). Newton starts off it,
        // along the singular direction, at either side.
        let surplus_s = available_s - z[6];
        if surplus_s <= SOLID_REACH_TOLERANCE_S {
            // At the edge of reach (the optimum's burn within the tolerance of the motor's):
            // the optimal law, which the held burn's differs from by less than the
            // equations can resolve at the fold.
            return Ok((z, p));
        }
        tally.spare_propellant_kg = self.arcs.last().and_then(|last| {
            let (p, ignition_s) = last.burn?;
            let burned_kg = |t_s: f64| p.propellant_burned_kg(t_s - ignition_s);
            Some(burned_kg(last.end_s) - burned_kg(last.start_s + z[6]))
        });
        // Where guidance chooses the ignition: earlier, so that the optimal steering's burn
        // is the motor's whole (no fold there: the burn needed falls steadily as the
        // ignition moves later, toward the coast's apogee).
        if let Some(w) = self.ignition_window {
            let mut start = z;
            start[6] = w.latest_s - w.earliest_s;
            let mut fresh = SolverMemory::default();
            if let Ok(done) = self.newton_ignition(&start, &mut fresh, tally) {
                *memory = fresh;
                return Ok(done);
            }
        }
        let in_band = surplus_s <= FOLD_BAND_S;
        if in_band && fold_band {
            memory.fold_band = true;
            tally.surplus_s = surplus_s;
            return Ok((z, p));
        }
        let eq = Equations::Burn(available_s);
        let mut start = z;
        start[6] = available_s;
        let mut fresh = SolverMemory::default();
        let mut last_error = match self.newton(&start, &mut fresh, eq, tally) {
            Ok(done) => {
                *memory = SolverMemory {
                    depletion: true,
                    ..fresh
                };
                return Ok(done);
            }
            Err(e) => e,
        };
        let (f0, _) = self.residuals(&start, eq);
        let j = self.jacobian(&start, &f0, eq);
        tally.predictions += 8;
        let svd = j.svd(false, true);
        let v_t = svd.v_t.expect("asked for V^T");
        let k = svd.singular_values.imin();
        let mut d: Unknowns = v_t.row(k).transpose();
        d[6] = 0.0;
        let d = d / Vector3::new(d[0], d[1], d[2]).norm().max(1e-12);
        let reach = (surplus_s / available_s).sqrt();
        for size in FOLD_STEPS {
            for side in [1.0, -1.0] {
                let mut fresh = SolverMemory::default();
                match self.newton(&(start + side * size * reach * d), &mut fresh, eq, tally) {
                    Ok(done) => {
                        *memory = SolverMemory {
                            depletion: true,
                            ..fresh
                        };
                        return Ok(done);
                    }
                    Err(e) => last_error = e,
                }
            }
        }
        if !in_band {
            return Err(last_error);
        }
        // No held burn found this close to the fold: the optimal law, with its burn to
        // spare (the solution says so, and the flight does not count it on target); the
        // next cycles in the band fly it without searching again.
        memory.fold_band = true;
        tally.surplus_s = surplus_s;
        Ok((z, p))
    }

    /// Newton's method on the ignition's equations from `z0`: the solution where its
    /// ignition is within the window, which `memory` then remembers.
    fn newton_ignition(
        &self,
        z0: &Unknowns,
        memory: &mut SolverMemory,
        tally: &mut Tally,
    ) -> Result<(Unknowns, Predicted), GuidanceError> {
        let w = self
            .ignition_window
            .ok_or_else(|| GuidanceError::Unsupported("no ignition window".into()))?;
        let (z, p) = self.newton(z0, memory, Equations::Ignition, tally)?;
        let ignition_s = self.ignition_at_s(&z, Equations::Ignition);
        // Later than planned is outside the window (the planned ignition is then the
        // solution, short of energy); the delay is kept positive, so a root before the
        // earliest does not converge.
        if ignition_s > w.latest_s {
            *memory = SolverMemory::default();
            return Err(GuidanceError::NoConvergence {
                iterations: 0,
                worst: format!(
                    "the top stage's ignition at {ignition_s:.3} s is after the planned {:.3} s",
                    w.latest_s
                ),
            });
        }
        memory.ignition_s = Some(ignition_s);
        tally.ignition_s = Some(ignition_s);
        Ok((z, p))
    }

    /// Newton's method from `z0` on `eq`, with the Jacobian of `memory` updated by
    /// Broyden's rule while it serves and taken again by forward differences when it does
    /// not: the unknowns and the cutoff state.
    fn newton(
        &self,
        z0: &Unknowns,
        memory: &mut SolverMemory,
        eq: Equations,
        tally: &mut Tally,
    ) -> Result<(Unknowns, Predicted), GuidanceError> {
        let mut z = normalized(z0, eq);
        let (mut f, mut p) = self.residuals(&z, eq);
        tally.predictions += 1;
        let mut jacobian = memory.jacobian;
        let mut fresh = false;
        let mut iterations = 0_u32;
        while f.amax() > 1.0 {
            if iterations >= MAX_ITERATIONS {
                return Err(self.no_convergence(iterations, &f));
            }
            iterations += 1;
            tally.iterations += 1;
            let j = match jacobian {
                Some(j) => j,
                None => {
                    let j = self.jacobian(&z, &f, eq);
                    tally.predictions += 7;
                    fresh = true;
                    j
                }
            };
            let Some(step) = j.lu().solve(&(-f)) else {
                if fresh {
                    return Err(self.no_convergence(iterations, &f));
                }
                jacobian = None;
                continue;
            };
            // A step turns the thrust by at most ~0.3 rad and changes the burn by at most a
            // quarter (Newton's full step from a rough guess can jump to the branch that
            // flies the other way), then backtracks on Σ F_i².
            let turn = Vector3::new(step[0], step[1], step[2]).norm();
            let stretch = step[6].abs() / z[6].abs().max(10.0);
            let merit = f.norm_squared();
            let mut alpha = (0.3 / turn).min(0.25 / stretch).min(1.0);
            let mut accepted = None;
            for _ in 0..12 {
                let trial = normalized(&(z + alpha * step), eq);
                let (ft, pt) = self.residuals(&trial, eq);
                tally.predictions += 1;
                if ft.norm_squared() < merit {
                    accepted = Some((trial, ft, pt));
                    break;
                }
                alpha *= 0.5;
            }
            let Some((trial, ft, pt)) = accepted else {
                if fresh {
                    return Err(self.no_convergence(iterations, &f));
                }
                jacobian = None;
                continue;
            };
            // Broyden's update of the Jacobian along the step taken.
            let dz = trial - z;
            let df = ft - f;
            let mut j = j;
            let dz2 = dz.norm_squared();
            if dz2 > 0.0 {
                j += (df - j * dz) * dz.transpose() / dz2;
            }
            jacobian = Some(j);
            fresh = false;
            (z, f, p) = (trial, ft, pt);
        }
        memory.jacobian = jacobian;
        Ok((z, p))
    }

    /// The solution at the converged `z` (its cutoff state `p`) after the work in `tally`.
    fn finish(&self, z: &Unknowns, p: &Predicted, tally: Tally) -> Result<Solution, GuidanceError> {
        let lv = Vector3::new(z[0], z[1], z[2]);
        // A chosen ignition burns the motor's whole; otherwise z[6] is the burn.
        let (cutoff_s, burn_s) = match tally.ignition_s {
            Some(t) => (t + self.last_available_s, self.last_available_s),
            None => (self.last_start_s() + z[6], z[6]),
        };
        let height = self.geometry.height_m(&p.r_eci);
        let potential = self.model.gravity.potential_j_kg(&p.r_eci, height);
        let shortfall_s = (burn_s - self.last_available_s).max(0.0);
        let shortfall_kg = self
            .arcs
            .last()
            .map_or(0.0, |last| beyond_propellant_kg(last, burn_s));
        // A burn beyond the propellant is the top stage's rates held on (or a solid's curve
        // stretched): past half the mass left at depletion, the shortfall is no longer a
        // measure of anything.
        let burnout_mass_kg = p.mass_kg + shortfall_kg;
        if shortfall_kg > 0.5 * burnout_mass_kg {
            return Err(GuidanceError::BeyondVehicle {
                shortfall_kg,
                burnout_mass_kg,
            });
        }
        Ok(Solution {
            steering: Steering {
                t_ref_s: self.now_s,
                lambda_v_eci: lv / lv.norm(),
                lambda_r_eci: Vector3::new(z[3], z[4], z[5]) / lv.norm(),
            },
            cutoff_s,
            terminal: *p,
            terminal_energy_j_kg: 0.5 * p.v_eci.norm_squared() + potential,
            shortfall_s,
            shortfall_kg,
            spare_propellant_kg: tally.spare_propellant_kg,
            surplus_s: tally.surplus_s,
            ignition_s: tally.ignition_s,
            iterations: tally.iterations,
            predictions: tally.predictions,
        })
    }

    /// The scaled Jacobian by forward differences at `z` (where the residuals are `f`).
    fn jacobian(&self, z: &Unknowns, f: &SVector<f64, 7>, eq: Equations) -> SMatrix<f64, 7, 7> {
        let t_scale = self.burn_s(z, eq).abs().max(10.0);
        let mut j = SMatrix::<f64, 7, 7>::zeros();
        for k in 0..7 {
            let h = match k {
                0..=2 => 1e-7,
                3..=5 => 1e-7 / t_scale,
                _ => 1e-6 * t_scale,
            };
            let mut zk = *z;
            zk[k] += h;
            let (fk, _) = self.residuals(&zk, eq);
            j.set_column(k, &((fk - f) / h));
        }
        j
    }

    fn no_convergence(&self, iterations: u32, f: &SVector<f64, 7>) -> GuidanceError {
        let i = f.iamax();
        GuidanceError::NoConvergence {
            iterations,
            worst: format!("{} is {:.3e}", NAMES[i], f[i] * TOLERANCE[i]),
        }
    }
}

/// `z` with |λ_v| = 1 (λ_v and λ_r divided by |λ_v|: the same steering, since only their
/// ratio steers) and a burn of positive length (an ignition delay not negative).
fn normalized(z: &Unknowns, eq: Equations) -> Unknowns {
    let n = Vector3::new(z[0], z[1], z[2]).norm();
    let mut out = *z;
    if n > 0.0 {
        for k in 0..6 {
            out[k] /= n;
        }
    }
    out[6] = match eq {
        Equations::Ignition => out[6].max(0.0),
        Equations::Optimal | Equations::Burn(_) => out[6].max(1e-3),
    };
    out
}

/// What closed-loop guidance did in a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct GuidanceReport {
    /// The guided steering phase, from 1.
    pub phase: usize,
    /// Cycles that found a solution.
    pub cycles: u32,
    /// Cycles that found none (the previous solution was flown on).
    pub failed_cycles: u32,
    /// Predictions flown in all.
    pub predictions: u64,
    /// The last solution.
    pub last: Option<Solution>,
    /// Whether the top stage cut off on the target's energy (false: its propellant ran out
    /// first, or the flight ended before).
    pub cut_off_on_target: bool,
    /// The top stage's propellant to spare, kg: a liquid stage's left at its cutoff; a
    /// solid's that the optimal burn to the target would leave unburnt, as guidance's first
    /// solution within reach found it (the energy it then spends steering off the optimum).
    /// Where the margin ran out (not on target, short), the shortfall at the end, negative.
    /// `None` until guidance ends.
    pub propellant_margin_kg: Option<f64>,
    /// The navigation error when guidance ended (`None`: perfect navigation).
    pub navigation_error: Option<crate::navigation::NavigationError>,
}

impl GuidanceReport {
    /// The propellant the last solution lacked to reach the target, kg (0: within reach).
    pub fn shortfall_kg(&self) -> f64 {
        self.last.map_or(0.0, |s| s.shortfall_kg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_turn_rate_is_the_thrust_direction_s_derivative() {
        let s = Steering {
            t_ref_s: 100.0,
            lambda_v_eci: Vector3::new(0.6, 0.8, 0.0),
            lambda_r_eci: Vector3::new(0.004, -0.002, 0.003),
        };
        for t in [100.0, 130.0, 190.0] {
            let (u, w) = (s.direction_eci(t), s.turn_rate_eci(t));
            // Central differences of the unit direction against u' = ω × u.
            let h = 1e-3;
            let du = (s.direction_eci(t + h) - s.direction_eci(t - h)) / (2.0 * h);
            assert!(
                (du - w.cross(&u)).norm() < 1e-9 * du.norm().max(1e-6),
                "{t}"
            );
            assert!(
                w.dot(&u).abs() < 1e-15,
                "{t}: no turn about the thrust axis"
            );
        }
    }
}
