//! `build()`: every value checked, every model constructed. A [`Mission`] cannot be invalid.
//! One module per part of the file: [`vehicle`] (`[vehicle]`), [`flight`] (`[flight]`,
//! `[initial_state]`), [`studies`] (`[sensitivity]`, `[dispersions]`, `[estimates]`),
//! [`targeting`] (`[targeting]`, and `--free` / `--goal` in its place), [`wind`]
//! (`[environment.wind]`), [`planet`] (`[environment.earth]`, gravity, atmosphere); the
//! rest (launch, target, integrator, dynamics) is here.

mod closed_loop;
mod flight;
mod optimization;
mod planet;
mod studies;
mod targeting;
mod vehicle;
mod wind;

use flight::build_flight;
use planet::{build_atmosphere, build_gravity, build_shape};
use studies::{build_dispersions, build_estimates, build_sensitivity};
use targeting::build_targeting;
use vehicle::build_vehicle;
use wind::build_wind;

use super::config::*;
use super::MissionDocument;
use crate::error::{MissionError, ModelError};
use crate::frames::{EarthRotation, Epoch, Geodetic, Vector3};
use crate::model::*;

/// Highest launch pad, m.
const MAX_PAD_ALTITUDE_M: f64 = 10_000.0;
/// Highest start of a flight that starts in the air (`[initial_state]`), m.
const MAX_START_ALTITUDE_M: f64 = 4e8;

/// Collects the error context (file name) for one build.
pub(super) struct Checker<'a> {
    source_name: &'a str,
}

impl Checker<'_> {
    pub(super) fn err(&self, key: &str, reason: impl Into<String>) -> MissionError {
        MissionError {
            source_name: self.source_name.to_string(),
            key_path: key.to_string(),
            reason: reason.into(),
        }
    }

    pub(super) fn model(&self, key: &str, e: ModelError) -> MissionError {
        self.err(key, e.reason)
    }

    pub(super) fn range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<f64, MissionError> {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be within [{lo}, {hi}], got {v}")))
        }
    }

    pub(super) fn positive(&self, key: &str, v: f64) -> Result<f64, MissionError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be > 0, got {v}")))
        }
    }

    pub(super) fn finite(&self, key: &str, v: f64) -> Result<f64, MissionError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be a finite number, got {v}")))
        }
    }

    pub(super) fn non_negative(&self, key: &str, v: f64) -> Result<f64, MissionError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be >= 0, got {v}")))
        }
    }
}

pub(super) fn build(c: &MissionConfig, doc: &MissionDocument) -> Result<Mission, MissionError> {
    let ck = Checker {
        source_name: &doc.source_name,
    };
    let l = &c.launch;
    ck.range("launch.latitude_deg", l.latitude_deg, -90.0, 90.0)?;
    ck.range("launch.longitude_deg", l.longitude_deg, -180.0, 360.0)?;
    // A pad is on the ground (up to 10 km); a flight that starts in the air (a carrier
    // aircraft's release, a check case, a body in orbit) may start anywhere below the Moon.
    let top_m = if c.initial_state.is_some() {
        MAX_START_ALTITUDE_M
    } else {
        MAX_PAD_ALTITUDE_M
    };
    ck.range("launch.altitude_m", l.altitude_m, -5_000.0, top_m)?;
    ck.range("launch.ut1_minus_utc_s", l.ut1_minus_utc_s, -0.9, 0.9)?;
    let epoch = Epoch::from_utc_rfc3339(&l.epoch_utc, l.ut1_minus_utc_s)
        .map_err(|r| ck.err("launch.epoch_utc", format!("{r}, got {:?}", l.epoch_utc)))?;
    let (shape, rotation_rad_s) = build_shape(&ck, c.environment.earth.as_ref())?;
    let gravity = build_gravity(&ck, &c.environment.gravity, shape)?;
    let atmosphere = build_atmosphere(&ck, &c.environment.atmosphere, doc)?;
    let wind = build_wind(&ck, c.environment.wind.as_ref(), doc)?;
    let target = c
        .target
        .as_ref()
        .map(|t| build_target(&ck, t, shape))
        .transpose()?;
    let vehicle = build_vehicle(&ck, &c.vehicle, doc)?;
    for (i, s) in vehicle.stages.iter().enumerate() {
        let orbital = s
            .propulsion
            .liquid()
            .and_then(|e| e.cutoff_condition)
            .is_some_and(|c| {
                !matches!(c, crate::vehicle::CutoffCondition::InertialVelocity { .. })
            });
        if orbital && gravity.mu_m3_s2().is_none() {
            return Err(ck.err(
                &format!("vehicle.stage[{i}].engine.cutoff"),
                "an apogee or energy cutoff is of the two-body orbit: it needs point_mass or j2 gravity",
            ));
        }
    }
    let flight = build_flight(
        &ck,
        &c.flight,
        c.initial_state.as_ref(),
        &vehicle,
        &gravity,
        (shape, rotation_rad_s, target.as_ref()),
    )?;
    let integrator = build_integrator(&ck, &c.integrator, &c.output)?;
    let a = &c.autopilot;
    let autopilot = AutopilotSettings {
        bandwidth_rad_s: ck.range("autopilot.bandwidth_rad_s", a.bandwidth_rad_s, 0.01, 100.0)?,
        damping_ratio: ck.range("autopilot.damping_ratio", a.damping_ratio, 0.05, 5.0)?,
        actuator_time_constant_s: ck.range(
            "autopilot.actuator_time_constant_s",
            a.actuator_time_constant_s,
            1e-3,
            2.0,
        )?,
    };
    let sensitivity = build_sensitivity(&ck, &c.sensitivity, doc)?;
    let dispersions = build_dispersions(&ck, &c.dispersions, doc)?;
    let estimates = build_estimates(&ck, &c.estimates, doc)?;
    let targeting = c
        .targeting
        .as_ref()
        .map(|t| build_targeting(&ck, t, &doc.value, target.as_ref()))
        .transpose()?;
    let optimization = c
        .optimization
        .as_ref()
        .map(|o| optimization::build_optimization(&ck, o, &doc.value, target.as_ref()))
        .transpose()?;
    let navigation = build_navigation(&ck, c.navigation.as_ref(), &flight)?;
    Ok(Mission {
        name: c.name.clone(),
        launch_site: Geodetic::from_degrees(l.latitude_deg, l.longitude_deg, l.altitude_m),
        epoch,
        shape,
        earth_rotation: EarthRotation {
            omega_rad_s: rotation_rad_s,
            ..EarthRotation::from_epoch(&epoch)
        },
        gravity,
        atmosphere,
        wind,
        target,
        vehicle,
        flight,
        integrator,
        autopilot,
        variable_mass_terms: build_variable_mass_terms(&ck, &c.dynamics)?,
        navigation,
        sensitivity,
        dispersions,
        estimates,
        targeting,
        optimization,
    })
}

/// The targeting problem of `mission` (built from `doc`): see
/// [`MissionDocument::targeting_problem`].
pub(super) fn targeting_problem(
    doc: &MissionDocument,
    mission: &Mission,
    free: Option<&[String]>,
    goals: Option<&[GoalRequest]>,
) -> Result<Targeting, MissionError> {
    let ck = Checker {
        source_name: &doc.source_name,
    };
    targeting::targeting_problem(&ck, mission, free, goals, &doc.value)
}

fn build_target(
    ck: &Checker,
    t: &TargetConfig,
    shape: crate::frames::PlanetShape,
) -> Result<Target, MissionError> {
    if !shape.has_orbits() {
        return Err(ck.err("target", "a flat planet has no orbits: remove [target]"));
    }
    Ok(Target {
        reference_radius_m: shape.equatorial_radius_m(),
        mean_altitude_m: 1000.0 * ck.range("target.altitude_km", t.altitude_km, 80.0, 100_000.0)?,
        velocity_mps: ck.positive("target.velocity_mps", t.velocity_mps)?,
        inclination_rad: ck
            .range("target.inclination_deg", t.inclination_deg, 0.0, 180.0)?
            .to_radians(),
        eccentricity: ck.range("target.eccentricity", t.eccentricity, 0.0, 0.999)?,
        altitude_tolerance_m: 1000.0
            * ck.positive("target.accuracy.altitude_km", t.accuracy.altitude_km)?,
        inclination_tolerance_rad: ck
            .positive(
                "target.accuracy.inclination_deg",
                t.accuracy.inclination_deg,
            )?
            .to_radians(),
    })
}

fn build_integrator(
    ck: &Checker,
    i: &IntegratorConfig,
    o: &OutputConfig,
) -> Result<IntegratorSettings, MissionError> {
    let max_time_s = ck.range(
        "integrator.max_time_s",
        i.max_time_s,
        1e-3,
        MAX_TIME_LIMIT_S,
    )?;
    let output_interval_s = ck.positive("output.interval_s", o.interval_s)?;
    if max_time_s / output_interval_s > MAX_OUTPUT_ROWS {
        return Err(ck.err(
            "output.interval_s",
            format!(
                "would write more than {MAX_OUTPUT_ROWS} rows over integrator.max_time_s = \
                 {max_time_s} s: needs >= {}, got {output_interval_s}",
                max_time_s / MAX_OUTPUT_ROWS
            ),
        ));
    }
    if !(1..=MAX_STEPS_LIMIT).contains(&i.max_steps) {
        return Err(ck.err(
            "integrator.max_steps",
            format!("must be within [1, {MAX_STEPS_LIMIT}], got {}", i.max_steps),
        ));
    }
    Ok(IntegratorSettings {
        method: i.method,
        coast_method: i.coast_method.unwrap_or(i.method),
        method_3dof: i.method_3dof.unwrap_or(i.method),
        step_s: ck.range("integrator.step_s", i.step_s, 1e-6, 10.0)?,
        relative_tolerance: ck.range(
            "integrator.relative_tolerance",
            i.relative_tolerance,
            1e-14,
            1e-2,
        )?,
        relative_tolerance_6dof: match i.relative_tolerance_6dof {
            Some(rtol) => ck.range("integrator.relative_tolerance_6dof", rtol, 1e-14, 1e-2)?,
            None => i.relative_tolerance,
        },
        max_time_s,
        coast_step_s: ck.range("integrator.coast_step_s", i.coast_step_s, 1e-6, 60.0)?,
        step_3dof_s: ck.range("integrator.step_3dof_s", i.step_3dof_s, 1e-6, 60.0)?,
        max_steps: i.max_steps,
        output_interval_s,
    })
}

/// `[navigation]`: the inertial navigation errors, in SI. They act through closed-loop
/// guidance alone, so a flight without a `closed_loop` phase may not have any.
fn build_navigation(
    ck: &Checker,
    n: Option<&NavigationConfig>,
    flight: &FlightPlan,
) -> Result<crate::navigation::NavigationErrors, MissionError> {
    let Some(n) = n else {
        return Ok(Default::default());
    };
    let angle = |name: &str, v: f64| {
        ck.range(&format!("navigation.{name}"), v, -10.0, 10.0)
            .map(f64::to_radians)
    };
    let bias = |name: &str, v: f64| ck.range(&format!("navigation.{name}"), v, -1.0, 1.0);
    let scale = |name: &str, v: f64| {
        ck.range(&format!("navigation.{name}"), v, -1e5, 1e5)
            .map(|ppm| ppm * 1e-6)
    };
    let drift = |name: &str, v: f64| {
        ck.range(&format!("navigation.{name}"), v, -3600.0, 3600.0)
            .map(|deg_h| deg_h.to_radians() / 3600.0)
    };
    let errors = crate::navigation::NavigationErrors {
        misalignment_ned_rad: Vector3::new(
            angle("misalignment_north_deg", n.misalignment_north_deg)?,
            angle("misalignment_east_deg", n.misalignment_east_deg)?,
            angle("misalignment_down_deg", n.misalignment_down_deg)?,
        ),
        accel_bias_body_mps2: Vector3::new(
            bias("accel_bias_x_mps2", n.accel_bias_x_mps2)?,
            bias("accel_bias_y_mps2", n.accel_bias_y_mps2)?,
            bias("accel_bias_z_mps2", n.accel_bias_z_mps2)?,
        ),
        accel_scale_error_body: Vector3::new(
            scale("accel_scale_x_ppm", n.accel_scale_x_ppm)?,
            scale("accel_scale_y_ppm", n.accel_scale_y_ppm)?,
            scale("accel_scale_z_ppm", n.accel_scale_z_ppm)?,
        ),
        gyro_drift_body_rad_s: Vector3::new(
            drift("gyro_drift_x_deg_h", n.gyro_drift_x_deg_h)?,
            drift("gyro_drift_y_deg_h", n.gyro_drift_y_deg_h)?,
            drift("gyro_drift_z_deg_h", n.gyro_drift_z_deg_h)?,
        ),
    };
    let guided = flight
        .steering
        .iter()
        .any(|p| matches!(p.law, SteeringLaw::ClosedLoop(_)));
    // Flown open loop on purpose (`flight.guidance_loop = "open"`), nothing navigates.
    if flight.guidance_loop == crate::model::GuidanceLoop::Open {
        return Ok(Default::default());
    }
    if !errors.is_perfect() && !guided {
        return Err(ck.err(
            "navigation",
            "navigation errors act through closed-loop guidance, and no [[flight.steering]] phase has law.type = \"closed_loop\" (open-loop phases fly the true attitude)",
        ));
    }
    Ok(errors)
}

/// `[dynamics]`: the variable-mass terms.
fn build_variable_mass_terms(
    ck: &Checker,
    d: &DynamicsConfig,
) -> Result<VariableMassTerms, MissionError> {
    match (d.variable_mass_terms, d.inertia_rate_factor) {
        (true, Some(_)) => Err(ck.err(
            "dynamics.inertia_rate_factor",
            "variable_mass_terms already includes the whole -(dJ/dt) w term: give one or the other",
        )),
        (true, None) => Ok(VariableMassTerms {
            jet_damping: true,
            inertia_rate_factor: 1.0,
        }),
        (false, k) => Ok(VariableMassTerms {
            jet_damping: false,
            inertia_rate_factor: ck.range(
                "dynamics.inertia_rate_factor",
                k.unwrap_or(0.0),
                0.0,
                1.0,
            )?,
        }),
    }
}
