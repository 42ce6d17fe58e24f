//! Mission files: the TOML document, its serde mirror ([`config`]), and `build()` into
//! validated runtime models ([`Mission`]).
//!
//! A [`MissionDocument`] is the file as a TOML value tree plus where its tables live; sweeps
//! change it with [`MissionDocument::apply`] and build it again, so every perturbed case
//! passes the same checks as the nominal one.

mod build;
pub mod config;
mod write;

pub use crate::model::{
    AutopilotSettings, FairingJettison, FlightPlan, IgnitionRule, InitialState, IntegratorSettings,
    Mission, PhaseStart, Pitchover, StageEvent, SteeringLaw, SteeringPhase, SweepRange, Target,
    VariableMassTerms, MAX_OUTPUT_ROWS, MAX_STEPS_LIMIT, MAX_TIME_LIMIT_S,
};
pub use config::MissionConfig;

use crate::error::MissionError;
use crate::params::{KeyPath, Parameter};
use crate::vehicle::tables::{parse_aero_csv, parse_fin_csv};
use crate::vehicle::AeroGrid;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// The Minotaur-I reference mission of the paper, embedded in the binary as the default.
pub const DEFAULT_MISSION_TOML: &str = include_str!("../../../../missions/minotaur1_sso.toml");
/// Name reported for the embedded mission in messages.
pub const DEFAULT_MISSION_NAME: &str = "<embedded missions/minotaur1_sso.toml>";

/// The data files the embedded mission names, by the relative path it uses.
const EMBEDDED_FILES: &[(&str, &str)] = &[
    (
        "minotaur1/aero_stack1.csv",
        include_str!("../../../../missions/minotaur1/aero_stack1.csv"),
    ),
    (
        "minotaur1/aero_stack2.csv",
        include_str!("../../../../missions/minotaur1/aero_stack2.csv"),
    ),
    (
        "minotaur1/aero_stack3.csv",
        include_str!("../../../../missions/minotaur1/aero_stack3.csv"),
    ),
    (
        "minotaur1/aero_stack4.csv",
        include_str!("../../../../missions/minotaur1/aero_stack4.csv"),
    ),
];

/// Where the tables a mission names by relative path are read from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileSource {
    /// Files beside the mission file.
    Directory(PathBuf),
    /// The files embedded with the default mission.
    Embedded,
    /// Files compiled into a program: (relative path, text).
    Static(&'static [(&'static str, &'static str)]),
}

impl FileSource {
    /// Reads a file named relative to the mission.
    pub fn read(&self, relative: &str) -> Result<String, String> {
        match self {
            Self::Directory(dir) => {
                let path = dir.join(relative);
                std::fs::read_to_string(&path)
                    .map_err(|e| format!("cannot read {}: {e}", path.display()))
            }
            Self::Embedded => Self::Static(EMBEDDED_FILES).read(relative),
            Self::Static(files) => files
                .iter()
                .find(|(name, _)| *name == relative)
                .map(|(_, text)| text.to_string())
                .ok_or_else(|| format!("no embedded file {relative:?}")),
        }
    }
}

/// A mission file as a TOML document, ready to be changed and built.
#[derive(Debug, Clone)]
pub struct MissionDocument {
    /// The file it came from, for messages.
    pub source_name: String,
    /// Where its tables live.
    pub files: FileSource,
    /// The document. It may be changed directly; [`MissionDocument::build`] always builds
    /// what it holds.
    pub value: toml::Value,
    /// The text it was read from and the value parsed from it, shared by clones: for
    /// line/column in errors while `value` is still that value, and for writing the
    /// document back with its comments ([`MissionDocument::to_toml_text`]).
    source: Arc<Source>,
    /// Tables already read (and aerodynamic grids already parsed), by relative path;
    /// shared by clones, so a sweep reads each file once however many cases it builds,
    /// and every case sees the same version of it.
    tables: TableCache,
}

/// A table a relocated document needs written beside it: (its path, its text).
pub type TableToWrite = (PathBuf, Arc<str>);

/// A named parameter of a mission, as listed for the user.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedParamListing {
    /// The parameter and its default range of changes (in the parameter's unit).
    pub range: SweepRange,
    /// The field it changes.
    pub key_path: KeyPath,
    /// That field's value in the mission, in the field's unit.
    pub nominal: f64,
}

impl NamedParamListing {
    /// The unit of the field (not of a change: an Isp's field is in s, its change in %).
    pub fn field_unit(&self) -> String {
        crate::params::field_unit(&self.key_path.to_string()).to_string()
    }
}

/// What the tables of a document and its clones have read.
#[derive(Debug, Default)]
struct Tables {
    /// File text by relative path.
    texts: BTreeMap<String, Arc<str>>,
    /// Parsed aerodynamic grids by relative path.
    aero_grids: BTreeMap<String, Arc<AeroGrid>>,
    /// Parsed fin-derivative grids by relative path.
    fin_grids: BTreeMap<String, Arc<AeroGrid>>,
}

/// The text a document was read from, and the value parsed from it: for a mission with a
/// `base`, the base's (the document is then that value with the file's tables laid over it).
#[derive(Debug)]
struct Source {
    text: String,
    parsed: toml::Value,
    /// The base's file name, if the document has one.
    base: Option<String>,
}

/// Lays `over` onto `under`: tables merge key by key, anything else replaces.
fn merge_into(under: &mut toml::Value, over: toml::Value) {
    match (under, over) {
        (toml::Value::Table(a), toml::Value::Table(b)) => {
            for (k, v) in b {
                match a.get_mut(&k) {
                    Some(slot) => merge_into(slot, v),
                    None => {
                        a.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

/// Shared [`Tables`].
type TableCache = Arc<Mutex<Tables>>;

impl MissionDocument {
    /// The embedded Minotaur-I mission.
    pub fn default_mission() -> Result<Self, MissionError> {
        Self::from_toml_str(
            DEFAULT_MISSION_TOML,
            DEFAULT_MISSION_NAME,
            FileSource::Embedded,
        )
    }

    /// Reads a mission file; its tables are read from beside it.
    pub fn from_file(path: &Path) -> Result<Self, MissionError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| MissionError {
            source_name: name.clone(),
            key_path: "<file>".into(),
            reason: format!("cannot read: {e}"),
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_toml_str(&text, &name, FileSource::Directory(dir))
    }

    /// Parses mission TOML (syntax only; [`MissionDocument::build`] checks the rest).
    ///
    /// A file whose top level says `base = "other.toml"` (a mission file in the same folder)
    /// is that mission with this file's tables laid over it: tables merge key by key, to any
    /// depth; a value or an array (an array of tables too: `[[vehicle.stage]]`) replaces the
    /// base's whole. So a variant names only what it changes. The base may not have a base.
    pub fn from_toml_str(
        text: &str,
        source_name: &str,
        files: FileSource,
    ) -> Result<Self, MissionError> {
        let mut value: toml::Value =
            toml::from_str(text).map_err(|e| toml_error(source_name, text, "<file>".into(), &e))?;
        let mut source = Source {
            text: text.to_string(),
            parsed: value.clone(),
            base: None,
        };
        if let Some(base) = value.as_table_mut().and_then(|t| t.remove("base")) {
            let err = |reason: String| MissionError {
                source_name: source_name.to_string(),
                key_path: "base".into(),
                reason,
            };
            let name = base
                .as_str()
                .filter(|n| n.ends_with(".toml") && !n.contains(['/', '\\']))
                .ok_or_else(|| {
                    err(format!(
                        "must name a mission file in the same folder, like \"minotaur1_sso.toml\", got {base}"
                    ))
                })?
                .to_string();
            let base_text = files.read(&name).map_err(err)?;
            let base_value: toml::Value = toml::from_str(&base_text)
                .map_err(|e| toml_error(&name, &base_text, "<file>".into(), &e))?;
            if base_value.get("base").is_some() {
                return Err(err(format!("{name} has a base of its own: one level only")));
            }
            let mut merged = base_value.clone();
            merge_into(&mut merged, value);
            value = merged;
            source = Source {
                text: base_text,
                parsed: base_value,
                base: Some(name),
            };
        }
        Ok(Self {
            source_name: source_name.to_string(),
            source: Arc::new(source),
            value,
            tables: match files {
                // The embedded tables never change: one cache for the whole process.
                FileSource::Embedded => {
                    static EMBEDDED: std::sync::OnceLock<TableCache> = std::sync::OnceLock::new();
                    EMBEDDED.get_or_init(TableCache::default).clone()
                }
                FileSource::Directory(_) | FileSource::Static(_) => TableCache::default(),
            },
            files,
        })
    }

    /// The serde mirror of the document; type errors carry the key path.
    pub fn config(&self) -> Result<MissionConfig, MissionError> {
        let at = |path: String| {
            if path == "." {
                "<file>".to_string()
            } else {
                path
            }
        };
        let text = &self.source.text;
        // From the text only while the value is the one parsed from it (never for a
        // mission with a base: the text is the base's).
        if self.source.parsed == self.value && self.source.base.is_none() {
            serde_path_to_error::deserialize(toml::Deserializer::new(text)).map_err(|e| {
                let path = at(e.path().to_string());
                toml_error(&self.source_name, text, path, e.inner())
            })
        } else {
            serde_path_to_error::deserialize(self.value.clone()).map_err(|e| MissionError {
                source_name: self.source_name.clone(),
                key_path: at(e.path().to_string()),
                reason: e.inner().message().trim().replace('\n', "; "),
            })
        }
    }

    /// Checks everything and builds the runtime models.
    pub fn build(&self) -> Result<Mission, MissionError> {
        build::build(&self.config()?, self)
    }

    /// The targeting problem `lvs target` solves on `mission` (this document built): the
    /// file's `[targeting]` with `free` and `goals` (`--free`, `--goal`) in place of its
    /// lists when given. It is complete (at least one free parameter, each starting within
    /// its bounds, and one goal) and within its flight budget; errors name the key path, or
    /// the flag for what came from the command line.
    pub fn targeting_problem(
        &self,
        mission: &Mission,
        free: Option<&[String]>,
        goals: Option<&[crate::model::GoalRequest]>,
    ) -> Result<crate::model::Targeting, MissionError> {
        build::targeting_problem(self, mission, free, goals)
    }

    /// The mission's study set as `lvs params` lists it: each parameter's default range,
    /// the field it changes and that field's value here.
    pub fn named_params(&self) -> Result<Vec<NamedParamListing>, MissionError> {
        self.build()?
            .sensitivity
            .into_iter()
            .map(|range| {
                let p = range.param.clone();
                let key_path = p.key_path(&self.value).map_err(|e| self.key_error(e))?;
                let nominal = p.nominal(&self.value).map_err(|e| self.key_error(e))?;
                Ok(NamedParamListing {
                    range,
                    key_path,
                    nominal,
                })
            })
            .collect()
    }

    /// Applies a parameter change (from nominal, in the parameter's unit) and returns the
    /// field's new value. The document must be built again to use it.
    pub fn apply(&mut self, parameter: &Parameter, delta: f64) -> Result<f64, MissionError> {
        parameter
            .apply(&mut self.value, delta)
            .map_err(|e| self.key_error(e))
    }

    /// Sets the existing numeric field at `path` to `value` (in the field's unit). The
    /// document must be built again to use it.
    pub fn set_value(&mut self, path: &KeyPath, value: f64) -> Result<(), MissionError> {
        path.set(&mut self.value, value)
            .map_err(|e| self.key_error(e))
    }

    /// A parameter error as an error of this document.
    fn key_error(&self, e: crate::params::ParamError) -> MissionError {
        MissionError {
            source_name: self.source_name.clone(),
            key_path: e.parameter,
            reason: e.reason,
        }
    }

    /// Sets an existing text field at `path` (for example an ignition's `trigger`); the
    /// document must be built again to use it, which validates the new text.
    pub fn set_text(&mut self, path: &KeyPath, text: &str) -> Result<(), MissionError> {
        path.set_text(&mut self.value, text)
            .map_err(|e| self.key_error(e))
    }

    /// The document as TOML text: the text it was read from, with every value that has
    /// changed since put in place, so that its comments and layout stay. `comments` are
    /// written after the named values (where a value ends its line: not inside an inline
    /// table or array); `note` lines go before the table at its key path (at the top of
    /// the file when there is no such table), replacing earlier lines that begin with the
    /// same first word. Keys the document gained are added, arrays whose length changed put
    /// in whole. For a mission with a `base`, the text is the base's with the variant's
    /// values put in: one complete mission file, with the base's comments.
    pub fn to_toml_text(
        &self,
        comments: &[(KeyPath, String)],
        note: Option<(&KeyPath, &[String])>,
    ) -> Result<String, MissionError> {
        let Source { text, parsed, .. } = self.source.as_ref();
        write::updated_text(text, parsed, &self.value, comments, note).map_err(|(path, reason)| {
            MissionError {
                source_name: self.source_name.clone(),
                key_path: path,
                reason,
            }
        })
    }

    /// The tables this document names, as (key path, path as written): every stage's
    /// `aero.table_csv`, `aero_power_off.table_csv`, `motor.thrust_shape.csv`,
    /// `mass_model.csv` and `control.fins.table_csv`, and the wind's
    /// `environment.wind.profile_csv`.
    pub fn table_fields(&self) -> Vec<(KeyPath, String)> {
        let stages = self
            .value
            .get("vehicle")
            .and_then(|v| v.get("stage"))
            .and_then(toml::Value::as_array);
        let mut out = Vec::new();
        for (i, stage) in stages.into_iter().flatten().enumerate() {
            for field in [
                "aero.table_csv",
                "aero_power_off.table_csv",
                "motor.thrust_shape.csv",
                "mass_model.csv",
                "control.fins.table_csv",
            ] {
                let path = format!("vehicle.stage[{i}].{field}");
                let Ok(key) = KeyPath::parse(&path) else {
                    continue;
                };
                let written = field
                    .split('.')
                    .try_fold(stage, |v, k| v.get(k))
                    .and_then(toml::Value::as_str);
                if let Some(w) = written {
                    out.push((key, w.to_string()));
                }
            }
        }
        let profile = ["environment", "wind", "profile_csv"]
            .iter()
            .try_fold(&self.value, |v, k| v.get(k))
            .and_then(toml::Value::as_str);
        if let (Some(w), Ok(key)) = (profile, KeyPath::parse("environment.wind.profile_csv")) {
            out.push((key, w.to_string()));
        }
        out
    }

    /// This document as it must be written into the folder `dir` (which must exist) to
    /// fly there: every table path it names rewritten relative to `dir` (absolute when no
    /// relative path leads there), and its tables read from `dir`. Tables that are not on
    /// disk (the embedded mission's) keep their names and are returned, as (path in
    /// `dir`, text), for the caller to write beside it.
    pub fn relocated(&self, dir: &Path) -> Result<(Self, Vec<TableToWrite>), MissionError> {
        let dir_abs = std::fs::canonicalize(dir).map_err(|e| MissionError {
            source_name: self.source_name.clone(),
            key_path: "<file>".into(),
            reason: format!("cannot write into {}: {e}", dir.display()),
        })?;
        let mut moved = self.clone();
        moved.files = FileSource::Directory(dir.to_path_buf());
        moved.tables = TableCache::default();
        let mut to_write = Vec::new();
        for (key, written) in self.table_fields() {
            match &self.files {
                FileSource::Directory(src) => {
                    let file = src.join(&written);
                    let file = std::fs::canonicalize(&file).unwrap_or(file);
                    let new = pathdiff::diff_paths(&file, &dir_abs).unwrap_or(file);
                    key.set_text(&mut moved.value, &new.to_string_lossy())
                        .map_err(|e| self.key_error(e))?;
                }
                FileSource::Embedded | FileSource::Static(_) => {
                    let text = self.read_table(&key.to_string(), &written)?;
                    to_write.push((dir.join(&written), text));
                }
            }
        }
        Ok((moved, to_write))
    }

    /// The parsed aerodynamic grid of the CSV at `relative`, from the cache when another
    /// build of this document (or of a clone) has read it already.
    pub(crate) fn aero_grid(
        &self,
        key_path: &str,
        relative: &str,
    ) -> Result<Arc<AeroGrid>, MissionError> {
        self.grid(key_path, relative, |t| &mut t.aero_grids, parse_aero_csv)
    }

    /// The fin-derivative grid of the table at `relative`, parsed once per document family.
    pub(crate) fn fin_grid(
        &self,
        key_path: &str,
        relative: &str,
    ) -> Result<Arc<AeroGrid>, MissionError> {
        self.grid(key_path, relative, |t| &mut t.fin_grids, parse_fin_csv)
    }

    /// A grid from the cache `cache`, or parsed from the table at `relative` by `parse`.
    fn grid(
        &self,
        key_path: &str,
        relative: &str,
        cache: fn(&mut Tables) -> &mut BTreeMap<String, Arc<AeroGrid>>,
        parse: fn(&str) -> Result<AeroGrid, crate::error::ModelError>,
    ) -> Result<Arc<AeroGrid>, MissionError> {
        if let Some(grid) = cache(&mut self.lock_tables()).get(relative) {
            return Ok(grid.clone());
        }
        let text = self.read_table(key_path, relative)?;
        let grid = Arc::new(parse(&text).map_err(|e| MissionError {
            source_name: self.source_name.clone(),
            key_path: key_path.to_string(),
            reason: format!("{relative}: {}", e.reason),
        })?);
        cache(&mut self.lock_tables()).insert(relative.to_string(), grid.clone());
        Ok(grid)
    }

    fn lock_tables(&self) -> std::sync::MutexGuard<'_, Tables> {
        // A panic while holding the lock cannot leave the maps inconsistent (one insert).
        self.tables.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Reads a table the mission names, as an error at `key_path` when it cannot.
    pub(crate) fn read_table(
        &self,
        key_path: &str,
        relative: &str,
    ) -> Result<Arc<str>, MissionError> {
        if let Some(text) = self.lock_tables().texts.get(relative) {
            return Ok(text.clone());
        }
        let text: Arc<str> = self
            .files
            .read(relative)
            .map_err(|reason| MissionError {
                source_name: self.source_name.clone(),
                key_path: key_path.to_string(),
                reason,
            })?
            .into();
        self.lock_tables()
            .texts
            .insert(relative.to_string(), text.clone());
        Ok(text)
    }
}

fn toml_error(
    source_name: &str,
    text: &str,
    key_path: String,
    e: &toml::de::Error,
) -> MissionError {
    let mut reason = e.message().trim().replace('\n', "; ");
    if let Some(span) = e.span() {
        let before = &text[..span.start.min(text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        reason = format!("{reason} (line {line}, column {column})");
    }
    MissionError {
        source_name: source_name.to_string(),
        key_path,
        reason,
    }
}

impl Mission {
    /// The embedded Minotaur-I reference mission, built.
    pub fn default_mission() -> Result<Self, MissionError> {
        MissionDocument::default_mission()?.build()
    }

    /// Reads, checks and builds a mission file.
    pub fn from_file(path: &Path) -> Result<Self, MissionError> {
        MissionDocument::from_file(path)?.build()
    }

    /// Parses, checks and builds mission TOML whose tables are in `files`.
    pub fn from_toml_str(
        text: &str,
        source_name: &str,
        files: FileSource,
    ) -> Result<Self, MissionError> {
        MissionDocument::from_toml_str(text, source_name, files)?.build()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::{AtmosphereModel, GravityModel};
    use crate::params::NamedParam;

    /// The stage-4 ignition time the embedded file holds, s (what `lvs target` wrote), read
    /// from its text rather than through the builder under test.
    fn stage4_ignition_in_file_s() -> f64 {
        let v: toml::Value = toml::from_str(DEFAULT_MISSION_TOML).unwrap();
        v["flight"]["ignition"][2]["time_s"].as_float().unwrap()
    }

    fn build_with(replace: &str, with: &str) -> Result<Mission, MissionError> {
        assert!(DEFAULT_MISSION_TOML.contains(replace), "{replace}");
        let text = DEFAULT_MISSION_TOML.replacen(replace, with, 1);
        Mission::from_toml_str(&text, "x.toml", FileSource::Embedded)
    }

    #[test]
    fn a_value_changed_directly_is_what_gets_built() {
        // Changing the public value tree (not through apply) must not be shadowed by the
        // original text kept for error positions.
        let mut doc = MissionDocument::default_mission().unwrap();
        KeyPath::parse("flight.ignition[2].time_s")
            .unwrap()
            .set(&mut doc.value, 510.0)
            .unwrap();
        let m = doc.build().unwrap();
        assert_eq!(m.flight.clock_ignition_s()[3], Some(510.0));
    }

    #[test]
    fn targeting_is_built_with_the_file() {
        let m = Mission::default_mission().unwrap();
        let t = m.targeting.expect("the nominal has [targeting]");
        assert_eq!(t.bounds.len(), 6);
        let free: Vec<String> = t.free.iter().map(|f| f.path.to_string()).collect();
        assert_eq!(
            free,
            [
                "flight.steering[1].law.pitch_deg[2]",
                "flight.ignition[2].time_s",
                "flight.steering[2].law.pitch_offset_deg",
                "flight.steering_inclination_deg",
            ]
        );
        let ignition = &t.free[1];
        assert_eq!(ignition.start, stage4_ignition_in_file_s());
        assert_eq!(
            (ignition.lower, ignition.upper, ignition.scale),
            (480.0, 560.0, 1.0)
        );
        // Alphabetical, as the file's table; values from [target] where not given.
        let goals: Vec<String> = t.goals.iter().map(|g| g.to_string()).collect();
        assert_eq!(
            goals,
            [
                "ecc = 0 ± 0.00001",
                "gamma_inertial_deg = 0 ± 0.001",
                "inclination_deg = 98.3 ± 0.001",
                "radial_alt_m = 741300 ± 10",
            ]
        );
        assert_eq!(t.max_flights, 40);
    }

    #[test]
    fn a_bad_targeting_entry_fails_the_build_with_its_key_path() {
        for (replace, with, key, reason) in [
            (
                "radial_alt_m = { tolerance = 10.0 }",
                "altitude = { tolerance = 10.0 }",
                "targeting.goals.altitude",
                "unknown quantity \"altitude\"",
            ),
            (
                "ecc = { tolerance = 0.00001 }",
                "ecc = { tolerance = 0.0 }",
                "targeting.goals.ecc",
                "tolerance > 0",
            ),
            (
                "lower = 16.0, upper = 40.0, scale = 1.0",
                "lower = 16.0, upper = 40.0, scale = 0.0",
                "targeting.bounds.\"flight.pitchover.end_s\".scale",
                "must be > 0",
            ),
            (
                "\"vehicle.payload.mass_kg\" = {",
                "\"vehicle.payload.mass_g\" = {",
                "targeting.bounds.\"vehicle.payload.mass_g\"",
                "vehicle.payload.mass_g",
            ),
            (
                "    \"flight.steering_inclination_deg\",\n]",
                "    \"flight.azimuth_deg\",\n]",
                "targeting.bounds.\"flight.azimuth_deg\"",
                "has no bounds",
            ),
            (
                "max_flights = 40",
                "max_flights = 5",
                "targeting.max_flights",
                "at least 6",
            ),
        ] {
            let e = build_with(replace, with).unwrap_err();
            assert_eq!(e.key_path, key, "{with}: {e}");
            assert!(e.reason.contains(reason), "{with}: {e}");
        }
    }

    #[test]
    fn a_free_value_outside_its_bounds_flies_but_makes_no_targeting_problem() {
        // A study's case may move a free field past its bounds: the case still builds, and
        // only the problem made from it (lvs target) refuses to start there.
        let mut doc = MissionDocument::default_mission().unwrap();
        doc.set_value(&KeyPath::parse("flight.ignition[2].time_s").unwrap(), 600.0)
            .unwrap();
        let m = doc.build().unwrap();
        let e = doc.targeting_problem(&m, None, None).unwrap_err();
        assert_eq!(e.key_path, "targeting.bounds.\"flight.ignition[2].time_s\"");
        assert!(
            e.reason
                .contains("starts at 600, outside its bounds [480, 560]"),
            "{e}"
        );
        // The command line's lists replace the file's, and their errors name the flag.
        let doc = MissionDocument::default_mission().unwrap();
        let m = doc.build().unwrap();
        let free = ["stage4_ignition".to_string()];
        let t = doc.targeting_problem(&m, Some(&free), None).unwrap();
        assert_eq!(t.free.len(), 1);
        assert_eq!(t.free[0].name, "stage4_ignition");
        assert_eq!(t.free[0].path.to_string(), "flight.ignition[2].time_s");
        assert_eq!(t.goals.len(), 4);
        let e = doc.targeting_problem(&m, Some(&[]), None).unwrap_err();
        assert_eq!(e.key_path, "--free");
        let goal = [crate::model::GoalRequest {
            quantity: "alt_m".into(),
            value: Some(1.0),
            tolerance: None,
        }];
        let e = doc.targeting_problem(&m, None, Some(&goal)).unwrap_err();
        assert_eq!(e.key_path, "--goal");
        assert!(e.reason.contains("unknown quantity \"alt_m\""), "{e}");
    }

    #[test]
    fn embedded_default_mission_builds_with_table_2() {
        let m = Mission::default_mission().unwrap();
        assert!((m.launch_site.lat_rad.to_degrees() - 34.576_35).abs() < 1e-4);
        assert_eq!(m.atmosphere, AtmosphereModel::UsStandard1976);
        assert_eq!(m.vehicle.stages.len(), 4);
        // GLOW: Table 2 gross masses + 302 kg payload + 170 kg fairing.
        let glow = 23_077.0 + 7_032.0 + 4_036.0 + 872.3 + 302.0 + 170.0;
        assert!((m.vehicle.glow_kg() - glow).abs() < 1e-9);
        assert_eq!(
            m.flight.clock_ignition_s(),
            vec![
                Some(0.0),
                Some(62.0),
                Some(130.0),
                Some(stage4_ignition_in_file_s())
            ]
        );
        assert_eq!(m.sensitivity.len(), 11);
        assert!(m.estimates.len() >= 10);
        let top = m.vehicle.stages[3].x_aft_m + m.vehicle.stages[3].length_m;
        assert!((top - 16.02).abs() < 1e-9);
    }

    #[test]
    fn the_verdict_judges_the_orbit_reached_not_the_insertion_point() {
        // A 620 x 670 km target (mean altitude 645 km) with the paper's accuracy.
        let a = crate::frames::wgs84::A_M;
        let t = Target {
            reference_radius_m: a,
            mean_altitude_m: 645e3,
            velocity_mps: 7500.0,
            inclination_rad: 98.0_f64.to_radians(),
            eccentricity: 25e3 / (a + 645e3),
            altitude_tolerance_m: 55.6e3,
            inclination_tolerance_rad: 0.2_f64.to_radians(),
        };
        assert!((t.perigee_altitude_m() - 620e3).abs() < 1e-6);
        assert!((t.apogee_altitude_m() - 670e3).abs() < 1e-6);
        let i = t.inclination_rad;
        assert!(t.within_limits(true, 600e3, 700e3, i));
        // Inserted at 617 km, but on a 282 x 617 km orbit.
        assert!(!t.within_limits(true, 282e3, 617e3, i));
        // The right mean altitude on an eccentric orbit.
        assert!(!t.within_limits(true, 545e3, 745e3, i));
        // Not in orbit (suborbital, impact, diverged): never within the limits.
        assert!(!t.within_limits(false, 620e3, 670e3, i));
        assert!(!t.within_limits(true, 620e3, 670e3, i + 0.3_f64.to_radians()));
    }

    #[test]
    fn bad_values_name_the_key_path() {
        let e = build_with("latitude_deg = 34.", "latitude_deg = 134.").unwrap_err();
        assert_eq!(e.key_path, "launch.latitude_deg");
        assert!(e
            .to_string()
            .starts_with("x.toml: launch.latitude_deg: must be within"));
        let e = build_with("isp_vac_s = 288.0", "isp_vac_s = -288.0").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[1].motor.isp_vac_s");
        let e = build_with("gross_mass_kg = 4036.0", "gross_mass_kg = 3000.0").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[2].gross_mass_kg");
        assert!(e.reason.contains("propellant mass"), "{e}");
    }

    #[test]
    fn unknown_keys_and_wrong_types_are_rejected_with_their_path() {
        let e = build_with("[launch]", "[launch]\nlatitude = 3").unwrap_err();
        assert!(e.reason.contains("unknown field"), "{e}");
        let e = build_with("altitude_m = 117.0", "altitude_m = \"high\"").unwrap_err();
        assert_eq!(e.key_path, "launch.altitude_m", "{e}");
        assert!(e.reason.contains("line"), "{e}");
        let e = build_with("model = \"us1976\"", "model = \"msis\"").unwrap_err();
        assert!(e.key_path.starts_with("environment.atmosphere"), "{e}");
        let e = build_with("\"minotaur1/aero_stack3.csv\"", "\"minotaur1/none.csv\"").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[2].aero.table_csv", "{e}");
        let e = build_with(
            "\"flight.pitchover.end_s\" = \"not",
            "\"flight.pitchover.finish_s\" = \"not",
        )
        .unwrap_err();
        assert!(e.key_path.starts_with("estimates."), "{e}");
    }

    #[test]
    fn planet_keys_are_checked_with_their_key_paths() {
        let with_earth = |earth: &str| {
            build_with(
                "[environment.atmosphere]",
                &format!("[environment.earth]\n{earth}\n[environment.atmosphere]"),
            )
        };
        let m =
            with_earth("shape = \"sphere\"\nradius_m = 6371000.0\nrotation_rad_s = 0.0").unwrap();
        assert_eq!(
            m.shape,
            crate::frames::PlanetShape::Sphere {
                radius_m: 6_371_000.0
            }
        );
        assert_eq!(m.earth_rotation.omega_rad_s, 0.0);
        // The J2 field's radius and the orbit altitudes follow the sphere's.
        assert!(matches!(m.gravity, GravityModel::J2 { radius_m, .. } if radius_m == 6_371_000.0));
        assert_eq!(m.target.unwrap().reference_radius_m, 6_371_000.0);
        let e = with_earth("shape = \"sphere\"\nradius_m = -1.0").unwrap_err();
        assert_eq!(e.key_path, "environment.earth.radius_m", "{e}");
        let e = with_earth("shape = \"wgs84\"\nradius_m = 6371000.0").unwrap_err();
        assert_eq!(e.key_path, "environment.earth.radius_m", "{e}");
        let e = with_earth("shape = \"oblate\"").unwrap_err();
        assert!(e.key_path.starts_with("environment.earth"), "{e}");
        let e = with_earth("shape = \"flat\"\nrotation_rad_s = 7e-5").unwrap_err();
        assert_eq!(e.key_path, "environment.earth.rotation_rad_s", "{e}");
        // A plane has no centre (J2 is the mission's gravity) and no orbits.
        let e = with_earth("shape = \"flat\"").unwrap_err();
        assert_eq!(e.key_path, "environment.gravity.model", "{e}");
        let text = DEFAULT_MISSION_TOML
            .replacen(
                "[environment.atmosphere]",
                "[environment.earth]\nshape = \"flat\"\n[environment.atmosphere]",
                1,
            )
            .replacen("model = \"j2\"", "model = \"uniform\"", 1);
        let e = Mission::from_toml_str(&text, "x.toml", FileSource::Embedded).unwrap_err();
        assert_eq!(e.key_path, "target", "{e}");
        let e = build_with(
            "model = \"us1976\"",
            "model = \"exponential\"\nscale_height_m = 7200.0",
        )
        .unwrap_err();
        assert!(e.reason.contains("density_sea_level_kg_m3"), "{e}");
        let e = build_with(
            "model = \"us1976\"",
            "model = \"exponential\"\nscale_height_m = 0.0\ndensity_sea_level_kg_m3 = 1.2",
        )
        .unwrap_err();
        assert_eq!(e.key_path, "environment.atmosphere.scale_height_m", "{e}");
        let e = build_with(
            "model = \"us1976\"",
            "model = \"table\"\ncsv = \"none.csv\"",
        )
        .unwrap_err();
        assert_eq!(e.key_path, "environment.atmosphere.csv", "{e}");
    }

    #[test]
    fn power_off_aero_is_built_with_its_own_key_paths_and_flown_at_zero_thrust() {
        let table = "table_csv = \"minotaur1/aero_stack1.csv\"\nreference_area_m2 = 2.190397   # pi (1.67 m)^2 / 4, as written by the generator\nreference_length_m = 1.67\nmoment_reference_x_m = 0.0";
        let with_off = |off: &str| {
            build_with(
                table,
                &format!("{table}\n\n[vehicle.stage.aero_power_off]\n{off}"),
            )
        };
        let m = with_off("cd = 0.5\nreference_area_m2 = 2.19").unwrap();
        let stage = &m.vehicle.stages[0];
        let off = crate::vehicle::Aerodynamics::Drag(crate::vehicle::DragOnly::Constant {
            cd: 0.5,
            reference_area_m2: 2.19,
        });
        assert_eq!(stage.aero_power_off, Some(off.clone()));
        assert_eq!(stage.aero_at(0.0), Some(&off));
        assert_eq!(stage.aero_at(1.0), stage.aero.as_ref());
        assert!(matches!(
            stage.aero,
            Some(crate::vehicle::Aerodynamics::Table(_))
        ));
        // The stages without one fly their aero at any thrust.
        assert_eq!(
            m.vehicle.stages[1].aero_at(0.0),
            m.vehicle.stages[1].aero.as_ref()
        );
        let e = with_off("cd = 0.5").unwrap_err();
        assert_eq!(
            e.key_path, "vehicle.stage[0].aero_power_off.reference_area_m2",
            "{e}"
        );
        let e = with_off("ballistic_coefficient_kg_m2 = -1.0").unwrap_err();
        assert_eq!(
            e.key_path, "vehicle.stage[0].aero_power_off.ballistic_coefficient_kg_m2",
            "{e}"
        );
    }

    #[test]
    fn drag_only_aero_is_built_and_its_keys_checked() {
        let table = "table_csv = \"minotaur1/aero_stack1.csv\"\nreference_area_m2 = 2.190397   # pi (1.67 m)^2 / 4, as written by the generator\nreference_length_m = 1.67\nmoment_reference_x_m = 0.0";
        let m = build_with(table, "cd = 0.3\nreference_area_m2 = 2.19").unwrap();
        assert_eq!(
            m.vehicle.stages[0].aero,
            Some(crate::vehicle::Aerodynamics::Drag(
                crate::vehicle::DragOnly::Constant {
                    cd: 0.3,
                    reference_area_m2: 2.19
                }
            ))
        );
        let e = build_with(table, "cd = 0.3").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].aero.reference_area_m2", "{e}");
        let e = build_with(
            table,
            "cd = 0.3\nreference_area_m2 = 2.19\nreference_length_m = 1.67",
        )
        .unwrap_err();
        assert_eq!(
            e.key_path, "vehicle.stage[0].aero.reference_length_m",
            "{e}"
        );
        let e = build_with(table, "ballistic_coefficient_kg_m2 = 100.0\ncd = 0.3").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].aero.cd", "{e}");
        let e = build_with(table, "ballistic_coefficient_kg_m2 = 0.0").unwrap_err();
        assert_eq!(
            e.key_path, "vehicle.stage[0].aero.ballistic_coefficient_kg_m2",
            "{e}"
        );
        let e = build_with(table, "reference_area_m2 = 2.19").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].aero.table_csv", "{e}");
    }

    #[test]
    fn liquid_engines_are_built_and_their_keys_checked() {
        // Stage 1's solid motor and geometry model replaced by liquid engines in a tank.
        let motor_start = DEFAULT_MISSION_TOML.find("[vehicle.stage.motor]").unwrap();
        let motor_end = motor_start
            + DEFAULT_MISSION_TOML[motor_start..]
                .find("[vehicle.stage.mass_model]")
                .unwrap();
        let motor = &DEFAULT_MISSION_TOML[motor_start..motor_end];
        let liquid_text = |engine: &str| {
            DEFAULT_MISSION_TOML
                .replacen(motor, &format!("[vehicle.stage.engine]\n{engine}\n\n"), 1)
                .replacen(
                    "grain_length_fraction = 0.85",
                    "tank_length_fraction = 0.85",
                    1,
                )
                .replacen("model = \"geometry\"", "model = \"tank\"", 1)
                .replacen(
                    "vehicle.stage[0].mass_model.grain_length_fraction",
                    "vehicle.stage[0].mass_model.tank_length_fraction",
                    1,
                )
                .replacen(
                    "\"vehicle.stage[0].motor.thrust_shape\"",
                    "\"vehicle.stage[0].engine.thrust_vac_n\"",
                    1,
                )
        };
        let liquid = |engine: &str| {
            Mission::from_toml_str(&liquid_text(engine), "x.toml", FileSource::Embedded)
        };
        let base = "count = 2\nthrust_vac_n = 440e3\nthrust_sl_n = 400e3\nisp_vac_s = 300.0\npropellant_mass_kg = 20785.0";
        let m = liquid(base).unwrap();
        let e = m.vehicle.stages[0].propulsion.liquid().unwrap();
        assert_eq!(e.thrust_vac_n, 880e3);
        assert!((e.nozzle_exit_area_m2 - 2.0 * 40e3 / 101_325.0).abs() < 1e-12);
        assert!((e.isp_vac_s() - 300.0).abs() < 1e-9);
        assert!(
            (e.burn_time_s() - 20785.0 / (880e3 / (300.0 * crate::vehicle::G0_M_S2))).abs() < 1e-9
        );
        let with = |extra: &str| liquid(&format!("{base}\n{extra}"));
        let e = with("mass_flow_kg_s = 150.0").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].engine.isp_vac_s", "{e}");
        let e = with("nozzle_exit_area_m2 = 0.4").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].engine.thrust_sl_n", "{e}");
        let e = with("throttle = { time_s = [0.0, 10.0], level = [1.0, 3.0] }").unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].engine.throttle", "{e}");
        let e = with("cutoff = { velocity_inertial_mps = 3000.0, apogee_altitude_km = 200.0 }")
            .unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].engine.cutoff", "{e}");
        let e = with("cutoff = { propellant_left_kg = 30000.0 }").unwrap_err();
        assert_eq!(
            e.key_path, "vehicle.stage[0].engine.cutoff.propellant_left_kg",
            "{e}"
        );
        let m = with("cutoff = { propellant_left_kg = 785.0, time_s = 1000.0 }").unwrap();
        assert_eq!(
            m.vehicle.stages[0]
                .propulsion
                .liquid()
                .unwrap()
                .usable_propellant_kg,
            20_000.0
        );
        let e = liquid(&base.replace("propellant_mass_kg = 20785.0", "propellant_mass_kg = 1e6"))
            .unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].gross_mass_kg", "{e}");
        // Stage 1's thrust is its engines' vacuum thrust, changed by per cent at the same
        // Isp (the mass flow follows); its Isp the engines' Isp.
        let text = liquid_text(base);
        let mut doc =
            MissionDocument::from_toml_str(&text, "x.toml", FileSource::Embedded).unwrap();
        let stage1 = crate::vehicle::StageNumber::FIRST;
        doc.apply(
            &crate::params::Parameter::Named(NamedParam::StageThrust(stage1)),
            5.0,
        )
        .unwrap();
        doc.apply(
            &crate::params::Parameter::Named(NamedParam::StageIsp(stage1)),
            -2.0,
        )
        .unwrap();
        let m = doc.build().unwrap();
        let e = m.vehicle.stages[0].propulsion.liquid().unwrap();
        assert!((e.thrust_vac_n - 2.0 * 440e3 * 1.05).abs() < 1e-6);
        assert!((e.isp_vac_s() - 300.0 * 0.98).abs() < 1e-9);
        // A solid grain model is not a liquid's.
        let text =
            DEFAULT_MISSION_TOML.replacen(motor, &format!("[vehicle.stage.engine]\n{base}\n\n"), 1);
        let e = Mission::from_toml_str(&text, "x.toml", FileSource::Embedded).unwrap_err();
        assert_eq!(e.key_path, "vehicle.stage[0].mass_model.model", "{e}");
    }

    #[test]
    fn parameters_change_the_document_and_it_builds_again() {
        let mut doc = MissionDocument::default_mission().unwrap();
        let nominal = doc.build().unwrap();
        let stage = |k: usize| crate::vehicle::StageNumber::new(k).unwrap();
        doc.apply(
            &crate::params::Parameter::Named(NamedParam::StageIsp(stage(3))),
            4.0,
        )
        .unwrap();
        doc.apply(&crate::params::Parameter::Named(NamedParam::Glow), -100.0)
            .unwrap();
        doc.apply(
            &crate::params::Parameter::Named(NamedParam::StageIgnition(stage(4))),
            5.0,
        )
        .unwrap();
        let changed = doc.build().unwrap();
        let isp = |m: &Mission| m.vehicle.stages[2].propulsion.solid().unwrap().isp_vac_s;
        assert!((isp(&changed) - 289.0 * 1.04).abs() < 1e-9);
        assert!((nominal.vehicle.glow_kg() - changed.vehicle.glow_kg() - 100.0).abs() < 1e-9);
        assert_eq!(
            changed.flight.clock_ignition_s()[3],
            Some(stage4_ignition_in_file_s() + 5.0)
        );
        // A change that breaks a rule is caught by the same checks as a file.
        doc.apply(
            &crate::params::Parameter::Named(NamedParam::PitchoverEnd),
            -20.0,
        )
        .unwrap();
        let e = doc.build().unwrap_err();
        assert_eq!(e.key_path, "flight.pitchover.end_s");
    }
}
