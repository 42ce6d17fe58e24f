//! Control effectors: the limits the autopilot must respect.

use serde::Deserialize;

/// The kind of pitch/yaw thrust-vector control (paper Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TvcKind {
    /// Gimballed or movable nozzle.
    Tvc,
    /// Liquid-injection TVC, treated as an equivalent nozzle deflection.
    Litvc,
    /// Electromechanical actuators on a gimballed nozzle.
    Ema,
    /// No thrust-vector control.
    None,
}

/// Effector limits of one stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlLimits {
    /// Pitch/yaw effector kind.
    pub tvc_kind: TvcKind,
    /// Largest deflection of the thrust axis from the body axis, rad.
    pub tvc_max_rad: f64,
    /// Largest deflection rate, rad/s.
    pub tvc_rate_max_rad_s: f64,
    /// Largest roll/coast torque of the reaction-control system, N·m.
    pub rcs_torque_max_nm: f64,
}

impl ControlLimits {
    /// No effectors at all: no TVC, no RCS (an uncontrolled body).
    pub fn none() -> Self {
        Self {
            tvc_kind: TvcKind::None,
            tvc_max_rad: 0.0,
            tvc_rate_max_rad_s: 0.0,
            rcs_torque_max_nm: 0.0,
        }
    }

    /// The deflection reached from `previous_rad` towards `command_rad` within one step of
    /// `dt_s`, respecting the rate and position limits, rad.
    pub fn limit_deflection(&self, previous_rad: f64, command_rad: f64, dt_s: f64) -> f64 {
        let max_step = self.tvc_rate_max_rad_s * dt_s;
        let target = command_rad.clamp(-self.tvc_max_rad, self.tvc_max_rad);
        previous_rad + (target - previous_rad).clamp(-max_step, max_step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deflection_respects_rate_and_position_limits() {
        let c = ControlLimits {
            tvc_kind: TvcKind::Ema,
            tvc_max_rad: 3f64.to_radians(),
            tvc_rate_max_rad_s: 10f64.to_radians(),
            rcs_torque_max_nm: 50.0,
        };
        let d = c.limit_deflection(0.0, 1.0, 0.1);
        assert!((d - 1f64.to_radians()).abs() < 1e-15);
        let mut d = 0.0;
        for _ in 0..100 {
            d = c.limit_deflection(d, 1.0, 0.1);
        }
        assert!((d - 3f64.to_radians()).abs() < 1e-15);
    }
}
