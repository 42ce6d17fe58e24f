//! A mission's targeting problem: the free parameters with their bounds and the goals on the
//! insertion, read from `[targeting]` (or given on the command line), and the flights that
//! evaluate it with the [`crate::targeting`] solver.
//!
//! A free parameter is a field of the mission file (a named parameter stands for its field:
//! `stage4_ignition` is `flight.ignition[2].time_s` under a clock rule); its values and
//! bounds are the field's own, in the file's unit. A goal is an insertion quantity with a
//! wanted value and a tolerance; the value defaults to the `[target]` one.

use crate::record::InsertionRecord;
use crate::targeting::{solve, FreeParameter, Goal, Solution, SolverOptions, TargetingError};
use lv_core::dynamics::Dof;
use lv_core::flight::{fly, Flight, FlightOptions, Insertion};
use lv_core::mission::{MissionDocument, Target};
use lv_core::params::{key_in_table, KeyPath, Parameter};
use lv_core::MissionError;

/// Flights one targeting run may use when the mission does not say.
pub const DEFAULT_MAX_FLIGHTS: usize = 40;

/// Finite-difference step as a fraction of each free parameter's scale. A change of an
/// event time moves the fixed-step integration grid behind it, which puts about 1 m of
/// noise on the insertion altitude; with 1 % of a 1 s scale (10 ms) that noise is about
/// 1 % of the derivative, where 0.1 % (1 ms) gave derivatives of the wrong sign.
pub const FD_RELATIVE_STEP: f64 = 1e-2;

/// An insertion quantity a goal can be put on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GoalQuantity {
    /// Geodetic altitude at insertion, m.
    AltGeodeticM,
    /// Radius at insertion less the equatorial radius, m.
    RadialAltM,
    /// Mean altitude of the orbit: semi-major axis less the equatorial radius, m.
    MeanAltM,
    /// Inertial speed, m/s.
    VInertialMps,
    /// Inertial flight-path angle, deg.
    GammaInertialDeg,
    /// Inclination, deg.
    InclinationDeg,
    /// Eccentricity, targeted as e·cos ν (see [`GoalQuantity::measure`]).
    Ecc,
    /// Perigee altitude above the equatorial radius, m.
    PerigeeAltM,
    /// Apogee altitude above the equatorial radius, m.
    ApogeeAltM,
}

impl GoalQuantity {
    /// Every quantity, in report order.
    pub const ALL: [Self; 9] = [
        Self::AltGeodeticM,
        Self::RadialAltM,
        Self::MeanAltM,
        Self::VInertialMps,
        Self::GammaInertialDeg,
        Self::InclinationDeg,
        Self::Ecc,
        Self::PerigeeAltM,
        Self::ApogeeAltM,
    ];

    /// The name, as in the insertion columns of `sweep.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Self::AltGeodeticM => "alt_geodetic_m",
            Self::RadialAltM => "radial_alt_m",
            Self::MeanAltM => "mean_alt_m",
            Self::VInertialMps => "v_inertial_mps",
            Self::GammaInertialDeg => "gamma_inertial_deg",
            Self::InclinationDeg => "inclination_deg",
            Self::Ecc => "ecc",
            Self::PerigeeAltM => "perigee_alt_m",
            Self::ApogeeAltM => "apogee_alt_m",
        }
    }

    /// The quantity of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }

    /// Tolerance when none is given, in the quantity's unit: 50 m for the altitudes at
    /// insertion and the mean altitude, 0.5 m/s, 0.005°, 0.005°, 0.0005, 100 m for perigee
    /// and apogee (half the targeting accuracy an upper stage is expected to reach).
    pub fn default_tolerance(self) -> f64 {
        match self {
            Self::AltGeodeticM | Self::RadialAltM | Self::MeanAltM => 50.0,
            Self::VInertialMps => 0.5,
            Self::GammaInertialDeg | Self::InclinationDeg => 0.005,
            Self::Ecc => 5e-4,
            Self::PerigeeAltM | Self::ApogeeAltM => 100.0,
        }
    }

    /// The `[target]` value, in the quantity's unit (0 for the flight-path angle; none for
    /// the geodetic altitude, which `[target]` does not give: its altitude is the orbit's;
    /// for the radial altitude, the target's altitude when the target is circular).
    pub fn target_value(self, target: Option<&Target>) -> Option<f64> {
        match self {
            Self::GammaInertialDeg => Some(0.0),
            Self::AltGeodeticM => None,
            Self::RadialAltM => target
                .filter(|t| t.eccentricity == 0.0)
                .map(|t| t.mean_altitude_m),
            Self::MeanAltM => target.map(|t| t.mean_altitude_m),
            Self::VInertialMps => target.map(|t| t.velocity_mps),
            Self::InclinationDeg => target.map(|t| t.inclination_rad.to_degrees()),
            Self::Ecc => target.map(|t| t.eccentricity),
            Self::PerigeeAltM => target.map(Target::perigee_altitude_m),
            Self::ApogeeAltM => target.map(Target::apogee_altitude_m),
        }
    }

    /// The value compared with the goal. The eccentricity is measured as e·cos ν, its
    /// component along the insertion radius: it is smooth where e is not (at e = 0), and a
    /// goal e₀ > 0 means insertion at the perigee of an orbit of eccentricity e₀. With the
    /// flight-path angle also a goal (which drives e·sin ν), both vanish only at e = 0.
    pub fn measure(self, i: &Insertion) -> f64 {
        match self {
            Self::Ecc => i.elements.eccentricity * i.elements.true_anomaly_rad.cos(),
            _ => self.value(i),
        }
    }

    /// The quantity at an insertion, in its unit.
    pub fn value(self, i: &Insertion) -> f64 {
        match self {
            Self::AltGeodeticM => i.alt_geodetic_m,
            Self::RadialAltM => i.radial_alt_m,
            Self::MeanAltM => i.elements.mean_altitude_m(),
            Self::VInertialMps => i.v_inertial_mps,
            Self::GammaInertialDeg => i.gamma_inertial_rad.to_degrees(),
            Self::InclinationDeg => i.elements.inclination_rad.to_degrees(),
            Self::Ecc => i.elements.eccentricity,
            Self::PerigeeAltM => i.elements.perigee_altitude_m(),
            Self::ApogeeAltM => i.elements.apogee_altitude_m(),
        }
    }
}

/// One free parameter of a problem.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpec {
    /// As written (a parameter name or a key path).
    pub name: String,
    /// The field it changes.
    pub path: KeyPath,
    /// The field's value in the mission, where the search starts.
    pub start: f64,
    /// Smallest value, in the field's unit.
    pub lower: f64,
    /// Largest value.
    pub upper: f64,
    /// Typical size of a change.
    pub scale: f64,
}

/// One goal of a problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalSpec {
    /// What.
    pub quantity: GoalQuantity,
    /// Wanted value, in the quantity's unit.
    pub value: f64,
    /// Largest acceptable |miss|.
    pub tolerance: f64,
}

impl GoalSpec {
    /// The wanted value and tolerance for reports: `741300 ± 10`.
    pub fn wanted(&self) -> String {
        format!(
            "{} ± {}",
            short_number(self.value),
            short_number(self.tolerance)
        )
    }
}

/// `radial_alt_m = 741300 ± 10`.
impl std::fmt::Display for GoalSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {}", self.quantity.name(), self.wanted())
    }
}

/// A goal as asked for, before checking: `radial_alt_m=741300+-50` on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalRequest {
    /// Quantity name.
    pub quantity: String,
    /// Wanted value (default: the `[target]` value).
    pub value: Option<f64>,
    /// Tolerance (default: [`GoalQuantity::default_tolerance`]).
    pub tolerance: Option<f64>,
}

/// What the command line puts in place of the mission's `[targeting]` lists.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// `--free`.
    pub free: Option<Vec<String>>,
    /// `--goal`.
    pub goals: Option<Vec<GoalRequest>>,
}

/// How the freedom left by the goals is used, for the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freedom {
    /// As many goals as free parameters: the goals fix the solution.
    Square,
    /// More goals than free parameters: the sum of squared misses over tolerances is
    /// minimized.
    LeastSquares,
    /// Fewer goals: of the parameters that meet them, those nearest the start (in units of
    /// each one's scale) are taken.
    SmallestChange,
}

impl Freedom {
    /// A sentence for the report.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Square => "as many goals as free parameters: the goals fix the solution",
            Self::LeastSquares => {
                "more goals than free parameters: least squares of the misses over their tolerances"
            }
            Self::SmallestChange => {
                "fewer goals than free parameters: cost = the change from the starting values \
                 (in units of each parameter's scale), made as small as the goals allow"
            }
        }
    }
}

/// A checked targeting problem.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetingProblem {
    /// Free parameters.
    pub free: Vec<FreeSpec>,
    /// Goals.
    pub goals: Vec<GoalSpec>,
    /// Most flights.
    pub max_flights: usize,
    /// Model flown.
    pub dof: Dof,
}

/// What one flight of a targeting run gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The free parameters' values.
    pub x: Vec<f64>,
    /// The insertion, when the flight reached one.
    pub insertion: Option<InsertionRecord>,
}

/// A targeting run that met its goals.
#[derive(Debug, Clone)]
pub struct Targeted {
    /// The solver's result.
    pub solution: Solution,
    /// The mission with the solution's values.
    pub document: MissionDocument,
    /// The insertion there.
    pub insertion: InsertionRecord,
    /// Every flight, in order (the first is the mission as given).
    pub evaluations: Vec<Evaluation>,
}

/// A targeting run that did not.
#[derive(Debug, Clone)]
pub struct NotTargeted {
    /// Why.
    pub error: Box<TargetingError>,
    /// Every flight, in order.
    pub evaluations: Vec<Evaluation>,
}

impl TargetingProblem {
    /// The problem of `doc`: `[targeting]` with the command line's lists in place of its own.
    /// Errors name the key path (`targeting.bounds.stage4_ignition`, or `--free` / `--goal`
    /// for what came from the command line).
    pub fn from_document(
        doc: &MissionDocument,
        overrides: &Overrides,
        dof: Dof,
    ) -> Result<Self, MissionError> {
        let config = doc.config()?;
        let mission = doc.build()?;
        let section = config.targeting.unwrap_or_default();
        let err = |key: &str, reason: String| MissionError {
            source_name: doc.source_name.clone(),
            key_path: key.to_string(),
            reason,
        };
        // Every bounds entry names a field, also those not free here (kept for `--free`):
        // a misspelt key would otherwise never apply.
        for (name, b) in &section.bounds {
            let key = key_in_table("targeting.bounds", name);
            Parameter::parse(name)
                .and_then(|p| p.key_path(&doc.value))
                .and_then(|path| Parameter::Path(path).nominal(&doc.value))
                .map_err(|e| err(&key, e.to_string()))?;
            if !(b.lower.is_finite() && b.upper.is_finite() && b.lower < b.upper) {
                return Err(err(
                    &key,
                    format!("needs finite lower < upper, got [{}, {}]", b.lower, b.upper),
                ));
            }
        }
        let (free_names, free_key) = match &overrides.free {
            Some(f) => (f.clone(), "--free"),
            None => (section.free.clone(), "targeting.free"),
        };
        if free_names.is_empty() {
            return Err(err(
                free_key,
                "no free parameters: give --free NAME[,NAME...] or `free = [...]` under [targeting]"
                    .into(),
            ));
        }
        let mut free: Vec<FreeSpec> = Vec::new();
        for name in &free_names {
            let path = Parameter::parse(name)
                .and_then(|p| p.key_path(&doc.value))
                .map_err(|e| err(free_key, e.to_string()))?;
            let start = Parameter::Path(path.clone())
                .nominal(&doc.value)
                .map_err(|e| err(free_key, format!("{name}: {e}")))?;
            if free.iter().any(|f| f.path == path) {
                return Err(err(free_key, format!("{name}: {path} is free twice")));
            }
            let key = key_in_table("targeting.bounds", name);
            let b = section
                .bounds
                .get(name)
                .or_else(|| section.bounds.get(&path.to_string()))
                .ok_or_else(|| {
                    err(
                        &key,
                        format!(
                            "free parameter {name} has no bounds: add `{} = {{ lower = ..., \
                             upper = ... }}` under [targeting.bounds] (in the unit of {path})",
                            &key["targeting.bounds.".len()..]
                        ),
                    )
                })?;
            if !(b.lower.is_finite() && b.upper.is_finite() && b.lower < b.upper) {
                return Err(err(
                    &key,
                    format!("needs finite lower < upper, got [{}, {}]", b.lower, b.upper),
                ));
            }
            let scale = b.scale.unwrap_or((b.upper - b.lower) / 10.0);
            if !(scale.is_finite() && scale > 0.0) {
                return Err(err(
                    &format!("{key}.scale"),
                    format!("must be > 0, got {scale}"),
                ));
            }
            if !(b.lower..=b.upper).contains(&start) {
                return Err(err(
                    &key,
                    format!(
                        "{path} starts at {start}, outside its bounds [{}, {}]",
                        b.lower, b.upper
                    ),
                ));
            }
            free.push(FreeSpec {
                name: name.clone(),
                path,
                start,
                lower: b.lower,
                upper: b.upper,
                scale,
            });
        }
        let (requests, goal_key): (Vec<GoalRequest>, Option<&str>) = match &overrides.goals {
            Some(g) => (g.clone(), Some("--goal")),
            None => (
                section
                    .goals
                    .iter()
                    .map(|(q, g)| GoalRequest {
                        quantity: q.clone(),
                        value: g.value,
                        tolerance: g.tolerance,
                    })
                    .collect(),
                None,
            ),
        };
        let goal_key =
            |q: &str| goal_key.map_or_else(|| key_in_table("targeting.goals", q), String::from);
        if requests.is_empty() {
            return Err(err(
                if overrides.goals.is_some() {
                    "--goal"
                } else {
                    "targeting.goals"
                },
                "no goals: give --goal QUANTITY=VALUE[,...] or [targeting.goals]".into(),
            ));
        }
        let mut goals: Vec<GoalSpec> = Vec::new();
        for r in &requests {
            let key = goal_key(&r.quantity);
            let names = GoalQuantity::ALL.map(GoalQuantity::name).join(", ");
            let quantity = GoalQuantity::from_name(&r.quantity).ok_or_else(|| {
                err(
                    &key,
                    format!("unknown quantity {:?}; one of {names}", r.quantity),
                )
            })?;
            if goals.iter().any(|g| g.quantity == quantity) {
                return Err(err(&key, format!("{} is a goal twice", r.quantity)));
            }
            let value = r
                .value
                .or_else(|| quantity.target_value(mission.target.as_ref()))
                .ok_or_else(|| {
                    err(
                        &key,
                        format!("{} needs a value ([target] gives none)", r.quantity),
                    )
                })?;
            let tolerance = r.tolerance.unwrap_or(quantity.default_tolerance());
            if !(value.is_finite() && tolerance.is_finite() && tolerance > 0.0) {
                return Err(err(
                    &key,
                    format!("needs a finite value and a tolerance > 0, got {value} ± {tolerance}"),
                ));
            }
            goals.push(GoalSpec {
                quantity,
                value,
                tolerance,
            });
        }
        let max_flights = section.max_flights.unwrap_or(DEFAULT_MAX_FLIGHTS);
        if max_flights < free.len() + 2 {
            return Err(err(
                "targeting.max_flights",
                format!(
                    "{max_flights} flights cannot take one step with {} free parameters (at least {})",
                    free.len(),
                    free.len() + 2
                ),
            ));
        }
        Ok(Self {
            free,
            goals,
            max_flights,
            dof,
        })
    }

    /// How the freedom left by the goals is used.
    pub fn freedom(&self) -> Freedom {
        use std::cmp::Ordering::*;
        match self.goals.len().cmp(&self.free.len()) {
            Equal => Freedom::Square,
            Greater => Freedom::LeastSquares,
            Less => Freedom::SmallestChange,
        }
    }

    /// `doc` with the free parameters at `x`.
    pub fn with_values(&self, doc: &MissionDocument, x: &[f64]) -> Result<MissionDocument, String> {
        let mut d = doc.clone();
        for (f, v) in self.free.iter().zip(x) {
            d.set_value(&f.path, *v).map_err(|e| e.to_string())?;
        }
        Ok(d)
    }

    /// Re-targets `doc`, starting from its own values of the free parameters (clamped to
    /// their bounds). Each evaluation is one flight.
    pub fn solve(&self, doc: &MissionDocument) -> Result<Targeted, NotTargeted> {
        self.solve_observed(doc, |_| {})
    }

    /// [`TargetingProblem::solve`], handing each flight to `observe` once it is evaluated
    /// (the first is `doc` as given, when its free values are within their bounds).
    pub fn solve_observed(
        &self,
        doc: &MissionDocument,
        mut observe: impl FnMut(Flight),
    ) -> Result<Targeted, NotTargeted> {
        let mut evaluations = Vec::new();
        let mut free = Vec::with_capacity(self.free.len());
        for f in &self.free {
            let start = Parameter::Path(f.path.clone())
                .nominal(&doc.value)
                .map_err(|e| NotTargeted {
                    error: Box::new(TargetingError::Setup(e.to_string())),
                    evaluations: Vec::new(),
                })?;
            free.push(FreeParameter {
                name: f.name.clone(),
                start,
                lower: f.lower,
                upper: f.upper,
                scale: f.scale,
            });
        }
        let goals: Vec<Goal> = self
            .goals
            .iter()
            .map(|g| Goal {
                name: g.quantity.name().to_string(),
                tolerance: g.tolerance,
            })
            .collect();
        let options = SolverOptions {
            max_evaluations: self.max_flights,
            relative_step: FD_RELATIVE_STEP,
        };
        let result = solve(&free, &goals, options, |x| {
            let d = self.with_values(doc, x)?;
            let m = d.build().map_err(|e| e.to_string())?;
            let f = fly(&m, FlightOptions { dof: self.dof });
            evaluations.push(Evaluation {
                x: x.to_vec(),
                insertion: InsertionRecord::from_flight(&f),
            });
            let residuals = match f.insertion.as_ref() {
                Some(i) => Ok(self
                    .goals
                    .iter()
                    .map(|g| g.quantity.measure(i) - g.value)
                    .collect()),
                None => Err(format!(
                    "the flight ended without insertion (status {})",
                    f.status.name()
                )),
            };
            observe(f);
            residuals
        });
        match result {
            Ok(solution) => {
                let insertion = evaluations
                    .iter()
                    .rev()
                    .find(|e| e.x == solution.x)
                    .and_then(|e| e.insertion)
                    .expect("the solution was flown and reached insertion");
                let document = self
                    .with_values(doc, &solution.x)
                    .expect("the solution's values were applied before");
                Ok(Targeted {
                    solution,
                    document,
                    insertion,
                    evaluations,
                })
            }
            Err(error) => Err(NotTargeted {
                error: Box::new(error),
                evaluations,
            }),
        }
    }
}

impl Targeted {
    /// The tuned mission as TOML: `doc`'s text with the solution's values (and any other
    /// changes `doc` carries) in place, a comment beside each free value saying where it
    /// started, and a note before `[targeting]` saying how they were found; `how` is the
    /// command that found them, for the note.
    pub fn tuned_text(
        &self,
        problem: &TargetingProblem,
        how: &str,
    ) -> Result<String, MissionError> {
        let start = &self.solution.iterations[0].x;
        let flights = self.solution.evaluations;
        let comments: Vec<(KeyPath, String)> = problem
            .free
            .iter()
            .zip(start)
            .map(|(f, s)| (f.path.clone(), format!("lvs target (from {s})")))
            .collect();
        let mut lines = vec![
            format!("{NOTE_WORD} the free values below were found by `{how}`"),
            format!(
                "{NOTE_WORD} ({} flights, {}); from the start values:",
                flights, problem.dof
            ),
        ];
        for ((f, s), x) in problem.free.iter().zip(start).zip(&self.solution.x) {
            lines.push(format!("{NOTE_WORD}   {} = {s} -> {x}", f.path));
        }
        lines.push(format!("{NOTE_WORD} insertion against the goals:"));
        let values = insertion_values(&self.insertion);
        for g in &problem.goals {
            lines.push(format!(
                "{NOTE_WORD}   {} = {} (goal {})",
                g.quantity.name(),
                short_number(values(g.quantity)),
                g.wanted()
            ));
        }
        let targeting = KeyPath::parse("targeting").expect("a valid key path");
        self.document
            .to_toml_text(&comments, Some((&targeting, &lines)))
    }
}

/// First word of the note lines `lvs target` writes (earlier ones are replaced).
const NOTE_WORD: &str = "lvs-target:";

/// The goal quantities of an insertion record (the eccentricity as e, not e·cos ν).
pub fn insertion_values(i: &InsertionRecord) -> impl Fn(GoalQuantity) -> f64 + '_ {
    move |q| match q {
        GoalQuantity::AltGeodeticM => i.alt_geodetic_m,
        GoalQuantity::RadialAltM => i.radial_alt_m,
        GoalQuantity::MeanAltM => i.mean_alt_m,
        GoalQuantity::VInertialMps => i.v_inertial_mps,
        GoalQuantity::GammaInertialDeg => i.gamma_inertial_deg,
        GoalQuantity::InclinationDeg => i.inclination_deg,
        GoalQuantity::Ecc => i.ecc,
        GoalQuantity::PerigeeAltM => i.perigee_alt_m,
        GoalQuantity::ApogeeAltM => i.apogee_alt_m,
    }
}

/// `v` to 10 significant digits, trailing zeros dropped (98.30000000000001 → 98.3), for
/// reports.
pub fn short_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (9 - v.abs().log10().floor() as i32).clamp(0, 15) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_keep_ten_significant_digits() {
        assert_eq!(short_number(98.30000000000001), "98.3");
        assert_eq!(short_number(741300.43125), "741300.4313");
        assert_eq!(short_number(-0.000375990764232), "-0.0003759907642");
        assert_eq!(short_number(50.0), "50");
        assert_eq!(short_number(0.0), "0");
    }
}
