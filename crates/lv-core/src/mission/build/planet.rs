//! `[environment.earth]`, `[environment.gravity]` and `[environment.atmosphere]`: the
//! planet's shape and rotation, its gravity and its air, each value checked with its key
//! path.

use super::Checker;
use crate::environment::atmosphere::{parse_atmosphere_csv, ExponentialAtmosphere};
use crate::environment::{AtmosphereModel, GravityModel};
use crate::error::MissionError;
use crate::frames::{wgs84, PlanetShape};
use crate::mission::config::*;
use crate::mission::MissionDocument;
use std::sync::Arc;

/// Smallest and largest radius of a planet, m (an asteroid of 1 km to a gas giant).
const RADIUS_RANGE_M: (f64, f64) = (1e3, 1e8);
/// Largest rotation rate, rad/s (a one-minute day).
const MAX_ROTATION_RAD_S: f64 = 0.1;
/// Standard sea-level pressure, Pa (the exponential atmosphere's default p0).
const STANDARD_PRESSURE_PA: f64 = 101_325.0;

/// The planet's shape and its rotation rate (rad/s).
pub(super) fn build_shape(
    ck: &Checker,
    e: Option<&EarthConfig>,
) -> Result<(PlanetShape, f64), MissionError> {
    let Some(e) = e else {
        return Ok((PlanetShape::Wgs84, wgs84::OMEGA_RAD_S));
    };
    let radius = |default_m: f64| {
        ck.range(
            "environment.earth.radius_m",
            e.radius_m.unwrap_or(default_m),
            RADIUS_RANGE_M.0,
            RADIUS_RANGE_M.1,
        )
    };
    let shape = match e.shape {
        ShapeKind::Wgs84 => {
            if e.radius_m.is_some() {
                return Err(ck.err(
                    "environment.earth.radius_m",
                    "is not used by shape = \"wgs84\" (its radii are the ellipsoid's)",
                ));
            }
            PlanetShape::Wgs84
        }
        ShapeKind::Sphere => PlanetShape::Sphere {
            radius_m: radius(wgs84::A_M)?,
        },
        ShapeKind::Flat => PlanetShape::Flat {
            reference_radius_m: radius(wgs84::A_M)?,
        },
    };
    let key = "environment.earth.rotation_rad_s";
    let rotation = match (shape, e.rotation_rad_s) {
        (PlanetShape::Flat { .. }, None) => 0.0,
        (PlanetShape::Flat { .. }, Some(w)) if w != 0.0 => {
            return Err(ck.err(
                key,
                format!(
                    "a flat planet is an inertial frame in lvs and cannot turn: must be 0, got {w}"
                ),
            ))
        }
        (_, w) => ck.range(
            key,
            w.unwrap_or(wgs84::OMEGA_RAD_S),
            -MAX_ROTATION_RAD_S,
            MAX_ROTATION_RAD_S,
        )?,
    };
    Ok((shape, rotation))
}

/// The gravity model; a J2 field's radius defaults to the planet's equatorial radius.
pub(super) fn build_gravity(
    ck: &Checker,
    g: &GravityConfig,
    shape: PlanetShape,
) -> Result<GravityModel, MissionError> {
    let mu = |mu_m3_s2: Option<f64>| {
        ck.positive(
            "environment.gravity.mu_m3_s2",
            mu_m3_s2.unwrap_or(wgs84::GM_M3_S2),
        )
    };
    let model = match *g {
        GravityConfig::None {} => GravityModel::None,
        GravityConfig::Uniform { g_mps2 } => GravityModel::Uniform {
            g_mps2: ck.range(
                "environment.gravity.g_mps2",
                g_mps2.unwrap_or(crate::vehicle::G0_M_S2),
                0.0,
                1000.0,
            )?,
        },
        GravityConfig::PointMass { mu_m3_s2 } => GravityModel::PointMass {
            mu_m3_s2: mu(mu_m3_s2)?,
        },
        GravityConfig::J2 {
            mu_m3_s2,
            j2,
            radius_m,
        } => GravityModel::J2 {
            mu_m3_s2: mu(mu_m3_s2)?,
            j2: ck.range(
                "environment.gravity.j2",
                j2.unwrap_or(wgs84::J2_EGM2008),
                -0.01,
                0.01,
            )?,
            radius_m: ck.positive(
                "environment.gravity.radius_m",
                radius_m.unwrap_or(shape.equatorial_radius_m()),
            )?,
        },
    };
    if !shape.has_orbits() && model.mu_m3_s2().is_some() {
        return Err(ck.err(
            "environment.gravity.model",
            "a flat planet has no centre to attract toward: use \"uniform\" or \"none\"",
        ));
    }
    Ok(model)
}

/// The atmosphere model.
pub(super) fn build_atmosphere(
    ck: &Checker,
    a: &AtmosphereConfig,
    doc: &MissionDocument,
) -> Result<AtmosphereModel, MissionError> {
    let key = |k: &str| format!("environment.atmosphere.{k}");
    Ok(match a {
        AtmosphereConfig::None {} => AtmosphereModel::None,
        AtmosphereConfig::Us1976 {} => AtmosphereModel::UsStandard1976,
        AtmosphereConfig::Exponential {
            density_sea_level_kg_m3,
            scale_height_m,
            pressure_sea_level_pa,
        } => AtmosphereModel::Exponential(ExponentialAtmosphere {
            density_sea_level_kg_m3: ck
                .positive(&key("density_sea_level_kg_m3"), *density_sea_level_kg_m3)?,
            scale_height_m: ck.positive(&key("scale_height_m"), *scale_height_m)?,
            pressure_sea_level_pa: ck.positive(
                &key("pressure_sea_level_pa"),
                pressure_sea_level_pa.unwrap_or(STANDARD_PRESSURE_PA),
            )?,
        }),
        AtmosphereConfig::Table { csv } => {
            let k = key("csv");
            let text = doc.read_table(&k, csv)?;
            let table = parse_atmosphere_csv(&text)
                .map_err(|e| ck.err(&k, format!("{csv}: {}", e.reason)))?;
            AtmosphereModel::Table(Arc::new(table))
        }
    })
}
