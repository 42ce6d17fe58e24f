//! Stages and the vehicle stack: what flies, and its mass properties at any moment.

use super::{
    Aerodynamics, ControlLimits, DragOnly, Fins, MassProperties, MassTable, PropellantGrain,
    PropellantTank, Propulsion,
};
use crate::frames::Vector3;

/// Where a stage's mass properties come from.
#[derive(Debug, Clone, PartialEq)]
pub enum StageMassModel {
    /// Inert mass as a shell over the stage, propellant as a radially burning grain.
    Geometry {
        /// Everything but propellant.
        inert: MassProperties,
        /// The propellant.
        grain: PropellantGrain,
    },
    /// Inert mass as a shell over the stage, propellant as a settled column in a tank (a
    /// liquid stage).
    Tank {
        /// Everything but propellant.
        inert: MassProperties,
        /// The propellant.
        tank: PropellantTank,
    },
    /// An explicit table of the whole stage against propellant fraction, positions already
    /// in vehicle stations.
    Table(MassTable),
    /// Constant mass properties (a stage without propellant), in vehicle stations.
    Rigid(MassProperties),
}

/// One stage, positioned in the stack.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Name.
    pub name: String,
    /// Length, m.
    pub length_m: f64,
    /// Outer diameter, m.
    pub diameter_m: f64,
    /// Station of the stage's aft end (its nozzle exit plane), m from the stage-1 nozzle
    /// exit plane, +x forward.
    pub x_aft_m: f64,
    /// Gross mass, kg.
    pub gross_mass_kg: f64,
    /// Propulsion.
    pub propulsion: Propulsion,
    /// Mass-property model.
    pub mass_model: StageMassModel,
    /// Aerodynamics of the stack with this stage at the bottom (`None`: no aerodynamic
    /// force or moment).
    pub aero: Option<Aerodynamics>,
    /// Aerodynamics of the same stack while nothing produces thrust (`None`: [`Stage::aero`]
    /// at all times).
    pub aero_power_off: Option<Aerodynamics>,
    /// Effector limits.
    pub control: ControlLimits,
    /// Aerodynamic control surfaces, acting while this stage is the stack's bottom one
    /// (they leave with it).
    pub fins: Option<Fins>,
    /// Its drag alone, once it has separated and falls.
    pub spent_drag: DragOnly,
    /// Thrust the source quotes, N (check value only).
    pub quoted_thrust_n: Option<f64>,
}

impl Stage {
    /// The aerodynamics of the stack with this stage at the bottom, under a thrust of
    /// `thrust_n` (N): [`Stage::aero_power_off`] at zero thrust when there is one.
    #[inline]
    pub fn aero_at(&self, thrust_n: f64) -> Option<&Aerodynamics> {
        match &self.aero_power_off {
            Some(off) if thrust_n == 0.0 => Some(off),
            _ => self.aero.as_ref(),
        }
    }

    /// Inert mass (gross − propellant), kg.
    pub fn inert_mass_kg(&self) -> f64 {
        self.gross_mass_kg - self.propulsion.propellant_mass_kg()
    }

    /// The stage's part that does not burn, where its mass model keeps it apart from the
    /// propellant (the shell of the geometry and tank models); `None` for a table or a
    /// rigid stage.
    pub fn inert_properties(&self) -> Option<MassProperties> {
        match &self.mass_model {
            StageMassModel::Geometry { inert, .. } | StageMassModel::Tank { inert, .. } => {
                Some(*inert)
            }
            StageMassModel::Table(_) | StageMassModel::Rigid(_) => None,
        }
    }

    /// The stage's mass properties with `propellant_remaining_kg` on board combined with
    /// `rest_and_inert`: everything else attached, already combined with the stage's
    /// [`Stage::inert_properties`] where it has them (the 6DOF stack at every derivative:
    /// the constant parts are combined once per phase, the propellant added to them here;
    /// a table or rigid stage, which has no separate inert part, is added whole).
    pub fn mass_properties_with(
        &self,
        rest_and_inert: &MassProperties,
        propellant_remaining_kg: f64,
    ) -> MassProperties {
        match &self.mass_model {
            StageMassModel::Geometry { grain, .. } => {
                rest_and_inert.with(&grain.properties(propellant_remaining_kg))
            }
            StageMassModel::Tank { tank, .. } => {
                rest_and_inert.with(&tank.properties(propellant_remaining_kg))
            }
            StageMassModel::Table(_) | StageMassModel::Rigid(_) => {
                rest_and_inert.with(&self.mass_properties(propellant_remaining_kg))
            }
        }
    }

    /// Mass properties with `propellant_remaining_kg` on board.
    pub fn mass_properties(&self, propellant_remaining_kg: f64) -> MassProperties {
        match &self.mass_model {
            StageMassModel::Geometry { inert, grain } => {
                MassProperties::combine(&[*inert, grain.properties(propellant_remaining_kg)])
            }
            StageMassModel::Tank { inert, tank } => {
                MassProperties::combine(&[*inert, tank.properties(propellant_remaining_kg)])
            }
            StageMassModel::Table(t) => {
                t.properties(propellant_remaining_kg / self.propulsion.propellant_mass_kg())
            }
            StageMassModel::Rigid(p) => *p,
        }
    }

    /// Station of the nozzle exit (where thrust acts), body axes, m.
    pub fn nozzle_exit_body_m(&self) -> Vector3 {
        Vector3::new(self.x_aft_m, 0.0, 0.0)
    }
}

/// The payload fairing.
#[derive(Debug, Clone, PartialEq)]
pub struct Fairing {
    /// Mass properties (a shell over the payload).
    pub properties: MassProperties,
    /// Length, m.
    pub length_m: f64,
    /// Diameter, m.
    pub diameter_m: f64,
    /// Its drag once jettisoned (its halves as one body).
    pub spent_drag: DragOnly,
}

/// A stage number as the mission file (`stage = 2`), the outputs (`stage2_ignition`, the
/// trajectory's `stage` column) and the user count them: 1 is the bottom stage. The runtime
/// arrays ([`Vehicle::stages`], `FlightPlan::ignition`) hold one entry per stage from stage
/// 1, and [`StageNumber::index`] is the one way from a number to an entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StageNumber(usize);

impl StageNumber {
    /// Stage 1, the bottom stage.
    pub const FIRST: Self = Self(1);

    /// Stage `number`; `None` for 0.
    pub fn new(number: usize) -> Option<Self> {
        (number >= 1).then_some(Self(number))
    }

    /// The stage held at `index` of a runtime array (index 0 is stage 1).
    pub fn of_index(index: usize) -> Self {
        Self(index + 1)
    }

    /// The number, from 1.
    pub fn number(self) -> usize {
        self.0
    }

    /// Its entry in a runtime array of one entry per stage from stage 1.
    pub fn index(self) -> usize {
        self.0 - 1
    }

    /// The stage above it.
    pub fn above(self) -> Self {
        Self(self.0 + 1)
    }

    /// The stage below it; `None` for stage 1.
    pub fn below(self) -> Option<Self> {
        Self::new(self.0 - 1)
    }
}

/// The entries of a runtime array of one entry per stage, with their stage numbers.
pub fn numbered<T>(per_stage: &[T]) -> impl Iterator<Item = (StageNumber, &T)> {
    per_stage
        .iter()
        .enumerate()
        .map(|(index, entry)| (StageNumber::of_index(index), entry))
}

impl std::fmt::Display for StageNumber {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The whole vehicle: stages bottom up, payload, fairing.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Stages, stage 1 first.
    pub stages: Vec<Stage>,
    /// Payload mass properties.
    pub payload: MassProperties,
    /// Fairing, if any.
    pub fairing: Option<Fairing>,
    /// Strap-on booster groups, attached to stage 1.
    pub boosters: Vec<super::BoosterGroup>,
}

impl Vehicle {
    /// Stage `n`, if the vehicle has it.
    pub fn stage(&self, n: StageNumber) -> Option<&Stage> {
        self.stages.get(n.index())
    }

    /// Each stage with its number, from stage 1.
    pub fn numbered_stages(&self) -> impl Iterator<Item = (StageNumber, &Stage)> {
        numbered(&self.stages)
    }

    /// Whether any stage carries fins.
    pub fn has_fins(&self) -> bool {
        self.stages.iter().any(|s| s.fins.is_some())
    }

    /// Whether `n` is the top stage (its burnout is the insertion).
    pub fn is_last(&self, n: StageNumber) -> bool {
        n.number() == self.stages.len()
    }

    /// Gross lift-off mass: every stage's and booster's gross mass, the payload and the
    /// fairing, kg.
    pub fn glow_kg(&self) -> f64 {
        self.stages.iter().map(|s| s.gross_mass_kg).sum::<f64>()
            + self
                .boosters
                .iter()
                .map(|b| f64::from(b.count) * b.gross_mass_kg)
                .sum::<f64>()
            + self.payload.mass_kg
            + self.fairing.as_ref().map_or(0.0, |f| f.properties.mass_kg)
    }

    /// Mass of what sits above stage `k` (zero-based): the stages above it, the payload,
    /// and the fairing if still attached, all fully loaded, kg.
    pub fn mass_above_kg(&self, k: usize, fairing_attached: bool) -> f64 {
        self.stages[k + 1..]
            .iter()
            .map(|s| s.gross_mass_kg)
            .sum::<f64>()
            + self.payload.mass_kg
            + if fairing_attached {
                self.fairing.as_ref().map_or(0.0, |f| f.properties.mass_kg)
            } else {
                0.0
            }
    }

    /// Mass properties of the stack from stage `bottom` (zero-based) up, with
    /// `propellant_remaining_kg[i]` in stage i (entries below `bottom` are ignored).
    pub fn stack_mass_properties(
        &self,
        bottom: usize,
        propellant_remaining_kg: &[f64],
        fairing_attached: bool,
    ) -> MassProperties {
        let mut total = self.payload;
        for (i, stage) in self.stages.iter().enumerate().skip(bottom) {
            total = MassProperties::combine(&[
                total,
                stage.mass_properties(propellant_remaining_kg[i]),
            ]);
        }
        match (&self.fairing, fairing_attached) {
            (Some(f), true) => MassProperties::combine(&[total, f.properties]),
            _ => total,
        }
    }
}
