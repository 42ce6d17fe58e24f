//! Running cases in parallel, deterministically: each case depends only on the nominal
//! document and its own changes, and records reach the sink in case order, so the output
//! is the same bytes whatever the thread count. No trajectory is kept beyond its case.

use crate::cases::{Case, CaseSource};
use crate::record::CaseRecord;
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions};
use lv_core::mission::MissionDocument;
use std::collections::BTreeMap;
use std::io;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// How to run.
#[derive(Debug, Clone, Copy)]
pub struct ExecutorOptions {
    /// Model.
    pub dof: Dof,
    /// Worker threads (0: one per core).
    pub threads: usize,
}

/// A hook that sees each flown case with its flight.
pub type FlightHook<'a> = dyn Fn(&Case, &Flight) -> io::Result<()> + Sync + 'a;

/// What the caller wants to hear about while cases run (on the worker threads).
#[derive(Default, Clone, Copy)]
pub struct Hooks<'a> {
    /// Called with each flown case and its flight, e.g. to write its trajectory; an error
    /// stops the run.
    pub on_flight: Option<&'a FlightHook<'a>>,
    /// Called once per finished case (in completion order, not case order), e.g. for a
    /// progress bar.
    pub on_case_done: Option<&'a (dyn Fn() + Sync)>,
}

/// Errors of the executor itself (a case that fails is a record, never an error).
#[derive(Debug, thiserror::Error)]
pub enum ExecutorError {
    /// The thread pool could not be made.
    #[error("cannot start {threads} worker threads: {source}")]
    Pool {
        /// Requested threads.
        threads: usize,
        /// Why.
        source: rayon::ThreadPoolBuildError,
    },
    /// The `on_flight` hook failed.
    #[error("case {case}: {source}")]
    Hook {
        /// Case number.
        case: usize,
        /// Why.
        source: io::Error,
    },
    /// The sink failed to take a record.
    #[error("writing case {case}: {source}")]
    Sink {
        /// Case number.
        case: usize,
        /// Why.
        source: io::Error,
    },
}

/// Runs one case: apply its changes to a copy of the document, build, fly.
pub fn run_case(doc: &MissionDocument, case: &Case, dof: Dof) -> CaseRecord {
    fly_case(doc, case, dof).0
}

/// Runs one case, returning the flight too when there was one.
fn fly_case(doc: &MissionDocument, case: &Case, dof: Dof) -> (CaseRecord, Option<Flight>) {
    let mut d = doc.clone();
    let deltas: Vec<f64> = case.changes.iter().map(|c| c.1).collect();
    let mut values = Vec::with_capacity(case.changes.len());
    for (p, delta) in &case.changes {
        match d.apply(p, *delta) {
            Ok(v) => values.push(v),
            Err(e) => return (invalid(case, deltas, e.to_string()), None),
        }
    }
    match d.build() {
        Ok(m) => {
            let f = fly(&m, FlightOptions { dof });
            let record = CaseRecord::from_flight(
                case.index,
                case.label.clone(),
                deltas,
                values,
                &f,
                m.target,
            );
            (record, Some(f))
        }
        Err(e) => (invalid(case, deltas, e.to_string()), None),
    }
}

fn invalid(case: &Case, deltas: Vec<f64>, reason: String) -> CaseRecord {
    CaseRecord {
        index: case.index,
        label: case.label.clone(),
        values: vec![f64::NAN; deltas.len()],
        deltas,
        status: "invalid".into(),
        reason,
        insertion: None,
        target: None,
    }
}

/// Runs cases `first..source.len()` and hands each record to `sink` in case order.
///
/// Every worker takes the next case number from a shared counter and sends its record to
/// this thread, which hands records to `sink` as soon as all earlier ones have arrived: the
/// sink sees case order whatever the thread count, and records are streamed as the cases
/// finish (only records, never trajectories, wait in the reorder buffer).
pub fn run_cases<S: CaseSource + ?Sized>(
    doc: &MissionDocument,
    source: &S,
    first: usize,
    options: ExecutorOptions,
    hooks: Hooks,
    mut sink: impl FnMut(&CaseRecord) -> io::Result<()>,
) -> Result<(), ExecutorError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|source| ExecutorError::Pool {
            threads: options.threads,
            source,
        })?;
    let end = source.len();
    let next = AtomicUsize::new(first);
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel::<(CaseRecord, io::Result<()>)>();
    let mut result = Ok(());
    pool.in_place_scope(|scope| {
        for _ in 0..pool.current_num_threads() {
            let sender = sender.clone();
            let (next, stop) = (&next, &stop);
            scope.spawn(move |_| {
                while !stop.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= end {
                        break;
                    }
                    let case = source.case(i);
                    let (record, flight) = fly_case(doc, &case, options.dof);
                    let hook = match (hooks.on_flight, &flight) {
                        (Some(h), Some(f)) => h(&case, f),
                        _ => Ok(()),
                    };
                    drop(flight);
                    if let Some(done) = hooks.on_case_done {
                        done();
                    }
                    if sender.send((record, hook)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(sender);
        let mut waiting: BTreeMap<usize, (CaseRecord, io::Result<()>)> = BTreeMap::new();
        let mut expected = first;
        'receive: for (record, hook) in receiver.iter() {
            waiting.insert(record.index, (record, hook));
            while let Some((record, hook)) = waiting.remove(&expected) {
                let emitted = hook
                    .map_err(|source| ExecutorError::Hook {
                        case: record.index,
                        source,
                    })
                    .and_then(|()| {
                        sink(&record).map_err(|source| ExecutorError::Sink {
                            case: record.index,
                            source,
                        })
                    });
                if let Err(e) = emitted {
                    result = Err(e);
                    stop.store(true, Ordering::Relaxed);
                    break 'receive;
                }
                expected += 1;
            }
        }
    });
    result
}
