//! One record per case, and the `sweep.csv` and `mc.csv` rows.

use lv_core::flight::{Flight, FlightStatus};
use lv_core::mission::Target;
use lv_core::params::Dispersion;

/// The insertion quantities a study compares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsertionRecord {
    /// Insertion time, s.
    pub t_insertion_s: f64,
    /// Geodetic altitude at insertion, m.
    pub alt_geodetic_m: f64,
    /// Radius at insertion less the equatorial radius, m (for a circular orbit, its
    /// altitude as launch providers quote it).
    pub radial_alt_m: f64,
    /// Inertial speed, m/s.
    pub v_inertial_mps: f64,
    /// Inertial flight-path angle, deg.
    pub gamma_inertial_deg: f64,
    /// Inclination, deg.
    pub inclination_deg: f64,
    /// Mean altitude of the orbit (semi-major axis less the equatorial radius), m.
    pub mean_alt_m: f64,
    /// Perigee altitude above the equatorial radius, m.
    pub perigee_alt_m: f64,
    /// Apogee altitude above the equatorial radius, m.
    pub apogee_alt_m: f64,
    /// Eccentricity.
    pub ecc: f64,
}

/// Names of the [`InsertionRecord`] columns, in CSV order.
pub const INSERTION_COLUMNS: [&str; 10] = [
    "t_insertion_s",
    "alt_geodetic_m",
    "radial_alt_m",
    "v_inertial_mps",
    "gamma_inertial_deg",
    "inclination_deg",
    "mean_alt_m",
    "perigee_alt_m",
    "apogee_alt_m",
    "ecc",
];

impl InsertionRecord {
    /// From a flight that reached final-stage burnout.
    pub fn from_flight(f: &Flight) -> Option<Self> {
        let i = f.insertion.as_ref()?;
        Some(Self {
            t_insertion_s: i.t_s,
            alt_geodetic_m: i.alt_geodetic_m,
            radial_alt_m: i.radial_alt_m,
            v_inertial_mps: i.v_inertial_mps,
            gamma_inertial_deg: i.gamma_inertial_rad.to_degrees(),
            inclination_deg: i.elements.inclination_rad.to_degrees(),
            mean_alt_m: i.elements.mean_altitude_m(),
            perigee_alt_m: i.elements.perigee_altitude_m(),
            apogee_alt_m: i.elements.apogee_altitude_m(),
            ecc: i.elements.eccentricity,
        })
    }

    /// The values in [`INSERTION_COLUMNS`] order.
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

/// How a case ended: its flight's status, or `invalid` when it could not be built. The
/// [`std::fmt::Display`] name is the `status` column of `sweep.csv` and `mc.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// Target orbit and injection accuracy limits, for `within_limits`.
    pub target: Option<Target>,
}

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
        let reason = match &f.status {
            FlightStatus::Diverged { reason } => reason.clone(),
            _ => String::new(),
        };
        Self {
            index,
            label,
            deltas,
            values,
            status: CaseStatus::of(&f.status),
            reason,
            insertion: InsertionRecord::from_flight(f),
            target,
        }
    }
}

/// Header of `sweep.csv`.
pub const SWEEP_COLUMNS: &str = "case,param,delta,value,status,t_insertion_s,alt_geodetic_m,radial_alt_m,v_inertial_mps,gamma_inertial_deg,inclination_deg,mean_alt_m,perigee_alt_m,apogee_alt_m,ecc,d_alt_geodetic_m,d_alt_geodetic_pct,d_v_mps,d_incl_deg,within_limits,reason";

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

/// A float in Rust's shortest round-trip form; empty when not finite.
pub fn num(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        String::new()
    }
}

/// The columns shared by both files: insertion record, deltas, `within_limits`, reason.
fn push_results(row: &mut String, r: &CaseRecord, nominal: Option<&InsertionRecord>) {
    match &r.insertion {
        Some(i) => {
            for v in i.values() {
                row.push(',');
                row.push_str(&num(v));
            }
        }
        None => row.push_str(&",".repeat(INSERTION_COLUMNS.len())),
    }
    match nominal.and_then(|n| deltas(r, n)) {
        Some(d) => row.push_str(&format!(
            ",{},{},{},{},{}",
            num(d.d_alt_geodetic_m),
            num(d.d_alt_geodetic_pct),
            num(d.d_v_mps),
            num(d.d_incl_deg),
            d.within_limits
        )),
        None => row.push_str(",,,,,false"),
    }
    row.push(',');
    // Reasons are free text: quote them.
    row.push_str(&format!("\"{}\"", r.reason.replace('"', "'")));
}

/// One `sweep.csv` row (empty fields where there is no value).
pub fn csv_row(r: &CaseRecord, nominal: Option<&InsertionRecord>) -> String {
    let mut row = format!(
        "{},{},{},{},{}",
        r.index,
        r.label,
        num(r.deltas.first().copied().unwrap_or(0.0)),
        num(r.values.first().copied().unwrap_or(f64::NAN)),
        r.status
    );
    push_results(&mut row, r, nominal);
    row
}

/// Header of `mc.csv`: `sample,status`, one column per dispersed parameter, then the
/// insertion record, the deltas from the nominal, `within_limits` and `reason`.
pub fn mc_columns(dispersions: &[Dispersion]) -> String {
    let mut h = String::from("sample,status");
    for d in dispersions {
        h.push(',');
        h.push_str(&d.column_name());
    }
    for c in INSERTION_COLUMNS {
        h.push(',');
        h.push_str(c);
    }
    h.push_str(",d_alt_geodetic_m,d_alt_geodetic_pct,d_v_mps,d_incl_deg,within_limits,reason");
    h
}

/// One `mc.csv` row with `n_params` drawn changes (zeros for the nominal, sample 0).
pub fn mc_row(r: &CaseRecord, nominal: Option<&InsertionRecord>, n_params: usize) -> String {
    let mut row = format!("{},{}", r.index, r.status);
    for j in 0..n_params {
        row.push(',');
        row.push_str(&num(r.deltas.get(j).copied().unwrap_or(0.0)));
    }
    push_results(&mut row, r, nominal);
    row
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
            target: Some(target),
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
        let row = csv_row(&case(CaseStatus::Suborbital, 741.3e3), Some(&nominal));
        assert!(
            row.contains(",suborbital,") && row.contains(",false,"),
            "{row}"
        );
    }
}
