//! A flight's outputs as `lvs run` writes them and the Python package returns them: the
//! trajectory rows (`trajectory.csv`) and the summary record (`summary.json`).

use lv_core::flight::{Flight, TrajectoryRow};
use lv_core::mission::Mission;
use lv_core::vehicle::G0_M_S2;
use serde_json::{json, Value};

/// Header of `trajectory.csv`.
pub const TRAJECTORY_COLUMNS: &[&str] = &[
    "t_s",
    "phase",
    "stage",
    "lat_deg",
    "lon_deg",
    "alt_geodetic_m",
    "x_ecef_m",
    "y_ecef_m",
    "z_ecef_m",
    "vx_ecef_mps",
    "vy_ecef_mps",
    "vz_ecef_mps",
    "v_rel_mps",
    "v_inertial_mps",
    "gamma_rel_deg",
    "gamma_inertial_deg",
    "heading_deg",
    "mach",
    "qbar_pa",
    "alpha_deg",
    "beta_deg",
    "thrust_n",
    "mass_kg",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "p_radps",
    "q_radps",
    "r_radps",
    "tvc_pitch_deg",
    "tvc_yaw_deg",
    "axial_accel_g",
];

/// Number of numeric columns of a trajectory row (all but `t_s`, `phase`, `stage`).
pub const TRAJECTORY_NUMBERS: usize = 29;

/// The numeric columns of a trajectory row, in [`TRAJECTORY_COLUMNS`] order from `lat_deg`.
pub fn trajectory_numbers(r: &TrajectoryRow) -> [f64; TRAJECTORY_NUMBERS] {
    let d = &r.diagnostics;
    let s = &r.state;
    [
        d.geodetic.lat_rad.to_degrees(),
        d.geodetic.lon_rad.to_degrees(),
        d.geodetic.alt_m,
        s.r_ecef.x,
        s.r_ecef.y,
        s.r_ecef.z,
        s.v_ecef.x,
        s.v_ecef.y,
        s.v_ecef.z,
        s.v_ecef.norm(),
        r.v_inertial_ecef.norm(),
        r.gamma_rel_rad.to_degrees(),
        r.gamma_inertial_rad.to_degrees(),
        r.heading_rad.to_degrees(),
        d.mach,
        d.qbar_pa,
        d.alpha_rad.to_degrees(),
        d.beta_rad.to_degrees(),
        d.thrust_n,
        d.mass.mass_kg,
        r.euler_ned.roll_rad.to_degrees(),
        r.euler_ned.pitch_rad.to_degrees(),
        r.euler_ned.yaw_rad.to_degrees(),
        s.w_body_rad_s.x,
        s.w_body_rad_s.y,
        s.w_body_rad_s.z,
        d.tvc_rad[0].to_degrees(),
        d.tvc_rad[1].to_degrees(),
        d.specific_force_body.x / G0_M_S2,
    ]
}

/// One CSV line; floats in Rust's shortest round-trip form, so they read back exactly.
pub fn trajectory_line(r: &TrajectoryRow) -> String {
    let mut line = format!("{},{},{}", r.t_s, r.phase, r.stage);
    for v in trajectory_numbers(r) {
        line.push(',');
        line.push_str(&v.to_string());
    }
    line
}

/// The summary record (also what the Python API returns as `flight.summary`).
pub fn summary_json(mission: &Mission, flight: &Flight, dof: lv_core::dynamics::Dof) -> Value {
    let insertion = flight.insertion.as_ref().map(|i| {
        let e = &i.elements;
        json!({
            "t_s": i.t_s,
            "alt_geodetic_m": i.alt_geodetic_m,
            "radial_alt_m": i.radial_alt_m,
            "v_inertial_mps": i.v_inertial_mps,
            "gamma_inertial_deg": i.gamma_inertial_rad.to_degrees(),
            "inclination_deg": e.inclination_rad.to_degrees(),
            "semi_major_axis_m": e.semi_major_axis_m,
            "eccentricity": e.eccentricity,
            "mean_alt_m": e.mean_altitude_m(),
            "perigee_alt_m": e.perigee_altitude_m(),
            "apogee_alt_m": e.apogee_altitude_m(),
            "raan_deg": e.raan_rad.to_degrees(),
            "arg_perigee_deg": e.arg_perigee_rad.to_degrees(),
            "true_anomaly_deg": e.true_anomaly_rad.to_degrees(),
        })
    });
    let target = match (&mission.target, &flight.insertion) {
        (Some(t), Some(i)) => {
            let e = &i.elements;
            json!({
                "mean_alt_m": t.mean_altitude_m,
                "perigee_alt_m": t.perigee_altitude_m(),
                "apogee_alt_m": t.apogee_altitude_m(),
                "velocity_mps": t.velocity_mps,
                "inclination_deg": t.inclination_rad.to_degrees(),
                "d_mean_alt_m": e.mean_altitude_m() - t.mean_altitude_m,
                "d_perigee_alt_m": e.perigee_altitude_m() - t.perigee_altitude_m(),
                "d_apogee_alt_m": e.apogee_altitude_m() - t.apogee_altitude_m(),
                "d_v_mps": i.v_inertial_mps - t.velocity_mps,
                "d_incl_deg": (e.inclination_rad - t.inclination_rad).to_degrees(),
                "within_limits": within_limits(t, flight),
            })
        }
        _ => Value::Null,
    };
    let reason = match &flight.status {
        lv_core::flight::FlightStatus::Diverged { reason } => Value::String(reason.clone()),
        _ => Value::Null,
    };
    json!({
        "mission": mission.name,
        "dof": dof.name(),
        "status": flight.status.name(),
        "reason": reason,
        "events": flight.events.iter().map(|e| json!({
            "name": e.name(), "t_s": e.t_s, "alt_geodetic_m": e.alt_geodetic_m,
            "v_rel_mps": e.v_rel_mps, "v_inertial_mps": e.v_inertial_mps,
        })).collect::<Vec<_>>(),
        "max_qbar_pa": flight.max_qbar.0,
        "max_qbar_t_s": flight.max_qbar.1,
        "max_axial_accel_g": flight.max_axial_accel_g.0,
        "max_axial_accel_t_s": flight.max_axial_accel_g.1,
        "aero_outside_table_count": flight.aero_outside_table_count,
        "insertion": insertion,
        "target": target,
    })
}

/// The verdict on a flight against its target ([`lv_core::mission::Target::within_limits`]):
/// false unless it reached orbit.
pub fn within_limits(target: &lv_core::mission::Target, flight: &Flight) -> bool {
    flight.insertion.as_ref().is_some_and(|i| {
        let e = &i.elements;
        target.within_limits(
            flight.status == lv_core::flight::FlightStatus::Orbit,
            e.perigee_altitude_m(),
            e.apogee_altitude_m(),
            e.inclination_rad,
        )
    })
}
