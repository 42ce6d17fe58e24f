//! Criterion benches of the environment models: the per-step cost the integrator pays.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use lv_core::environment::{AtmosphereModel, GravityModel};
use lv_core::frames::{ecef_to_geodetic, geodetic_to_ecef, Geodetic, Vector3};

fn environment(c: &mut Criterion) {
    let atm = AtmosphereModel::UsStandard1976;
    // Build the upper-atmosphere table once, outside the measurement.
    atm.state_at(500_000.0).unwrap();
    c.bench_function("us1976 at 30 km", |b| {
        b.iter(|| atm.state_at(black_box(30_000.0)).unwrap())
    });
    c.bench_function("us1976 at 400 km", |b| {
        b.iter(|| atm.state_at(black_box(400_000.0)).unwrap())
    });
    let g = GravityModel::wgs84_j2();
    let r = Vector3::new(-2_500_000.0, -4_500_000.0, 3_600_000.0);
    let down = -r.normalize();
    c.bench_function("j2 gravity", |b| {
        b.iter(|| g.acceleration_ecef(black_box(&r), &down).unwrap())
    });
    let p = geodetic_to_ecef(&Geodetic::from_degrees(34.6, -120.6, 741_300.0));
    c.bench_function("ecef to geodetic", |b| {
        b.iter(|| ecef_to_geodetic(black_box(&p)))
    });
}

criterion_group!(benches, environment);
criterion_main!(benches);
