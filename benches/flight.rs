//! Criterion benches of whole flights: the nominal Minotaur-I mission, 6DOF and 3DOF, and
//! OpenTsiolkovsky's sample mission (missions/bench/one_stage_1000s.toml, 3DOF) at its own
//! 0.5 s step and at 0.01 s (issue 17's per-evaluation comparison); and the sample
//! mission's `trajectory.csv` written to memory (its 1001 rows: the row quantities, the
//! impact point of each, the text). Each mission is built outside the measurement.

use criterion::{criterion_group, criterion_main, Criterion};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::mission::{Mission, MissionDocument};
use lv_core::params::KeyPath;
use std::path::Path;

fn one_stage(step_s: f64) -> Mission {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("missions/bench/one_stage_1000s.toml");
    let mut doc = MissionDocument::from_file(&path).unwrap();
    for key in [
        "integrator.step_s",
        "integrator.step_3dof_s",
        "integrator.coast_step_s",
    ] {
        doc.set_value(&KeyPath::parse(key).unwrap(), step_s)
            .unwrap();
    }
    doc.build().unwrap()
}

fn flights(c: &mut Criterion) {
    let m = Mission::default_mission().unwrap();
    let mut g = c.benchmark_group("flight");
    g.sample_size(10);
    g.bench_function("nominal_6dof", |b| {
        b.iter(|| fly(&m, FlightOptions { dof: Dof::Six }))
    });
    g.bench_function("nominal_3dof", |b| {
        b.iter(|| fly(&m, FlightOptions { dof: Dof::Three }))
    });
    for (name, step_s) in [
        ("one_stage_3dof_step_0.5s", 0.5),
        ("one_stage_3dof_step_0.01s", 0.01),
    ] {
        let m = one_stage(step_s);
        g.bench_function(name, |b| {
            b.iter(|| fly(&m, FlightOptions { dof: Dof::Three }))
        });
    }
    let flight = fly(&one_stage(0.5), FlightOptions { dof: Dof::Three });
    let mut csv = Vec::with_capacity(1 << 20);
    g.bench_function("one_stage_3dof_trajectory_csv", |b| {
        b.iter(|| {
            csv.clear();
            lv_sens::flight_output::write_trajectory(&mut csv, &flight).unwrap();
            csv.len()
        })
    });
    g.finish();
}

criterion_group!(benches, flights);
criterion_main!(benches);
