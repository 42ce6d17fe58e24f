//! A `closed_loop` steering law: its settings, its target (given, or the `[target]`'s
//! perigee) and what the guidance needs of the vehicle and the planet.

use super::Checker;
use crate::closed_loop::{ClosedLoopLaw, GuidanceTarget, TargetPlane, TopIgnition};
use crate::environment::GravityModel;
use crate::error::MissionError;
use crate::frames::PlanetShape;
use crate::mission::config::TopIgnitionConfig;
use crate::model::{IgnitionRule, Target};
use crate::vehicle::Vehicle;

/// What a closed-loop law is checked against.
pub(super) struct GuidanceContext<'a> {
    pub shape: PlanetShape,
    pub rotation_rad_s: f64,
    pub gravity: &'a GravityModel,
    pub target: Option<&'a Target>,
    pub vehicle: &'a Vehicle,
    /// The flight plan has top-stage restarts.
    pub has_restarts: bool,
    /// How the top stage lights (`None`: the bottom stage, at lift-off).
    pub top_ignition_rule: Option<IgnitionRule>,
}

/// The settings of a `closed_loop` law as the file gives them.
pub(super) struct ClosedLoopSettings {
    pub cycle_s: f64,
    pub hold_s: f64,
    pub predictor_step_s: f64,
    pub altitude_km: Option<f64>,
    pub speed_mps: Option<f64>,
    pub flight_path_deg: Option<f64>,
    pub inclination_deg: Option<f64>,
    pub node_deg: Option<f64>,
    pub top_ignition: TopIgnitionConfig,
}

/// The law at `key` (`flight.steering[i].law`).
pub(super) fn build_closed_loop(
    ck: &Checker,
    key: &str,
    s: &ClosedLoopSettings,
    ctx: &GuidanceContext,
) -> Result<ClosedLoopLaw, MissionError> {
    let cycle_s = ck.range(&format!("{key}.cycle_s"), s.cycle_s, 1e-3, 100.0)?;
    let hold_s = ck.range(&format!("{key}.hold_s"), s.hold_s, 0.0, 1000.0)?;
    let predictor_step_s = ck.range(
        &format!("{key}.predictor_step_s"),
        s.predictor_step_s,
        1e-3,
        60.0,
    )?;
    let n = ctx.vehicle.stages.len();
    let top = &ctx.vehicle.stages[n - 1];
    if top.propulsion.nominal_burn_time_s().is_none() {
        return Err(ck.err(
            key,
            format!(
                "closed-loop guidance steers the top stage's burn, but stage {n} ({}) has no motor",
                top.name
            ),
        ));
    }
    if ctx.has_restarts {
        return Err(ck.err(
            key,
            "closed-loop guidance of a top stage with [[flight.restart]] burns is not built yet",
        ));
    }
    let flat = !ctx.shape.has_orbits();
    if flat && ctx.rotation_rad_s != 0.0 {
        return Err(ck.err(
            key,
            "closed-loop guidance over a flat planet needs environment.earth.rotation_rad_s = 0",
        ));
    }
    let radius_m = ctx.shape.equatorial_radius_m();
    let from_target = s.altitude_km.is_none() && s.speed_mps.is_none();
    let (altitude_m, speed_mps, inclination_rad) = if from_target {
        let Some(t) = ctx.target else {
            return Err(ck.err(
                key,
                "give altitude_km and speed_mps (and inclination_deg for an orbit plane), or a [target] to aim at",
            ));
        };
        let Some(mu) = ctx.gravity.mu_m3_s2() else {
            return Err(ck.err(
                &format!("{key}.speed_mps"),
                "aiming at [target] takes the speed at its perigee from μ, which this gravity model has not: give speed_mps",
            ));
        };
        let r_p = t.perigee_altitude_m() + t.reference_radius_m;
        let a = t.semi_major_axis_m();
        let v_p = (mu * (2.0 / r_p - 1.0 / a)).sqrt();
        let inclination = match s.inclination_deg {
            Some(i) => ck
                .range(&format!("{key}.inclination_deg"), i, 0.0, 180.0)?
                .to_radians(),
            None => t.inclination_rad,
        };
        (t.perigee_altitude_m(), v_p, Some(inclination))
    } else {
        let (Some(alt), Some(v)) = (s.altitude_km, s.speed_mps) else {
            let missing = if s.altitude_km.is_none() {
                "altitude_km"
            } else {
                "speed_mps"
            };
            return Err(ck.err(
                &format!("{key}.{missing}"),
                "give both altitude_km and speed_mps, or neither to aim at [target]",
            ));
        };
        let alt_km = ck.range(&format!("{key}.altitude_km"), alt, -radius_m / 2e3, 1e6)?;
        let v = ck.positive(&format!("{key}.speed_mps"), v)?;
        let inclination = s
            .inclination_deg
            .map(|i| ck.range(&format!("{key}.inclination_deg"), i, 0.0, 180.0))
            .transpose()?
            .map(f64::to_radians);
        (alt_km * 1e3, v, inclination)
    };
    let node_rad = match (s.node_deg, inclination_rad) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(ck.err(
                &format!("{key}.node_deg"),
                "a node fixes an orbit plane with its inclination: give inclination_deg too (or aim at a [target])",
            ))
        }
        (Some(node), Some(_)) => Some(
            ck.range(&format!("{key}.node_deg"), node, -360.0, 360.0)?
                .to_radians(),
        ),
    };
    if flat && inclination_rad.is_some() {
        return Err(ck.err(
            &format!("{key}.inclination_deg"),
            "a flat planet has no orbit plane: leave inclination out (guidance holds the launch plane)",
        ));
    }
    let flight_path_rad = ck
        .range(
            &format!("{key}.flight_path_deg"),
            s.flight_path_deg.unwrap_or(0.0),
            -89.0,
            89.0,
        )?
        .to_radians();
    let top_ignition = match s.top_ignition {
        TopIgnitionConfig::Planned => TopIgnition::Planned,
        TopIgnitionConfig::Guided => {
            let key = format!("{key}.top_ignition");
            if top.propulsion.solid().is_none() {
                return Err(ck.err(
                    &key,
                    format!(
                        "a guided ignition spends a solid motor's energy to spare, but stage {n} ({}) is not solid (a liquid stage cuts off where guidance says)",
                        top.name
                    ),
                ));
            }
            match ctx.top_ignition_rule {
                Some(IgnitionRule::Clock { .. } | IgnitionRule::AfterBurnout { .. }) => {}
                _ => {
                    return Err(ck.err(
                        &key,
                        format!("a guided ignition needs stage {n} lit on the clock or after the burnout below (the planned ignition is the latest)"),
                    ))
                }
            }
            TopIgnition::Guided
        }
    };
    Ok(ClosedLoopLaw {
        cycle_s,
        hold_s,
        predictor_step_s,
        target: GuidanceTarget {
            altitude_m,
            speed_mps,
            flight_path_rad,
            plane: match (inclination_rad, node_rad) {
                (Some(i), Some(node)) => TargetPlane::fixed(i, node),
                (Some(inclination_rad), None) => TargetPlane::Inclination { inclination_rad },
                (None, _) => TargetPlane::Launch,
            },
        },
        top_ignition,
    })
}
