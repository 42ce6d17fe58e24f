//! The guidance's model of the flight ahead: vacuum, the mission's gravity, the remaining
//! burns at their vacuum thrust, steered along the primer vector λ_v, with its costate
//! λ_r (λ_v' = −λ_r, λ_r' = −G λ_v, G the point-mass gravity gradient), integrated by RK4
//! in ECI with a fixed number of steps per arc (so that the end state is a smooth function
//! of the unknowns within one solve).
//!
//! The gravity models are symmetric about the planet's axis (point mass, J2) or act along
//! a fixed down (uniform, over a plane that does not turn), so the ECEF formulas hold in
//! ECI axes as they are: the prediction needs no rotation.
//!
//! The last arc (the top stage's burn) may be flown longer than its propellant allows,
//! which is how a shortfall is measured: a liquid stage's thrust and mass flow are held on
//! past its depletion; a solid motor's thrust curve is stretched in time over the arc (the
//! same levels over a longer burn, so that the end state is smooth in the burn length, and
//! exactly the motor at its own length).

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

/// A liquid top stage flown beyond its propellant holds the rates it had this long before
/// its depletion, s (the rates at depletion itself are the motor's end, zero).
const HELD_BEFORE_DEPLETION_S: f64 = 1e-6;

/// A burn as the prediction flies it.
#[derive(Debug, Clone, Copy)]
struct Burn<'a> {
    propulsion: &'a Propulsion,
    ignition_s: f64,
    clock: MotorClock,
}

/// How the motor's own time (since ignition) follows the prediction's time.
#[derive(Debug, Clone, Copy)]
enum MotorClock {
    /// As flown.
    Real,
    /// As flown up to `after_s` since ignition, the rates then held on.
    HeldAfter { after_s: f64 },
    /// From `tau0_s` since ignition at `t0_s`, running at `rate` (s of motor time per s).
    Stretched { t0_s: f64, tau0_s: f64, rate: f64 },
}

impl Burn<'_> {
    /// Thrust (vacuum, N) and mass flow (kg/s) at `t_s`.
    fn rates(&self, t_s: f64) -> (f64, f64) {
        let tau = match self.clock {
            MotorClock::Real => t_s - self.ignition_s,
            MotorClock::HeldAfter { after_s } => (t_s - self.ignition_s).min(after_s),
            MotorClock::Stretched { t0_s, tau0_s, rate } => tau0_s + (t_s - t0_s) * rate,
        };
        let p = self.propulsion;
        (p.thrust_n(tau, 0.0), p.mass_flow_kg_s(tau))
    }
}

/// The pieces of an arc from `t_s` to `end_s` (s) with their RK4 steps, `steps` in all:
/// a solid motor's burn is cut at the corners of its thrust curve, so that no step straddles
/// one, and its steps are shared in proportion to the motor time of each piece (which a
/// stretched burn keeps whatever its length, so that the end state stays smooth in it).
fn segments(burn: Option<Burn>, t_s: f64, end_s: f64, steps: usize) -> Vec<(f64, usize)> {
    let whole = vec![(end_s, steps)];
    let Some(b) = burn.filter(|b| b.propulsion.solid().is_some()) else {
        return whole;
    };
    // Motor time τ = τ0 + (t − t0)·rate, and back.
    let (t0, tau0, rate) = match b.clock {
        MotorClock::Stretched { t0_s, tau0_s, rate } => (t0_s, tau0_s, rate),
        MotorClock::Real | MotorClock::HeldAfter { .. } => (b.ignition_s, 0.0, 1.0),
    };
    let tau_of = |t: f64| tau0 + (t - t0) * rate;
    let t_of = |tau: f64| t0 + (tau - tau0) / rate;
    let (tau_start, tau_end) = (tau_of(t_s), tau_of(end_s));
    if tau_end <= tau_start {
        return whole;
    }
    let mut corners = Vec::new();
    let mut tau = tau_start;
    loop {
        let next = b.propulsion.next_corner_s(0.0, tau);
        if next >= tau_end {
            break;
        }
        corners.push(next);
        tau = next;
    }
    corners.push(tau_end);
    let mut from = tau_start;
    corners
        .into_iter()
        .map(|tau_k| {
            let share = (tau_k - from) / (tau_end - tau_start);
            from = tau_k;
            let n = ((steps as f64 * share).round() as usize).max(1);
            (if tau_k == tau_end { end_s } else { t_of(tau_k) }, n)
        })
        .collect()
}

/// The propellant (kg) a top-stage burn of `burn_s` from the last arc's start takes beyond
/// what its propellant allows (0 within it).
pub fn beyond_propellant_kg(last: &Arc, burn_s: f64) -> f64 {
    let Some((p, ignition_s)) = last.burn else {
        return 0.0;
    };
    let available_s = last.end_s - last.start_s;
    let beyond_s = burn_s - available_s;
    if beyond_s <= 0.0 {
        return 0.0;
    }
    match p.solid() {
        // Stretched: the rest of the propellant in proportion.
        Some(_) => {
            let left = p.propellant_mass_kg() - p.propellant_burned_kg(last.start_s - ignition_s);
            left * beyond_s / available_s.max(1e-9)
        }
        // Held on at the mass flow of its depletion.
        None => p.mass_flow_kg_s(last.end_s - ignition_s - HELD_BEFORE_DEPLETION_S) * beyond_s,
    }
}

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
    fn derivative(&self, t_s: f64, y: &State, burn: Option<Burn>) -> State {
        let r = Vector3::new(y[0], y[1], y[2]);
        let lv = Vector3::new(y[7], y[8], y[9]);
        let lr = Vector3::new(y[10], y[11], y[12]);
        let g = self
            .gravity
            .acceleration_ecef(&r, &self.uniform_down_eci)
            .unwrap_or_else(|_| Vector3::zeros());
        let (thrust_n, mdot) = burn.map_or((0.0, 0.0), |b| b.rates(t_s));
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
            if end <= t {
                t = end;
                continue;
            }
            // The top stage's burn to `end` instead of its planned end: a liquid stage's
            // rates held from `HELD_BEFORE_DEPLETION_S` before it, a solid motor's curve stretched
            // over it.
            let burn = arc.burn.map(|(propulsion, ignition_s)| {
                let clock = if i + 1 < arcs.len() {
                    MotorClock::Real
                } else if propulsion.solid().is_some() {
                    let (tau0_s, tau_end_s) = (t - ignition_s, arc.end_s - ignition_s);
                    MotorClock::Stretched {
                        t0_s: t,
                        tau0_s,
                        rate: (tau_end_s - tau0_s) / (end - t),
                    }
                } else {
                    MotorClock::HeldAfter {
                        after_s: arc.end_s - ignition_s - HELD_BEFORE_DEPLETION_S,
                    }
                };
                Burn {
                    propulsion,
                    ignition_s,
                    clock,
                }
            });
            for (segment_end, segment_steps) in segments(burn, t, end, steps) {
                let h = (segment_end - t) / segment_steps as f64;
                for j in 0..segment_steps {
                    y = self.rk4(t, h, &y, burn);
                    t = if j + 1 == segment_steps {
                        segment_end
                    } else {
                        t + h
                    };
                }
            }
        }
        unpack(&y)
    }
}
