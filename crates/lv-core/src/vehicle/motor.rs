//! Rocket motors. A solid motor is defined by its vacuum Isp, propellant mass, burn time,
//! nozzle exit area and a normalized thrust–time shape; everything else follows from those,
//! so that total impulse is Isp·g0·m_p exactly and the propellant burned is m_p exactly.

use super::G0_M_S2;
use crate::error::ModelError;

/// A normalized thrust–time shape: piecewise-linear relative thrust against the fraction
/// of burn time τ = t/t_b ∈ [0, 1], scaled so that its mean over the burn is 1.
#[derive(Debug, Clone, PartialEq)]
pub struct ThrustShape {
    tau: Vec<f64>,
    level: Vec<f64>,
    /// Cumulative ∫₀^τ level dτ at each node (the last one is 1).
    cumulative: Vec<f64>,
}

impl ThrustShape {
    /// Constant thrust.
    pub fn flat() -> Self {
        Self::new(&[0.0, 1.0], &[1.0, 1.0]).expect("a flat shape is valid")
    }

    /// Builds a shape from nodes. `tau` must start at 0, end at 1 and increase strictly;
    /// levels must be finite, ≥ 0, with a positive area. Levels are rescaled to mean 1,
    /// so only their ratios matter.
    pub fn new(tau: &[f64], level: &[f64]) -> Result<Self, ModelError> {
        if tau.len() != level.len() || tau.len() < 2 {
            return Err(ModelError::new(
                "thrust shape needs at least two (tau, level) points of equal count",
            ));
        }
        if tau[0] != 0.0 || tau[tau.len() - 1] != 1.0 {
            return Err(ModelError::new(format!(
                "thrust shape tau must run from 0 to 1, got {} to {}",
                tau[0],
                tau[tau.len() - 1]
            )));
        }
        if let Some(w) = super::first_non_increasing(tau) {
            return Err(ModelError::new(format!(
                "thrust shape tau must increase strictly, but tau[{}] = {} >= tau[{}] = {}",
                w,
                tau[w],
                w + 1,
                tau[w + 1]
            )));
        }
        if let Some(i) = level.iter().position(|l| !(l.is_finite() && *l >= 0.0)) {
            return Err(ModelError::new(format!(
                "thrust shape level[{i}] must be finite and >= 0, got {}",
                level[i]
            )));
        }
        let mut cumulative = vec![0.0; tau.len()];
        for i in 1..tau.len() {
            cumulative[i] =
                cumulative[i - 1] + 0.5 * (level[i - 1] + level[i]) * (tau[i] - tau[i - 1]);
        }
        let area = cumulative[tau.len() - 1];
        if area.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(ModelError::new("thrust shape has zero area"));
        }
        Ok(Self {
            tau: tau.to_vec(),
            level: level.iter().map(|l| l / area).collect(),
            cumulative: cumulative.iter().map(|c| c / area).collect(),
        })
    }

    /// The burn fractions of the shape's nodes, where the thrust's slope jumps.
    pub fn knots_tau(&self) -> &[f64] {
        &self.tau
    }

    fn segment(&self, tau: f64) -> usize {
        super::interval_index(&self.tau, tau)
    }

    /// Relative thrust (mean 1) at burn fraction `tau`; zero outside [0, 1]. A burn
    /// fraction within 1e-12 of an end counts as that end, so that a time computed as
    /// `ignition + burn_time` (one rounding off) still sees the last thrust level.
    pub fn level_at(&self, tau: f64) -> f64 {
        const SLACK: f64 = 1e-12;
        if !(-SLACK..=1.0 + SLACK).contains(&tau) {
            return 0.0;
        }
        let tau = tau.clamp(0.0, 1.0);
        let i = self.segment(tau);
        let s = (tau - self.tau[i]) / (self.tau[i + 1] - self.tau[i]);
        self.level[i] + s * (self.level[i + 1] - self.level[i])
    }

    /// ∫₀^τ level dτ, exactly (the fraction of total impulse delivered by `tau`), clamped
    /// to [0, 1].
    pub fn impulse_fraction(&self, tau: f64) -> f64 {
        if tau <= 0.0 {
            return 0.0;
        }
        if tau >= 1.0 {
            return 1.0;
        }
        let i = self.segment(tau);
        let dt = tau - self.tau[i];
        let slope = (self.level[i + 1] - self.level[i]) / (self.tau[i + 1] - self.tau[i]);
        self.cumulative[i] + self.level[i] * dt + 0.5 * slope * dt * dt
    }

    /// Largest relative thrust (peak / average).
    pub fn peak_level(&self) -> f64 {
        self.level.iter().copied().fold(0.0, f64::max)
    }
}

/// A solid rocket motor that burns to depletion.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidMotor {
    /// Vacuum specific impulse, s.
    pub isp_vac_s: f64,
    /// Propellant mass, kg.
    pub propellant_mass_kg: f64,
    /// Burn time from ignition to depletion, s.
    pub burn_time_s: f64,
    /// Nozzle exit area A_e, m².
    pub nozzle_exit_area_m2: f64,
    /// Thrust–time shape.
    pub shape: ThrustShape,
}

impl SolidMotor {
    /// Builds a motor, checking every value.
    pub fn new(
        isp_vac_s: f64,
        propellant_mass_kg: f64,
        burn_time_s: f64,
        nozzle_exit_area_m2: f64,
        shape: ThrustShape,
    ) -> Result<Self, ModelError> {
        for (name, v) in [
            ("isp_vac_s", isp_vac_s),
            ("propellant_mass_kg", propellant_mass_kg),
            ("burn_time_s", burn_time_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ModelError::new(format!("{name} must be > 0, got {v}")));
            }
        }
        if !(nozzle_exit_area_m2.is_finite() && nozzle_exit_area_m2 >= 0.0) {
            return Err(ModelError::new(format!(
                "nozzle_exit_area_m2 must be >= 0, got {nozzle_exit_area_m2}"
            )));
        }
        Ok(Self {
            isp_vac_s,
            propellant_mass_kg,
            burn_time_s,
            nozzle_exit_area_m2,
            shape,
        })
    }

    /// Total vacuum impulse Isp·g0·m_p, N·s.
    pub fn total_impulse_ns(&self) -> f64 {
        self.isp_vac_s * G0_M_S2 * self.propellant_mass_kg
    }

    /// Average vacuum thrust over the burn, I/t_b, N.
    pub fn average_vacuum_thrust_n(&self) -> f64 {
        self.total_impulse_ns() / self.burn_time_s
    }

    /// Peak vacuum thrust of the shape, N.
    pub fn peak_vacuum_thrust_n(&self) -> f64 {
        self.average_vacuum_thrust_n() * self.shape.peak_level()
    }

    /// Vacuum thrust `t_s` seconds after ignition, N (zero before ignition and after
    /// depletion).
    pub fn vacuum_thrust_n(&self, t_s: f64) -> f64 {
        self.average_vacuum_thrust_n() * self.shape.level_at(t_s / self.burn_time_s)
    }

    /// Thrust at ambient pressure `p_atm_pa`: T_vac − p_atm·A_e (paper Eq. 10), N. Never
    /// negative: when the pressure term exceeds the vacuum thrust (tail-off at low
    /// altitude) the nozzle is taken as separated and the thrust as zero.
    pub fn thrust_n(&self, t_s: f64, p_atm_pa: f64) -> f64 {
        let t_vac = self.vacuum_thrust_n(t_s);
        if t_vac <= 0.0 {
            return 0.0;
        }
        (t_vac - p_atm_pa * self.nozzle_exit_area_m2).max(0.0)
    }

    /// Propellant mass flow T_vac/(Isp·g0), kg/s (positive while burning).
    pub fn mass_flow_kg_s(&self, t_s: f64) -> f64 {
        self.vacuum_thrust_n(t_s) / (self.isp_vac_s * G0_M_S2)
    }

    /// Propellant burned by `t_s` seconds after ignition, kg: exactly the integral of the
    /// mass flow, and exactly m_p from burnout on.
    pub fn propellant_burned_kg(&self, t_s: f64) -> f64 {
        self.propellant_mass_kg * self.shape.impulse_fraction(t_s / self.burn_time_s)
    }
}

/// The propulsion of one stage: the rest of lvs asks only these methods.
#[derive(Debug, Clone, PartialEq)]
pub enum Propulsion {
    /// A solid motor burning to depletion.
    Solid(SolidMotor),
    /// Liquid engines, throttled, cut off on a time, a residual or a condition.
    Liquid(super::LiquidEngine),
    /// No motor: an unpowered body (a dropped sphere, a jettisoned stage).
    None,
}

impl Propulsion {
    /// Thrust `t_s` after ignition at ambient pressure `p_atm_pa`, N.
    pub fn thrust_n(&self, t_s: f64, p_atm_pa: f64) -> f64 {
        match self {
            Self::Solid(m) => m.thrust_n(t_s, p_atm_pa),
            Self::Liquid(e) => e.thrust_n(t_s, p_atm_pa),
            Self::None => 0.0,
        }
    }

    /// Propellant mass flow `t_s` after ignition, kg/s.
    pub fn mass_flow_kg_s(&self, t_s: f64) -> f64 {
        match self {
            Self::Solid(m) => m.mass_flow_kg_s(t_s),
            Self::Liquid(e) => e.mass_flow_at_kg_s(t_s),
            Self::None => 0.0,
        }
    }

    /// Propellant burned by `t_s` after ignition, kg.
    pub fn propellant_burned_kg(&self, t_s: f64) -> f64 {
        match self {
            Self::Solid(m) => m.propellant_burned_kg(t_s),
            Self::Liquid(e) => e.propellant_burned_kg(t_s),
            Self::None => 0.0,
        }
    }

    /// Loaded propellant mass, kg.
    pub fn propellant_mass_kg(&self) -> f64 {
        match self {
            Self::Solid(m) => m.propellant_mass_kg,
            Self::Liquid(e) => e.propellant_mass_kg,
            Self::None => 0.0,
        }
    }

    /// Time from ignition to burnout when nothing commands a shutdown, s (`None` without
    /// a motor: there is no burnout).
    pub fn nominal_burn_time_s(&self) -> Option<f64> {
        match self {
            Self::Solid(m) => Some(m.burn_time_s),
            Self::Liquid(e) => Some(e.burn_time_s()),
            Self::None => None,
        }
    }

    /// The first corner of the thrust curve (a node of a solid motor's shape) after `t_s`,
    /// for ignition at `ignition_s`, both absolute, s; infinite if none. Computed as
    /// `ignition_s + τ·t_b`, so that a step landed on a corner does not find it again.
    pub fn next_corner_s(&self, ignition_s: f64, t_s: f64) -> f64 {
        match self {
            Self::Solid(m) => m
                .shape
                .knots_tau()
                .iter()
                .map(|tau| ignition_s + tau * m.burn_time_s)
                .find(|&t| t > t_s)
                .unwrap_or(f64::INFINITY),
            Self::Liquid(e) => e
                .throttle
                .knots_s()
                .iter()
                .map(|k| ignition_s + k)
                .find(|&t| t > t_s)
                .unwrap_or(f64::INFINITY),
            Self::None => f64::INFINITY,
        }
    }

    /// The solid motor, if this is one.
    pub fn solid(&self) -> Option<&SolidMotor> {
        match self {
            Self::Solid(m) => Some(m),
            Self::Liquid(_) | Self::None => None,
        }
    }

    /// The liquid engines, if these are.
    pub fn liquid(&self) -> Option<&super::LiquidEngine> {
        match self {
            Self::Liquid(e) => Some(e),
            Self::Solid(_) | Self::None => None,
        }
    }

    /// Vacuum specific impulse, s (zero without a motor).
    pub fn isp_vac_s(&self) -> f64 {
        match self {
            Self::Solid(m) => m.isp_vac_s,
            Self::Liquid(e) => e.isp_vac_s(),
            Self::None => 0.0,
        }
    }

    /// Nozzle exit area, m² (the pressure term; zero without a motor).
    pub fn nozzle_exit_area_m2(&self) -> f64 {
        match self {
            Self::Solid(m) => m.nozzle_exit_area_m2,
            Self::Liquid(e) => e.nozzle_exit_area_m2,
            Self::None => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Orion 50XL-like shape of the KSP-RO guess quoted in shared/minotaur-sources.md.
    fn progressive() -> ThrustShape {
        ThrustShape::new(&[0.0, 0.5, 0.9, 1.0], &[0.53, 1.0, 0.64, 0.0]).unwrap()
    }

    fn motor(shape: ThrustShape) -> SolidMotor {
        // Paper Table 2, stage 3 (Orion 50XL): m_p 3645 kg, Isp 289 s, 71 s.
        SolidMotor::new(289.0, 3645.0, 71.0, 0.58, shape).unwrap()
    }

    #[test]
    fn burned_propellant_is_the_integral_of_mass_flow_and_ends_at_m_p() {
        for shape in [ThrustShape::flat(), progressive()] {
            let m = motor(shape);
            // Simpson's rule on each linear piece is exact; use a fine composite rule.
            let n = 7100;
            let h = m.burn_time_s / n as f64;
            let mut integral = 0.0;
            for i in 0..n {
                let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
                integral += h / 6.0
                    * (m.mass_flow_kg_s(a)
                        + 4.0 * m.mass_flow_kg_s(0.5 * (a + b))
                        + m.mass_flow_kg_s(b - 1e-12));
            }
            assert!(
                (integral / m.propellant_mass_kg - 1.0).abs() < 1e-9,
                "{integral}"
            );
            let burned = m.propellant_burned_kg(m.burn_time_s);
            assert!((burned / m.propellant_mass_kg - 1.0).abs() < 1e-12);
            assert_eq!(m.propellant_burned_kg(1e9), m.propellant_mass_kg);
            assert_eq!(m.propellant_burned_kg(-1.0), 0.0);
        }
    }

    #[test]
    fn total_impulse_average_and_peak_thrust() {
        let m = motor(ThrustShape::flat());
        // Hand calculation: 289 s × 9.80665 m/s² × 3645 kg = 10 330 374.1 N·s; / 71 s = 145 498.23 N.
        assert!((m.total_impulse_ns() - 289.0 * 9.80665 * 3645.0).abs() < 1e-6);
        assert!((m.average_vacuum_thrust_n() - 145_498.23).abs() < 0.01);
        assert_eq!(m.peak_vacuum_thrust_n(), m.average_vacuum_thrust_n());
        let p = motor(progressive());
        // Area of the raw shape: 0.5·(0.53+1)/2 + 0.4·(1+0.64)/2 + 0.1·0.64/2 = 0.7425.
        assert!(
            (p.peak_vacuum_thrust_n() / p.average_vacuum_thrust_n() - 1.0 / 0.7425).abs() < 1e-12
        );
    }

    #[test]
    fn pressure_correction_is_eq_10_and_vanishes_in_vacuum() {
        let m = motor(ThrustShape::flat());
        let t_vac = m.vacuum_thrust_n(10.0);
        assert_eq!(m.thrust_n(10.0, 0.0), t_vac);
        assert!((m.thrust_n(10.0, 101_325.0) - (t_vac - 101_325.0 * 0.58)).abs() < 1e-9);
        // Before ignition and after depletion: nothing, whatever the pressure.
        assert_eq!(m.thrust_n(-0.1, 101_325.0), 0.0);
        assert_eq!(m.thrust_n(71.01, 0.0), 0.0);
    }

    #[test]
    fn isp_change_scales_thrust_with_mass_and_burn_time_fixed() {
        let a = motor(progressive());
        let mut b = a.clone();
        b.isp_vac_s *= 0.98;
        assert!((b.vacuum_thrust_n(30.0) / a.vacuum_thrust_n(30.0) - 0.98).abs() < 1e-12);
        assert_eq!(b.propellant_burned_kg(71.0), a.propellant_burned_kg(71.0));
    }

    #[test]
    fn invalid_inputs_are_errors() {
        assert!(SolidMotor::new(0.0, 1.0, 1.0, 0.0, ThrustShape::flat()).is_err());
        assert!(SolidMotor::new(280.0, -1.0, 1.0, 0.0, ThrustShape::flat()).is_err());
        assert!(SolidMotor::new(280.0, 1.0, f64::NAN, 0.0, ThrustShape::flat()).is_err());
        assert!(ThrustShape::new(&[0.0, 0.5, 0.5, 1.0], &[1.0; 4]).is_err());
        assert!(ThrustShape::new(&[0.1, 1.0], &[1.0, 1.0]).is_err());
        assert!(ThrustShape::new(&[0.0, 1.0], &[0.0, 0.0]).is_err());
        assert!(ThrustShape::new(&[0.0, 1.0], &[1.0, -0.1]).is_err());
    }
}
