//! Fuzzing that flies: mutants of every shipped mission (the Minotaur-I and the NESC check
//! cases) with sections dropped or repeated, stages repeated up to twelve, arrays emptied,
//! values scaled by 1e±3 or made NaN, infinite, zero, negative or extreme, and the output
//! and step settings pushed to extremes. Every mutant either fails to build with a key path
//! and a reason (`lvs` exit code 2) or flies, in 3DOF and 6DOF, to one of the documented
//! statuses (exit code 0, or 3 for `impact` and `diverged`, which carry a reason) within a
//! step budget, with a bounded number of finite rows. Never a panic, never a hang.
//!
//! Each flight gets `integrator.max_steps = 20000` after mutation: the budget that keeps
//! the run short (a whole Minotaur flight takes about 10,000 steps) and exercises the limit
//! itself. Two threads run 4,000 cases each; the test prints what the mutants came to.

use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions, FlightStatus};
use lv_core::mission::{FileSource, MissionDocument, DEFAULT_MISSION_TOML};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;
use toml::Value;

/// Steps each mutant flight may take.
const STEP_BUDGET: i64 = 20_000;
/// Cases per thread (two threads).
const CASES_PER_THREAD: u32 = 4_000;

/// Values that break arithmetic.
const NASTY: &[f64] = &[
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -1.0,
    1e300,
    1e-300,
    -1e-9,
];

#[derive(Debug, Clone)]
enum Mutation {
    /// Remove the key (table, array or value) number `0` of the document's keys.
    Drop(usize),
    /// Append a copy of entry `1` of array-of-tables number `0`.
    Repeat(usize, usize),
    /// Repeat the last stage until the vehicle has `0` stages, each igniting after the
    /// burnout of the one below.
    Stages(usize),
    /// Empty array number `0`.
    Empty(usize),
    /// Scale number `0` of the numeric values by 10^`1`.
    Scale(usize, i32),
    /// Replace number `0` of the numeric values by `NASTY[1]`.
    Nasty(usize, usize),
    /// An extreme output interval or step: setting `0`, value 10^`1`.
    Setting(usize, i32),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let n = 10_000usize;
    // Weighted towards the mutations that leave a mission that builds, so that most
    // mutants fly; the rest exercise the checks.
    prop_oneof![
        1 => (0..n).prop_map(Mutation::Drop),
        2 => (0..n, 0..n).prop_map(|(a, b)| Mutation::Repeat(a, b)),
        2 => (5..=12usize).prop_map(Mutation::Stages),
        1 => (0..n).prop_map(Mutation::Empty),
        4 => (0..n, -3..=3i32).prop_map(|(a, k)| Mutation::Scale(a, k)),
        1 => (0..n, 0..NASTY.len()).prop_map(|(a, b)| Mutation::Nasty(a, b)),
        2 => (0..6usize, prop_oneof![-8..=4i32, -320..=320i32]).prop_map(|(a, k)| Mutation::Setting(a, k)),
    ]
}

/// A path into the document: keys and array indices.
type Path_ = Vec<Step>;
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn walk(v: &Value, path: &mut Path_, visit: &mut dyn FnMut(&Path_, &Value)) {
    visit(path, v);
    match v {
        Value::Table(t) => {
            for (k, c) in t {
                path.push(Step::Key(k.clone()));
                walk(c, path, visit);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                path.push(Step::Index(i));
                walk(c, path, visit);
                path.pop();
            }
        }
        _ => {}
    }
}

/// The paths of the values for which `keep` holds.
fn paths(v: &Value, keep: impl Fn(&Path_, &Value) -> bool) -> Vec<Path_> {
    let mut out = Vec::new();
    walk(v, &mut Vec::new(), &mut |p, v| {
        if !p.is_empty() && keep(p, v) {
            out.push(p.clone());
        }
    });
    out
}

fn get_mut<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    path.iter().try_fold(v, |v, s| match s {
        Step::Key(k) => v.get_mut(k.as_str()),
        Step::Index(i) => v.get_mut(*i),
    })
}

fn pick(list: &[Path_], i: usize) -> Option<&Path_> {
    (!list.is_empty()).then(|| &list[i % list.len()])
}

fn set_setting(doc: &mut Value, table: &str, key: &str, value: Value) {
    if let Some(root) = doc.as_table_mut() {
        let t = root
            .entry(table)
            .or_insert_with(|| Value::Table(toml::Table::new()));
        if let Some(t) = t.as_table_mut() {
            t.insert(key.into(), value);
        }
    }
}

fn apply(doc: &mut Value, m: &Mutation) {
    match *m {
        Mutation::Drop(i) => {
            if let Some(p) = pick(&paths(doc, |_, _| true), i).cloned() {
                let (last, parent) = p.split_last().unwrap();
                match (get_mut(doc, parent), last) {
                    (Some(Value::Table(t)), Step::Key(k)) => {
                        t.remove(k);
                    }
                    (Some(Value::Array(a)), Step::Index(j)) => {
                        a.remove(*j);
                    }
                    _ => {}
                }
            }
        }
        Mutation::Repeat(i, j) => {
            let arrays = paths(doc, |_, v| {
                v.as_array()
                    .is_some_and(|a| a.first().is_some_and(Value::is_table))
            });
            if let Some(p) = pick(&arrays, i).cloned() {
                if let Some(Value::Array(a)) = get_mut(doc, &p) {
                    let copy = a[j % a.len()].clone();
                    a.push(copy);
                }
            }
        }
        Mutation::Stages(n) => {
            let Some(Value::Array(stages)) = get_mut(
                doc,
                &[Step::Key("vehicle".into()), Step::Key("stage".into())],
            ) else {
                return;
            };
            let Some(last) = stages.last().cloned() else {
                return;
            };
            let first_new = stages.len() + 1;
            while stages.len() < n {
                stages.push(last.clone());
            }
            let mut ignitions = Vec::new();
            for k in first_new..=n {
                let mut ig = toml::Table::new();
                ig.insert("stage".into(), Value::Integer(k as i64));
                ig.insert("trigger".into(), Value::String("after_burnout".into()));
                ig.insert("burnout_delay_s".into(), Value::Float(1.0));
                ignitions.push(Value::Table(ig));
            }
            if let Some(root) = doc.as_table_mut() {
                let flight = root
                    .entry("flight")
                    .or_insert_with(|| Value::Table(toml::Table::new()));
                if let Some(f) = flight.as_table_mut() {
                    let list = f
                        .entry("ignition")
                        .or_insert_with(|| Value::Array(Vec::new()));
                    if let Some(a) = list.as_array_mut() {
                        a.extend(ignitions);
                    }
                }
            }
        }
        Mutation::Empty(i) => {
            if let Some(p) = pick(&paths(doc, |_, v| v.is_array()), i).cloned() {
                *get_mut(doc, &p).unwrap() = Value::Array(Vec::new());
            }
        }
        Mutation::Scale(i, k) => {
            let numbers = paths(doc, |_, v| v.is_float() || v.is_integer());
            if let Some(p) = pick(&numbers, i).cloned() {
                let v = get_mut(doc, &p).unwrap();
                let x = v.as_float().or(v.as_integer().map(|n| n as f64)).unwrap();
                *v = Value::Float(x * 10f64.powi(k));
            }
        }
        Mutation::Nasty(i, j) => {
            let numbers = paths(doc, |_, v| v.is_float() || v.is_integer());
            if let Some(p) = pick(&numbers, i).cloned() {
                *get_mut(doc, &p).unwrap() = Value::Float(NASTY[j]);
            }
        }
        Mutation::Setting(i, k) => {
            let v = Value::Float(10f64.powi(k));
            let (table, key) = [
                ("output", "interval_s"),
                ("integrator", "step_s"),
                ("integrator", "coast_step_s"),
                ("integrator", "step_3dof_s"),
                ("integrator", "max_time_s"),
                ("integrator", "relative_tolerance"),
            ][i];
            set_setting(doc, table, key, v);
            if k % 2 == 0 {
                set_setting(
                    doc,
                    "integrator",
                    "method",
                    Value::String("adaptive".into()),
                );
            }
        }
    }
}

/// The shipped missions: name, text, where their tables are.
fn bases() -> Vec<(String, String, FileSource)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions");
    let mut out = vec![(
        "minotaur1_sso".to_string(),
        DEFAULT_MISSION_TOML.to_string(),
        FileSource::Embedded,
    )];
    for name in ["atmos_01", "atmos_02", "atmos_17"] {
        let text = std::fs::read_to_string(dir.join(format!("nesc/{name}.toml"))).unwrap();
        out.push((name.into(), text, FileSource::Directory(dir.join("nesc"))));
    }
    out
}

/// What the mutants came to, by outcome.
type Tally = BTreeMap<String, usize>;

fn fly_mutant(
    base: &(String, String, FileSource),
    mutations: &[Mutation],
    tally: &Mutex<Tally>,
) -> Result<(), TestCaseError> {
    let (name, text, files) = base;
    let mut doc: Value = toml::from_str(text).unwrap();
    for m in mutations {
        apply(&mut doc, m);
    }
    set_setting(
        &mut doc,
        "integrator",
        "max_steps",
        Value::Integer(STEP_BUDGET),
    );
    // Some mutants are not TOML any more (NaN keys are fine, but a dropped table header
    // can leave nothing): those are the loader's text errors.
    let count = |outcome: String| *tally.lock().unwrap().entry(outcome).or_default() += 1;
    count("mutants".into());
    let Ok(mutant) = toml::to_string(&doc) else {
        count("not writable as TOML".into());
        return Ok(());
    };
    let document = match MissionDocument::from_toml_str(&mutant, "fuzz.toml", files.clone()) {
        Ok(d) => d,
        Err(e) => {
            prop_assert!(!e.reason.is_empty(), "{name}: {e}");
            count("not TOML (exit 2)".into());
            return Ok(());
        }
    };
    let mission = match document.build() {
        Ok(m) => m,
        Err(e) => {
            prop_assert!(
                !e.key_path.is_empty() && !e.reason.is_empty(),
                "{name}: {e}"
            );
            prop_assert!(e.to_string().starts_with("fuzz.toml: "));
            count("bad input (exit 2)".into());
            return Ok(());
        }
    };
    for dof in [Dof::Three, Dof::Six] {
        let f = fly(&mission, FlightOptions { dof });
        if let FlightStatus::Diverged { reason } = &f.status {
            prop_assert!(!reason.is_empty());
        }
        let code = if f.status.ended_as_planned() { 0 } else { 3 };
        count(format!("flown: {} (exit {code})", f.status.name()));
        prop_assert!(!f.rows.is_empty(), "{name} {dof:?}: no rows");
        let bound = lv_core::mission::MAX_OUTPUT_ROWS as usize + 2 * f.events.len() + 2;
        prop_assert!(
            f.rows.len() <= bound,
            "{name} {dof:?}: {} rows",
            f.rows.len()
        );
        for r in &f.rows {
            prop_assert!(
                r.t_s.is_finite() && r.t_s >= 0.0,
                "{name} {dof:?}: t = {}",
                r.t_s
            );
            prop_assert!(r.state.r_ecef.iter().all(|v| v.is_finite()));
            prop_assert!(r.diagnostics.mass.mass_kg.is_finite());
        }
    }
    Ok(())
}

#[test]
fn mutants_of_every_shipped_mission_fly_to_a_documented_outcome() {
    let bases = bases();
    let tally = Mutex::new(Tally::new());
    let n_bases = bases.len();
    std::thread::scope(|s| {
        for seed in 0..2u8 {
            let (bases, tally) = (&bases, &tally);
            s.spawn(move || {
                let strategy = (0..n_bases, proptest::collection::vec(mutation(), 1..3));
                let config = Config {
                    cases: CASES_PER_THREAD,
                    failure_persistence: None,
                    ..Config::default()
                };
                let rng = proptest::test_runner::TestRng::from_seed(
                    proptest::test_runner::RngAlgorithm::ChaCha,
                    &[seed; 32],
                );
                let mut runner = TestRunner::new_with_rng(config, rng);
                runner
                    .run(&strategy, |(b, mutations): (usize, Vec<Mutation>)| {
                        fly_mutant(&bases[b], &mutations, tally)
                    })
                    .unwrap();
            });
        }
    });
    let tally = tally.into_inner().unwrap();
    let total = tally["mutants"];
    println!("{total} mutants (each one that builds flown in 3DOF and 6DOF):");
    for (outcome, n) in &tally {
        println!("  {n:>6}  {outcome}");
    }
    assert!(total >= 2_000, "{total} mutants");
    let flown: usize = tally
        .iter()
        .filter(|(k, _)| k.starts_with("flown"))
        .map(|(_, n)| n)
        .sum();
    assert!(
        flown >= 2 * 2_000,
        "{flown} flights: fewer than 2,000 mutants flown"
    );
    // Most mutants build: the structured mutations keep the file's shape.
    assert!(flown / 2 > total / 4, "{flown} flights of {total} mutants");
}
