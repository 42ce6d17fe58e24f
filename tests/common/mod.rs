//! Helpers shared by the workspace-level tests.

// Each test binary includes this module and uses a subset of it.
#![allow(dead_code)]

use std::path::PathBuf;

/// Path of a file in `tests/fixtures/`.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("fixtures")
        .join(name)
}

/// Reads a fixture CSV (lines starting with `#` are comments) into rows of f64.
pub fn read_fixture(name: &str) -> Vec<Vec<f64>> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(fixture(name))
        .unwrap_or_else(|e| panic!("cannot open fixture {name}: {e}"));
    reader
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect()
}

/// The nominal mission (`missions/minotaur1_sso.toml`) with each `(from, to)` of `changes`
/// made in its text. Each `from` must occur exactly once, so that a change to the file
/// that moves or duplicates the text fails here instead of quietly flying something else.
pub fn nominal_with(changes: &[(&str, &str)]) -> lv_core::mission::Mission {
    let mut text = lv_core::mission::DEFAULT_MISSION_TOML.to_string();
    for (from, to) in changes {
        let count = text.matches(from).count();
        assert_eq!(count, 1, "{from:?} occurs {count} times in the nominal");
        text = text.replacen(from, to, 1);
    }
    lv_core::mission::Mission::from_toml_str(
        &text,
        "nominal_with.toml",
        lv_core::mission::FileSource::Embedded,
    )
    .unwrap()
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// The time of the first event of a flight that `kind` picks, s.
pub fn event_time(
    f: &lv_core::flight::Flight,
    kind: impl Fn(&lv_core::flight::EventKind) -> bool,
) -> f64 {
    f.events
        .iter()
        .find(|e| kind(&e.kind))
        .expect("the event")
        .t_s
}

/// The body x axis of a trajectory row in the launch inertial frame (the pad's NED frame at
/// lift-off, fixed in ECI), from the row's Euler angles in its own local NED frame through
/// ECEF and ECI: the axis an `inertial_program` steering law points.
pub fn launch_frame_axis(
    m: &lv_core::mission::Mission,
    r: &lv_core::flight::TrajectoryRow,
) -> lv_core::frames::Vector3 {
    let c_launch_from_eci = m
        .shape
        .dcm_ned_from_ecef(m.launch_site.lat_rad, m.launch_site.lon_rad)
        * m.earth_rotation.dcm_ecef_from_eci(0.0);
    let (th, ps) = (r.euler_ned.pitch_rad, r.euler_ned.yaw_rad);
    let x_ned = lv_core::frames::Vector3::new(th.cos() * ps.cos(), th.cos() * ps.sin(), -th.sin());
    let x_ecef = m
        .shape
        .dcm_ned_from_ecef(r.geodetic.lat_rad, r.geodetic.lon_rad)
        .transpose()
        * x_ned;
    c_launch_from_eci * (m.earth_rotation.dcm_eci_from_ecef(r.t_s) * x_ecef)
}

/// The unit vector at elevation `pitch_rad` and azimuth `yaw_rad` in a NED frame.
pub fn ned_axis(pitch_rad: f64, yaw_rad: f64) -> lv_core::frames::Vector3 {
    lv_core::frames::Vector3::new(
        pitch_rad.cos() * yaw_rad.cos(),
        pitch_rad.cos() * yaw_rad.sin(),
        -pitch_rad.sin(),
    )
}

/// The numbers of the array at `key` in a mission document (a steering law's nodes).
pub fn array_field(doc: &lv_core::mission::MissionDocument, key: &str) -> Vec<f64> {
    lv_core::params::KeyPath::parse(key)
        .unwrap()
        .get(&doc.value)
        .unwrap()
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_float().unwrap())
        .collect()
}

/// Linear interpolation in a node table, held outside it.
pub fn node_table(ts: &[f64], vs: &[f64], t: f64) -> f64 {
    if t <= ts[0] {
        return vs[0];
    }
    if t >= ts[ts.len() - 1] {
        return vs[vs.len() - 1];
    }
    let i = ts.partition_point(|&a| a <= t);
    vs[i - 1] + (vs[i] - vs[i - 1]) * (t - ts[i - 1]) / (ts[i] - ts[i - 1])
}

/// The Delta III benchmark vehicle's table (Betts, Example 6.15;
/// `../shared/benchmarks/delta3-gto.md`): masses in kg, thrusts in N, burn times in s.
pub mod delta3 {
    /// Gross mass of one solid booster.
    pub const BOOSTER_GROSS_KG: f64 = 19_290.0;
    /// Propellant of one solid booster.
    pub const BOOSTER_PROPELLANT_KG: f64 = 17_010.0;
    /// Thrust of one solid booster (constant).
    pub const BOOSTER_THRUST_N: f64 = 628_500.0;
    /// Burn time of one solid booster.
    pub const BOOSTER_BURN_S: f64 = 75.2;
    /// Gross mass of the core (stage 1).
    pub const CORE_GROSS_KG: f64 = 104_380.0;
    /// Propellant of the core.
    pub const CORE_PROPELLANT_KG: f64 = 95_550.0;
    /// Thrust of the core (constant).
    pub const CORE_THRUST_N: f64 = 1_083_100.0;
    /// Burn time of the core.
    pub const CORE_BURN_S: f64 = 261.0;
    /// Gross mass of the second stage.
    pub const UPPER_GROSS_KG: f64 = 19_300.0;
    /// Propellant of the second stage.
    pub const UPPER_PROPELLANT_KG: f64 = 16_820.0;
    /// Thrust of the second stage (constant).
    pub const UPPER_THRUST_N: f64 = 110_094.0;
    /// Longest burn of the second stage.
    pub const UPPER_BURN_S: f64 = 700.0;
    /// Payload.
    pub const PAYLOAD_KG: f64 = 4_164.0;

    /// Delta III's core (with two of its engines: twice the thrust and mass flow, half the
    /// burn time, so that it lifts off without the boosters) and second stage over Betts's
    /// planet, as mission text; each field is a piece of it.
    pub struct TwoStage<'a> {
        /// The body of `[environment.atmosphere]`.
        pub atmosphere: &'a str,
        /// The upper stage's `aero = { ... }` value.
        pub upper_aero: &'a str,
        /// Lines added to the upper stage's engine (a `cutoff`, say).
        pub upper_engine: &'a str,
        /// Lines added to stage 2's `[[flight.ignition]]` (a separation delay, say).
        pub ignition: &'a str,
        /// Coast from core burnout to the upper stage's ignition, s.
        pub coast_s: f64,
        /// `flight.end_time_s`.
        pub end_time_s: f64,
        /// `output.interval_s`.
        pub interval_s: f64,
    }

    /// The exponential atmosphere of Betts's planet.
    pub const EXPONENTIAL: &str = r#"model = "exponential"
density_sea_level_kg_m3 = 1.225
scale_height_m = 7200.0"#;

    /// The core's drag: CD 0.5 on 4 pi m^2 (the benchmark's).
    pub const CORE_CD: f64 = 0.5;
    /// The core's reference area, m^2.
    pub const CORE_AREA_M2: f64 = 12.566370614359172;

    impl TwoStage<'_> {
        /// The mission text.
        pub fn text(&self) -> String {
            let core_mdot = CORE_PROPELLANT_KG / CORE_BURN_S;
            let upper_mdot = UPPER_PROPELLANT_KG / UPPER_BURN_S;
            let Self {
                atmosphere,
                upper_aero,
                upper_engine,
                ignition,
                coast_s,
                end_time_s,
                interval_s,
            } = self;
            format!(
                r#"name = "two-stage liquid check"
[launch]
latitude_deg = 28.5
longitude_deg = 0.0
altitude_m = 0.0
epoch_utc = "2000-01-01T12:00:00Z"

[environment.earth]
shape = "sphere"
radius_m = 6378145.0
rotation_rad_s = 7.29211585e-5
[environment.gravity]
model = "point_mass"
mu_m3_s2 = 3.986012e14
[environment.atmosphere]
{atmosphere}

[[vehicle.stage]]
name = "core"
length_m = 38.0
diameter_m = 2.44
gross_mass_kg = {CORE_GROSS_KG}
mass_model = {{ model = "tank", tank_length_fraction = 0.8 }}
aero = {{ cd = {CORE_CD}, reference_area_m2 = {CORE_AREA_M2} }}
[vehicle.stage.engine]
count = 2
thrust_vac_n = {CORE_THRUST_N}
mass_flow_kg_s = {core_mdot}
propellant_mass_kg = {CORE_PROPELLANT_KG}

[[vehicle.stage]]
name = "upper"
length_m = 8.0
diameter_m = 4.0
gross_mass_kg = {UPPER_GROSS_KG}
mass_model = {{ model = "tank", tank_length_fraction = 0.7 }}
aero = {upper_aero}
[vehicle.stage.engine]
thrust_vac_n = {UPPER_THRUST_N}
mass_flow_kg_s = {upper_mdot}
propellant_mass_kg = {UPPER_PROPELLANT_KG}
{upper_engine}

[vehicle.payload]
mass_kg = {PAYLOAD_KG}
cg_above_top_stage_m = 1.0

[flight]
azimuth_deg = 90.0
end_time_s = {end_time_s}
[flight.pitchover]
start_s = 10.0
end_s = 25.0
angle_deg = 6.0
[[flight.ignition]]
stage = 2
trigger = "after_burnout"
burnout_delay_s = {coast_s}
{ignition}
[[flight.steering]]
start_s = 25.0
law = {{ type = "gravity_turn" }}

[integrator]
method = "rk4"
method_3dof = "rk4"
step_s = 0.05
step_3dof_s = 0.05
coast_step_s = 0.05
max_time_s = 2000.0

[output]
interval_s = {interval_s}
"#
            )
        }
    }
}

/// The flight's mass at its insertion (the row at the insertion time), kg.
pub fn mass_at_insertion_kg(f: &lv_core::flight::Flight) -> f64 {
    let t = f.insertion.as_ref().expect("an insertion").t_s;
    let row = f.rows.iter().rev().find(|r| r.t_s == t).expect("the row");
    row.diagnostics.mass.mass_kg
}

/// The vacuum two-stage fixture (`vacuum_two_stage.toml`) as a TOML tree with its steering
/// replaced by closed-loop guidance aimed at `[target]` and `[optimization]` left out; the
/// caller edits it further.
pub fn vacuum_two_stage_closed_loop() -> toml::Value {
    let text = std::fs::read_to_string(fixture("vacuum_two_stage.toml")).unwrap();
    let mut value: toml::Value = toml::from_str(&text).unwrap();
    let root = value.as_table_mut().unwrap();
    assert!(root.remove("optimization").is_some());
    let phase = root["flight"]["steering"].as_array_mut().unwrap()[0]
        .as_table_mut()
        .unwrap();
    phase.insert(
        "law".into(),
        toml::from_str("type = \"closed_loop\"").unwrap(),
    );
    value
}
