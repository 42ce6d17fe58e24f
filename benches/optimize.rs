//! Criterion benches of whole optimizations (`lvs optimize`, 3DOF flights): the Delta III
//! benchmark (42 free nodes) and Minotaur-I's maximum payload (16 free fields), each from its
//! file's start. The flights, iterations and optimum of each are printed once.

use criterion::{criterion_group, criterion_main, Criterion};
use lv_core::dynamics::Dof;
use lv_core::mission::MissionDocument;
use lv_sens::optimize::{optimize, problem_of};
use std::path::Path;
use std::time::Duration;

fn optimizations(c: &mut Criterion) {
    let mut g = c.benchmark_group("optimize");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(60));
    for (name, file) in [
        ("delta3_gto_3dof", "missions/benchmarks/delta3_gto.toml"),
        (
            "minotaur1_max_payload_3dof",
            "missions/minotaur1_sso_max_payload.toml",
        ),
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        let doc = MissionDocument::from_file(&path).unwrap();
        let problem = problem_of(&doc, None).unwrap();
        let r = optimize(&doc, &problem, Dof::Three).unwrap();
        eprintln!(
            "{name}: {} ({} flights, {} iterations, {:.1} s), {} = {:?}",
            r.outcome.name(),
            r.flights,
            r.iterations,
            r.wall_time_s,
            problem.objective.quantity(),
            r.point.objective
        );
        g.bench_function(name, |b| {
            b.iter(|| optimize(&doc, &problem, Dof::Three).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, optimizations);
criterion_main!(benches);
