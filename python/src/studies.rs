//! Studies run in parallel in Rust with the GIL released: one-at-a-time sweeps and Monte
//! Carlo as the CLI's CSV text (the same rows, from the same functions, as `sweep.csv` and
//! `mc.csv`), and `evaluate`, a batch of cases given as an array of parameter changes.

use crate::errors::{lvs_error, mission_error};
use crate::mission::{parse_dof, Mission};
use lv_core::params::Parameter;
use lv_sens::cases::{linspace, oat_cases, Case, CaseSource};
use lv_sens::record::{insertion_columns, mc_columns, mc_row, sweep_columns, sweep_row};
use lv_sens::record::{CaseRecord, InsertionRecord};
use lv_sens::table::header_line;
use lv_sens::{run_cases, run_cases_against_nominal, ExecutorOptions, Hooks, MonteCarlo, OpenLoop};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use serde::Serialize;

/// The bodies whose falls each case flies: every droppable body of `mission` when
/// `impacts`, none otherwise.
fn study_bodies(mission: &Mission, impacts: bool) -> PyResult<Vec<String>> {
    if !impacts {
        return Ok(Vec::new());
    }
    let m = mission.doc.build().map_err(crate::errors::from_mission)?;
    Ok(lv_core::impact::droppable_bodies(&m))
}

/// The executor's settings: the model of `dof`, `threads` workers (0: one per core).
fn executor_options(dof: u8, threads: usize) -> PyResult<ExecutorOptions> {
    Ok(ExecutorOptions {
        dof: parse_dof(dof)?,
        threads,
    })
}

/// `name` as a parameter of `mission` (a named one or a key path to a numeric field);
/// otherwise bad input naming it.
fn checked_parameter(mission: &Mission, name: &str) -> PyResult<Parameter> {
    let bad =
        |e: &dyn std::fmt::Display| mission_error(&mission.doc.source_name, name, &e.to_string());
    let p = Parameter::parse(name).map_err(|e| bad(&e))?;
    p.nominal(&mission.doc.value).map_err(|e| bad(&e))?;
    Ok(p)
}

/// How a study's cases run: the executor's settings, and the bodies whose falls are flown.
struct Runs {
    options: ExecutorOptions,
    bodies: Vec<String>,
}

/// Runs `source`'s cases `first..` as `runs` says, and returns `header` (when given) and one
/// line per case made by `row` from the record and the nominal's insertion (case 0's, flown
/// here when `first` > 0).
fn run_to_text<S: CaseSource, T: Serialize>(
    py: Python<'_>,
    mission: &Mission,
    source: &S,
    first: usize,
    runs: Runs,
    header: Option<Vec<String>>,
    row: impl Fn(&CaseRecord, Option<&InsertionRecord>) -> T + Send + Sync,
) -> PyResult<String> {
    let doc = &mission.doc;
    py.allow_threads(|| {
        let mut text = lv_sens::table::writer(Vec::new());
        if let Some(columns) = header {
            text.write_record(&columns).map_err(lvs_error)?;
        }
        let hooks = Hooks::default();
        run_cases_against_nominal(
            doc,
            source,
            first,
            runs.options,
            &OpenLoop {
                impacts: runs.bodies,
            },
            hooks,
            |r, nominal| Ok(text.serialize(row(r, nominal))?),
        )
        .map_err(lvs_error)?;
        let bytes = text.into_inner().map_err(|e| lvs_error(e.into_error()))?;
        Ok(String::from_utf8(bytes).expect("CSV cells are UTF-8"))
    })
}

/// `sweep.csv` of a one-at-a-time sweep of `param` (a name from `Mission.params()` or a
/// key path) over `deltas` (changes from nominal in its unit; default: the mission's range
/// for a named parameter), the nominal first; with `impacts`, each case's dropped bodies
/// flown to the ground (the `impact_<body>_*` columns).
#[pyfunction]
#[pyo3(signature = (mission, param, deltas = None, dof = 6, threads = 0, impacts = false))]
pub fn sweep_csv(
    py: Python<'_>,
    mission: &Mission,
    param: &str,
    deltas: Option<Vec<f64>>,
    dof: u8,
    threads: usize,
    impacts: bool,
) -> PyResult<String> {
    let options = executor_options(dof, threads)?;
    let source = &mission.doc.source_name;
    let p = checked_parameter(mission, param)?;
    let in_set = || -> PyResult<Option<(f64, f64, usize)>> {
        let m = mission.doc.build().map_err(crate::errors::from_mission)?;
        Ok(m.sensitivity
            .iter()
            .find(|r| r.param == p)
            .map(|r| (r.from, r.to, r.steps)))
    };
    let deltas = match (deltas, &p) {
        (Some(d), _) => d,
        (None, _) => match (in_set()?, &p) {
            (Some((from, to, steps)), _) => linspace(from, to, steps),
            (None, Parameter::Named(n)) => {
                let (from, to) = n.paper_range();
                linspace(from, to, n.default_steps())
            }
            (None, Parameter::Path(k)) => {
                return Err(mission_error(
                    source,
                    param,
                    &format!("{k} has no default range: give deltas"),
                ))
            }
        },
    };
    if let Some(bad) = deltas.iter().find(|d| !d.is_finite()) {
        return Err(mission_error(
            source,
            "deltas",
            &format!("{bad} is not a finite change"),
        ));
    }
    let cases = oat_cases(&[(p, deltas)]);
    let bodies = study_bodies(mission, impacts)?;
    let n_bodies = bodies.len();
    let columns = sweep_columns(&bodies);
    run_to_text(
        py,
        mission,
        &cases,
        0,
        Runs { options, bodies },
        Some(columns),
        move |r, nominal| sweep_row(r, nominal, n_bodies),
    )
}

/// `mc.csv` rows of samples `first..end` (0 is the nominal; `end` default: samples + 1)
/// of a Monte Carlo of `samples` samples drawn with `seed` from the mission's
/// `[dispersions]`; with the header line when `header`. Sample i depends on (seed, i)
/// alone, so chunks put end to end are the whole file. With `impacts`, each sample's
/// dropped bodies are flown to the ground (the `impact_<body>_*` columns).
#[pyfunction]
#[pyo3(signature = (mission, samples, seed, first = 0, end = None, header = true, dof = 6, threads = 0, impacts = false))]
#[allow(clippy::too_many_arguments)]
pub fn monte_carlo_csv(
    py: Python<'_>,
    mission: &Mission,
    samples: usize,
    seed: u64,
    first: usize,
    end: Option<usize>,
    header: bool,
    dof: u8,
    threads: usize,
    impacts: bool,
) -> PyResult<String> {
    let options = executor_options(dof, threads)?;
    let source = &mission.doc.source_name;
    let m = mission.doc.build().map_err(crate::errors::from_mission)?;
    if m.dispersions.is_empty() {
        return Err(mission_error(
            source,
            "dispersions",
            "the mission has no [dispersions] table to draw from",
        ));
    }
    if samples == 0 {
        return Err(mission_error(source, "samples", "must be at least 1"));
    }
    let end = end.unwrap_or(samples + 1);
    if !(first <= end && end <= samples + 1) {
        return Err(mission_error(
            source,
            "first, end",
            &format!("need 0 <= first <= end <= samples + 1, got {first}, {end}"),
        ));
    }
    // Cases first..end of the study are cases first.. of one with end - 1 samples.
    let study = MonteCarlo {
        dispersions: m.dispersions.clone(),
        seed,
        samples: end.saturating_sub(1),
    };
    let bodies = study_bodies(mission, impacts)?;
    let n_bodies = bodies.len();
    let columns = mc_columns(&study.dispersions, &bodies);
    if end == 0 {
        return Ok(if header {
            header_line(&columns) + "\n"
        } else {
            String::new()
        });
    }
    let n_params = study.dispersions.len();
    run_to_text(
        py,
        mission,
        &study,
        first,
        Runs { options, bodies },
        header.then_some(columns),
        move |r, nominal| mc_row(r, nominal, n_params, n_bodies),
    )
}

/// Runs one case per row of `changes` (n × len(names): each name's change from nominal,
/// in its unit, as in a sweep) in parallel, and returns the insertion quantities
/// (n × 10, in `INSERTION_COLUMNS` order, NaN where a case did not reach insertion) and
/// each case's status.
#[pyfunction]
#[pyo3(signature = (mission, names, changes, dof = 6, threads = 0))]
pub fn evaluate<'py>(
    py: Python<'py>,
    mission: &Mission,
    names: Vec<String>,
    changes: PyReadonlyArray2<'py, f64>,
    dof: u8,
    threads: usize,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Vec<String>)> {
    let options = executor_options(dof, threads)?;
    let source = &mission.doc.source_name;
    let params = names
        .iter()
        .map(|n| checked_parameter(mission, n))
        .collect::<PyResult<Vec<_>>>()?;
    let x = changes.as_array();
    if x.ncols() != params.len() {
        return Err(mission_error(
            source,
            "changes",
            &format!("has {} columns for {} names", x.ncols(), params.len()),
        ));
    }
    let cases: Vec<Case> = x
        .rows()
        .into_iter()
        .enumerate()
        .map(|(i, row)| Case {
            index: i,
            label: "sample".into(),
            changes: params.iter().cloned().zip(row.iter().copied()).collect(),
        })
        .collect();
    let n = cases.len();
    let doc = &mission.doc;
    let (values, status) = py
        .allow_threads(|| {
            let columns = insertion_columns().len();
            let mut values = Array2::<f64>::from_elem((n, columns), f64::NAN);
            let mut status = Vec::with_capacity(n);
            run_cases(doc, &cases, 0, options, Hooks::default(), |r| {
                if let Some(i) = &r.insertion {
                    for (j, v) in i.values().into_iter().enumerate() {
                        values[(r.index, j)] = v;
                    }
                }
                status.push(r.status.to_string());
                Ok(())
            })
            .map(|()| (values, status))
            .map_err(|e| e.to_string())
        })
        .map_err(lvs_error)?;
    Ok((values.into_pyarray(py), status))
}
