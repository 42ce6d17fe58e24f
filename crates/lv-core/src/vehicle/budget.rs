//! The vehicle at a glance: ideal Δv per stage (Tsiolkovsky, the paper's Eq. 11) and the
//! thrust a motor implies beside the thrust its source quotes.

use super::{Propulsion, Vehicle, G0_M_S2};

/// Sea-level standard pressure for the implied sea-level thrust, Pa.
const P0_PA: f64 = 101_325.0;

/// One stage's line in the budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageBudget {
    /// Mass of the stack at the stage's ignition, kg.
    pub initial_mass_kg: f64,
    /// Mass at its burnout, kg.
    pub burnout_mass_kg: f64,
    /// Ideal Δv = Isp g0 ln(m0/mf), m/s (no gravity, drag or pressure losses).
    pub ideal_delta_v_mps: f64,
    /// Average vacuum thrust I/t_b, N.
    pub average_vacuum_thrust_n: f64,
    /// Peak vacuum thrust of the shape, N.
    pub peak_vacuum_thrust_n: f64,
    /// Average thrust at sea-level pressure, N.
    pub average_sea_level_thrust_n: f64,
    /// The thrust the source quotes, N.
    pub quoted_thrust_n: Option<f64>,
}

impl Vehicle {
    /// The Δv budget, with the fairing (if any) carried by stages 1..=`fairing_stages`
    /// and dropped at the next ignition.
    pub fn budget(&self, fairing_stages: usize) -> Vec<StageBudget> {
        self.stages
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let m0 = s.gross_mass_kg + self.mass_above_kg(k, k < fairing_stages);
                let mf = m0 - s.propulsion.propellant_mass_kg();
                match &s.propulsion {
                    Propulsion::Solid(motor) => StageBudget {
                        initial_mass_kg: m0,
                        burnout_mass_kg: mf,
                        ideal_delta_v_mps: motor.isp_vac_s * G0_M_S2 * (m0 / mf).ln(),
                        average_vacuum_thrust_n: motor.average_vacuum_thrust_n(),
                        peak_vacuum_thrust_n: motor.peak_vacuum_thrust_n(),
                        average_sea_level_thrust_n: motor.average_vacuum_thrust_n()
                            - P0_PA * motor.nozzle_exit_area_m2,
                        quoted_thrust_n: s.quoted_thrust_n,
                    },
                    Propulsion::Liquid(engine) => {
                        // The burn as planned: its usable propellant, or what its cutoff
                        // time leaves unburnt (a condition cutoff is not known in advance).
                        let burned = engine.propellant_burned_kg(engine.burn_time_s());
                        let mf = m0 - burned;
                        let average = engine.isp_vac_s() * G0_M_S2 * burned / engine.burn_time_s();
                        StageBudget {
                            initial_mass_kg: m0,
                            burnout_mass_kg: mf,
                            ideal_delta_v_mps: engine.isp_vac_s() * G0_M_S2 * (m0 / mf).ln(),
                            average_vacuum_thrust_n: average,
                            peak_vacuum_thrust_n: engine.thrust_vac_n
                                * engine.throttle_peak_level(),
                            average_sea_level_thrust_n: average
                                - P0_PA * engine.nozzle_exit_area_m2,
                            quoted_thrust_n: s.quoted_thrust_n,
                        }
                    }
                    Propulsion::None => StageBudget {
                        initial_mass_kg: m0,
                        burnout_mass_kg: m0,
                        ideal_delta_v_mps: 0.0,
                        average_vacuum_thrust_n: 0.0,
                        peak_vacuum_thrust_n: 0.0,
                        average_sea_level_thrust_n: 0.0,
                        quoted_thrust_n: None,
                    },
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use crate::mission::Mission;

    #[test]
    fn minotaur_budget_matches_hand_calculation() {
        let m = Mission::default_mission().unwrap();
        let b = m.vehicle.budget(2);
        // Stage 4: m0 = 872.3 + 302 = 1174.3 kg, mf = 404.1 kg;
        // Δv = 287 × 9.80665 × ln(1174.3 / 404.1) = 2814.508 × 1.066767 = 3002.4 m/s.
        assert!((b[3].initial_mass_kg - 1174.3).abs() < 1e-9);
        assert!(
            (b[3].ideal_delta_v_mps - 3002.4).abs() < 0.1,
            "{}",
            b[3].ideal_delta_v_mps
        );
        // Stage 1: m0 = GLOW = 35489.3 kg, mf = 14704.3 kg;
        // Δv = 262 × 9.80665 × ln(35489.3 / 14704.3) = 2569.342 × 0.881100 = 2263.8 m/s.
        assert!((b[0].initial_mass_kg - 35_489.3).abs() < 1e-9);
        assert!(
            (b[0].ideal_delta_v_mps - 2263.8).abs() < 0.1,
            "{}",
            b[0].ideal_delta_v_mps
        );
        // Stage 3 carries no fairing: m0 = 4036 + 872.3 + 302 = 5210.3 kg.
        assert!((b[2].initial_mass_kg - 5210.3).abs() < 1e-9);
        // Implied thrusts: stage 1 average vacuum 20785 × 262 × 9.80665 / 61.3 = 871.19 kN,
        // minus 101325 Pa × 0.829 m² = 84.0 kN at sea level: 787.19 kN against the quoted 792.
        assert!((b[0].average_vacuum_thrust_n - 871_187.0).abs() < 1.0);
        assert!((b[0].average_sea_level_thrust_n - 787_188.8).abs() < 1.0);
        // Stage 3 peak: 145.498 kN × 1/0.7425 = 195.96 kN against the quoted 194.4 kN.
        assert!((b[2].peak_vacuum_thrust_n - 195_957.2).abs() < 1.0);
        assert_eq!(b[2].quoted_thrust_n, Some(194_400.0));
    }
}
