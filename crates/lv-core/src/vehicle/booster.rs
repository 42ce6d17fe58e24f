//! Strap-on boosters: groups of identical motors burning beside the core (stage 1), each
//! group with its ignition time and its jettison, its inert mass dropped with it.

use super::{MassProperties, Propulsion};
use crate::frames::{Matrix3, Vector3};

/// When a booster group leaves the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoosterJettison {
    /// A delay after its burnout, s.
    AfterBurnout {
        /// Delay, s.
        delay_s: f64,
    },
    /// At a mission time, s after lift-off.
    AtTime {
        /// Time, s.
        time_s: f64,
    },
}

/// A group of identical boosters spaced evenly around the core.
#[derive(Debug, Clone, PartialEq)]
pub struct BoosterGroup {
    /// Name.
    pub name: String,
    /// Number of boosters (two or more: a ring about the axis).
    pub count: u32,
    /// Gross mass of one booster, kg.
    pub gross_mass_kg: f64,
    /// One booster's motor.
    pub propulsion: Propulsion,
    /// Ignition, s after lift-off (0: ground-lit).
    pub ignition_s: f64,
    /// Jettison.
    pub jettison: BoosterJettison,
    /// Station of each booster's centre of mass, m from the stage-1 nozzle exit plane.
    pub x_cg_m: f64,
    /// Distance of each booster's axis from the vehicle's, m.
    pub radius_m: f64,
    /// Length of one booster, m.
    pub length_m: f64,
    /// Diameter of one booster, m.
    pub diameter_m: f64,
    /// One booster's drag once it has left the vehicle.
    pub spent_drag: super::DragOnly,
}

impl BoosterGroup {
    /// Inert mass of one booster, kg.
    pub fn inert_mass_kg(&self) -> f64 {
        self.gross_mass_kg - self.propulsion.propellant_mass_kg()
    }

    /// The burn's end, s after lift-off.
    pub fn burnout_s(&self) -> f64 {
        self.ignition_s + self.propulsion.nominal_burn_time_s().unwrap_or(0.0)
    }

    /// The jettison, s after lift-off.
    pub fn jettison_s(&self) -> f64 {
        match self.jettison {
            BoosterJettison::AfterBurnout { delay_s } => self.burnout_s() + delay_s,
            BoosterJettison::AtTime { time_s } => time_s,
        }
    }

    /// Mass of the whole group at `t_s` after lift-off, kg.
    pub fn mass_kg(&self, t_s: f64) -> f64 {
        let burned = self
            .propulsion
            .propellant_burned_kg((t_s - self.ignition_s).max(0.0));
        f64::from(self.count) * (self.gross_mass_kg - burned)
    }

    /// Thrust of the whole group at `t_s` after lift-off at ambient pressure `p_atm_pa`,
    /// N, along the vehicle's axis (the boosters' cant and steering are not modelled).
    pub fn thrust_n(&self, t_s: f64, p_atm_pa: f64) -> f64 {
        f64::from(self.count) * self.propulsion.thrust_n(t_s - self.ignition_s, p_atm_pa)
    }

    /// Mass properties of the group at `t_s` (vehicle stations): the boosters as point
    /// masses on a ring of radius r, whose centre of mass is on the axis, with
    /// Ixx = m r² and Iyy = Izz = m r²/2 (each booster's own inertia neglected).
    pub fn mass_properties(&self, t_s: f64) -> MassProperties {
        let m = self.mass_kg(t_s);
        let mr2 = m * self.radius_m * self.radius_m;
        MassProperties {
            mass_kg: m,
            cg_body_m: Vector3::new(self.x_cg_m, 0.0, 0.0),
            inertia_cg_kg_m2: Matrix3::from_diagonal(&Vector3::new(mr2, 0.5 * mr2, 0.5 * mr2)),
        }
    }
}
