//! One record per case, and the typed rows of `sweep.csv` and `mc.csv`.

use crate::table::{header, Num};
use lv_core::flight::{Flight, FlightStatus, Insertion};
use lv_core::mission::Target;
use lv_core::params::Dispersion;
use serde::{Deserialize, Serialize};

/// The state at insertion as every output reports it, in output units (m, m/s, deg): the
/// insertion columns of `sweep.csv` and `mc.csv` ([`InsertionCells`]), the `insertion`
/// object of `summary.json` (this record serialized, where two names differ: `t_s` and
/// `eccentricity`) and the arrays of the Python API ([`InsertionRecord::values`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InsertionRecord {
    /// Insertion time, s.
    #[serde(rename = "t_s")]
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub t_insertion_s: f64,
    /// Geodetic altitude at insertion, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub alt_geodetic_m: f64,
    /// Radius at insertion less the equatorial radius, m (for a circular orbit, its
    /// altitude as launch providers quote it).
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub radial_alt_m: f64,
    /// Inertial speed, m/s.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub v_inertial_mps: f64,
    /// Inertial flight-path angle, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub gamma_inertial_deg: f64,
    /// Inclination, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub inclination_deg: f64,
    /// Mean altitude of the orbit (semi-major axis less the equatorial radius), m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub mean_alt_m: f64,
    /// Perigee altitude above the equatorial radius, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub perigee_alt_m: f64,
    /// Apogee altitude above the equatorial radius, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub apogee_alt_m: f64,
    /// Eccentricity.
    #[serde(rename = "eccentricity")]
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub ecc: f64,
    /// Semi-major axis, m.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub semi_major_axis_m: f64,
    /// Right ascension of the ascending node, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub raan_deg: f64,
    /// Argument of perigee, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub arg_perigee_deg: f64,
    /// True anomaly, deg.
    #[serde(deserialize_with = "crate::table::f64_or_nan")]
    pub true_anomaly_deg: f64,
}

impl InsertionRecord {
    /// The record of a flight's insertion.
    pub fn of(i: &Insertion) -> Self {
        let e = &i.elements;
        Self {
            t_insertion_s: i.t_s,
            alt_geodetic_m: i.alt_geodetic_m,
            radial_alt_m: i.radial_alt_m,
            v_inertial_mps: i.v_inertial_mps,
            gamma_inertial_deg: i.gamma_inertial_rad.to_degrees(),
            inclination_deg: e.inclination_rad.to_degrees(),
            mean_alt_m: e.mean_altitude_m(),
            perigee_alt_m: e.perigee_altitude_m(),
            apogee_alt_m: e.apogee_altitude_m(),
            ecc: e.eccentricity,
            semi_major_axis_m: e.semi_major_axis_m,
            raan_deg: e.raan_rad.to_degrees(),
            arg_perigee_deg: e.arg_perigee_rad.to_degrees(),
            true_anomaly_deg: e.true_anomaly_rad.to_degrees(),
        }
    }

    /// From a flight that reached final-stage burnout.
    pub fn from_flight(f: &Flight) -> Option<Self> {
        f.insertion.as_ref().map(Self::of)
    }

    /// The values of the study columns, in [`insertion_columns`] order.
    pub fn values(&self) -> [f64; 10] {
        [
            self.t_insertion_s,
            self.alt_geodetic_m,
            self.radial_alt_m,
            self.v_inertial_mps,
            self.gamma_inertial_deg,
            self.inclination_deg,
            self.mean_alt_m,
            self.perigee_alt_m,
            self.apogee_alt_m,
            self.ecc,
        ]
    }
}

/// The insertion columns of `sweep.csv` and `mc.csv`: [`InsertionRecord::values`] under
/// their column names, empty for a case without insertion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InsertionCells {
    t_insertion_s: Num,
    alt_geodetic_m: Num,
    radial_alt_m: Num,
    v_inertial_mps: Num,
    gamma_inertial_deg: Num,
    inclination_deg: Num,
    mean_alt_m: Num,
    perigee_alt_m: Num,
    apogee_alt_m: Num,
    ecc: Num,
}

impl InsertionCells {
    /// The cells of `insertion` (all empty for `None`).
    pub fn of(insertion: Option<&InsertionRecord>) -> Self {
        let [t_insertion_s, alt_geodetic_m, radial_alt_m, v_inertial_mps, gamma_inertial_deg, inclination_deg, mean_alt_m, perigee_alt_m, apogee_alt_m, ecc] =
            insertion
                .map_or([f64::NAN; 10], InsertionRecord::values)
                .map(Num);
        Self {
            t_insertion_s,
            alt_geodetic_m,
            radial_alt_m,
            v_inertial_mps,
            gamma_inertial_deg,
            inclination_deg,
            mean_alt_m,
            perigee_alt_m,
            apogee_alt_m,
            ecc,
        }
    }
}

/// Names of the insertion columns of the studies, in CSV order (that of
/// [`InsertionRecord::values`]).
pub fn insertion_columns() -> Vec<String> {
    header(&InsertionCells::of(None))
}

/// How a case ended: its flight's status, or `invalid` when it could not be built. The
/// [`std::fmt::Display`] and serde name is the `status` column of `sweep.csv` and `mc.csv`
/// and the `status` of `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseStatus {
    /// The flight reached orbit.
    Orbit,
    /// Final-stage burnout with a perigee below 100 km.
    Suborbital,
    /// The vehicle reached the ground before insertion.
    Impact,
    /// The flight reached `flight.end_time_s`.
    Ended,
    /// The flight could not continue (the record's reason says why).
    Diverged,
    /// Closed-loop guidance found no steering to its target (the record's reason says why).
    GuidanceFailed,
    /// The case's mission could not be built (the record's reason says why).
    Invalid,
}

impl CaseStatus {
    /// The status of a flight.
    pub fn of(status: &FlightStatus) -> Self {
        match status {
            FlightStatus::Orbit => Self::Orbit,
            FlightStatus::Suborbital => Self::Suborbital,
            FlightStatus::Impact => Self::Impact,
            FlightStatus::Ended => Self::Ended,
            FlightStatus::Diverged { .. } => Self::Diverged,
            FlightStatus::GuidanceFailed { .. } => Self::GuidanceFailed,
        }
    }

    /// The name in the study files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Invalid => "invalid",
            Self::Orbit => FlightStatus::Orbit.name(),
            Self::Suborbital => FlightStatus::Suborbital.name(),
            Self::Impact => FlightStatus::Impact.name(),
            Self::Ended => FlightStatus::Ended.name(),
            Self::Diverged => "diverged",
            Self::GuidanceFailed => "guidance_failed",
        }
    }
}

impl std::fmt::Display for CaseStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The result of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRecord {
    /// Case number.
    pub index: usize,
    /// Parameter name or key path of an OAT case, `nominal`, or `sample`.
    pub label: String,
    /// The changes from nominal, in the parameters' units (empty for the nominal).
    pub deltas: Vec<f64>,
    /// The changed fields' values (NaN where a change could not be applied).
    pub values: Vec<f64>,
    /// How it ended.
    pub status: CaseStatus,
    /// Why, when the case failed.
    pub reason: String,
    /// Insertion quantities, when the last stage burnt out.
    pub insertion: Option<InsertionRecord>,
    /// The flight's largest loads (`None` when it could not fly).
    pub loads: Option<Loads>,
    /// What closed-loop guidance did (`None` for a flight without it).
    pub guidance: Option<GuidanceOutcome>,
    /// Target orbit and injection accuracy limits, for `within_limits`.
    pub target: Option<Target>,
    /// Where each droppable body came down, in the study's body order
    /// (`lv_core::impact::droppable_bodies`), when the study flies the falls; empty
    /// otherwise, and for a case that did not fly.
    pub impacts: Vec<BodyImpact>,
}

/// How one droppable body of a case ended, as the study files report it.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyImpact {
    /// `impact`, `stays_up`, `diverged` (its fall), or `not_dropped` (the flight ended
    /// with it still on).
    pub status: &'static str,
    /// Mission time of the impact (of the fall's end otherwise), s; NaN when not dropped.
    pub t_s: f64,
    /// Geodetic latitude of the fall's end, deg.
    pub lat_deg: f64,
    /// Longitude of the fall's end, deg.
    pub lon_deg: f64,
    /// Earth-relative speed at the end, m/s.
    pub v_mps: f64,
}

impl BodyImpact {
    /// A body the flight did not drop.
    pub const NOT_DROPPED: Self = Self {
        status: "not_dropped",
        t_s: f64::NAN,
        lat_deg: f64::NAN,
        lon_deg: f64::NAN,
        v_mps: f64::NAN,
    };

    /// The record of a fall.
    pub fn of(fall: &lv_core::impact::Fall) -> Self {
        Self {
            status: fall.status.name(),
            t_s: fall.end_t_s,
            lat_deg: fall.end.lat_rad.to_degrees(),
            lon_deg: fall.end.lon_rad.to_degrees(),
            v_mps: fall.end_v_rel_mps,
        }
    }

    /// Each of `bodies` flown from `flight` to the ground (or [`Self::NOT_DROPPED`]).
    pub fn all(mission: &lv_core::model::Mission, flight: &Flight, bodies: &[String]) -> Vec<Self> {
        bodies
            .iter()
            .map(|name| {
                flight
                    .dropped
                    .iter()
                    .find(|b| &b.name == name)
                    .map_or(Self::NOT_DROPPED, |b| {
                        Self::of(&lv_core::impact::fall(
                            mission,
                            b,
                            lv_core::impact::FallRows::Ends,
                        ))
                    })
            })
            .collect()
    }
}

/// The impact columns of one body (all empty for a case that did not fly).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactCells {
    status: &'static str,
    t_s: Num,
    lat_deg: Num,
    lon_deg: Num,
    v_mps: Num,
}

impl ImpactCells {
    /// The cells of `i`.
    pub fn of(i: Option<&BodyImpact>) -> Self {
        match i {
            Some(i) => Self {
                status: i.status,
                t_s: Num(i.t_s),
                lat_deg: Num(i.lat_deg),
                lon_deg: Num(i.lon_deg),
                v_mps: Num(i.v_mps),
            },
            None => Self {
                status: "",
                t_s: Num(f64::NAN),
                lat_deg: Num(f64::NAN),
                lon_deg: Num(f64::NAN),
                v_mps: Num(f64::NAN),
            },
        }
    }

    /// The cells of `r`'s `n_bodies` bodies.
    pub fn all(r: &CaseRecord, n_bodies: usize) -> Vec<Self> {
        (0..n_bodies).map(|k| Self::of(r.impacts.get(k))).collect()
    }
}

/// The impact columns of a study that flies the falls of `bodies`:
/// `impact_<body>_status`, `_t_s`, `_lat_deg`, `_lon_deg`, `_v_mps` per body.
pub fn impact_columns(bodies: &[String]) -> Vec<String> {
    let fields = header(&ImpactCells::of(None));
    bodies
        .iter()
        .flat_map(|b| fields.iter().map(move |f| impact_column(b, f)))
        .collect()
}

/// The column of `field` (`lat_deg`, say) of `body`'s impact.
pub fn impact_column(body: &str, field: &str) -> String {
    format!("impact_{body}_{field}")
}

/// The largest aerodynamic loads of a flight, as the study files report them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loads {
    /// Largest dynamic pressure, Pa.
    pub max_qbar_pa: f64,
    /// Largest q̄·α_t (dynamic pressure times total angle of attack), Pa·deg.
    pub max_qalpha_pa_deg: f64,
    /// When, s.
    pub max_qalpha_t_s: f64,
}

impl Loads {
    /// The loads of a flight.
    pub fn of(f: &Flight) -> Self {
        Self {
            max_qbar_pa: f.max_qbar.0,
            max_qalpha_pa_deg: f.max_qalpha_pa_deg.0,
            max_qalpha_t_s: f.max_qalpha_pa_deg.1,
        }
    }
}

/// The columns of the loads (empty for a case that did not fly).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoadCells {
    max_qbar_pa: Num,
    max_qalpha_pa_deg: Num,
    max_qalpha_t_s: Num,
}

impl LoadCells {
    /// The cells of `l`.
    pub fn of(l: Option<&Loads>) -> Self {
        let nan = f64::NAN;
        Self {
            max_qbar_pa: Num(l.map_or(nan, |l| l.max_qbar_pa)),
            max_qalpha_pa_deg: Num(l.map_or(nan, |l| l.max_qalpha_pa_deg)),
            max_qalpha_t_s: Num(l.map_or(nan, |l| l.max_qalpha_t_s)),
        }
    }
}

/// The load columns the Monte Carlo summary gives statistics of.
pub const LOAD_COLUMNS: [&str; 2] = ["max_qbar_pa", "max_qalpha_pa_deg"];

/// The numeric closed-loop guidance columns a Monte Carlo summary gives statistics of.
pub const GUIDANCE_COLUMNS: [&str; 4] = [
    "guidance_shortfall_kg",
    "propellant_margin_kg",
    "nav_position_error_m",
    "nav_velocity_error_mps",
];

impl CaseRecord {
    /// A record from a flight.
    pub fn from_flight(
        index: usize,
        label: String,
        deltas: Vec<f64>,
        values: Vec<f64>,
        f: &Flight,
        target: Option<Target>,
    ) -> Self {
        let reason = f.status.reason().unwrap_or_default().to_string();
        Self {
            index,
            label,
            deltas,
            values,
            status: CaseStatus::of(&f.status),
            reason,
            insertion: InsertionRecord::from_flight(f),
            loads: Some(Loads::of(f)),
            guidance: f.guidance.as_ref().map(GuidanceOutcome::of),
            target,
            impacts: Vec::new(),
        }
    }
}

/// What closed-loop guidance did in one case, as the study files report it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuidanceOutcome {
    /// Whether the top stage ended on the target (see
    /// `lv_core::closed_loop::GuidanceReport::cut_off_on_target`).
    pub on_target: bool,
    /// The propellant its last solution lacked to reach the target, kg (0 within reach).
    pub shortfall_kg: f64,
    /// The top stage's propellant to spare at the target, kg (negative: the shortfall; NaN
    /// when unknown): see `lv_core::closed_loop::GuidanceReport::propellant_margin_kg`.
    pub propellant_margin_kg: f64,
    /// The navigation's position error when guidance ended, m (0: perfect navigation).
    pub nav_position_error_m: f64,
    /// The navigation's velocity error when guidance ended, m/s.
    pub nav_velocity_error_mps: f64,
}

impl GuidanceOutcome {
    /// The outcome of a flight's guidance report.
    pub fn of(r: &lv_core::closed_loop::GuidanceReport) -> Self {
        let nav = r.navigation_error.unwrap_or_default();
        Self {
            on_target: r.cut_off_on_target,
            shortfall_kg: r.shortfall_kg(),
            propellant_margin_kg: r.propellant_margin_kg.unwrap_or(f64::NAN),
            nav_position_error_m: nav.dr_eci_m.norm(),
            nav_velocity_error_mps: nav.dv_eci_mps.norm(),
        }
    }
}

/// Differences of a case from the nominal, and the accuracy check against the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deltas {
    /// Change of the geodetic altitude at insertion (the paper's Fig. 5 quantity), m.
    pub d_alt_geodetic_m: f64,
    /// The same, per cent of the nominal's.
    pub d_alt_geodetic_pct: f64,
    /// Inertial speed change, m/s.
    pub d_v_mps: f64,
    /// Inclination change, deg.
    pub d_incl_deg: f64,
    /// The orbit reached within the injection accuracy limits of the target
    /// ([`Target::within_limits`]; false when the case did not reach orbit or the mission
    /// has no target).
    pub within_limits: bool,
}

/// Deltas of a case against the nominal; `None` when the case has no insertion.
pub fn deltas(r: &CaseRecord, nominal: &InsertionRecord) -> Option<Deltas> {
    let i = r.insertion.as_ref()?;
    let d_alt_m = i.alt_geodetic_m - nominal.alt_geodetic_m;
    let within_limits = r.target.is_some_and(|t| {
        t.within_limits(
            r.status == CaseStatus::Orbit,
            i.perigee_alt_m,
            i.apogee_alt_m,
            i.inclination_deg.to_radians(),
        )
    });
    Some(Deltas {
        d_alt_geodetic_m: d_alt_m,
        d_alt_geodetic_pct: 100.0 * d_alt_m / nominal.alt_geodetic_m,
        d_v_mps: i.v_inertial_mps - nominal.v_inertial_mps,
        d_incl_deg: i.inclination_deg - nominal.inclination_deg,
        within_limits,
    })
}

/// The columns of the deltas from the nominal and the verdict (empty deltas and `false`
/// for a case without insertion, or without a nominal to compare with).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DeltaCells {
    d_alt_geodetic_m: Num,
    d_alt_geodetic_pct: Num,
    d_v_mps: Num,
    d_incl_deg: Num,
    within_limits: bool,
}

impl DeltaCells {
    /// The cells of `d`.
    pub fn of(d: Option<Deltas>) -> Self {
        match d {
            Some(d) => Self {
                d_alt_geodetic_m: Num(d.d_alt_geodetic_m),
                d_alt_geodetic_pct: Num(d.d_alt_geodetic_pct),
                d_v_mps: Num(d.d_v_mps),
                d_incl_deg: Num(d.d_incl_deg),
                within_limits: d.within_limits,
            },
            None => Self {
                d_alt_geodetic_m: Num(f64::NAN),
                d_alt_geodetic_pct: Num(f64::NAN),
                d_v_mps: Num(f64::NAN),
                d_incl_deg: Num(f64::NAN),
                within_limits: false,
            },
        }
    }
}

/// The closed-loop guidance columns (empty for a flight without closed-loop guidance):
/// whether the top stage ended on the target; the propellant its last solution lacked to
/// reach the target, kg (0 within reach); the top
/// stage's propellant to spare, kg (negative: short); the navigation's position and
/// velocity errors at the end of guidance, m and m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GuidanceCell {
    guidance_on_target: Option<bool>,
    guidance_shortfall_kg: Num,
    propellant_margin_kg: Num,
    nav_position_error_m: Num,
    nav_velocity_error_mps: Num,
}

impl GuidanceCell {
    fn of(g: Option<&GuidanceOutcome>) -> Self {
        let cell = |f: fn(&GuidanceOutcome) -> f64| Num(g.map_or(f64::NAN, f));
        Self {
            guidance_on_target: g.map(|g| g.on_target),
            guidance_shortfall_kg: cell(|g| g.shortfall_kg),
            propellant_margin_kg: cell(|g| g.propellant_margin_kg),
            nav_position_error_m: cell(|g| g.nav_position_error_m),
            nav_velocity_error_mps: cell(|g| g.nav_velocity_error_mps),
        }
    }
}

/// The last column of both files: why a case failed (empty when it did not).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReasonCell {
    reason: String,
}

/// The columns both files end with: the insertion, the deltas from the nominal, the
/// verdict, the loads, guidance's shortfall and the reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResultCells(
    InsertionCells,
    DeltaCells,
    LoadCells,
    GuidanceCell,
    ReasonCell,
);

impl ResultCells {
    /// The cells of `r`, compared with `nominal`.
    pub fn of(r: &CaseRecord, nominal: Option<&InsertionRecord>) -> Self {
        Self(
            InsertionCells::of(r.insertion.as_ref()),
            DeltaCells::of(nominal.and_then(|n| deltas(r, n))),
            LoadCells::of(r.loads.as_ref()),
            GuidanceCell::of(r.guidance.as_ref()),
            ReasonCell {
                reason: r.reason.clone(),
            },
        )
    }

    /// Their column names.
    pub fn columns() -> Vec<String> {
        header(&Self(
            InsertionCells::of(None),
            DeltaCells::of(None),
            LoadCells::of(None),
            GuidanceCell::of(None),
            ReasonCell {
                reason: String::new(),
            },
        ))
    }
}

/// The columns of a `sweep.csv` row before its results.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct SweepCase {
    case: usize,
    param: String,
    delta: Num,
    value: Num,
    status: CaseStatus,
}

/// One `sweep.csv` row (empty cells where there is no value), then the impact cells of a
/// study that flies the falls.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow(SweepCase, ResultCells, Vec<ImpactCells>);

/// One `sweep.csv` row of `r`, compared with the nominal's insertion, with the impact cells
/// of the study's `n_bodies` bodies (none when it does not fly the falls).
pub fn sweep_row(r: &CaseRecord, nominal: Option<&InsertionRecord>, n_bodies: usize) -> SweepRow {
    SweepRow(
        SweepCase {
            case: r.index,
            param: r.label.clone(),
            delta: Num(r.deltas.first().copied().unwrap_or(0.0)),
            value: Num(r.values.first().copied().unwrap_or(f64::NAN)),
            status: r.status,
        },
        ResultCells::of(r, nominal),
        ImpactCells::all(r, n_bodies),
    )
}

/// Header of `sweep.csv`: the fields of [`SweepRow`], then the impact columns of `bodies`
/// (empty when the study does not fly the falls).
pub fn sweep_columns(bodies: &[String]) -> Vec<String> {
    let nominal = CaseRecord {
        index: 0,
        label: String::new(),
        deltas: Vec::new(),
        values: Vec::new(),
        status: CaseStatus::Invalid,
        reason: String::new(),
        insertion: None,
        loads: None,
        guidance: None,
        target: None,
        impacts: Vec::new(),
    };
    header(&sweep_row(&nominal, None, 0))
        .into_iter()
        .chain(impact_columns(bodies))
        .collect()
}

/// The columns of an `mc.csv` row before its drawn changes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
struct McCase {
    sample: usize,
    status: CaseStatus,
}

/// One `mc.csv` row: the sample, its status, its drawn changes (in the dispersions'
/// order), its results, then the impact cells of a study that flies the falls.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McRow(McCase, Vec<Num>, ResultCells, Vec<ImpactCells>);

/// One `mc.csv` row of `r` with `n_params` drawn changes (zeros for the nominal, sample 0)
/// and the impact cells of the study's `n_bodies` bodies.
pub fn mc_row(
    r: &CaseRecord,
    nominal: Option<&InsertionRecord>,
    n_params: usize,
    n_bodies: usize,
) -> McRow {
    McRow(
        McCase {
            sample: r.index,
            status: r.status,
        },
        (0..n_params)
            .map(|j| Num(r.deltas.get(j).copied().unwrap_or(0.0)))
            .collect(),
        ResultCells::of(r, nominal),
        ImpactCells::all(r, n_bodies),
    )
}

/// Header of `mc.csv`: `sample,status`, one column per dispersed parameter, then the
/// insertion record, the deltas from the nominal, `within_limits`, the loads, `reason`,
/// and the impact columns of `bodies` (none when the study does not fly the falls).
pub fn mc_columns(dispersions: &[Dispersion], bodies: &[String]) -> Vec<String> {
    header(&McCase {
        sample: 0,
        status: CaseStatus::Invalid,
    })
    .into_iter()
    .chain(dispersions.iter().map(Dispersion::column_name))
    .chain(ResultCells::columns())
    .chain(impact_columns(bodies))
    .collect()
}

impl AsRef<CaseRecord> for CaseRecord {
    fn as_ref(&self) -> &CaseRecord {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_case_that_did_not_reach_orbit_is_never_within_the_limits() {
        let target = lv_core::mission::Mission::default_mission()
            .unwrap()
            .target
            .unwrap();
        let nominal = InsertionRecord {
            t_insertion_s: 567.0,
            alt_geodetic_m: 743.3e3,
            radial_alt_m: 741.3e3,
            v_inertial_mps: 7482.5,
            gamma_inertial_deg: 0.0,
            inclination_deg: 98.3,
            mean_alt_m: 741.3e3,
            perigee_alt_m: 741.3e3,
            apogee_alt_m: 741.3e3,
            ecc: 0.0,
            semi_major_axis_m: 7119.437e3,
            raan_deg: 0.0,
            arg_perigee_deg: 0.0,
            true_anomaly_deg: 0.0,
        };
        let case = |status: CaseStatus, perigee_alt_m: f64| CaseRecord {
            index: 1,
            label: "x".into(),
            deltas: vec![1.0],
            values: vec![1.0],
            status,
            reason: String::new(),
            insertion: Some(InsertionRecord {
                perigee_alt_m,
                ..nominal
            }),
            loads: None,
            guidance: None,
            target: Some(target),
            impacts: Vec::new(),
        };
        let within = |status, perigee| {
            deltas(&case(status, perigee), &nominal)
                .unwrap()
                .within_limits
        };
        assert!(within(CaseStatus::Orbit, 741.3e3));
        // The insertion altitude is the target's, the perigee is not (nor is the status).
        assert!(!within(CaseStatus::Orbit, 318e3));
        assert!(!within(CaseStatus::Suborbital, 741.3e3));
        // The row says so too.
        let case = case(CaseStatus::Suborbital, 741.3e3);
        let row = crate::table::row_line(&sweep_row(&case, Some(&nominal), 0)).unwrap();
        assert!(
            row.contains(",suborbital,") && row.contains(",false,"),
            "{row}"
        );
    }

    fn read_cells(line: &str) -> Vec<String> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(line.as_bytes());
        let rec = r.records().next().unwrap().unwrap();
        rec.iter().map(String::from).collect()
    }

    #[test]
    fn the_study_columns_are_the_files_and_the_insertion_cells_follow_values() {
        assert_eq!(
            sweep_columns(&[]).join(","),
            "case,param,delta,value,status,t_insertion_s,alt_geodetic_m,radial_alt_m,\
             v_inertial_mps,gamma_inertial_deg,inclination_deg,mean_alt_m,perigee_alt_m,\
             apogee_alt_m,ecc,d_alt_geodetic_m,d_alt_geodetic_pct,d_v_mps,d_incl_deg,\
             within_limits,max_qbar_pa,max_qalpha_pa_deg,max_qalpha_t_s,guidance_on_target,guidance_shortfall_kg,propellant_margin_kg,\
             nav_position_error_m,nav_velocity_error_mps,reason"
        );
        // Distinct values: each cell must sit under its own column.
        let i = InsertionRecord {
            t_insertion_s: 1.0,
            alt_geodetic_m: 2.0,
            radial_alt_m: 3.0,
            v_inertial_mps: 4.0,
            gamma_inertial_deg: 5.0,
            inclination_deg: 6.0,
            mean_alt_m: 7.0,
            perigee_alt_m: 8.0,
            apogee_alt_m: 9.0,
            ecc: 0.5,
            semi_major_axis_m: 11.0,
            raan_deg: 12.0,
            arg_perigee_deg: 13.0,
            true_anomaly_deg: 14.0,
        };
        let cells = read_cells(&crate::table::row_line(&InsertionCells::of(Some(&i))).unwrap());
        let expected: Vec<String> = i.values().iter().map(|v| v.to_string()).collect();
        assert_eq!(cells, expected);
        let loads = Loads {
            max_qbar_pa: 1.5,
            max_qalpha_pa_deg: 2.5,
            max_qalpha_t_s: 3.5,
        };
        let line = crate::table::row_line(&LoadCells::of(Some(&loads))).unwrap();
        assert_eq!(line, "1.5,2.5,3.5");
        assert_eq!(
            header(&LoadCells::of(None)),
            LOAD_COLUMNS
                .iter()
                .copied()
                .chain(["max_qalpha_t_s"])
                .collect::<Vec<_>>()
        );
        let columns = insertion_columns();
        let json = serde_json::to_value(i).unwrap();
        for (c, v) in columns.iter().zip(i.values()) {
            // summary.json names two of them differently.
            let key = match c.as_str() {
                "t_insertion_s" => "t_s",
                "ecc" => "eccentricity",
                other => other,
            };
            assert_eq!(json[key].as_f64(), Some(v), "{c}");
        }
        assert_eq!(
            crate::table::row_line(&InsertionCells::of(None)).unwrap(),
            ",,,,,,,,,"
        );
    }

    #[test]
    fn a_reason_with_commas_and_quotes_reads_back_as_it_was() {
        let reason = "x.toml: targeting.bounds.\"flight.azimuth_deg\": needs finite lower < upper, got [1, 0]";
        let r = CaseRecord {
            index: 7,
            label: "flight.azimuth_deg".into(),
            deltas: vec![1.0],
            values: vec![f64::NAN],
            status: CaseStatus::Invalid,
            reason: reason.into(),
            insertion: None,
            loads: None,
            guidance: None,
            target: None,
            impacts: Vec::new(),
        };
        let line = crate::table::row_line(&sweep_row(&r, None, 0)).unwrap();
        let cells = read_cells(&line);
        assert_eq!(cells.len(), sweep_columns(&[]).len(), "{line}");
        assert_eq!(cells[0], "7");
        assert_eq!(cells[2], "1");
        assert_eq!(cells[3], "");
        assert_eq!(cells[4], "invalid");
        assert_eq!(cells[19], "false");
        // A case that did not fly has no loads.
        assert_eq!(&cells[20..23], ["", "", ""]);
        // Nor guidance (on target, shortfall, margin, the navigation's two errors).
        assert_eq!(&cells[23..28], ["", "", "", "", ""]);
        assert_eq!(cells[28], reason);
    }

    #[test]
    fn statuses_have_one_name_in_text_and_serde() {
        use CaseStatus::*;
        for s in [Orbit, Suborbital, Impact, Ended, Diverged, Invalid] {
            assert_eq!(serde_json::to_value(s).unwrap(), s.name());
            let back: CaseStatus = serde_json::from_value(s.name().into()).unwrap();
            assert_eq!(back, s);
        }
    }
}
