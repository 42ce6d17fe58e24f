//! Criterion bench of a whole targeting run: `lvs target`'s default problem on the
//! Minotaur-I mission from the detuned start of tests/fixtures/minotaur1_detuned_start.txt
//! (6DOF flights; the number of flights is printed once).

use criterion::{criterion_group, criterion_main, Criterion};
use lv_core::dynamics::Dof;
use lv_core::mission::MissionDocument;
use lv_core::params::KeyPath;
use lv_sens::problem::{Overrides, TargetingProblem};

fn detuned() -> MissionDocument {
    let mut doc = MissionDocument::default_mission().unwrap();
    let sets = include_str!("../tests/fixtures/minotaur1_detuned_start.txt");
    for line in sets.lines().filter(|l| !l.is_empty()) {
        let (path, v) = line.split_once('=').unwrap();
        doc.set_value(&KeyPath::parse(path).unwrap(), v.parse().unwrap())
            .unwrap();
    }
    doc
}

fn targeting(c: &mut Criterion) {
    let doc = detuned();
    let problem = TargetingProblem::from_document(&doc, &Overrides::default(), Dof::Six).unwrap();
    let flights = problem.solve(&doc).unwrap().solution.evaluations;
    eprintln!("targeting from the detuned start: {flights} flights");
    let mut g = c.benchmark_group("targeting");
    g.sample_size(10);
    g.bench_function("minotaur_detuned_6dof", |b| {
        b.iter(|| problem.solve(&doc).unwrap())
    });
    g.finish();
}

criterion_group!(benches, targeting);
criterion_main!(benches);
