//! Named, typed parameters that sweeps perturb, and key paths to any numeric field.
//!
//! A parameter change is always applied to the mission *document* (the TOML value tree),
//! which is then validated again by `build()`: a sweep never reaches past the mission file.
//! Key paths are dotted, with zero-based indices as in error messages:
//! `vehicle.stage[3].motor.isp_vac_s` is stage 4's Isp.

use crate::mission::config::IgnitionTrigger;
use crate::vehicle::StageNumber;
use serde::Deserialize;
use std::fmt;
use toml::Value;

/// The named sensitivity parameters, each with a unit and a rule. Stage parameters are
/// numbered for the vehicle at hand (`stage{k}_isp`, `stage{k}_ignition`,
/// `stage{k}_thrust`, `stage{k}_inert_mass`), so the paper's eleven (its Table 4,
/// [`NamedParam::paper`]) are `glow`, `stage1_isp` … `stage4_isp`, the pitch-over's three and
/// `stage2_ignition` … `stage4_ignition`; the wind's five are [`NamedParam::WIND`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum NamedParam {
    /// Gross lift-off weight: kg added to the payload, so GLOW changes by that amount.
    Glow,
    /// A stage's vacuum Isp, per cent change (propellant mass and burn time fixed, so
    /// thrust scales with Isp).
    StageIsp(StageNumber),
    /// A stage's thrust, per cent change with its propellant and Isp fixed: the burn time
    /// is divided by 1 + change/100 (the mass flow scales with the thrust).
    StageThrust(StageNumber),
    /// A stage's inert mass, kg added (to its gross mass; the propellant fixed).
    StageInertMass(StageNumber),
    /// A stage's ignition time, s shift (an earlier ignition separates the stage below with
    /// its unburnt propellant): of `time_s` on the clock rule, of `apogee_offset_s` on the
    /// apogee rule, of `burnout_delay_s` after burnout. Stage 1 only in a flight that
    /// starts in the air: the drop's length before it lights.
    StageIgnition(StageNumber),
    /// A liquid stage's cutoff: per cent change of its condition's value (the inertial
    /// velocity, apogee altitude or orbital energy reached; else its time, else the
    /// propellant it leaves).
    StageCutoff(StageNumber),
    /// A booster group's vacuum Isp, per cent change (as [`NamedParam::StageIsp`]); the
    /// group's number from 1 in the file's order.
    BoosterIsp(u16),
    /// A booster group's thrust, per cent change (as [`NamedParam::StageThrust`]).
    BoosterThrust(u16),
    /// A booster group's inert mass, kg added to each booster's gross mass.
    BoosterInertMass(u16),
    /// A booster group's ignition time, s shift (a ground-lit group cannot light before
    /// lift-off: its default range starts at 0).
    BoosterIgnition(u16),
    /// Pitch-over start time, s shift.
    PitchoverStart,
    /// Pitch-over end time, s shift.
    PitchoverEnd,
    /// Pitch-over manoeuvre angle, deg added (4.75° nominal in the paper).
    TvcAngle,
    /// Steady wind speed, per cent change of `environment.wind.scale`.
    WindScale,
    /// Wind direction: deg added to `environment.wind.rotation_deg` (turns the steady wind
    /// and the gust clockwise seen from above).
    WindAzimuth,
    /// Gust amplitude, m/s added.
    GustAmplitude,
    /// Gust altitude, m added.
    GustAltitude,
    /// Turbulence realization: whole numbers added to `environment.wind.turbulence.seed`.
    TurbulenceSeed,
}

/// A stage parameter of a stage.
type StagedParam = fn(StageNumber) -> NamedParam;

/// The stage's parameter kinds, by the suffix of their names.
const STAGE_KINDS: [(&str, StagedParam); 5] = [
    ("isp", NamedParam::StageIsp),
    ("thrust", NamedParam::StageThrust),
    ("inert_mass", NamedParam::StageInertMass),
    ("ignition", NamedParam::StageIgnition),
    ("cutoff", NamedParam::StageCutoff),
];

/// A booster group's parameter of a group number.
type GroupParam = fn(u16) -> NamedParam;

/// The booster groups' parameter kinds, by the suffix of their names.
const BOOSTER_KINDS: [(&str, GroupParam); 4] = [
    ("isp", NamedParam::BoosterIsp),
    ("thrust", NamedParam::BoosterThrust),
    ("inert_mass", NamedParam::BoosterInertMass),
    ("ignition", NamedParam::BoosterIgnition),
];

/// The parameters without a stage, by name.
const UNSTAGED: [(&str, NamedParam); 9] = [
    ("glow", NamedParam::Glow),
    ("pitchover_start", NamedParam::PitchoverStart),
    ("pitchover_end", NamedParam::PitchoverEnd),
    ("tvc_angle", NamedParam::TvcAngle),
    ("wind_scale", NamedParam::WindScale),
    ("wind_azimuth", NamedParam::WindAzimuth),
    ("gust_amplitude", NamedParam::GustAmplitude),
    ("gust_altitude", NamedParam::GustAltitude),
    ("turbulence_seed", NamedParam::TurbulenceSeed),
];

impl NamedParam {
    /// The wind's parameters, named for a mission with `[environment.wind]` (each one when
    /// the mission has its field).
    pub const WIND: [NamedParam; 5] = [
        Self::WindScale,
        Self::WindAzimuth,
        Self::GustAmplitude,
        Self::GustAltitude,
        Self::TurbulenceSeed,
    ];

    /// The paper's eleven (x1 … x11), in its order.
    pub fn paper() -> [NamedParam; 11] {
        let stage = |k: usize| StageNumber::new(k).expect("stages from 1");
        [
            Self::Glow,
            Self::StageIsp(stage(1)),
            Self::StageIsp(stage(2)),
            Self::StageIsp(stage(3)),
            Self::StageIsp(stage(4)),
            Self::PitchoverEnd,
            Self::PitchoverStart,
            Self::StageIgnition(stage(2)),
            Self::StageIgnition(stage(3)),
            Self::StageIgnition(stage(4)),
            Self::TvcAngle,
        ]
    }

    /// The name used on the command line and in `[sensitivity]`.
    pub fn name(self) -> String {
        let stage = |k: StageNumber, kind: &str| format!("stage{}_{kind}", k.number());
        match self {
            Self::StageIsp(k) => stage(k, "isp"),
            Self::StageThrust(k) => stage(k, "thrust"),
            Self::StageInertMass(k) => stage(k, "inert_mass"),
            Self::StageIgnition(k) => stage(k, "ignition"),
            Self::StageCutoff(k) => stage(k, "cutoff"),
            Self::BoosterIsp(g) => format!("booster{g}_isp"),
            Self::BoosterThrust(g) => format!("booster{g}_thrust"),
            Self::BoosterInertMass(g) => format!("booster{g}_inert_mass"),
            Self::BoosterIgnition(g) => format!("booster{g}_ignition"),
            other => UNSTAGED
                .iter()
                .find(|(_, p)| *p == other)
                .map(|(n, _)| n.to_string())
                .expect("every unstaged parameter has a name"),
        }
    }

    /// Looks a parameter up by [`NamedParam::name`]; `stage{k}_…` for any k ≥ 1. Whether
    /// the vehicle has the stage (and stage 1 an ignition after a drop) is the mission's
    /// to say.
    pub fn from_name(name: &str) -> Option<Self> {
        if let Some((_, p)) = UNSTAGED.iter().find(|(n, _)| *n == name) {
            return Some(*p);
        }
        if let Some(rest) = name.strip_prefix("booster") {
            let digits = rest.find(|c: char| !c.is_ascii_digit())?;
            let (number, kind) = rest.split_at(digits);
            if number.starts_with('0') {
                return None;
            }
            let g: u16 = number.parse().ok()?;
            let (_, make) = BOOSTER_KINDS
                .iter()
                .find(|(n, _)| Some(*n) == kind.strip_prefix('_'))?;
            return Some(make(g));
        }
        let rest = name.strip_prefix("stage")?;
        let digits = rest.find(|c: char| !c.is_ascii_digit())?;
        let (number, kind) = rest.split_at(digits);
        if number.starts_with('0') {
            return None;
        }
        let k = StageNumber::new(number.parse().ok()?)?;
        let kind = kind.strip_prefix('_')?;
        let (_, make) = STAGE_KINDS.iter().find(|(n, _)| *n == kind)?;
        Some(make(k))
    }

    /// How a change is applied to the field.
    pub fn change_rule(self) -> ChangeRule {
        match self {
            Self::StageIsp(_) | Self::BoosterIsp(_) | Self::StageCutoff(_) | Self::WindScale => {
                ChangeRule::Percent
            }
            Self::StageThrust(_) | Self::BoosterThrust(_) => ChangeRule::InversePercent,
            Self::TurbulenceSeed => ChangeRule::AddWhole,
            _ => ChangeRule::Add,
        }
    }

    /// Unit of the change.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Glow | Self::StageInertMass(_) | Self::BoosterInertMass(_) => "kg",
            Self::StageIsp(_)
            | Self::StageThrust(_)
            | Self::BoosterIsp(_)
            | Self::BoosterThrust(_)
            | Self::StageCutoff(_)
            | Self::WindScale => "%",
            Self::TvcAngle | Self::WindAzimuth => "deg",
            Self::GustAmplitude => "mps",
            Self::GustAltitude => "m",
            Self::TurbulenceSeed => "",
            _ => "s",
        }
    }

    /// What a change does.
    pub fn description(self) -> &'static str {
        match self {
            Self::StageIgnition(StageNumber::FIRST) => {
                "shift of stage 1's ignition after the release: the drop's length"
            }
            Self::Glow => "kg added to the payload (GLOW changes by the same amount)",
            Self::StageIsp(_) => {
                "per cent change of vacuum Isp; propellant mass and burn time fixed, thrust scales (liquid engines given by mass flow: thrust fixed, mass flow down)"
            }
            Self::StageThrust(_) => {
                "per cent change of thrust; propellant and Isp fixed, burn time divided by 1 + change/100"
            }
            Self::StageInertMass(_) => "kg added to the stage's inert mass (propellant fixed)",
            Self::BoosterIsp(_) => {
                "per cent change of each booster's vacuum Isp (as stage{k}_isp)"
            }
            Self::BoosterThrust(_) => {
                "per cent change of each booster's thrust (as stage{k}_thrust)"
            }
            Self::BoosterInertMass(_) => {
                "kg added to each booster's inert mass (propellant fixed)"
            }
            Self::BoosterIgnition(_) => "shift of the group's ignition time",
            Self::StageCutoff(_) => {
                "per cent change of the cutoff's value (its condition's, else its time, else the propellant left; an orbital energy is negative: +1 % is less energy)"
            }
            Self::PitchoverStart => "shift of the pitch-over start time",
            Self::PitchoverEnd => "shift of the pitch-over end time",
            Self::StageIgnition(_) => {
                "shift of the ignition time; the stage below separates at ignition"
            }
            Self::TvcAngle => "degrees added to the pitch-over manoeuvre angle",
            Self::WindScale => "per cent change of the steady wind's speed at every altitude",
            Self::WindAzimuth => {
                "degrees the steady wind and the gust are turned, clockwise seen from above"
            }
            Self::GustAmplitude => "m/s added to the gust amplitude",
            Self::GustAltitude => "m added to the altitude where the gust starts",
            Self::TurbulenceSeed => {
                "whole numbers added to the turbulence seed: another realization"
            }
        }
    }

    /// The default range (change from nominal, in [`NamedParam::unit`]): the paper's
    /// Table 4 for its eleven; ±10 % of thrust; ±10 % of the inert mass's order (±50 kg);
    /// for the wind's, ±50 % of the steady wind, the whole circle in 15° steps, ±5 m/s and
    /// ±2 km of gust, and seeds +0 to +20.
    pub fn paper_range(self) -> (f64, f64) {
        match self {
            Self::Glow => (-100.0, 50.0),
            Self::StageIsp(_) => (-4.0, 4.0),
            Self::StageThrust(_) | Self::BoosterThrust(_) => (-10.0, 10.0),
            Self::StageInertMass(_) | Self::BoosterInertMass(_) => (-50.0, 50.0),
            Self::BoosterIsp(_) => (-4.0, 4.0),
            Self::StageCutoff(_) => (-1.0, 1.0),
            Self::TvcAngle => (-1.0, 1.0),
            Self::WindScale => (-50.0, 50.0),
            Self::WindAzimuth => (-180.0, 165.0),
            Self::GustAmplitude => (-5.0, 5.0),
            Self::GustAltitude => (-2000.0, 2000.0),
            Self::TurbulenceSeed => (0.0, 20.0),
            _ => (-10.0, 10.0),
        }
    }

    /// Points of the default range: 24 for the wind azimuth (every 15°), else 21.
    pub fn default_steps(self) -> usize {
        match self {
            Self::WindAzimuth => 24,
            _ => 21,
        }
    }

    /// The stage the parameter belongs to.
    pub fn stage(self) -> Option<StageNumber> {
        match self {
            Self::StageIsp(k)
            | Self::StageThrust(k)
            | Self::StageInertMass(k)
            | Self::StageIgnition(k)
            | Self::StageCutoff(k) => Some(k),
            _ => None,
        }
    }

    /// The mission field the parameter acts on.
    pub fn key_path(self, doc: &Value) -> Result<KeyPath, ParamError> {
        let text = match self {
            Self::Glow => "vehicle.payload.mass_kg".to_string(),
            // A liquid stage's engines: Isp, and the thrust at that Isp (the mass flow
            // follows); a solid motor's Isp, and its thrust through the burn time at the
            // same impulse.
            // Engines given by mass flow: Isp up at the same thrust is the mass flow down.
            Self::StageIsp(k) if has_engine(doc, k) && !engine_has(doc, k, "isp_vac_s") => {
                format!("vehicle.stage[{}].engine.mass_flow_kg_s", k.index())
            }
            Self::StageIsp(k) if has_engine(doc, k) => {
                format!("vehicle.stage[{}].engine.isp_vac_s", k.index())
            }
            Self::StageThrust(k) if has_engine(doc, k) => {
                format!("vehicle.stage[{}].engine.thrust_vac_n", k.index())
            }
            Self::BoosterIsp(g)
            | Self::BoosterThrust(g)
            | Self::BoosterInertMass(g)
            | Self::BoosterIgnition(g) => {
                let name = self.name();
                let index = usize::from(g) - 1;
                let group = doc
                    .get("vehicle")
                    .and_then(|v| v.get("booster"))
                    .and_then(Value::as_array)
                    .and_then(|b| b.get(index))
                    .ok_or_else(|| {
                        ParamError::new(&name, format!("the mission has no booster group {g}"))
                    })?;
                let table = format!("vehicle.booster[{index}]");
                let engine = group.get("engine");
                match self {
                    Self::BoosterIsp(_) => match engine {
                        Some(e) if e.get("isp_vac_s").is_none() => {
                            format!("{table}.engine.mass_flow_kg_s")
                        }
                        Some(_) => format!("{table}.engine.isp_vac_s"),
                        None => format!("{table}.motor.isp_vac_s"),
                    },
                    Self::BoosterThrust(_) => match engine {
                        Some(_) => format!("{table}.engine.thrust_vac_n"),
                        None => format!("{table}.motor.burn_time_s"),
                    },
                    Self::BoosterInertMass(_) => format!("{table}.gross_mass_kg"),
                    _ => format!("{table}.ignition_s"),
                }
            }
            Self::StageCutoff(k) => {
                let name = self.name();
                let cutoff = engine_table(doc, k)
                    .and_then(|e| e.get("cutoff"))
                    .ok_or_else(|| {
                        ParamError::new(
                            &name,
                            format!(
                                "vehicle.stage[{}] has no engine cutoff (engine.cutoff)",
                                k.index()
                            ),
                        )
                    })?;
                let field = [
                    "velocity_inertial_mps",
                    "apogee_altitude_km",
                    "orbital_energy_j_kg",
                    "time_s",
                    "propellant_left_kg",
                ]
                .into_iter()
                .find(|f| cutoff.get(*f).is_some())
                .ok_or_else(|| ParamError::new(&name, "the cutoff gives no value"))?;
                format!("vehicle.stage[{}].engine.cutoff.{field}", k.index())
            }
            Self::StageIsp(k) => format!("vehicle.stage[{}].motor.isp_vac_s", k.index()),
            Self::StageThrust(k) => format!("vehicle.stage[{}].motor.burn_time_s", k.index()),
            Self::StageInertMass(k) => format!("vehicle.stage[{}].gross_mass_kg", k.index()),
            Self::PitchoverStart => "flight.pitchover.start_s".into(),
            Self::PitchoverEnd => "flight.pitchover.end_s".into(),
            Self::TvcAngle => "flight.pitchover.angle_deg".into(),
            Self::WindScale => "environment.wind.scale".into(),
            Self::WindAzimuth => "environment.wind.rotation_deg".into(),
            Self::GustAmplitude => "environment.wind.gust.amplitude_mps".into(),
            Self::GustAltitude => "environment.wind.gust.altitude_m".into(),
            Self::TurbulenceSeed => "environment.wind.turbulence.seed".into(),
            Self::StageIgnition(stage) => {
                let name = self.name();
                // The file's entry whose `stage` is this one.
                let entries = KeyPath::parse("flight.ignition")?
                    .get(doc)
                    .and_then(Value::as_array)
                    .ok_or_else(|| {
                        ParamError::new(&name, "the mission has no [[flight.ignition]]")
                    })?;
                let index = entries
                    .iter()
                    .position(|e| {
                        e.get("stage").and_then(Value::as_integer)
                            == i64::try_from(stage.number()).ok()
                    })
                    .ok_or_else(|| {
                        let why = if stage == StageNumber::FIRST {
                            " (stage 1 lights at 0 s unless the flight starts in the air after a drop)"
                        } else {
                            ""
                        };
                        ParamError::new(
                            &name,
                            format!("no [[flight.ignition]] with stage = {stage}{why}"),
                        )
                    })?;
                // The field of the entry's rule: a clock time, an offset from apogee, a
                // coast after burnout (the file's serde mapping reads the trigger).
                let trigger = match entries[index].get("trigger") {
                    None => IgnitionTrigger::default(),
                    Some(v) => IgnitionTrigger::deserialize(v.clone()).map_err(|e| {
                        ParamError::new(
                            &format!("flight.ignition[{index}].trigger"),
                            e.to_string().trim(),
                        )
                    })?,
                };
                format!("flight.ignition[{index}].{}", trigger.time_field())
            }
        };
        KeyPath::parse(&text)
    }

    /// The field's value after a change `delta` from `nominal` (both in the field's units
    /// except for the per cent rules), for the field at `path` (a liquid stage's thrust is
    /// its own field, changed by per cent, where a solid's is its burn time, inversely).
    pub fn changed_value(self, path: &KeyPath, nominal: f64, delta: f64) -> f64 {
        let rule = match self {
            Self::StageThrust(_) | Self::BoosterThrust(_)
                if path.to_string().ends_with("thrust_vac_n") =>
            {
                ChangeRule::Percent
            }
            Self::StageIsp(_) | Self::BoosterIsp(_)
                if path.to_string().ends_with("mass_flow_kg_s") =>
            {
                ChangeRule::InversePercent
            }
            _ => self.change_rule(),
        };
        match rule {
            ChangeRule::Percent => nominal * (1.0 + delta / 100.0),
            ChangeRule::InversePercent => nominal / (1.0 + delta / 100.0),
            ChangeRule::Add => nominal + delta,
            ChangeRule::AddWhole => nominal + delta.floor(),
        }
    }
}

/// Stage `k`'s `[vehicle.stage.engine]` table in the mission file, if it has liquid
/// engines.
fn engine_table(doc: &Value, k: StageNumber) -> Option<&Value> {
    doc.get("vehicle")
        .and_then(|v| v.get("stage"))
        .and_then(Value::as_array)
        .and_then(|stages| stages.get(k.index()))
        .and_then(|s| s.get("engine"))
}

/// Whether stage `k` of the mission file has liquid engines.
fn has_engine(doc: &Value, k: StageNumber) -> bool {
    engine_table(doc, k).is_some()
}

/// Whether stage `k`'s engines give `field`.
fn engine_has(doc: &Value, k: StageNumber, field: &str) -> bool {
    engine_table(doc, k).is_some_and(|e| e.get(field).is_some())
}

impl<'de> Deserialize<'de> for NamedParam {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Self::from_name(&name).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown parameter {name:?}: a name of `lvs params` (glow, stage{{k}}_isp, stage{{k}}_thrust, stage{{k}}_inert_mass, stage{{k}}_ignition, stage{{k}}_cutoff, booster{{g}}_isp, booster{{g}}_thrust, booster{{g}}_inert_mass, booster{{g}}_ignition, pitchover_start, pitchover_end, tvc_angle, the wind's)"
            ))
        })
    }
}

/// How a named parameter's change from nominal is applied to its field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChangeRule {
    /// The change is added to the field, in the field's unit.
    Add,
    /// The change is a per cent of the field's nominal value.
    Percent,
    /// The field is divided by 1 + change/100 (a burn time, for a thrust change).
    InversePercent,
    /// The change's whole part (rounded down) is added: for a seed, so that every change
    /// gives another whole number.
    AddWhole,
}

impl fmt::Display for NamedParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A parameter given by the user: a named one, or a key path to any numeric field (changed
/// by adding `delta` in the field's own unit).
#[derive(Debug, Clone, PartialEq)]
pub enum Parameter {
    /// One of the paper's parameters.
    Named(NamedParam),
    /// Any numeric field.
    Path(KeyPath),
}

impl Parameter {
    /// Parses a name or a key path.
    pub fn parse(text: &str) -> Result<Self, ParamError> {
        match NamedParam::from_name(text) {
            Some(p) => Ok(Self::Named(p)),
            None => KeyPath::parse(text).map(Self::Path),
        }
    }

    /// Unit of a change: a named parameter's, a key path's field's (from its suffix).
    pub fn unit(&self) -> String {
        match self {
            Self::Named(p) => p.unit().to_string(),
            Self::Path(k) => field_unit(&k.to_string()).to_string(),
        }
    }

    /// What a change does.
    pub fn description(&self) -> &'static str {
        match self {
            Self::Named(p) => p.description(),
            Self::Path(_) => "change added to the field, in its own unit",
        }
    }

    /// The key path it acts on in `doc`.
    pub fn key_path(&self, doc: &Value) -> Result<KeyPath, ParamError> {
        match self {
            Self::Named(p) => p.key_path(doc),
            Self::Path(k) => Ok(k.clone()),
        }
    }

    /// Nominal value of the underlying field in `doc` (for a field the file may leave out,
    /// its [`KeyPath::omitted_value`]).
    pub fn nominal(&self, doc: &Value) -> Result<f64, ParamError> {
        let path = self.key_path(doc)?;
        match path.get(doc) {
            Some(v) => as_f64(v),
            None => path.omitted_value(doc),
        }
        .ok_or_else(|| ParamError::new(&path.to_string(), "no numeric value at this key path"))
    }

    /// Applies a change from nominal to `doc`; returns the new value of the field.
    pub fn apply(&self, doc: &mut Value, delta: f64) -> Result<f64, ParamError> {
        let nominal = self.nominal(doc)?;
        let path = self.key_path(doc)?;
        let value = match self {
            Self::Named(p) => p.changed_value(&path, nominal, delta),
            Self::Path(_) => nominal + delta,
        };
        // A field left out at its omitted value is added (`KeyPath::set`).
        path.set(doc, value)?;
        Ok(value)
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Named(p) => write!(f, "{p}"),
            Self::Path(k) => write!(f, "{k}"),
        }
    }
}

/// A TOML number (float or integer) as f64.
pub fn as_f64(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// One step of a key path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum KeySegment {
    /// A table key.
    Key(String),
    /// An array index (zero-based).
    Index(usize),
}

/// A dotted key path with zero-based indices: `vehicle.stage[2].motor.isp_vac_s`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyPath(pub Vec<KeySegment>);

impl KeyPath {
    /// Parses a key path.
    pub fn parse(text: &str) -> Result<Self, ParamError> {
        let bad = |why: &str| ParamError::new(text, why);
        let mut segments = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(i) => (&part[..i], &part[i..]),
                None => (part, ""),
            };
            let valid = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
            if key.is_empty() || !key.chars().all(valid) {
                return Err(bad(
                    "not a parameter name or key path (like vehicle.stage[0].motor.isp_vac_s)",
                ));
            }
            segments.push(KeySegment::Key(key.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(|| bad("unclosed '['"))?;
                let index = rest[1..close]
                    .parse::<usize>()
                    .map_err(|_| bad("an index must be a non-negative integer"))?;
                segments.push(KeySegment::Index(index));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(bad("unexpected text after ']'"));
                }
            }
        }
        Ok(Self(segments))
    }

    /// The value at this path, if any.
    pub fn get<'a>(&self, doc: &'a Value) -> Option<&'a Value> {
        self.0.iter().try_fold(doc, |v, s| match s {
            KeySegment::Key(k) => v.get(k.as_str()),
            KeySegment::Index(i) => v.get(*i),
        })
    }

    /// The existing value at this path, for changing it.
    fn existing_mut<'a>(&self, doc: &'a mut Value) -> Result<&'a mut Value, ParamError> {
        let mut v = doc;
        for s in &self.0 {
            v = match s {
                KeySegment::Key(k) => v.get_mut(k.as_str()),
                KeySegment::Index(i) => v.get_mut(*i),
            }
            .ok_or_else(|| ParamError::new(&self.to_string(), "no such key in the mission"))?;
        }
        Ok(v)
    }

    /// The table that holds the path's last key, if there is one.
    fn parent_table<'a>(&self, doc: &'a Value) -> Option<&'a toml::Table> {
        let (_, parent) = self.0.split_last()?;
        KeyPath(parent.to_vec()).get(doc)?.as_table()
    }

    /// Adds the numeric field `value` at a path whose last key is missing from an existing
    /// table.
    fn insert(&self, doc: &mut Value, value: f64) -> Result<(), ParamError> {
        self.insert_value(doc, Value::Float(value))
    }

    fn insert_value(&self, doc: &mut Value, value: Value) -> Result<(), ParamError> {
        let missing = || ParamError::new(&self.to_string(), "no such key in the mission");
        let Some((KeySegment::Key(last), parent)) = self.0.split_last() else {
            return Err(missing());
        };
        let table = KeyPath(parent.to_vec())
            .existing_mut(doc)?
            .as_table_mut()
            .ok_or_else(missing)?;
        table.insert(last.clone(), value);
        Ok(())
    }

    /// The text the loader takes for this mode when the file leaves it out (its table
    /// being there), for the modes a study compares: `flight.guidance_loop` (`closed`) and
    /// a closed-loop law's `top_ignition` (`planned`). So `--set flight.guidance_loop=open`
    /// works on any file.
    pub fn omitted_text(&self, doc: &Value) -> Option<&'static str> {
        self.parent_table(doc)?;
        let path = self.to_string();
        if path == "flight.guidance_loop" {
            return Some("closed");
        }
        let law = KeyPath(self.0[..self.0.len() - 1].to_vec());
        let closed_loop = law
            .get(doc)
            .and_then(|l| l.get("type"))
            .and_then(Value::as_str)
            == Some("closed_loop");
        (path.starts_with("flight.steering[") && path.ends_with(".law.top_ignition") && closed_loop)
            .then_some("planned")
    }

    /// The value the loader takes for this field when the file leaves it out (its table
    /// being there), for the optional fields a study or a search may change: the wind's
    /// scale 1, rotation 0° and turbulence seed 1, every `[navigation]` error 0, and
    /// `flight.steering_inclination_deg`, the inclination the steering aims at, the
    /// target's. So such a field can be freed, swept and tuned without first being written
    /// into the file.
    pub fn omitted_value(&self, doc: &Value) -> Option<f64> {
        self.parent_table(doc)?;
        match self.to_string().as_str() {
            "environment.wind.scale" | "environment.wind.turbulence.seed" => Some(1.0),
            "environment.wind.rotation_deg" => Some(0.0),
            path if path.strip_prefix("navigation.").is_some_and(|field| {
                crate::mission::config::NavigationConfig::FIELDS.contains(&field)
            }) =>
            {
                Some(0.0)
            }
            "flight.steering_inclination_deg" => KeyPath::parse("target.inclination_deg")
                .ok()?
                .get(doc)
                .and_then(as_f64),
            _ => None,
        }
    }

    /// Sets a numeric field to `value`: an existing one, or one the file leaves out at its
    /// [`KeyPath::omitted_value`] (added to its table).
    pub fn set(&self, doc: &mut Value, value: f64) -> Result<(), ParamError> {
        if self.get(doc).is_none() && self.omitted_value(doc).is_some() {
            return self.insert(doc, value);
        }
        let v = self.existing_mut(doc)?;
        if as_f64(v).is_none() {
            return Err(ParamError::new(&self.to_string(), "not a numeric field"));
        }
        *v = Value::Float(value);
        Ok(())
    }

    /// Sets a text field (a mode such as `flight.ignition[2].trigger`) to `text`: an existing
    /// one, or a mode the file leaves out at its [`KeyPath::omitted_text`] (added to its table).
    pub fn set_text(&self, doc: &mut Value, text: &str) -> Result<(), ParamError> {
        if self.get(doc).is_none() && self.omitted_text(doc).is_some() {
            return self.insert_value(doc, Value::String(text.to_string()));
        }
        let v = self.existing_mut(doc)?;
        if !v.is_str() {
            return Err(ParamError::new(&self.to_string(), "not a text field"));
        }
        *v = Value::String(text.to_string());
        Ok(())
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                KeySegment::Key(k) if i == 0 => write!(f, "{k}")?,
                KeySegment::Key(k) => write!(f, ".{k}")?,
                KeySegment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

/// Unit of a field, from the suffix of its key, which by the mission files' convention
/// names it (`…isp_vac_s` → `s`, `…mass_kg` → `kg`, `…azimuth_deg` → `deg`).
/// A key without a suffix (`environment.wind.scale`) has no unit: "".
pub fn field_unit(key: &str) -> &str {
    let last = key.rsplit('.').next().unwrap_or(key);
    // An element of an array field has the array's unit (`velocity_ned_mps[1]` → `mps`).
    let last = last.split('[').next().unwrap_or(last);
    // The units of two parts (a rate, a ratio) before the one-part ones.
    const COMPOUND: [&str; 8] = [
        "kg_s", "kg_m2", "kg_m3", "m3_s2", "j_kg", "rad_s", "deg_s", "m_s2",
    ];
    if let Some(unit) = COMPOUND
        .iter()
        .find(|u| last.len() > u.len() && last.ends_with(&format!("_{u}")))
    {
        return &last[last.len() - unit.len()..];
    }
    match last.rsplit_once('_') {
        Some((_, unit)) => unit,
        None => "",
    }
}

/// `table.key` for a message, the key quoted when it is not a bare TOML key:
/// `dispersions.stage1_isp`, `targeting.bounds."flight.pitchover.end_s"`.
pub fn key_in_table(table: &str, key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        format!("{table}.{key}")
    } else {
        format!("{table}.{key:?}")
    }
}

/// A parameter that cannot be resolved or applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{parameter}: {reason}")]
pub struct ParamError {
    /// The parameter or key path as given.
    pub parameter: String,
    /// Why.
    pub reason: String,
}

impl ParamError {
    fn new(parameter: &str, reason: impl Into<String>) -> Self {
        Self {
            parameter: parameter.to_string(),
            reason: reason.into(),
        }
    }
}

/// The distribution of a parameter's change from nominal, in the parameter's unit
/// (validated: finite, σ > 0, min < max). Serialized tagged by `distribution`
/// (`mc_summary.json`); the file's `[dispersions]` are read through their own config type.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum Distribution {
    /// Normal.
    Normal {
        /// Mean change.
        mean: f64,
        /// Standard deviation.
        sigma: f64,
    },
    /// Uniform on `[min, max]`.
    Uniform {
        /// Smallest change.
        min: f64,
        /// Largest change.
        max: f64,
    },
    /// Normal redrawn until it falls in `[min, max]`; `min <= mean <= max` and
    /// `max - min >= sigma`, so at least a third of the draws are accepted.
    TruncatedNormal {
        /// Mean change before truncation.
        mean: f64,
        /// Standard deviation before truncation.
        sigma: f64,
        /// Smallest change.
        min: f64,
        /// Largest change.
        max: f64,
    },
}

/// One Monte Carlo dispersion: a parameter and the distribution of its change.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersion {
    /// The parameter.
    pub param: Parameter,
    /// Its change from nominal.
    pub distribution: Distribution,
}

impl Dispersion {
    /// Column name for the drawn change, with its unit: `stage1_isp_delta_pct`,
    /// `glow_delta_kg`, or `<key path>_delta` for a key path (whose name carries the unit).
    pub fn column_name(&self) -> String {
        match &self.param {
            Parameter::Named(p) => match p.change_rule() {
                ChangeRule::Percent | ChangeRule::InversePercent => {
                    format!("{}_delta_pct", p.name())
                }
                ChangeRule::Add => format!("{}_delta_{}", p.name(), p.unit()),
                ChangeRule::AddWhole => format!("{}_delta", p.name()),
            },
            Parameter::Path(k) => format!("{k}_delta"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_units_of_two_parts_are_read_whole() {
        assert_eq!(field_unit("vehicle.stage[0].engine.mass_flow_kg_s"), "kg_s");
        assert_eq!(field_unit("initial_state.velocity_ned_mps[1]"), "mps");
        assert_eq!(field_unit("flight.steering[0].law.pitch_deg[5]"), "deg");
        assert_eq!(field_unit("environment.gravity.mu_m3_s2"), "m3_s2");
        assert_eq!(field_unit("vehicle.stage[0].motor.isp_vac_s"), "s");
        assert_eq!(field_unit("vehicle.payload.mass_kg"), "kg");
        assert_eq!(field_unit("environment.wind.scale"), "");
    }

    #[test]
    fn a_liquid_stages_isp_by_mass_flow_changes_inversely() {
        let mut doc: Value = toml::from_str(
            "[[vehicle.stage]]\nengine = { thrust_vac_n = 1e6, mass_flow_kg_s = 300.0 }",
        )
        .unwrap();
        let isp = Parameter::Named(NamedParam::StageIsp(StageNumber::FIRST));
        assert_eq!(
            isp.key_path(&doc).unwrap().to_string(),
            "vehicle.stage[0].engine.mass_flow_kg_s"
        );
        let v = isp.apply(&mut doc, 4.0).unwrap();
        assert!((v - 300.0 / 1.04).abs() < 1e-12);
    }

    fn doc() -> Value {
        toml::from_str(
            r#"
            [vehicle.payload]
            mass_kg = 302
            [[vehicle.stage]]
            motor = { isp_vac_s = 262.0 }
            [[vehicle.stage]]
            motor = { isp_vac_s = 288.0 }
            [flight.pitchover]
            start_s = 8.0
            end_s = 18.0
            angle_deg = 4.75
            [[flight.ignition]]
            stage = 2
            time_s = 62.0
            "#,
        )
        .unwrap()
    }

    #[test]
    fn key_paths_round_trip_and_reject_nonsense() {
        let k = KeyPath::parse("vehicle.stage[3].motor.isp_vac_s").unwrap();
        assert_eq!(k.to_string(), "vehicle.stage[3].motor.isp_vac_s");
        for bad in ["", "a..b", "a[", "a[x]", "a[1]b", "a b"] {
            assert!(KeyPath::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn named_parameters_follow_their_rules() {
        let mut d = doc();
        let v = Parameter::parse("stage2_isp")
            .unwrap()
            .apply(&mut d, -2.0)
            .unwrap();
        assert!((v - 288.0 * 0.98).abs() < 1e-12);
        let v = Parameter::parse("glow")
            .unwrap()
            .apply(&mut d, 50.0)
            .unwrap();
        assert_eq!(v, 352.0);
        let v = Parameter::parse("stage2_ignition")
            .unwrap()
            .apply(&mut d, 5.0)
            .unwrap();
        assert_eq!(v, 67.0);
        let v = Parameter::parse("tvc_angle")
            .unwrap()
            .apply(&mut d, 0.5)
            .unwrap();
        assert_eq!(v, 5.25);
        assert!(Parameter::parse("stage3_ignition")
            .unwrap()
            .apply(&mut d, 1.0)
            .is_err());
        assert!(Parameter::parse("stage3_isp")
            .unwrap()
            .apply(&mut d, 1.0)
            .is_err());
    }

    #[test]
    fn key_path_parameters_add_in_the_fields_unit() {
        let mut d = doc();
        let p = Parameter::parse("flight.pitchover.end_s").unwrap();
        assert_eq!(p.apply(&mut d, -3.0).unwrap(), 15.0);
        assert!(Parameter::parse("flight.pitchover.nope")
            .unwrap()
            .apply(&mut d, 1.0)
            .is_err());
        assert!(Parameter::parse("flight.pitchover")
            .unwrap()
            .apply(&mut d, 1.0)
            .is_err());
    }

    #[test]
    fn names_and_serde_agree() {
        let k = |n: usize| StageNumber::new(n).unwrap();
        let others = [
            NamedParam::StageThrust(k(1)),
            NamedParam::StageInertMass(k(7)),
            NamedParam::StageIsp(k(12)),
            NamedParam::StageIgnition(k(5)),
            NamedParam::StageIgnition(k(1)),
            NamedParam::BoosterIsp(1),
            NamedParam::BoosterThrust(2),
            NamedParam::BoosterInertMass(3),
            NamedParam::BoosterIgnition(12),
            NamedParam::StageCutoff(k(2)),
        ];
        for p in NamedParam::paper()
            .into_iter()
            .chain(NamedParam::WIND)
            .chain(others)
        {
            let parsed: NamedParam =
                Deserialize::deserialize(toml::Value::String(p.name())).unwrap();
            assert_eq!(parsed, p);
            assert_eq!(NamedParam::from_name(&p.name()), Some(p));
        }
        assert_eq!(
            NamedParam::paper().map(|p| p.name()).join(","),
            "glow,stage1_isp,stage2_isp,stage3_isp,stage4_isp,pitchover_end,pitchover_start,\
             stage2_ignition,stage3_ignition,stage4_ignition,tvc_angle"
        );
        for bad in [
            "stage0_isp",
            "stage01_isp",
            "booster0_isp",
            "booster01_isp",
            "booster_isp",
            "booster1_burn",
            "stage2_burn",
            "stage_isp",
            "stagex_isp",
            "stage2isp",
            "glow2",
        ] {
            assert_eq!(NamedParam::from_name(bad), None, "{bad}");
        }
    }

    #[test]
    fn thrust_and_inert_mass_act_on_burn_time_and_gross_mass() {
        let mut d = doc();
        d["vehicle"]["stage"][1]["motor"]
            .as_table_mut()
            .unwrap()
            .insert("burn_time_s".into(), Value::Float(66.0));
        d["vehicle"]["stage"][1]
            .as_table_mut()
            .unwrap()
            .insert("gross_mass_kg".into(), Value::Float(7032.0));
        let thrust = Parameter::parse("stage2_thrust").unwrap();
        assert_eq!(thrust.apply(&mut d, 10.0).unwrap(), 66.0 / 1.1);
        let inert = Parameter::parse("stage2_inert_mass").unwrap();
        assert_eq!(inert.apply(&mut d, -32.0).unwrap(), 7000.0);
        assert!(Parameter::parse("stage3_thrust")
            .unwrap()
            .apply(&mut d, 1.0)
            .is_err());
    }
}
