//! Serde structs that mirror the mission TOML one to one. They reject unknown keys and
//! check types; values are checked by [`super::build`].

pub use crate::model::{BodyRateFrame, IntegratorMethod};
pub use crate::vehicle::TvcKind;
use serde::Deserialize;
use std::collections::BTreeMap;

/// A mission file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionConfig {
    /// Human-readable mission name.
    pub name: String,
    /// Launch site and epoch.
    pub launch: LaunchConfig,
    /// Earth models; WGS-84 with EGM2008 J2 and the 1976 atmosphere when omitted.
    #[serde(default)]
    pub environment: EnvironmentConfig,
    /// Target orbit and injection accuracy limits (optional: verification cases have none).
    pub target: Option<TargetConfig>,
    /// `[initial_state]`: the motion at the `[launch]` point when the flight starts in the
    /// air (a check case, a dropped stage); without it the vehicle stands on the pad.
    pub initial_state: Option<InitialStateConfig>,
    /// The vehicle.
    pub vehicle: VehicleConfig,
    /// Events and steering.
    #[serde(default)]
    pub flight: FlightConfig,
    /// Integrator settings.
    #[serde(default)]
    pub integrator: IntegratorConfig,
    /// 6DOF attitude autopilot gains.
    #[serde(default)]
    pub autopilot: AutopilotConfig,
    /// Optional terms of the equations of motion.
    #[serde(default)]
    pub dynamics: DynamicsConfig,
    /// `[navigation]`: the errors of the inertial navigation system that closed-loop
    /// guidance navigates by (perfect when omitted).
    pub navigation: Option<NavigationConfig>,
    /// Output settings.
    #[serde(default)]
    pub output: OutputConfig,
    /// Default sensitivity ranges.
    #[serde(default)]
    pub sensitivity: SensitivityConfig,
    /// `[targeting]`: the default problem of `lvs target` and `lvs sweep --retarget`.
    pub targeting: Option<TargetingConfig>,
    /// `[optimization]`: the problem of `lvs optimize`.
    pub optimization: Option<OptimizationConfig>,
    /// `[dispersions]`: parameter name or key path → its Monte Carlo distribution.
    #[serde(default)]
    pub dispersions: BTreeMap<String, DispersionConfig>,
    /// `[estimates]`: key path → reasoning, for every value that no source gives.
    #[serde(default)]
    pub estimates: BTreeMap<String, String>,
}

/// `[launch]`: where and when.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchConfig {
    /// Geodetic latitude of the pad, deg.
    pub latitude_deg: f64,
    /// Longitude of the pad, deg east.
    pub longitude_deg: f64,
    /// Pad height above the WGS-84 ellipsoid, m.
    pub altitude_m: f64,
    /// Lift-off epoch, RFC 3339 UTC (`2026-06-01T18:30:00Z`).
    pub epoch_utc: String,
    /// UT1 − UTC at the epoch, s (IERS Bulletin A); 0 when omitted.
    #[serde(default)]
    pub ut1_minus_utc_s: f64,
}

/// `[initial_state]`: velocity, attitude and body rates at the `[launch]` point at t = 0.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialStateConfig {
    /// Earth-relative velocity in NED, m/s.
    #[serde(default)]
    pub velocity_ned_mps: [f64; 3],
    /// 3-2-1 Euler angles of the body relative to NED, deg: yaw (heading).
    #[serde(default)]
    pub yaw_deg: f64,
    /// Pitch, deg.
    #[serde(default)]
    pub pitch_deg: f64,
    /// Roll, deg.
    #[serde(default)]
    pub roll_deg: f64,
    /// Body rates (p, q, r) in body axes, deg/s.
    #[serde(default)]
    pub body_rate_deg_s: [f64; 3],
    /// What the body rates are relative to.
    pub body_rate_relative_to: BodyRateFrame,
}

/// `[environment]`: the planet's shape and rotation, gravity, atmosphere and wind.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// Shape and rotation; WGS-84 turning at its rate when omitted.
    pub earth: Option<EarthConfig>,
    /// Gravity model.
    #[serde(default)]
    pub gravity: GravityConfig,
    /// Atmosphere model.
    #[serde(default)]
    pub atmosphere: AtmosphereConfig,
    /// Wind; calm when omitted.
    pub wind: Option<WindConfig>,
}

/// `[environment.earth]`: the planet's shape and rotation rate (see
/// [`crate::frames::shape`]).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EarthConfig {
    /// `wgs84` (default), `sphere` or `flat`.
    #[serde(default)]
    pub shape: ShapeKind,
    /// `sphere`: its radius; `flat`: the radius that turns latitude and longitude into
    /// distances. m; the WGS-84 equatorial radius when omitted.
    pub radius_m: Option<f64>,
    /// Rotation rate about the polar axis, rad/s: WGS-84's (7.292115e-5) when omitted, zero
    /// on a plane (which cannot turn).
    pub rotation_rad_s: Option<f64>,
}

/// The planet's shape.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// The WGS-84 ellipsoid.
    #[default]
    Wgs84,
    /// A sphere.
    Sphere,
    /// A plane.
    Flat,
}

/// `[environment.wind]`: the air's velocity relative to the Earth (see
/// [`crate::environment::wind`]). A plain struct rather than a tagged enum so that errors
/// inside it keep their full key path; `model` selects the steady part, and the gust and
/// turbulence go with any of them.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// The steady wind.
    pub model: WindKind,
    /// `constant`: the component toward the east, m/s.
    pub east_mps: Option<f64>,
    /// `constant`: the component toward the north, m/s.
    pub north_mps: Option<f64>,
    /// `constant`: the upward component, m/s (0 when omitted).
    pub up_mps: Option<f64>,
    /// `profile`: CSV with columns `altitude_m,east_mps,north_mps` and optionally `up_mps`,
    /// relative to the mission file.
    pub profile_csv: Option<String>,
    /// Factor on the steady wind (1 when omitted).
    pub scale: Option<f64>,
    /// Rotation of the steady wind and the gust about the local vertical, deg, clockwise
    /// seen from above (0 when omitted).
    pub rotation_deg: Option<f64>,
    /// `[environment.wind.gust]`: a discrete gust.
    pub gust: Option<GustConfig>,
    /// `[environment.wind.turbulence]`: Dryden turbulence.
    pub turbulence: Option<TurbulenceConfig>,
}

/// The steady wind's kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WindKind {
    /// No steady wind (a gust or turbulence may still blow).
    None,
    /// One vector at every altitude.
    Constant,
    /// A profile table against altitude.
    Profile,
}

/// `[environment.wind.gust]`: the "1 − cosine" discrete gust of MIL-F-8785C, horizontal.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustConfig {
    /// Where the gust starts, m above the ellipsoid.
    pub altitude_m: f64,
    /// Gust length d_m, m: the height over which it rises to its amplitude.
    pub length_m: f64,
    /// Amplitude V_m, m/s.
    pub amplitude_mps: f64,
    /// The direction it blows from, deg clockwise from north (270: from the west).
    pub from_azimuth_deg: f64,
    /// `ramp` (MIL-F-8785C's: rises over d_m and holds) or `pulse` (rises over d_m, falls
    /// over the next d_m); `ramp` when omitted.
    #[serde(default)]
    pub shape: GustShapeConfig,
}

/// A gust's shape, as written.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GustShapeConfig {
    /// Rises and holds.
    #[default]
    Ramp,
    /// Rises and falls.
    Pulse,
}

/// `[environment.wind.turbulence]`: a Dryden field frozen along the vertical.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceConfig {
    /// The spectra; `dryden`.
    pub model: TurbulenceKind,
    /// Intensity σ of each component, m/s.
    pub sigma_mps: f64,
    /// Scale length L, m (MIL-F-8785C's 1750 ft = 533.4 m when omitted).
    pub scale_length_m: Option<f64>,
    /// Bottom of the band the field fills, m above the ellipsoid (0 when omitted).
    pub altitude_min_m: Option<f64>,
    /// Top of the band, m (20 000 when omitted).
    pub altitude_max_m: Option<f64>,
    /// Distance between samples, m (L/20 when omitted).
    pub spacing_m: Option<f64>,
    /// Seed of the realization: a whole number in [0, 2^53] (1 when omitted). A Monte
    /// Carlo disperses it with `turbulence_seed`.
    pub seed: Option<f64>,
}

/// Turbulence spectra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceKind {
    /// MIL-F-8785C's Dryden spectra.
    Dryden,
}

/// `[environment.gravity]`, selected by `model = "none" | "uniform" | "point_mass" | "j2"`;
/// constants default to WGS-84 (μ), EGM2008 (J2), the planet's equatorial radius and
/// standard gravity (uniform).
///
/// Variants without fields are written `Name {}`: serde ignores unknown keys beside the tag
/// of a unit variant, even with `deny_unknown_fields`, and a struct variant rejects them.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum GravityConfig {
    /// No gravity.
    None {},
    /// Uniform, along the local down.
    Uniform {
        /// g, m/s² (standard gravity 9.80665 when omitted).
        g_mps2: Option<f64>,
    },
    /// Point mass.
    PointMass {
        /// μ, m³/s².
        mu_m3_s2: Option<f64>,
    },
    /// Point mass + J2.
    J2 {
        /// μ, m³/s².
        mu_m3_s2: Option<f64>,
        /// J2, dimensionless.
        j2: Option<f64>,
        /// Reference radius, m.
        radius_m: Option<f64>,
    },
}

impl Default for GravityConfig {
    fn default() -> Self {
        Self::J2 {
            mu_m3_s2: None,
            j2: None,
            radius_m: None,
        }
    }
}

/// `[environment.atmosphere]`, selected by `model = "none" | "us1976" | "exponential" |
/// "table"` (struct variants, as [`GravityConfig`], so that unknown keys are rejected).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum AtmosphereConfig {
    /// Vacuum.
    None {},
    /// US Standard Atmosphere 1976.
    Us1976 {},
    /// Isothermal exponential.
    Exponential {
        /// Density at zero altitude, kg/m³.
        density_sea_level_kg_m3: f64,
        /// Scale height, m.
        scale_height_m: f64,
        /// Pressure at zero altitude, Pa (101325 when omitted).
        pressure_sea_level_pa: Option<f64>,
    },
    /// A CSV table (see [`crate::environment::atmosphere::parse_atmosphere_csv`]), relative
    /// to the mission file.
    Table {
        /// The table's file.
        csv: String,
    },
}

impl Default for AtmosphereConfig {
    fn default() -> Self {
        Self::Us1976 {}
    }
}

/// `[target]`: the orbit to reach.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetConfig {
    /// Mean altitude of the orbit, km: its semi-major axis less the WGS-84 equatorial
    /// radius (for a circular orbit, its radius less the equatorial radius).
    pub altitude_km: f64,
    /// Inertial velocity at insertion, m/s.
    pub velocity_mps: f64,
    /// Inclination, deg.
    pub inclination_deg: f64,
    /// Eccentricity (0 for circular).
    #[serde(default)]
    pub eccentricity: f64,
    /// Injection accuracy limits.
    pub accuracy: AccuracyConfig,
}

/// `[target.accuracy]`: half-widths of the acceptable injection band.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccuracyConfig {
    /// ± altitude of the perigee and of the apogee, km (above the equatorial radius).
    pub altitude_km: f64,
    /// ± inclination, deg.
    pub inclination_deg: f64,
}

/// `[vehicle]`: stages from the bottom up, payload and fairing.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleConfig {
    /// `[[vehicle.stage]]`, stage 1 first.
    pub stage: Vec<StageConfig>,
    /// The payload (none when omitted).
    pub payload: Option<PayloadConfig>,
    /// The payload fairing, if any.
    pub fairing: Option<FairingConfig>,
    /// `[[vehicle.booster]]`: strap-on booster groups beside stage 1 (none when omitted).
    #[serde(default)]
    pub booster: Vec<BoosterConfig>,
}

/// `[[vehicle.booster]]`: a group of identical strap-on boosters on stage 1.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoosterConfig {
    /// Name.
    pub name: String,
    /// Number of boosters in the group (two or more, spaced evenly around the core).
    pub count: u32,
    /// Gross mass of one booster, kg.
    pub gross_mass_kg: f64,
    /// Ignition, s after lift-off (0: ground-lit).
    #[serde(default)]
    pub ignition_s: f64,
    /// Jettison this long after burnout, s (0 when neither this nor `jettison_time_s`).
    pub jettison_after_burnout_s: Option<f64>,
    /// Jettison at this time after lift-off, s.
    pub jettison_time_s: Option<f64>,
    /// Station of each booster's centre of mass above the stage-1 nozzle exit plane, m.
    pub x_cg_m: f64,
    /// Distance of each booster's axis from the vehicle's, m.
    pub radius_m: f64,
    /// Length of one booster, m (its drag once dropped).
    pub length_m: f64,
    /// Diameter of one booster, m.
    pub diameter_m: f64,
    /// One booster's drag once dropped (default: a tumbling cylinder of its length and
    /// diameter).
    pub spent_aero: Option<SpentAeroConfig>,
    /// One booster's solid motor.
    pub motor: Option<MotorConfig>,
    /// One booster's liquid engines.
    pub engine: Option<EngineConfig>,
}

/// `[vehicle.payload]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadConfig {
    /// Payload mass, kg.
    pub mass_kg: f64,
    /// Height of the payload's centre of mass above the top of the last stage, m.
    pub cg_above_top_stage_m: f64,
}

/// `[vehicle.fairing]`: a shell over the payload, dropped at jettison.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FairingConfig {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Length above the top of the last stage, m.
    pub length_m: f64,
    /// Outer diameter, m.
    pub diameter_m: f64,
    /// Its drag once jettisoned (default: a tumbling cylinder).
    pub spent_aero: Option<SpentAeroConfig>,
}

/// `spent_aero`: the drag of a body once it has left the vehicle, `cd` with
/// `reference_area_m2` or `ballistic_coefficient_kg_m2` (default: a tumbling cylinder of
/// the body's length and diameter, see `lv_core::vehicle::tumbling_cylinder_drag`).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpentAeroConfig {
    /// Drag coefficient, on `reference_area_m2`.
    pub cd: Option<f64>,
    /// Reference area of `cd`, m².
    pub reference_area_m2: Option<f64>,
    /// Ballistic coefficient m/(CD·S), kg/m².
    pub ballistic_coefficient_kg_m2: Option<f64>,
}

/// `[[vehicle.stage]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageConfig {
    /// Name (the motor's, for example).
    pub name: String,
    /// Length, m, including whatever interstage drops with the stage.
    pub length_m: f64,
    /// Outer diameter, m.
    pub diameter_m: f64,
    /// Gross mass: propellant plus everything that drops with the stage, kg.
    pub gross_mass_kg: f64,
    /// The solid motor (none: an unpowered stage, or a liquid one).
    pub motor: Option<MotorConfig>,
    /// The liquid engines (none: an unpowered stage, or a solid one).
    pub engine: Option<EngineConfig>,
    /// How the stage's mass properties are obtained.
    #[serde(default)]
    pub mass_model: MassModelConfig,
    /// Aerodynamics of the stack that flies with this stage at the bottom (none: no
    /// aerodynamic force or moment).
    pub aero: Option<AeroConfig>,
    /// Aerodynamics of the same stack while nothing in it produces thrust (power-off base
    /// drag, a ballistic coast): same keys as `aero` (none: `aero` at all times).
    pub aero_power_off: Option<AeroConfig>,
    /// Control effectors (none: no TVC and no RCS).
    pub control: Option<ControlConfig>,
    /// Its drag once separated (default: a tumbling cylinder).
    pub spent_aero: Option<SpentAeroConfig>,
}

/// `[vehicle.stage.motor]`. A plain struct rather than a tagged enum so that errors
/// inside it keep their full key path; `type` selects the kind.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorConfig {
    /// Motor kind.
    #[serde(rename = "type")]
    pub kind: MotorKind,
    /// Propellant mass, kg.
    pub propellant_mass_kg: f64,
    /// Vacuum specific impulse, s.
    pub isp_vac_s: f64,
    /// Burn time, s.
    pub burn_time_s: f64,
    /// Nozzle exit area, m².
    pub nozzle_exit_area_m2: f64,
    /// Thrust–time shape; flat when omitted.
    pub thrust_shape: Option<ThrustShapeConfig>,
    /// Thrust the source quotes, kN (a check value only; see `lvs check`).
    pub quoted_thrust_kn: Option<f64>,
}

/// `[vehicle.stage.engine]`: a liquid stage's engines. Thrust, mass flow and exit area are
/// each engine's; the load is the stage's.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineConfig {
    /// Number of engines (1 when omitted).
    pub count: Option<u32>,
    /// Vacuum thrust of one engine at full throttle, N.
    pub thrust_vac_n: f64,
    /// Vacuum specific impulse, s (or `mass_flow_kg_s`).
    pub isp_vac_s: Option<f64>,
    /// Mass flow of one engine at full throttle, kg/s (or `isp_vac_s`).
    pub mass_flow_kg_s: Option<f64>,
    /// Sea-level thrust of one engine at full throttle, N (or `nozzle_exit_area_m2`; with
    /// neither, no pressure term).
    pub thrust_sl_n: Option<f64>,
    /// Nozzle exit area of one engine, m².
    pub nozzle_exit_area_m2: Option<f64>,
    /// Propellant loaded in the stage, kg.
    pub propellant_mass_kg: f64,
    /// Throttle schedule against time since ignition: `{ time_s = [...], level = [...] }`
    /// (full throttle when omitted).
    pub throttle: Option<ThrottleConfig>,
    /// When the burn ends before depletion: the first of these met.
    pub cutoff: Option<CutoffConfig>,
    /// Thrust the source quotes, kN (a check value only; see `lvs check`).
    pub quoted_thrust_kn: Option<f64>,
}

/// `throttle = { time_s = [...], level = [...] }`: piecewise linear, held after the last
/// point.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrottleConfig {
    /// Times since ignition, s, from 0.
    pub time_s: Vec<f64>,
    /// Levels (1: full thrust).
    pub level: Vec<f64>,
}

/// `cutoff = { ... }`: a time, a residual, and at most one condition of the flight; the
/// first met ends the burn.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CutoffConfig {
    /// Time after ignition, s.
    pub time_s: Option<f64>,
    /// Propellant left on board at cutoff, kg (a residual the burn may not use).
    pub propellant_left_kg: Option<f64>,
    /// Inertial speed reached, m/s.
    pub velocity_inertial_mps: Option<f64>,
    /// Osculating apogee altitude reached (above the equatorial radius), km.
    pub apogee_altitude_km: Option<f64>,
    /// Specific orbital energy reached, J/kg.
    pub orbital_energy_j_kg: Option<f64>,
    /// Osculating perigee altitude reached (above the equatorial radius), km: below the
    /// altitude of the burn (an orbit's perigee never exceeds the altitude of a point on
    /// it, so a burn aimed at exactly its own altitude may never reach it).
    pub perigee_altitude_km: Option<f64>,
}

/// Kinds of motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotorKind {
    /// A solid motor burning to depletion.
    Solid,
}

/// A normalized thrust–time shape: inline `{ tau = [...], level = [...] }`, or
/// `{ csv = "file.csv" }` (columns `tau,level`, relative to the mission file).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrustShapeConfig {
    /// Burn-time fractions from 0 to 1.
    pub tau: Option<Vec<f64>>,
    /// Relative thrust at each fraction.
    pub level: Option<Vec<f64>>,
    /// A CSV file instead of `tau` and `level`.
    pub csv: Option<String>,
}

/// `[vehicle.stage.mass_model]`, selected by `model`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum MassModelConfig {
    /// From geometry: the inert mass as a thin cylindrical shell over the stage length, the
    /// propellant as a radially burning grain centred in the stage.
    Geometry {
        /// Grain length as a fraction of the stage length.
        grain_length_fraction: f64,
    },
    /// From a CSV with columns `propellant_fraction,mass_kg,x_cg_m,ixx_kg_m2,iyy_kg_m2,
    /// izz_kg_m2`, x_cg measured from the stage's aft end.
    Table {
        /// Path of the CSV, relative to the mission file.
        csv: String,
    },
    /// A liquid stage from geometry: the inert mass as a thin cylindrical shell over the
    /// stage, the propellant as a settled column that drains from the top of a tank
    /// centred in the stage.
    Tank {
        /// Tank length as a fraction of the stage length.
        tank_length_fraction: f64,
    },
    /// Constant mass properties of a stage without propellant (mass: the gross mass);
    /// the centre of mass from the stage's aft end, inertias about it in body axes.
    Rigid {
        /// Centre of mass above the stage's aft end, m.
        x_cg_m: f64,
        /// Roll inertia, kg·m².
        ixx_kg_m2: f64,
        /// Pitch inertia, kg·m².
        iyy_kg_m2: f64,
        /// Yaw inertia, kg·m².
        izz_kg_m2: f64,
        /// Product of inertia Ixy (positive-integral convention), kg·m².
        #[serde(default)]
        ixy_kg_m2: f64,
        /// Product of inertia Ixz, kg·m².
        #[serde(default)]
        ixz_kg_m2: f64,
        /// Product of inertia Iyz, kg·m².
        #[serde(default)]
        iyz_kg_m2: f64,
    },
}

impl Default for MassModelConfig {
    fn default() -> Self {
        Self::Geometry {
            grain_length_fraction: 0.85,
        }
    }
}

/// `[vehicle.stage.aero]`: a table (`table_csv` with its reference area, length and
/// moment reference point), a constant drag coefficient (`cd` and `reference_area_m2`), or
/// a ballistic coefficient (`ballistic_coefficient_kg_m2`). A plain struct rather than a
/// tagged enum so that errors inside it keep their full key path; which keys are present
/// selects the kind.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroConfig {
    /// CSV with columns `mach,alpha_deg,beta_deg,ca,cy,cn,cl,cm,cln` (or the stability- or
    /// wind-axis forms), relative to the mission file.
    pub table_csv: Option<String>,
    /// Reference area, m² (a table's, or the constant drag coefficient's).
    pub reference_area_m2: Option<f64>,
    /// Reference length, m (a table's).
    pub reference_length_m: Option<f64>,
    /// Moment reference point: station from the stage-1 nozzle exit plane, m (a table's).
    pub moment_reference_x_m: Option<f64>,
    /// Rotary damping derivatives (a table's; none when omitted).
    pub damping: Option<DampingConfig>,
    /// Constant drag coefficient, dimensionless (drag alone, no table).
    pub cd: Option<f64>,
    /// Ballistic coefficient m/(CD·S), kg/m² (drag alone, no table).
    pub ballistic_coefficient_kg_m2: Option<f64>,
}

/// `damping = { clp = ..., cmq = ..., cnr = ... }`: per radian of p L/(2V), q L/(2V),
/// r L/(2V), with L the reference length; each 0 when omitted.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingConfig {
    /// Roll damping ∂Cl/∂(pL/2V).
    #[serde(default)]
    pub clp: f64,
    /// Pitch damping ∂Cm/∂(qL/2V).
    #[serde(default)]
    pub cmq: f64,
    /// Yaw damping ∂Cn/∂(rL/2V).
    #[serde(default)]
    pub cnr: f64,
}

/// `[vehicle.stage.control]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlConfig {
    /// Pitch/yaw effector.
    pub tvc: TvcKind,
    /// Largest nozzle (or equivalent) deflection, deg.
    pub tvc_max_deg: f64,
    /// Largest deflection rate, deg/s.
    pub tvc_rate_max_deg_s: f64,
    /// Largest roll/coast attitude-control torque of the RCS, N·m.
    pub rcs_torque_max_nm: f64,
    /// Aerodynamic control surfaces (none when omitted).
    pub fins: Option<FinsConfig>,
}

/// `[vehicle.stage.control.fins]`: a fin set's control derivatives and actuator limits.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinsConfig {
    /// CSV with columns `mach,alpha_deg,cn_delta_per_deg,cm_delta_per_deg,cl_delta_per_deg`,
    /// relative to the mission file.
    pub table_csv: String,
    /// Reference area of the coefficients, m².
    pub reference_area_m2: f64,
    /// Reference length of the moment coefficients, m.
    pub reference_length_m: f64,
    /// Moment reference point of Cm_δ: station from the stage-1 nozzle exit plane, m.
    pub moment_reference_x_m: f64,
    /// Largest deflection of each channel (pitch, yaw, roll), deg.
    pub max_deg: f64,
    /// Largest deflection rate of each channel, deg/s.
    pub rate_max_deg_s: f64,
}

/// `[flight]`: events and steering.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightConfig {
    /// Launch azimuth, deg from north (needed for a launch from the pad).
    pub azimuth_deg: Option<f64>,
    /// Inclination the upper-stage steering aims at, deg (default: the target's). A guidance
    /// aim point, biased by `lvs target` so that the flown inclination meets the target.
    pub steering_inclination_deg: Option<f64>,
    /// The pitch-over manoeuvre (needed for a launch from the pad).
    pub pitchover: Option<PitchoverConfig>,
    /// End the flight at this time, s (status `ended`), before any insertion.
    pub end_time_s: Option<f64>,
    /// `[[flight.ignition]]` of stages 2 and up.
    #[serde(default)]
    pub ignition: Vec<IgnitionConfig>,
    /// Fairing jettison condition.
    pub fairing_jettison: Option<JettisonConfig>,
    /// `[[flight.steering]]` phases after the gravity turn, by start time.
    #[serde(default)]
    pub steering: Vec<SteeringPhaseConfig>,
    /// `[[flight.restart]]`: the top stage's later burns, in order.
    #[serde(default)]
    pub restart: Vec<RestartConfig>,
    /// `closed` (default): the `closed_loop` steering phases fly; `open`: they are not
    /// flown (the phases they would stand in for fly instead, `[navigation]` unused), the
    /// same file and cases flown open loop.
    #[serde(default)]
    pub guidance_loop: GuidanceLoopConfig,
}

/// `flight.guidance_loop`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GuidanceLoopConfig {
    /// The closed-loop phases fly.
    #[default]
    Closed,
    /// They do not.
    Open,
}

/// `[[flight.restart]]`: a later burn of the top (liquid) stage.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestartConfig {
    /// Stage number: the top stage's.
    pub stage: usize,
    /// `after_cutoff` (`coast_s` after the previous burn ends, the default) or `apogee`
    /// (`apogee_offset_s` from the osculating apogee).
    #[serde(default)]
    pub trigger: RestartTrigger,
    /// Coast from the end of the previous burn, s (the `after_cutoff` rule).
    pub coast_s: Option<f64>,
    /// Ignition relative to the predicted apogee, s, negative before it (the `apogee`
    /// rule).
    pub apogee_offset_s: Option<f64>,
    /// What ends the burn besides depletion: `time_s` (burn length) and at most one
    /// condition; the engine's residual `propellant_left_kg` holds for every burn.
    pub cutoff: Option<CutoffConfig>,
}

/// What lights a restart.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RestartTrigger {
    /// A coast of fixed length after the previous burn.
    #[default]
    AfterCutoff,
    /// A time relative to the predicted apogee.
    Apogee,
}

/// `[flight.pitchover]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PitchoverConfig {
    /// Start, s after lift-off.
    pub start_s: f64,
    /// End, s after lift-off.
    pub end_s: f64,
    /// Manoeuvre angle, deg (the paper's "TVC angle", 4.75° nominal).
    pub angle_deg: f64,
}

/// `[[flight.ignition]]`: when a stage ignites; the stage below separates then.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IgnitionConfig {
    /// Stage number, 2 and up.
    pub stage: usize,
    /// The rule: `clock` (at `time_s`, the default), `apogee` (at `apogee_offset_s` from
    /// the osculating apogee) or `after_burnout` (`burnout_delay_s` after the stage below
    /// burns out).
    #[serde(default)]
    pub trigger: IgnitionTrigger,
    /// Ignition time, s after lift-off (the `clock` rule).
    pub time_s: Option<f64>,
    /// Ignition time relative to the predicted apogee of the coast, s, negative before it
    /// (the `apogee` rule). Either field may be given beside the other rule's, so that a
    /// study can switch rules with `--set`; only the rule's own field is used.
    pub apogee_offset_s: Option<f64>,
    /// Coast from the burnout of the stage below to this ignition, s (the `after_burnout`
    /// rule).
    pub burnout_delay_s: Option<f64>,
    /// The stage below separates this long after its burn ends, s, if that is before this
    /// ignition (without it, or if this ignition comes first: at this ignition).
    pub separation_after_burnout_s: Option<f64>,
}

/// What starts an ignition.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IgnitionTrigger {
    /// A fixed mission time.
    #[default]
    Clock,
    /// A time relative to the apogee predicted from the osculating orbit (two-body,
    /// Kepler's equation).
    Apogee,
    /// A coast of fixed length after the stage below burns out (to depletion).
    AfterBurnout,
}

impl IgnitionTrigger {
    /// The `[[flight.ignition]]` field that holds this rule's time.
    pub fn time_field(self) -> &'static str {
        match self {
            Self::Clock => "time_s",
            Self::Apogee => "apogee_offset_s",
            Self::AfterBurnout => "burnout_delay_s",
        }
    }
}

/// `[flight.fairing_jettison]`: the first condition met.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JettisonConfig {
    /// At this time after lift-off, s.
    pub time_s: Option<f64>,
    /// Once above this altitude, m.
    pub altitude_m: Option<f64>,
    /// Once the dynamic pressure falls below this after max-q, Pa.
    pub qbar_below_pa: Option<f64>,
}

/// `[[flight.steering]]`: a phase starts on the clock (`start_s`) or at an offset after a
/// stage's event (`start`); a pitch program's times are mission times on the clock, times
/// since the phase start after an event.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringPhaseConfig {
    /// Start, s after lift-off.
    pub start_s: Option<f64>,
    /// Start after a stage's event: `{ event = "ignition", stage = 3, offset_s = 0.0 }`.
    pub start: Option<PhaseStartConfig>,
    /// The attitude law from then on.
    pub law: SteeringLawConfig,
}

/// `start = { event = ..., stage = ..., offset_s = ... }` of a steering phase, or
/// `start = { altitude_m = ... }`, or `start = { qbar_below_pa = ... }`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseStartConfig {
    /// The stage's event.
    pub event: Option<StageEventConfig>,
    /// Stage number, from 1.
    pub stage: Option<usize>,
    /// Once the geodetic altitude climbs through this, m.
    pub altitude_m: Option<f64>,
    /// Once the dynamic pressure falls below this after max-q, Pa.
    pub qbar_below_pa: Option<f64>,
    /// Delay after the event, s (0 when omitted).
    #[serde(default)]
    pub offset_s: f64,
    /// Which of the stage's burns, from 1 (1 when omitted; later ones are restarts).
    pub burn: Option<u32>,
}

/// A stage's event a steering phase can start on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StageEventConfig {
    /// The stage lights.
    Ignition,
    /// Its burn ends (burnout, or a cutoff on a condition).
    Burnout,
    /// It separates (at the ignition of the stage above).
    Separation,
}

fn one() -> f64 {
    1.0
}

/// An attitude law, selected by `type` (struct variants, as [`GravityConfig`], so that
/// unknown keys are rejected).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum SteeringLawConfig {
    /// Zero angle of attack and sideslip.
    GravityTurn {},
    /// Hold the inertial attitude held at the phase start.
    InertialHold {},
    /// Pitch above the local horizontal against time, in the target plane.
    PitchProgram {
        /// Times, s after lift-off.
        time_s: Vec<f64>,
        /// Pitch above the local horizontal, deg.
        pitch_deg: Vec<f64>,
    },
    /// Local horizontal plus a pitch offset, in the target plane.
    LocalHorizontal {
        /// Pitch offset above the horizontal, deg.
        pitch_offset_deg: f64,
    },
    /// Pitch and yaw against time in the launch inertial frame (the launch site's NED
    /// frame at lift-off, fixed in inertial space), linearly interpolated and held outside
    /// the table: a continuous attitude, the law `lvs optimize` tunes.
    InertialProgram {
        /// Times, s after lift-off (after the phase start for a phase keyed to an event).
        time_s: Vec<f64>,
        /// Elevation of the body x axis above the launch horizontal plane, deg.
        pitch_deg: Vec<f64>,
        /// Azimuth of the body x axis from the launch north toward east, deg.
        yaw_deg: Vec<f64>,
        /// Start from the attitude commanded when the phase begins: that attitude is the
        /// program's first node, at the phase start, before the table's (whose times must
        /// then all be later). So the command is continuous into the phase whatever the
        /// law before it did (default false).
        #[serde(default)]
        from_current_attitude: bool,
    },
    /// The bilinear-tangent law, tan θ = (a + b τ) / (c + d τ), τ the time since the phase
    /// start: θ the elevation of the body x axis above the launch horizontal plane (the
    /// launch inertial frame, as [`SteeringLawConfig::InertialProgram`]'s), at a fixed
    /// azimuth in that frame. The linear-tangent law (optimal in vacuum over a flat Earth)
    /// is c = 1, d = 0. Smooth in time and in its coefficients, so `lvs optimize` can free
    /// them.
    BilinearTangent {
        /// a (dimensionless).
        a: f64,
        /// b, 1/s.
        b_per_s: f64,
        /// c (dimensionless; 1 when omitted).
        #[serde(default = "one")]
        c: f64,
        /// d, 1/s (0 when omitted: the linear-tangent law).
        #[serde(default)]
        d_per_s: f64,
        /// Azimuth of the body x axis from the launch north toward east, deg.
        yaw_deg: f64,
    },
    /// Closed-loop guidance ([`crate::closed_loop`]): every `cycle_s` the steering that
    /// reaches the target with the most mass left is solved again from the current state,
    /// and the top stage (liquid) cuts off on the target's energy. The target is given
    /// here, or taken from `[target]` (its perigee: altitude, the speed there, a flight-path
    /// angle of 0, its inclination). Without an inclination the plane is the launch plane
    /// (fixed at lift-off: the launch site's vertical and the launch azimuth).
    ClosedLoop {
        /// Time between solutions, s (default 1).
        #[serde(default = "default_guidance_cycle_s")]
        cycle_s: f64,
        /// Below this predicted time to cutoff the last solution is flown to the cutoff, s
        /// (default 4).
        #[serde(default = "default_guidance_hold_s")]
        hold_s: f64,
        /// Longest step of the guidance's own prediction (RK4), s (default 2).
        #[serde(default = "default_predictor_step_s")]
        predictor_step_s: f64,
        /// Height at cutoff, km: above the equatorial radius on a round planet (as orbit
        /// altitudes), above the plane on a flat one.
        altitude_km: Option<f64>,
        /// Inertial speed at cutoff, m/s.
        speed_mps: Option<f64>,
        /// Flight-path angle at cutoff above the local horizontal, deg (default 0).
        flight_path_deg: Option<f64>,
        /// Inclination of the plane at cutoff, deg, the node free (round planets).
        inclination_deg: Option<f64>,
        /// Right ascension of the ascending node at cutoff, deg, in lvs's ECI (the orbit's
        /// `raan_deg` in summary.json), with the inclination: a plane fixed in ECI.
        node_deg: Option<f64>,
        /// When a solid top stage after a coast lights: `planned` (default) or `guided`
        /// (no later than planned, earlier where its energy to spare allows).
        #[serde(default)]
        top_ignition: TopIgnitionConfig,
    },
}

/// `top_ignition` of a `closed_loop` law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TopIgnitionConfig {
    /// When the flight plan says.
    #[default]
    Planned,
    /// Chosen by guidance, no later than planned.
    Guided,
}

fn default_guidance_cycle_s() -> f64 {
    1.0
}

fn default_guidance_hold_s() -> f64 {
    4.0
}

fn default_predictor_step_s() -> f64 {
    2.0
}

/// `[integrator]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorConfig {
    /// Method of 6DOF flight under power or in the atmosphere (where the autopilot flies).
    #[serde(default)]
    pub method: IntegratorMethod,
    /// Method of 6DOF flight unpowered above 120 km; `method` if not given.
    #[serde(default)]
    pub coast_method: Option<IntegratorMethod>,
    /// Method of the 3DOF model, its coasts included; `method` if not given.
    #[serde(default)]
    pub method_3dof: Option<IntegratorMethod>,
    /// Fixed step (RK4) or initial step (adaptive), s.
    #[serde(default = "default_step_s")]
    pub step_s: f64,
    /// Relative tolerance of the adaptive method (in 6DOF too unless
    /// `relative_tolerance_6dof` is given).
    #[serde(default = "default_rtol")]
    pub relative_tolerance: f64,
    /// Relative tolerance of the adaptive method in 6DOF flight; `relative_tolerance` if
    /// not given.
    #[serde(default)]
    pub relative_tolerance_6dof: Option<f64>,
    /// Longest flight simulated, s.
    #[serde(default = "default_max_time_s")]
    pub max_time_s: f64,
    /// Fixed step in unpowered flight above the sensible atmosphere (RK4), s.
    #[serde(default = "default_coast_step_s")]
    pub coast_step_s: f64,
    /// Fixed step of the 3DOF model (no attitude or actuator dynamics to resolve), s.
    #[serde(default = "default_step_3dof_s")]
    pub step_3dof_s: f64,
    /// Most integration steps one flight may take (it ends `diverged` after them).
    #[serde(default = "default_max_steps")]
    pub max_steps: u64,
}

fn default_max_steps() -> u64 {
    10_000_000
}

fn default_step_3dof_s() -> f64 {
    1.0
}

fn default_coast_step_s() -> f64 {
    0.5
}

/// `[autopilot]`: the 6DOF attitude loop. Moments are commanded as
/// J (ωn² φ − 2 ζ ωn ω) with the current inertia J, so the closed loop keeps the chosen
/// bandwidth as mass properties change; the nozzle deflection is that moment over the
/// current thrust × lever arm.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutopilotConfig {
    /// Closed-loop natural frequency ωn, rad/s (choose ≥ 2× the aerodynamic divergence rate
    /// √(q S L Cm_α / J) at max-q, and ≤ 1/5 of the actuator bandwidth).
    #[serde(default = "default_bandwidth")]
    pub bandwidth_rad_s: f64,
    /// Damping ratio ζ.
    #[serde(default = "default_damping")]
    pub damping_ratio: f64,
    /// First-order nozzle actuator time constant, s.
    #[serde(default = "default_actuator_tau")]
    pub actuator_time_constant_s: f64,
}

fn default_bandwidth() -> f64 {
    3.0
}
fn default_damping() -> f64 {
    0.8
}
fn default_actuator_tau() -> f64 {
    0.05
}

impl Default for AutopilotConfig {
    fn default() -> Self {
        Self {
            bandwidth_rad_s: default_bandwidth(),
            damping_ratio: default_damping(),
            actuator_time_constant_s: default_actuator_tau(),
        }
    }
}

fn default_step_s() -> f64 {
    0.0625
}
fn default_rtol() -> f64 {
    1e-9
}
fn default_max_time_s() -> f64 {
    3600.0
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        Self {
            method: IntegratorMethod::default(),
            coast_method: None,
            method_3dof: None,
            step_s: default_step_s(),
            relative_tolerance: default_rtol(),
            relative_tolerance_6dof: None,
            max_time_s: default_max_time_s(),
            coast_step_s: default_coast_step_s(),
            step_3dof_s: default_step_3dof_s(),
            max_steps: default_max_steps(),
        }
    }
}

/// `[dynamics]`: optional terms of the 6DOF equations of motion.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsConfig {
    /// Jet damping and the −(dJ/dt) ω term of a variable-mass body (off by default, as in
    /// the paper's Eq. 2).
    #[serde(default)]
    pub variable_mass_terms: bool,
    /// k in a lone −k (dJ/dt) ω term without jet damping (0 when omitted), for comparing
    /// with tools that model the variable-mass body so; not with `variable_mass_terms`.
    pub inertia_rate_factor: Option<f64>,
}

/// `[navigation]`: the inertial navigation system's errors, each zero when omitted (the
/// nominal; `[dispersions]` draws them by key path, `navigation.accel_bias_x_mps2`).
/// Closed-loop guidance sees the navigated state and its command is flown in the
/// navigation frame.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NavigationConfig {
    /// Misalignment of the navigation frame at launch about the launch site's north axis
    /// (a level tilt), deg.
    #[serde(default)]
    pub misalignment_north_deg: f64,
    /// Misalignment about the east axis (the other level tilt), deg.
    #[serde(default)]
    pub misalignment_east_deg: f64,
    /// Misalignment about the down axis (the azimuth error), deg.
    #[serde(default)]
    pub misalignment_down_deg: f64,
    /// Accelerometer bias along body x, m/s².
    #[serde(default)]
    pub accel_bias_x_mps2: f64,
    /// Accelerometer bias along body y, m/s².
    #[serde(default)]
    pub accel_bias_y_mps2: f64,
    /// Accelerometer bias along body z, m/s².
    #[serde(default)]
    pub accel_bias_z_mps2: f64,
    /// Accelerometer scale-factor error along body x, parts per million.
    #[serde(default)]
    pub accel_scale_x_ppm: f64,
    /// Accelerometer scale-factor error along body y, parts per million.
    #[serde(default)]
    pub accel_scale_y_ppm: f64,
    /// Accelerometer scale-factor error along body z, parts per million.
    #[serde(default)]
    pub accel_scale_z_ppm: f64,
    /// Gyro drift about body x, deg/h.
    #[serde(default)]
    pub gyro_drift_x_deg_h: f64,
    /// Gyro drift about body y, deg/h.
    #[serde(default)]
    pub gyro_drift_y_deg_h: f64,
    /// Gyro drift about body z, deg/h.
    #[serde(default)]
    pub gyro_drift_z_deg_h: f64,
}

impl NavigationConfig {
    /// The fields, by name: what a key path under `navigation.` may name (each 0 when the
    /// file leaves it out).
    pub const FIELDS: [&'static str; 12] = [
        "misalignment_north_deg",
        "misalignment_east_deg",
        "misalignment_down_deg",
        "accel_bias_x_mps2",
        "accel_bias_y_mps2",
        "accel_bias_z_mps2",
        "accel_scale_x_ppm",
        "accel_scale_y_ppm",
        "accel_scale_z_ppm",
        "gyro_drift_x_deg_h",
        "gyro_drift_y_deg_h",
        "gyro_drift_z_deg_h",
    ];
}

/// `[output]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputConfig {
    /// Trajectory row interval, s.
    #[serde(default = "default_interval_s")]
    pub interval_s: f64,
}

fn default_interval_s() -> f64 {
    1.0
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            interval_s: default_interval_s(),
        }
    }
}

/// `[targeting]`: which fields `lvs target` may change, within which bounds, to meet which
/// goals on the insertion record.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetingConfig {
    /// Default free parameters: names (`stage4_ignition`) or key paths.
    #[serde(default)]
    pub free: Vec<String>,
    /// `[targeting.goals]`: insertion quantity (`radial_alt_m`, `ecc`..., named as in
    /// `sweep.csv`) → value and tolerance.
    #[serde(default)]
    pub goals: BTreeMap<String, GoalConfig>,
    /// `[targeting.bounds]`: free parameter (as written in `free` or `--free`) → bounds.
    #[serde(default)]
    pub bounds: BTreeMap<String, BoundsConfig>,
    /// Most flights one targeting run may use (finite differences included).
    pub max_flights: Option<usize>,
}

/// `[optimization]`: what `lvs optimize` makes best, under which goals and limits, by
/// changing which fields within which bounds.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizationConfig {
    /// What is made best.
    pub objective: crate::model::Objective,
    /// Free fields: names (`stage4_ignition`) or key paths; a key path to an array of
    /// numbers (`flight.steering[0].law.pitch_deg`) frees each of its entries.
    pub free: Vec<String>,
    /// `[optimization.goals]`: insertion quantity → value and tolerance, as
    /// `[targeting.goals]`.
    #[serde(default)]
    pub goals: BTreeMap<String, GoalConfig>,
    /// `[optimization.bounds]`: free field (as written in `free`, or one entry of a freed
    /// array) → bounds.
    #[serde(default)]
    pub bounds: BTreeMap<String, BoundsConfig>,
    /// `[optimization.limits]`: limits along the flight.
    #[serde(default)]
    pub limits: LimitsConfig,
    /// Most flights (finite differences included).
    pub max_flights: Option<usize>,
    /// Central-difference step as a fraction of each free field's scale.
    pub relative_step: Option<f64>,
    /// Convergence tolerance on the scaled KKT conditions.
    pub tolerance: Option<f64>,
}

/// `[optimization.limits]`: the largest value each quantity may reach over the flight.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsConfig {
    /// Dynamic pressure, Pa.
    pub max_qbar_pa: Option<f64>,
    /// Dynamic pressure times total angle of attack, Pa·deg.
    pub max_qalpha_pa_deg: Option<f64>,
    /// Axial acceleration, g0.
    pub max_axial_accel_g: Option<f64>,
    /// Rate of the attitude in inertial space while thrust acts, deg/s.
    pub max_attitude_rate_deg_s: Option<f64>,
}

/// One goal of `[targeting.goals]`, in the quantity's unit.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalConfig {
    /// Wanted value (default: the `[target]` value of the quantity, 0 for a flight-path angle).
    pub value: Option<f64>,
    /// Largest acceptable miss (default: the quantity's documented default).
    pub tolerance: Option<f64>,
}

/// Bounds of one free parameter, in the field's own unit (`flight.ignition[2].time_s`: s).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsConfig {
    /// Smallest value.
    pub lower: f64,
    /// Largest value.
    pub upper: f64,
    /// Typical size of a change, for scaling (default: a tenth of the range).
    pub scale: Option<f64>,
}

/// `[sensitivity]`: the mission's study set (what `lvs sweep --all` sweeps) and the ranges
/// of its parameters.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensitivityConfig {
    /// The study set: parameter names or key paths, in sweep order. When omitted, every
    /// named parameter of the vehicle's default set (GLOW, each stage's Isp, the
    /// pitch-over's three, each upper stage's ignition, the wind's) and every key of
    /// `range`.
    pub params: Option<Vec<String>>,
    /// `[sensitivity.range]`: parameter name or key path → range of the change from
    /// nominal.
    #[serde(default)]
    pub range: BTreeMap<String, RangeConfig>,
}

/// A range of changes from nominal, in the parameter's unit.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeConfig {
    /// Smallest change.
    pub from: f64,
    /// Largest change.
    pub to: f64,
    /// Number of points (21 when omitted, as in the paper's study).
    #[serde(default = "default_steps")]
    pub steps: usize,
}

fn default_steps() -> usize {
    21
}

/// One entry of `[dispersions]`: the distribution of a parameter's change from nominal, in
/// the parameter's unit (per cent for the Isp parameters, s for times, kg for GLOW, the
/// field's own unit for a key path).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum DispersionConfig {
    /// Normal with mean `mean` (0 when omitted) and standard deviation `sigma`.
    Normal {
        /// Mean change.
        #[serde(default)]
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
    /// Normal with `mean` and `sigma`, redrawn until it falls in `[min, max]`.
    TruncatedNormal {
        /// Mean change (before truncation).
        #[serde(default)]
        mean: f64,
        /// Standard deviation (before truncation).
        sigma: f64,
        /// Smallest change.
        min: f64,
        /// Largest change.
        max: f64,
    },
}
