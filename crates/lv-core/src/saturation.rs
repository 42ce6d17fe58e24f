//! How the actuators' limits enter the equations of one integration step.
//!
//! The autopilot commands each nozzle and fin channel a deflection within its limit, and
//! the first-order actuator moves towards it at `(command − δ)/τ`, within its slew-rate
//! limit. Clamping either inside the derivative puts a kink in the equations that a step
//! crosses without knowing: the step's order drops there and the error jumps about with
//! the step length. A flight instead holds each limit's [`Saturation`] fixed for a step
//! (free, or at one end) and locates where one changes on the step's dense output
//! ([`ActuatorModes::switch_value`]), as it locates any event, so that every step
//! integrates smooth equations.

/// How one limited quantity (`|v| ≤ max`) is flown during a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Saturation {
    /// Clamped at each evaluation (for callers that do not locate the switches).
    Clamped,
    /// The value as demanded, unclamped: it was within its limit at the step's start.
    Free,
    /// Held at `+max`: the demand was above it.
    AtUpper,
    /// Held at `−max`: the demand was below its negative.
    AtLower,
}

/// One limited quantity as a state demands it: the value before its limit and the limit
/// (rad or rad/s). A quantity that does not apply (no thrust, no fins, a zero limit) is
/// [`Limited::NONE`], which never switches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limited {
    /// The value demanded, before the limit.
    pub value: f64,
    /// The limit on its magnitude.
    pub max: f64,
}

impl Limited {
    /// A quantity that does not apply: zero under an infinite limit.
    pub const NONE: Self = Self {
        value: 0.0,
        max: f64::INFINITY,
    };
}

impl Saturation {
    /// The value flown for the demanded `value` under limit `max`.
    pub fn apply(self, value: f64, max: f64) -> f64 {
        match self {
            Self::Clamped => value.clamp(-max, max),
            Self::Free => value,
            Self::AtUpper => max,
            Self::AtLower => -max,
        }
    }

    /// The switching function (in the quantity's unit): negative while the mode holds for
    /// the demand `d`, ≥ 0 once the demand has reached the point where it changes (−∞ for
    /// [`Saturation::Clamped`], which never switches).
    pub fn switch_value(self, d: Limited) -> f64 {
        match self {
            Self::Clamped => f64::NEG_INFINITY,
            Self::Free => d.value.abs() - d.max,
            Self::AtUpper => d.max - d.value,
            Self::AtLower => d.value + d.max,
        }
    }

    /// The mode to hold next for the demand `d`: this one while its switching function is
    /// negative, else the one the demand has moved into (a tie moves on, so that the mode
    /// held has a negative function again unless the demand sits exactly on the limit).
    pub fn next(self, d: Limited) -> Self {
        if self == Self::Clamped || self.switch_value(d) < 0.0 {
            return self;
        }
        match self {
            Self::Free if d.value >= 0.0 => Self::AtUpper,
            Self::Free => Self::AtLower,
            _ if d.value > d.max => Self::AtUpper,
            _ if d.value < -d.max => Self::AtLower,
            _ => Self::Free,
        }
    }
}

/// The limited quantities of a vehicle's actuators: each of the nozzle's pitch and yaw
/// and of the fins' pitch, yaw and roll channels has a deflection and a slew rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuators<T> {
    /// Nozzle deflection (pitch, yaw).
    pub tvc_deflection: [T; 2],
    /// Nozzle slew rate (pitch, yaw).
    pub tvc_rate: [T; 2],
    /// Fin deflection (pitch, yaw, roll channels).
    pub fin_deflection: [T; 3],
    /// Fin slew rate (pitch, yaw, roll channels).
    pub fin_rate: [T; 3],
}

impl<T: Copy> Actuators<T> {
    /// The same `value` for every quantity.
    pub const fn all(value: T) -> Self {
        Self {
            tvc_deflection: [value; 2],
            tvc_rate: [value; 2],
            fin_deflection: [value; 3],
            fin_rate: [value; 3],
        }
    }

    /// Every quantity, in a fixed order.
    fn iter(&self) -> impl Iterator<Item = T> + '_ {
        self.tvc_deflection
            .iter()
            .chain(&self.tvc_rate)
            .chain(&self.fin_deflection)
            .chain(&self.fin_rate)
            .copied()
    }

    /// Each quantity of `self` with its counterpart of `other`.
    fn zip_map<U: Copy, V>(&self, other: &Actuators<U>, f: impl Fn(T, U) -> V) -> Actuators<V> {
        Actuators {
            tvc_deflection: std::array::from_fn(|k| {
                f(self.tvc_deflection[k], other.tvc_deflection[k])
            }),
            tvc_rate: std::array::from_fn(|k| f(self.tvc_rate[k], other.tvc_rate[k])),
            fin_deflection: std::array::from_fn(|k| {
                f(self.fin_deflection[k], other.fin_deflection[k])
            }),
            fin_rate: std::array::from_fn(|k| f(self.fin_rate[k], other.fin_rate[k])),
        }
    }
}

/// The actuator quantities a state demands, each with its limit.
pub type ActuatorDemand = Actuators<Limited>;

/// The mode each actuator limit is flown in.
pub type ActuatorModes = Actuators<Saturation>;

impl ActuatorDemand {
    /// Nothing applies.
    pub const NONE: Self = Self::all(Limited::NONE);
}

impl ActuatorModes {
    /// Every limit clamped at each evaluation.
    pub const CLAMPED: Self = Self::all(Saturation::Clamped);

    /// Every quantity free.
    pub const FREE: Self = Self::all(Saturation::Free);

    /// Each quantity's [`Saturation::next`] for `demand`.
    pub fn next(&self, demand: &ActuatorDemand) -> Self {
        self.zip_map(demand, Saturation::next)
    }

    /// The largest quantity's switching function for `demand`: negative while every mode
    /// holds; it goes ≥ 0 where the first one switches. (Deflections in rad and rates in
    /// rad/s are compared by sign only.)
    pub fn switch_value(&self, demand: &ActuatorDemand) -> f64 {
        self.iter()
            .zip(demand.iter())
            .map(|(mode, d)| mode.switch_value(d))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MAX: f64 = 0.35;

    fn d(value: f64) -> Limited {
        Limited { value, max: MAX }
    }

    #[test]
    fn each_mode_flies_the_clamped_value_where_it_holds() {
        for value in [-2.0, -MAX, -0.1, 0.0, 0.2, MAX, 1.5] {
            let clamped = Saturation::Clamped.apply(value, MAX);
            assert_eq!(clamped, f64::clamp(value, -MAX, MAX));
            for mode in [Saturation::Free, Saturation::AtUpper, Saturation::AtLower] {
                // Where the mode holds (its function negative) or just switches (zero),
                // it flies the clamped value.
                if mode.switch_value(d(value)) <= 0.0 {
                    assert_eq!(mode.apply(value, MAX), clamped, "{mode:?} {value}");
                }
            }
        }
    }

    #[test]
    fn next_holds_a_mode_while_its_function_is_negative_and_switches_at_the_limit() {
        use Saturation::*;
        assert_eq!(Free.next(d(0.3)), Free);
        assert_eq!(Free.next(d(0.4)), AtUpper);
        assert_eq!(Free.next(d(-0.4)), AtLower);
        assert_eq!(Free.next(d(MAX)), AtUpper);
        assert_eq!(AtUpper.next(d(0.4)), AtUpper);
        assert_eq!(AtUpper.next(d(MAX)), Free);
        assert_eq!(AtUpper.next(d(0.0)), Free);
        assert_eq!(AtUpper.next(d(-1.0)), AtLower);
        assert_eq!(AtLower.next(d(-0.4)), AtLower);
        assert_eq!(AtLower.next(d(-0.2)), Free);
        assert_eq!(AtLower.next(d(1.0)), AtUpper);
        assert_eq!(Clamped.next(d(5.0)), Clamped);
        // Away from a tie, the mode chosen holds: its function is negative.
        for value in [-2.0, -0.3, 0.0, 0.3, 2.0] {
            for mode in [Free, AtUpper, AtLower] {
                assert!(mode.next(d(value)).switch_value(d(value)) < 0.0);
            }
        }
    }

    #[test]
    fn the_vehicle_switches_with_its_first_quantity_and_ignores_what_does_not_apply() {
        let demand = ActuatorDemand {
            tvc_rate: [d(0.1), d(-0.2)],
            fin_deflection: [
                Limited::NONE,
                Limited {
                    value: 0.5,
                    max: 1.0,
                },
                Limited::NONE,
            ],
            ..ActuatorDemand::NONE
        };
        let modes = ActuatorModes::FREE;
        // The nearest to switching: the nozzle's yaw rate, 0.2 of its 0.35 rad/s.
        assert!((modes.switch_value(&demand) - (0.2 - MAX)).abs() < 1e-15);
        let held = ActuatorModes {
            tvc_rate: [Saturation::AtUpper, Saturation::Free],
            ..modes
        };
        assert!((held.switch_value(&demand) - (MAX - 0.1)).abs() < 1e-15);
        assert_eq!(held.next(&demand).tvc_rate[0], Saturation::Free);
        assert_eq!(held.next(&demand).fin_deflection, [Saturation::Free; 3]);
        assert_eq!(
            ActuatorModes::CLAMPED.switch_value(&demand),
            f64::NEG_INFINITY
        );
        // Nothing applying: nothing switches.
        let none = ActuatorDemand::NONE;
        assert_eq!(modes.switch_value(&none), f64::NEG_INFINITY);
        assert_eq!(modes.next(&none), modes);
    }
}
