//! The targeting problem a mission carries (`[targeting]`): the fields `lvs target` may
//! change, with their bounds, and the goals on the insertion, each checked by the loader.

use super::Target;
use crate::params::KeyPath;

/// Flights one targeting run may use when the mission does not say.
pub const DEFAULT_MAX_FLIGHTS: usize = 40;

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
    /// Eccentricity, targeted as e·cos ν (see [`crate::flight::Insertion::goal_measure`]).
    Ecc,
    /// Perigee altitude above the equatorial radius, m.
    PerigeeAltM,
    /// Apogee altitude above the equatorial radius, m.
    ApogeeAltM,
    /// Semi-major axis, m.
    SemiMajorAxisM,
    /// The osculating eccentricity wherever the insertion is on the orbit (unlike
    /// [`GoalQuantity::Ecc`]; not smooth at e = 0, so for eccentric orbits).
    Eccentricity,
    /// Right ascension of the ascending node, deg (its miss is wrapped to ±180°).
    RaanDeg,
    /// Argument of perigee, deg (its miss is wrapped to ±180°).
    ArgPerigeeDeg,
}

impl GoalQuantity {
    /// Every quantity, in report order.
    pub const ALL: [Self; 13] = [
        Self::AltGeodeticM,
        Self::RadialAltM,
        Self::MeanAltM,
        Self::VInertialMps,
        Self::GammaInertialDeg,
        Self::InclinationDeg,
        Self::Ecc,
        Self::PerigeeAltM,
        Self::ApogeeAltM,
        Self::SemiMajorAxisM,
        Self::Eccentricity,
        Self::RaanDeg,
        Self::ArgPerigeeDeg,
    ];

    /// The name, as in the insertion columns of `sweep.csv` and the keys of
    /// `[targeting.goals]`.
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
            Self::SemiMajorAxisM => "semi_major_axis_m",
            Self::Eccentricity => "eccentricity",
            Self::RaanDeg => "raan_deg",
            Self::ArgPerigeeDeg => "arg_perigee_deg",
        }
    }

    /// The miss `measured − wanted`, in the quantity's unit; for the node and the argument
    /// of perigee the difference wrapped to (−180°, 180°].
    pub fn miss(self, measured: f64, wanted: f64) -> f64 {
        let d = measured - wanted;
        match self {
            Self::RaanDeg | Self::ArgPerigeeDeg => {
                let w = d.rem_euclid(360.0);
                if w > 180.0 {
                    w - 360.0
                } else {
                    w
                }
            }
            _ => d,
        }
    }

    /// The quantity of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }

    /// Tolerance when none is given, in the quantity's unit: 50 m for the altitudes at
    /// insertion and the mean altitude, 0.5 m/s, 0.005°, 0.005°, 0.0005, 100 m for perigee,
    /// apogee and the semi-major axis, 1e-4 for the eccentricity, 0.005° for the node and
    /// the argument of perigee (half the targeting accuracy an upper stage is expected to
    /// reach).
    pub fn default_tolerance(self) -> f64 {
        match self {
            Self::AltGeodeticM | Self::RadialAltM | Self::MeanAltM => 50.0,
            Self::VInertialMps => 0.5,
            Self::GammaInertialDeg | Self::InclinationDeg => 0.005,
            Self::Ecc => 5e-4,
            Self::PerigeeAltM | Self::ApogeeAltM | Self::SemiMajorAxisM => 100.0,
            Self::Eccentricity => 1e-4,
            Self::RaanDeg | Self::ArgPerigeeDeg => 0.005,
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
            Self::SemiMajorAxisM => target.map(|t| t.mean_altitude_m + t.reference_radius_m),
            Self::Eccentricity => target.map(|t| t.eccentricity),
            Self::RaanDeg | Self::ArgPerigeeDeg => None,
        }
    }
}

/// One free parameter of a targeting problem: a numeric field of the mission file with its
/// bounds, in the field's own unit (`flight.ignition[2].time_s`: s).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeSpec {
    /// As written (a parameter name or a key path).
    pub name: String,
    /// The field it changes.
    pub path: KeyPath,
    /// The field's value in the mission, where the search starts.
    pub start: f64,
    /// Smallest value.
    pub lower: f64,
    /// Largest value.
    pub upper: f64,
    /// Typical size of a change (the finite-difference step and the smallest-change cost
    /// are measured in it).
    pub scale: f64,
}

/// One goal of a targeting problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalSpec {
    /// What.
    pub quantity: GoalQuantity,
    /// Wanted value, in the quantity's unit.
    pub value: f64,
    /// Largest acceptable |miss|, in the quantity's unit.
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

/// A goal as asked for, before checking: `radial_alt_m=741300+-50` on the command line, or
/// one entry of `[targeting.goals]`.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalRequest {
    /// Quantity name.
    pub quantity: String,
    /// Wanted value (default: the `[target]` value).
    pub value: Option<f64>,
    /// Tolerance (default: [`GoalQuantity::default_tolerance`]).
    pub tolerance: Option<f64>,
}

/// `[targeting]`, checked: every bounds entry names a numeric field and has finite bounds
/// and a positive scale; the free list and the goals are each valid on their own. Whether
/// the free values start within their bounds is the problem's question (a study's case may
/// move a free field outside them and still fly), asked when a problem is made from it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Targeting {
    /// Every `[targeting.bounds]` entry, in the file's (alphabetical) order, named as its
    /// key is written: the parameters `free` or `--free` may choose from.
    pub bounds: Vec<FreeSpec>,
    /// `free`, each with its bounds (empty when the file leaves it to `--free`).
    pub free: Vec<FreeSpec>,
    /// `[targeting.goals]`, in the file's (alphabetical) order (empty when the file leaves
    /// them to `--goal`).
    pub goals: Vec<GoalSpec>,
    /// Most flights one targeting run may use (finite differences included).
    pub max_flights: usize,
}

impl Targeting {
    /// The bounds entry of a free parameter named `name` (as written) that changes `path`:
    /// the entry written as `name`, else the one written as the key path.
    pub fn bounds_of(&self, name: &str, path: &KeyPath) -> Option<&FreeSpec> {
        let path = path.to_string();
        self.bounds
            .iter()
            .find(|b| b.name == name)
            .or_else(|| self.bounds.iter().find(|b| b.name == path))
    }
}

/// `v` to 10 significant digits, trailing zeros dropped (98.30000000000001 → 98.3), for
/// reports and notes.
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

    #[test]
    fn every_goal_quantity_is_found_by_its_name() {
        for q in GoalQuantity::ALL {
            assert_eq!(GoalQuantity::from_name(q.name()), Some(q));
        }
        assert_eq!(GoalQuantity::from_name("altitude"), None);
    }
}
