//! Gravity models against their own potential (a conservation property no implementation
//! detail can fake) and against the point-mass limit.

use lv_core::environment::GravityModel;
use lv_core::frames::{geodetic_to_ecef, wgs84, Geodetic, Vector3};

/// The acceleration of a field model (the local down is the uniform model's alone).
fn accel(model: &GravityModel, r: &Vector3) -> Vector3 {
    model.acceleration_ecef(r, &-r.normalize()).unwrap()
}

/// The potential of a field model (the height is the uniform model's alone).
fn potential(model: &GravityModel, r: &Vector3) -> f64 {
    model.potential_j_kg(r, f64::NAN)
}

fn sample_points() -> Vec<Vector3> {
    let mut v = Vec::new();
    for lat in [-90.0, -62.0, -35.0, 0.0, 1.0, 34.576, 60.0, 89.0, 90.0] {
        for lon in [-150.0, -30.0, 0.0, 75.0, 179.0] {
            for alt in [0.0, 10_000.0, 741_300.0, 2_000_000.0] {
                v.push(geodetic_to_ecef(&Geodetic::from_degrees(lat, lon, alt)));
            }
        }
    }
    v
}

/// −∇V by central differences with step `h` (m). Truncation error is ~ (h/r)² relative;
/// round-off is ~ ε|V|/h ≈ 1e-8 m/s² / (h in m).
fn numerical_gradient(model: &GravityModel, r: &Vector3, h: f64) -> Vector3 {
    let mut g = Vector3::zeros();
    for k in 0..3 {
        let mut dr = Vector3::zeros();
        dr[k] = h;
        g[k] = -(potential(model, &(r + dr)) - potential(model, &(r - dr))) / (2.0 * h);
    }
    g
}

#[test]
fn val_j2_acceleration_is_the_gradient_of_the_j2_potential() {
    let model = GravityModel::wgs84_j2();
    let mut worst = 0.0_f64;
    for r in sample_points() {
        let g = accel(&model, &r);
        let g_num = numerical_gradient(&model, &r, 1.0);
        let err = (g - g_num).norm() / g.norm();
        assert!(err < 1e-7, "at {r:?}: {g:?} vs {g_num:?} ({err:e})");
        worst = worst.max(err);
    }
    println!("J2: max |g − (−∇V)| / |g| = {worst:.2e}");
}

#[test]
fn val_j2_perturbation_alone_is_the_gradient_of_its_potential() {
    // The J2 part is ~1e-3 of the total, so check it on its own: a wrong z term (the
    // paper's Eq. 5 misprint) would pass a total-acceleration check at 1e-3 but fails here.
    let j2 = GravityModel::wgs84_j2();
    let pm = GravityModel::PointMass {
        mu_m3_s2: wgs84::GM_M3_S2,
    };
    for r in sample_points() {
        let dg = accel(&j2, &r) - accel(&pm, &r);
        // A 100 m step keeps round-off (~1e-10 m/s²) well below 1e-7 of the J2 part
        // (≥ 4e-3 m/s² here), with truncation ~ (100 m / 6.4e6 m)² ≈ 2e-10.
        let dg_num = numerical_gradient(&j2, &r, 100.0) - numerical_gradient(&pm, &r, 100.0);
        let err = (dg - dg_num).norm() / dg.norm();
        assert!(err < 1e-7, "at {r:?}: {err:e}");
    }
}

#[test]
fn val_j2_reduces_to_point_mass_when_j2_is_zero() {
    let j2_zero = GravityModel::J2 {
        mu_m3_s2: wgs84::GM_M3_S2,
        j2: 0.0,
        radius_m: wgs84::A_M,
    };
    let pm = GravityModel::PointMass {
        mu_m3_s2: wgs84::GM_M3_S2,
    };
    for r in sample_points() {
        let a = accel(&j2_zero, &r);
        let b = accel(&pm, &r);
        assert!((a - b).norm() <= 1e-15 * b.norm(), "at {r:?}");
        assert_eq!(potential(&j2_zero, &r), potential(&pm, &r));
    }
}

#[test]
fn val_j2_surface_gravity_is_the_known_magnitude() {
    // Gravitation (no centrifugal term) of the J2 field: GM/a² (1 + 3/2 J2) at the equator,
    // GM/b² (1 − 3 J2 (a/b)²) at the pole (the zonal expansion's exact values there).
    let model = GravityModel::wgs84_j2();
    let g_eq = accel(&model, &Vector3::new(wgs84::A_M, 0.0, 0.0)).norm();
    let expect_eq = wgs84::GM_M3_S2 / wgs84::A_M.powi(2) * (1.0 + 1.5 * wgs84::J2_EGM2008);
    assert!((g_eq - expect_eq).abs() < 1e-12);
    let g_pole = accel(&model, &Vector3::new(0.0, 0.0, wgs84::B_M)).norm();
    let ab2 = (wgs84::A_M / wgs84::B_M).powi(2);
    let expect_pole = wgs84::GM_M3_S2 / wgs84::B_M.powi(2) * (1.0 - 3.0 * wgs84::J2_EGM2008 * ab2);
    assert!((g_pole - expect_pole).abs() < 1e-12);
    // And both near the textbook 9.81 m/s² (equator 9.814, pole 9.832 without rotation).
    assert!((g_eq - 9.814).abs() < 2e-3 && (g_pole - 9.832).abs() < 2e-3);
}
