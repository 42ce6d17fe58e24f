//! Every motor of the Minotaur-I mission obeys its definition: the mass flow integrates to
//! the loaded propellant, total impulse is Isp·g0·m_p, and thrust at altitude is the paper's
//! Eq. 10.

use lv_core::environment::AtmosphereModel;
use lv_core::mission::Mission;
use lv_core::vehicle::G0_M_S2;

/// Composite Simpson over [0, t_b] with `n` panels (exact per panel for the piecewise-linear
/// shapes when the breakpoints fall on panel edges; the residual is what a user would see).
fn simpson(f: impl Fn(f64) -> f64, t_end: f64, n: usize) -> f64 {
    let h = t_end / n as f64;
    (0..n)
        .map(|i| {
            let a = i as f64 * h;
            h / 6.0 * (f(a) + 4.0 * f(a + 0.5 * h) + f((a + h).min(t_end * (1.0 - 1e-15))))
        })
        .sum()
}

#[test]
fn val_burned_propellant_and_impulse_of_every_motor() {
    let m = Mission::default_mission().unwrap();
    for (k, s) in m.vehicle.stages.iter().enumerate() {
        let motor = s.propulsion.solid().unwrap();
        let t_b = motor.burn_time_s;
        // Panels of 1 ms keep every shape breakpoint within one panel.
        let n = (t_b * 1000.0).round() as usize;
        let burned = simpson(|t| motor.mass_flow_kg_s(t), t_b, n);
        let rel = (burned / motor.propellant_mass_kg - 1.0).abs();
        assert!(
            rel < 1e-9,
            "stage {}: {burned} vs {} ({rel:e})",
            k + 1,
            motor.propellant_mass_kg
        );
        let impulse = simpson(|t| motor.vacuum_thrust_n(t), t_b, n);
        let expected = motor.isp_vac_s * G0_M_S2 * motor.propellant_mass_kg;
        assert!((impulse / expected - 1.0).abs() < 1e-9, "stage {}", k + 1);
        assert!((motor.propellant_burned_kg(t_b) / motor.propellant_mass_kg - 1.0).abs() < 1e-12);
    }
}

#[test]
fn val_pressure_correction_is_eq_10_at_sea_level_and_altitude() {
    let m = Mission::default_mission().unwrap();
    let atm = AtmosphereModel::UsStandard1976;
    for s in &m.vehicle.stages {
        let motor = s.propulsion.solid().unwrap();
        for alt_m in [0.0, 10_000.0, 50_000.0] {
            let p = atm.state_at(alt_m).unwrap().pressure_pa;
            let t = 0.3 * motor.burn_time_s;
            let expected = motor.vacuum_thrust_n(t) - p * motor.nozzle_exit_area_m2;
            assert!((s.propulsion.thrust_n(t, p) - expected).abs() <= 1e-9 * expected);
        }
    }
    // Stage 1 at sea level on average thrust: 871.19 kN − 101325 Pa × 0.829 m² = 787.19 kN,
    // 0.6 % from the 792 kN the paper's Table 2 quotes (a sea-level figure).
    let s1 = m.vehicle.stages[0].propulsion.solid().unwrap();
    let sl = s1.average_vacuum_thrust_n() - 101_325.0 * s1.nozzle_exit_area_m2;
    assert!((sl / 792_000.0 - 1.0).abs() < 0.01, "{sl}");
}
