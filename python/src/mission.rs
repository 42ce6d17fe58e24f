//! `Mission`: a mission document (file, embedded default or text), its named parameters,
//! changed copies, and one flight.

use crate::errors::{from_mission, lvs_error, mission_error};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, FlightOptions};
use lv_core::mission::{FileSource, MissionDocument};
use lv_core::params::Parameter;
use lv_sens::flight_output::{
    falls, fin_numbers, summary_json, trajectory_numbers, FIN_NUMBERS, TRAJECTORY_NUMBERS,
};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// A mission: the document as read (or changed by `with_params`), checked when made.
#[pyclass(module = "lvs._lvs", frozen)]
#[derive(Clone)]
pub struct Mission {
    /// The document.
    pub doc: MissionDocument,
    /// The mission's `name`.
    name: String,
}

/// One flight's data: the summary record as JSON text (`summary.json`'s), then the
/// trajectory: t_s (s), phase, stage and the numeric columns from `lat_deg` on.
type FlightData<'py> = (
    String,
    Bound<'py, PyArray1<f64>>,
    Vec<String>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray2<f64>>,
);

/// The model of `dof` (3 or 6).
pub fn parse_dof(dof: u8) -> PyResult<Dof> {
    Dof::from_count(dof).map_err(|reason| mission_error("<call>", "dof", &reason))
}

impl Mission {
    /// Checks `doc` (builds it once) and keeps it.
    pub fn checked(doc: MissionDocument) -> PyResult<Self> {
        let built = doc.build().map_err(from_mission)?;
        Ok(Self {
            name: built.name,
            doc,
        })
    }
}

#[pymethods]
impl Mission {
    /// Reads a mission TOML file (its tables are read from beside it).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Self::checked(MissionDocument::from_file(&path).map_err(from_mission)?)
    }

    /// The embedded Minotaur-I reference mission.
    #[staticmethod]
    fn default() -> PyResult<Self> {
        Self::checked(MissionDocument::default_mission().map_err(from_mission)?)
    }

    /// A mission from TOML text; tables are read relative to `base_dir` (default: the
    /// current folder).
    #[staticmethod]
    #[pyo3(signature = (text, source_name = "<text>", base_dir = None))]
    fn from_toml(text: &str, source_name: &str, base_dir: Option<PathBuf>) -> PyResult<Self> {
        let files = FileSource::Directory(base_dir.unwrap_or_default());
        Self::checked(
            MissionDocument::from_toml_str(text, source_name, files).map_err(from_mission)?,
        )
    }

    /// What rebuilds this mission elsewhere (pickling, Dask workers): the TOML text with
    /// every change in place, the source name, and the absolute folder its tables are read
    /// from (`None` for the embedded mission's tables).
    fn state(&self) -> PyResult<(String, String, Option<PathBuf>)> {
        let text = self.doc.to_toml_text(&[], None).map_err(from_mission)?;
        let dir = match &self.doc.files {
            // Absolute, so that a worker started elsewhere finds the tables (on a shared
            // file system).
            FileSource::Directory(d) => Some(absolute_dir(d)),
            FileSource::Embedded => None,
            FileSource::Static(_) => {
                return Err(lvs_error(
                    "a mission with tables compiled into a program cannot be sent elsewhere",
                ))
            }
        };
        Ok((text, self.doc.source_name.clone(), dir))
    }

    /// The mission of a [`Mission::state`].
    #[staticmethod]
    #[pyo3(signature = (text, source_name, tables_dir))]
    fn from_state(text: &str, source_name: &str, tables_dir: Option<PathBuf>) -> PyResult<Self> {
        let files = match tables_dir {
            Some(d) => FileSource::Directory(d),
            None => FileSource::Embedded,
        };
        Self::checked(
            MissionDocument::from_toml_str(text, source_name, files).map_err(from_mission)?,
        )
    }

    /// The mission's name.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// Where the mission came from (a path, `<embedded Minotaur-I>` or `<text>`).
    #[getter]
    fn source_name(&self) -> String {
        self.doc.source_name.clone()
    }

    /// The named sensitivity parameters: (name, key path, nominal value, the field's unit,
    /// unit of a change, default range from, to, points, meaning).
    #[allow(clippy::type_complexity)]
    fn params(
        &self,
    ) -> PyResult<Vec<(String, String, f64, String, String, f64, f64, usize, String)>> {
        let params = self.doc.named_params().map_err(from_mission)?;
        Ok(params
            .into_iter()
            .map(|p| {
                let r = &p.range;
                (
                    r.param.to_string(),
                    p.key_path.to_string(),
                    p.nominal,
                    p.field_unit(),
                    r.param.unit(),
                    r.from,
                    r.to,
                    r.steps,
                    r.param.description().to_string(),
                )
            })
            .collect())
    }

    /// The numeric value of a field by key path (`vehicle.payload.mass_kg`) or of a named
    /// parameter's field (`stage1_isp`), in the field's unit.
    fn value(&self, name: &str) -> PyResult<f64> {
        let p = Parameter::parse(name).map_err(|e| param_error(&self.doc, name, e))?;
        p.nominal(&self.doc.value)
            .map_err(|e| param_error(&self.doc, name, e))
    }

    /// A copy with changes: a named parameter's value is a change from nominal in its unit
    /// (`stage1_isp=-2` is 2 % less Isp), a key path's the field's new value (a number, or
    /// text for a text field such as `flight.ignition[2].trigger`), as `lvs run --set`.
    fn with_params(&self, changes: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut doc = self.doc.clone();
        for (key, value) in changes.iter() {
            let name: String = key.extract()?;
            let param = Parameter::parse(&name).map_err(|e| param_error(&doc, &name, e))?;
            match (&param, value.extract::<f64>()) {
                (Parameter::Named(_), Ok(delta)) => {
                    doc.apply(&param, delta).map_err(from_mission)?;
                }
                (Parameter::Path(path), Ok(v)) => doc.set_value(path, v).map_err(from_mission)?,
                (Parameter::Path(path), Err(_)) => {
                    let text: String = value.extract().map_err(|_| {
                        mission_error(&doc.source_name, &name, "expected a number or a text")
                    })?;
                    doc.set_text(path, &text).map_err(from_mission)?;
                }
                (Parameter::Named(_), Err(_)) => {
                    return Err(mission_error(
                        &doc.source_name,
                        &name,
                        "a named parameter's change must be a number",
                    ))
                }
            }
        }
        Self::checked(doc)
    }

    /// The mission as TOML: the source text with any changed values in place. With
    /// `path`, it is also written there, its table paths made relative to that folder
    /// (and the embedded mission's tables written beside it), so that it flies from there;
    /// the text returned is the one written.
    #[pyo3(signature = (path = None))]
    fn to_toml(&self, path: Option<PathBuf>) -> PyResult<String> {
        use lv_sens::mission_file::{prepare, write_atomically, WriteMissionError};
        let fail = |e: WriteMissionError| match e {
            WriteMissionError::Mission(m) => from_mission(m),
            other => lvs_error(other),
        };
        match path {
            None => self.doc.to_toml_text(&[], None).map_err(from_mission),
            Some(path) => {
                let (moved, _) = prepare(&self.doc, &path).map_err(fail)?;
                let text = moved.to_toml_text(&[], None).map_err(from_mission)?;
                write_atomically(&path, |w| w.write_all(text.as_bytes()))
                    .map_err(|e| lvs_error(format!("cannot write {}: {e}", path.display())))?;
                Ok(text)
            }
        }
    }

    /// Flies the mission (GIL released): see `lvs.Mission.run`.
    #[pyo3(signature = (dof = 6))]
    fn run_data<'py>(&self, py: Python<'py>, dof: u8) -> PyResult<FlightData<'py>> {
        let dof = parse_dof(dof)?;
        let mission = self.doc.build().map_err(from_mission)?;
        let (flight, falls) = py.allow_threads(|| {
            let flight = fly(&mission, FlightOptions { dof });
            let falls = falls(&mission, &flight, lv_core::impact::FallRows::Ends);
            (flight, falls)
        });
        let summary = summary_json(&mission, &flight, &falls, dof).to_string();
        let n = flight.rows.len();
        let t_s: Vec<f64> = flight.rows.iter().map(|r| r.t_s).collect();
        let phase: Vec<String> = flight.rows.iter().map(|r| r.phase.to_string()).collect();
        let stage: Vec<i64> = flight
            .rows
            .iter()
            .map(|r| r.stage.number() as i64)
            .collect();
        let width = TRAJECTORY_NUMBERS + if flight.has_fins { FIN_NUMBERS } else { 0 };
        let mut numbers = Array2::<f64>::zeros((n, width));
        for (k, r) in flight.rows.iter().enumerate() {
            for (j, v) in trajectory_numbers(r, &flight.planet)
                .into_iter()
                .enumerate()
            {
                numbers[(k, j)] = v;
            }
            if flight.has_fins {
                for (j, v) in fin_numbers(r).into_iter().enumerate() {
                    numbers[(k, TRAJECTORY_NUMBERS + j)] = v;
                }
            }
        }
        Ok((
            summary,
            t_s.into_pyarray(py),
            phase,
            stage.into_pyarray(py),
            numbers.into_pyarray(py),
        ))
    }

    fn __repr__(&self) -> String {
        format!("Mission({:?} from {})", self.name, self.doc.source_name)
    }
}

/// `dir` made absolute against the current folder (an empty one is the current folder).
fn absolute_dir(dir: &std::path::Path) -> PathBuf {
    let dir = if dir.as_os_str().is_empty() {
        std::path::Path::new(".")
    } else {
        dir
    };
    std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf())
}

/// A parameter that cannot be read, as bad input naming it.
fn param_error(doc: &MissionDocument, name: &str, e: impl std::fmt::Display) -> PyErr {
    mission_error(&doc.source_name, name, &e.to_string())
}
