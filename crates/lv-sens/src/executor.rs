//! Running cases in parallel, deterministically: each case depends only on the nominal
//! document and its own changes, and records reach the sink in case order, so the output
//! is the same bytes whatever the thread count. No trajectory is kept beyond its case.

use crate::cases::{Case, CaseSource};
use crate::record::{CaseRecord, InsertionRecord};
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

/// What a study does with each case: fly it open loop ([`OpenLoop`]) or, say, re-target
/// it as well ([`crate::retarget::Retarget`]). Runs on the worker threads.
pub trait CaseRunner: Sync {
    /// The result of one case; its [`CaseRecord`] is the case flown as given.
    type Record: AsRef<CaseRecord> + Send;

    /// Runs `case` on `doc`, returning its record and, when there was one, the flight of
    /// the case as given (for [`Hooks::on_flight`]).
    fn run(&self, doc: &MissionDocument, case: &Case, dof: Dof) -> (Self::Record, Option<Flight>);
}

/// Each case flown once, as given; with `impacts`, the bodies it dropped flown to the
/// ground as well ([`crate::record::BodyImpact::all`]).
#[derive(Debug, Clone, Default)]
pub struct OpenLoop {
    /// The bodies whose falls are flown (`lv_core::impact::droppable_bodies` of the
    /// nominal; empty: none).
    pub impacts: Vec<String>,
}

impl OpenLoop {
    /// Cases flown without their falls.
    pub const NO_FALLS: Self = Self {
        impacts: Vec::new(),
    };
}

impl CaseRunner for OpenLoop {
    type Record = CaseRecord;

    fn run(&self, doc: &MissionDocument, case: &Case, dof: Dof) -> (CaseRecord, Option<Flight>) {
        match case_document(doc, case) {
            Ok((d, values)) => fly_document(&d, case, values, dof, &self.impacts),
            Err(record) => (*record, None),
        }
    }
}

/// Runs one case: apply its changes to a copy of the document, build, fly.
pub fn run_case(doc: &MissionDocument, case: &Case, dof: Dof) -> CaseRecord {
    OpenLoop::NO_FALLS.run(doc, case, dof).0
}

/// The case's document (a copy of `doc` with its changes) and the changed fields' values,
/// or the `invalid` record of a change that cannot be applied.
pub fn case_document(
    doc: &MissionDocument,
    case: &Case,
) -> Result<(MissionDocument, Vec<f64>), Box<CaseRecord>> {
    let mut d = doc.clone();
    let mut values = Vec::with_capacity(case.changes.len());
    for (p, delta) in &case.changes {
        match d.apply(p, *delta) {
            Ok(v) => values.push(v),
            Err(e) => return Err(Box::new(invalid(case, e.to_string()))),
        }
    }
    Ok((d, values))
}

/// Builds and flies a case's document.
fn fly_document(
    d: &MissionDocument,
    case: &Case,
    values: Vec<f64>,
    dof: Dof,
    impacts: &[String],
) -> (CaseRecord, Option<Flight>) {
    match d.build() {
        Ok(m) => {
            let f = fly(&m, FlightOptions { dof });
            let mut record = case_record(case, values, &f, m.target);
            record.impacts = crate::record::BodyImpact::all(&m, &f, impacts);
            (record, Some(f))
        }
        Err(e) => (invalid(case, e.to_string()), None),
    }
}

/// The record of a case flown with `values` in its changed fields.
pub fn case_record(
    case: &Case,
    values: Vec<f64>,
    f: &Flight,
    target: Option<lv_core::mission::Target>,
) -> CaseRecord {
    let deltas = case.changes.iter().map(|c| c.1).collect();
    CaseRecord::from_flight(case.index, case.label.clone(), deltas, values, f, target)
}

/// The record of a case that could not be built: its status is `invalid`.
pub fn invalid(case: &Case, reason: String) -> CaseRecord {
    let deltas: Vec<f64> = case.changes.iter().map(|c| c.1).collect();
    CaseRecord {
        index: case.index,
        label: case.label.clone(),
        values: vec![f64::NAN; deltas.len()],
        deltas,
        status: crate::record::CaseStatus::Invalid,
        reason,
        insertion: None,
        loads: None,
        guidance: None,
        target: None,
        impacts: Vec::new(),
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
    sink: impl FnMut(&CaseRecord) -> io::Result<()>,
) -> Result<(), ExecutorError> {
    run_cases_with(
        doc,
        source,
        first,
        options,
        &OpenLoop::NO_FALLS,
        hooks,
        sink,
    )
}

/// [`run_cases_with`], handing `sink` each record together with the nominal's insertion,
/// which a row's deltas are measured from: case 0's own, or, when the run starts after it
/// (`first` > 0, a resumed study or a chunk), case 0 flown once here first.
pub fn run_cases_against_nominal<S: CaseSource + ?Sized, R: CaseRunner>(
    doc: &MissionDocument,
    source: &S,
    first: usize,
    options: ExecutorOptions,
    runner: &R,
    hooks: Hooks,
    mut sink: impl FnMut(&R::Record, Option<&InsertionRecord>) -> io::Result<()>,
) -> Result<(), ExecutorError> {
    let mut nominal = if first > 0 {
        run_case(doc, &source.case(0), options.dof).insertion
    } else {
        None
    };
    run_cases_with(doc, source, first, options, runner, hooks, |r| {
        let case = r.as_ref();
        if case.index == 0 {
            nominal = case.insertion;
        }
        sink(r, nominal.as_ref())
    })
}

/// [`run_cases`] with each case run by `runner`: the same order, streaming and
/// determinism, whatever a case does (one flight, or a whole targeting run).
pub fn run_cases_with<S: CaseSource + ?Sized, R: CaseRunner>(
    doc: &MissionDocument,
    source: &S,
    first: usize,
    options: ExecutorOptions,
    runner: &R,
    hooks: Hooks,
    mut sink: impl FnMut(&R::Record) -> io::Result<()>,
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
    let (sender, receiver) = mpsc::channel::<(R::Record, io::Result<()>)>();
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
                    let (record, flight) = runner.run(doc, &case, options.dof);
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
        let mut waiting: BTreeMap<usize, (R::Record, io::Result<()>)> = BTreeMap::new();
        let mut expected = first;
        'receive: for (record, hook) in receiver.iter() {
            waiting.insert(record.as_ref().index, (record, hook));
            while let Some((record, hook)) = waiting.remove(&expected) {
                let case = record.as_ref().index;
                let emitted = hook
                    .map_err(|source| ExecutorError::Hook { case, source })
                    .and_then(|()| {
                        sink(&record).map_err(|source| ExecutorError::Sink { case, source })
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
