//! The generated Minotaur-I aerodynamic tables against slender-body theory and the
//! physics every finless rocket shares. (DATCOM output for this vehicle is not public;
//! see scripts/make_minotaur_aero.py for the method.)

use lv_core::mission::Mission;
use lv_core::vehicle::AeroTable;

fn tables() -> Vec<AeroTable> {
    Mission::default_mission()
        .unwrap()
        .vehicle
        .stages
        .into_iter()
        .map(|s| {
            s.aero
                .and_then(|a| a.table().cloned())
                .expect("every Minotaur stack has a table")
        })
        .collect()
}

/// Fits CN(α) = a α + b α|α| through α = 2° and 4° (β = 0): `a` is the linear
/// (potential) normal-force slope, per rad.
fn linear_normal_force_slope(t: &AeroTable, mach: f64) -> f64 {
    let (a1, a2) = (2f64.to_radians(), 4f64.to_radians());
    let c1 = t.lookup(mach, a1, 0.0).coefficients.cn;
    let c2 = t.lookup(mach, a2, 0.0).coefficients.cn;
    // c1 = a a1 + b a1², c2 = a a2 + b a2²  →  a = (c1 a2² − c2 a1²) / (a1 a2² − a2 a1²).
    (c1 * a2 * a2 - c2 * a1 * a1) / (a1 * a2 * a2 - a2 * a1 * a1)
}

#[test]
fn val_normal_force_slope_is_the_slender_body_value() {
    // Slender-body theory (Munk 1924; Jones 1946): CN_alpha = 2 S_base / S_ref per rad for a
    // pointed body of revolution, whatever the Mach number. Configuration 1's base is its
    // largest section (2/rad); configuration 4 ends in the 0.97 m Orion 38 under a 1.27 m
    // fairing, so 2 (0.97/1.27)² = 1.167/rad.
    let t = tables();
    for mach in [0.3, 0.8, 2.0, 5.0] {
        let a1 = linear_normal_force_slope(&t[0], mach);
        assert!((a1 - 2.0).abs() < 0.02, "stack 1, M {mach}: {a1}");
        let a4 = linear_normal_force_slope(&t[3], mach);
        let expected = 2.0 * (0.97f64 / 1.27).powi(2);
        assert!((a4 - expected).abs() < 0.02, "stack 4, M {mach}: {a4}");
    }
}

#[test]
fn val_coefficients_have_the_symmetries_of_a_body_of_revolution() {
    for t in tables() {
        for mach in [0.5, 1.1, 3.0] {
            // Angles on both the α and β grids, so no interpolation enters the comparison.
            for deg in [2.0, 10.0, 20.0] {
                let a = f64::to_radians(deg);
                let up = t.lookup(mach, a, 0.0).coefficients;
                let down = t.lookup(mach, -a, 0.0).coefficients;
                let side = t.lookup(mach, 0.0, a).coefficients;
                assert!((up.cn + down.cn).abs() < 1e-9 && (up.cm + down.cm).abs() < 1e-9);
                assert!((up.ca - down.ca).abs() < 1e-9);
                // Sideslip β is incidence in the other plane: CY = −CN, Cn = −Cm.
                assert!((side.cy + up.cn).abs() < 1e-9, "{side:?} {up:?}");
                assert!((side.cn_yaw + up.cm).abs() < 1e-9);
                assert_eq!(up.cl, 0.0);
            }
        }
    }
}

#[test]
fn val_zero_lift_axial_force_has_the_transonic_drag_rise() {
    // The shape every slender launch vehicle's zero-lift drag has: a subsonic plateau of
    // roughly 0.2-0.35, a transonic peak of about twice that near Mach 1, then a decline
    // with Mach number (the behaviour Fleeman's component build-up, Tactical Missile
    // Design 2006 ch. 2, describes). A table without it would misplace the max-q losses.
    let t = &tables()[0];
    let ca = |m: f64| t.lookup(m, 0.0, 0.0).coefficients.ca;
    let subsonic = ca(0.5);
    assert!((0.15..0.35).contains(&subsonic), "{subsonic}");
    let peak = [0.95, 1.0, 1.05, 1.1, 1.2]
        .map(ca)
        .into_iter()
        .fold(0.0, f64::max);
    assert!(
        peak > 1.8 * subsonic && peak < 3.5 * subsonic,
        "{peak} vs {subsonic}"
    );
    assert!(ca(2.0) < peak && ca(5.0) < ca(2.0) && ca(10.0) < ca(5.0));
}

#[test]
fn val_finless_vehicle_is_statically_unstable_at_lift_off() {
    // Without fins the centre of pressure of a slender body sits well forward (the nose
    // carries the potential lift), ahead of the centre of mass: Minuteman-derived stacks
    // are aerodynamically unstable and fly on thrust-vector control.
    let m = Mission::default_mission().unwrap();
    let v = &m.vehicle;
    let full: Vec<f64> = v
        .stages
        .iter()
        .map(|s| s.propulsion.propellant_mass_kg())
        .collect();
    let cg = v.stack_mass_properties(0, &full, true).cg_body_m.x;
    let t = v.stages[0].aero.as_ref().and_then(|a| a.table()).unwrap();
    let c = t.lookup(0.8, 4f64.to_radians(), 0.0).coefficients;
    let x_cp = t.moment_reference_body_m.x + c.cm / c.cn * t.reference_length_m;
    assert!(x_cp > cg + 2.0, "cp {x_cp:.2} m, cg {cg:.2} m");
    println!("stack 1 at Mach 0.8, 4 deg: cp at {x_cp:.2} m, cg at {cg:.2} m");
}
