//! The guidance's model of the flight ahead: vacuum, the mission's gravity, the remaining
//! burns at their vacuum thrust, steered along the primer vector λ_v, with its costate
//! λ_r (λ_v' = −λ_r, λ_r' = −G λ_v, G the point-mass gravity gradient), integrated by RK4
//! in ECI with a fixed number of steps per arc (so that the end state is a smooth function
//! of the unknowns within one solve).
//!
//! The gravity models are symmetric about the planet's axis (point mass, J2) or act along
//! a fixed down (uniform, over a plane that does not turn), so the ECEF formulas hold in
//! ECI axes as they are: the prediction needs no rotation.

use crate::environment::GravityModel;
use crate::frames::Vector3;
use crate::vehicle::Propulsion;

/// One arc of the flight ahead: a burn of one stage or a coast.
#[derive(Debug, Clone)]
pub struct Arc<'m> {
    /// Start, s (mission time).
    pub start_s: f64,
    /// End, s (mission time; for the last arc, the cutoff the unknown sets instead).
    pub end_s: f64,
    /// The burning stage's propulsion and its ignition time, s; `None`: a coast.
    pub burn: Option<(&'m Propulsion, f64)>,
    /// The mass at the arc's start when it begins a stage (staging), kg.
    pub mass_at_start_kg: Option<f64>,
    /// RK4 steps over the arc.
    pub steps: usize,
}

/// The predicted state (ECI) with its costate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Predicted {
    /// Position, ECI, m.
    pub r_eci: Vector3,
    /// Inertial velocity, ECI, m/s.
    pub v_eci: Vector3,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Primer vector λ_v (the thrust direction), ECI.
    pub lambda_v_eci: Vector3,
    /// Its costate λ_r = −λ_v', ECI, 1/s.
    pub lambda_r_eci: Vector3,
}

type State = [f64; 13];

/// A burn: the propulsion, its ignition time (s) and the time since ignition after which its
/// thrust and mass flow are held, s.
type Burn<'a> = (&'a Propulsion, f64, f64);

fn pack(p: &Predicted) -> State {
    let mut y = [0.0; 13];
    y[0..3].copy_from_slice(p.r_eci.as_slice());
    y[3..6].copy_from_slice(p.v_eci.as_slice());
    y[6] = p.mass_kg;
    y[7..10].copy_from_slice(p.lambda_v_eci.as_slice());
    y[10..13].copy_from_slice(p.lambda_r_eci.as_slice());
    y
}

fn unpack(y: &State) -> Predicted {
    Predicted {
        r_eci: Vector3::new(y[0], y[1], y[2]),
        v_eci: Vector3::new(y[3], y[4], y[5]),
        mass_kg: y[6],
        lambda_v_eci: Vector3::new(y[7], y[8], y[9]),
        lambda_r_eci: Vector3::new(y[10], y[11], y[12]),
    }
}

/// The model the prediction flies.
#[derive(Debug, Clone, Copy)]
pub struct Model<'m> {
    /// Gravity.
    pub gravity: &'m GravityModel,
    /// The local down of a uniform field (a plane's −x), unit, ECI.
    pub uniform_down_eci: Vector3,
}

impl Model<'_> {
    /// `burn`: the propulsion, its ignition time and the latest time since ignition whose
    /// thrust and mass flow are flown (held after it: the top stage's burn beyond its
    /// propellant, when the target needs more than it has).
    fn derivative(&self, t_s: f64, y: &State, burn: Option<Burn>) -> State {
        let r = Vector3::new(y[0], y[1], y[2]);
        let lv = Vector3::new(y[7], y[8], y[9]);
        let lr = Vector3::new(y[10], y[11], y[12]);
        let g = self
            .gravity
            .acceleration_ecef(&r, &self.uniform_down_eci)
            .unwrap_or_else(|_| Vector3::zeros());
        let (thrust_n, mdot) = match burn {
            Some((p, ignition_s, held_after_s)) => {
                let tau = (t_s - ignition_s).min(held_after_s);
                (p.thrust_n(tau, 0.0), p.mass_flow_kg_s(tau))
            }
            None => (0.0, 0.0),
        };
        let n = lv.norm();
        let a = if thrust_n > 0.0 && n > 0.0 {
            // A mass run below zero (a burn far beyond the propellant) is held at 1 kg.
            lv * (thrust_n / (y[6].max(1.0) * n))
        } else {
            Vector3::zeros()
        };
        // G λ_v for the point-mass part: μ/r³ (3 r̂ (r̂·λ) − λ).
        let g_lv = match self.gravity.mu_m3_s2() {
            Some(mu) => {
                let rn = r.norm();
                let u = r / rn;
                mu / (rn * rn * rn) * (3.0 * u * u.dot(&lv) - lv)
            }
            _ => Vector3::zeros(),
        };
        let mut d = [0.0; 13];
        d[0..3].copy_from_slice(&y[3..6]);
        d[3..6].copy_from_slice((g + a).as_slice());
        d[6] = -mdot;
        d[7..10].copy_from_slice((-lr).as_slice());
        d[10..13].copy_from_slice((-g_lv).as_slice());
        d
    }

    fn rk4(&self, t_s: f64, h: f64, y: &State, burn: Option<Burn>) -> State {
        let add = |a: &State, b: &State, s: f64| {
            let mut o = *a;
            for i in 0..13 {
                o[i] += s * b[i];
            }
            o
        };
        let k1 = self.derivative(t_s, y, burn);
        let k2 = self.derivative(t_s + 0.5 * h, &add(y, &k1, 0.5 * h), burn);
        let k3 = self.derivative(t_s + 0.5 * h, &add(y, &k2, 0.5 * h), burn);
        let k4 = self.derivative(t_s + h, &add(y, &k3, h), burn);
        let mut o = *y;
        for i in 0..13 {
            o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        o
    }

    /// Flies `arcs` from `start` at `t0_s`, the last arc ending at `last_end_s` (s); the
    /// state at the end.
    pub fn fly(&self, start: &Predicted, t0_s: f64, arcs: &[Arc], last_end_s: f64) -> Predicted {
        let mut y = pack(start);
        let mut t = t0_s;
        for (i, arc) in arcs.iter().enumerate() {
            if let Some(m) = arc.mass_at_start_kg {
                y[6] = m;
            }
            let end = if i + 1 == arcs.len() {
                last_end_s
            } else {
                arc.end_s
            };
            let steps = arc.steps.max(1);
            let h = (end - t) / steps as f64;
            if h <= 0.0 {
                t = end;
                continue;
            }
            // The top stage's thrust is held past its planned end (1 µs before it).
            let burn = arc.burn.map(|(p, ignition_s)| {
                let held = if i + 1 == arcs.len() {
                    arc.end_s - ignition_s - 1e-6
                } else {
                    f64::INFINITY
                };
                (p, ignition_s, held)
            });
            for j in 0..steps {
                y = self.rk4(t, h, &y, burn);
                t = if j + 1 == steps { end } else { t + h };
            }
        }
        unpack(&y)
    }
}
