//! Criterion benches of one derivative evaluation and its parts (issue 17's per-evaluation
//! budget: 3DOF ≤ 80 ns, 6DOF ≤ 250 ns), at a state of the nominal Minotaur-I flight during
//! the stage-1 burn (t = 40 s: thrust, drag, TVC and autopilot all active); and in 3DOF on
//! the one-stage bench mission (missions/bench/one_stage_1000s.toml, the work of issue 17's
//! RK4 0.01 s comparison) in its burn (t = 60 s) and its ballistic coast (t = 500 s, 88 % of
//! its flight), where a step's end above the air is also benched as the flight evaluates
//! it (`_step_end`: only what the step's checks read).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use lv_core::dynamics::{clock_ignition_s, derivative, Dof, PhaseContext};
use lv_core::flight::{fly, FlightOptions};
use lv_core::guidance::{Guidance, GuidanceMode};
use lv_core::integrate::OdeSystem;
use lv_core::mission::{Mission, MissionDocument};
use lv_core::vehicle::MassProperties;

fn dynamics(c: &mut Criterion) {
    let m = Mission::default_mission().unwrap();
    let flight = fly(&m, FlightOptions { dof: Dof::Six });
    let row = flight
        .rows
        .iter()
        .find(|r| r.t_s >= 40.0)
        .expect("the nominal flies past 40 s");
    let (t_s, x) = (row.t_s, row.state.pack());
    let guidance = Guidance::new(&m);
    let mode = GuidanceMode::GravityTurn;
    let ignition_s = clock_ignition_s(&m);
    let shutdown_s = vec![f64::INFINITY; ignition_s.len()];
    let mut g = c.benchmark_group("derivative");
    for dof in [Dof::Three, Dof::Six] {
        let ctx = PhaseContext::new(
            &m,
            &guidance,
            &mode,
            dof,
            0,
            Some(0),
            true,
            false,
            &ignition_s,
            &shutdown_s,
            &[],
        );
        derivative(&ctx, t_s, &x).unwrap();
        g.bench_function(format!("stage1_burn_{dof}"), |b| {
            b.iter(|| derivative(black_box(&ctx), black_box(t_s), black_box(&x)).unwrap())
        });
        // The integrator's stage evaluation: the rate without the diagnostics.
        g.bench_function(format!("stage1_burn_{dof}_rate"), |b| {
            b.iter(|| black_box(&ctx).rate(black_box(t_s), black_box(&x)).unwrap())
        });
    }
    one_stage(&mut g);
    g.finish();

    let mut g = c.benchmark_group("parts");
    let stage = &m.vehicle.stages[0];
    let propellant_kg = stage.propulsion.solid().unwrap().propellant_mass_kg * 0.5;
    g.bench_function("stage1_mass_properties", |b| {
        b.iter(|| stage.mass_properties(black_box(propellant_kg)))
    });
    let parts: Vec<MassProperties> = m
        .vehicle
        .stages
        .iter()
        .map(|s| s.mass_properties(0.0))
        .collect();
    g.bench_function("combine_4_stages", |b| {
        b.iter(|| MassProperties::combine(black_box(&parts)))
    });
    let aero = stage
        .aero
        .as_ref()
        .and_then(|a| a.table())
        .expect("stage 1 has an aero table");
    let (mach, alpha, beta) = (row.diagnostics.mach, 0.03, -0.01);
    g.bench_function("stage1_aero_lookup", |b| {
        b.iter(|| aero.lookup(black_box(mach), black_box(alpha), black_box(beta)))
    });
    g.finish();
}

/// The one-stage bench mission's 3DOF derivative and rate in its burn and its coast, each
/// at a state of its own flight.
fn one_stage(g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("missions/bench/one_stage_1000s.toml");
    let m = MissionDocument::from_file(&path).unwrap().build().unwrap();
    let flight = fly(&m, FlightOptions { dof: Dof::Three });
    let guidance = Guidance::new(&m);
    let ignition_s = clock_ignition_s(&m);
    let shutdown_s = vec![f64::INFINITY; ignition_s.len()];
    let burn = GuidanceMode::PitchProgram {
        time_s: vec![0.0, 120.0],
        pitch_rad: vec![83f64.to_radians(); 2],
    };
    for (name, t_s, mode, burning) in [
        ("one_stage_burn_3dof", 60.0, burn, true),
        (
            "one_stage_coast_3dof",
            500.0,
            GuidanceMode::GravityTurn,
            false,
        ),
    ] {
        let row = flight.rows.iter().find(|r| r.t_s >= t_s).unwrap();
        let x = row.state.pack();
        let mut ctx = PhaseContext::new(
            &m,
            &guidance,
            &mode,
            Dof::Three,
            0,
            Some(0),
            false,
            false,
            &ignition_s,
            &shutdown_s,
            &[],
        );
        ctx.active_burning = burning;
        // The context is the flight's: the same mass, thrust and air data at the row.
        let (_, d) = derivative(&ctx, row.t_s, &x).unwrap();
        let flown = &row.diagnostics;
        assert_eq!(
            (d.mass.mass_kg, d.thrust_n, d.qbar_pa),
            (flown.mass.mass_kg, flown.thrust_n, flown.qbar_pa)
        );
        g.bench_function(name, |b| {
            b.iter(|| derivative(black_box(&ctx), black_box(row.t_s), black_box(&x)).unwrap())
        });
        g.bench_function(format!("{name}_rate"), |b| {
            b.iter(|| {
                black_box(&ctx)
                    .rate(black_box(row.t_s), black_box(&x))
                    .unwrap()
            })
        });
        // A step's end that only the step's checks read (above the air in the coast).
        let checks_only = PhaseContext {
            row_quantities: false,
            ..ctx.clone()
        };
        if !derivative(&checks_only, row.t_s, &x).unwrap().1.row_ready {
            g.bench_function(format!("{name}_step_end"), |b| {
                b.iter(|| {
                    derivative(black_box(&checks_only), black_box(row.t_s), black_box(&x)).unwrap()
                })
            });
        }
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
