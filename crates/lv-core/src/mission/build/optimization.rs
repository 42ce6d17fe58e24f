//! `[optimization]`: the objective, the free fields (an array field freed whole stands for
//! each entry) with their bounds, the goals on the insertion and the limits along the flight.

use super::targeting::{goal_requests, goals};
use super::Checker;
use crate::error::MissionError;
use crate::mission::config::{BoundsConfig, OptimizationConfig};
use crate::model::{
    FreeSpec, Objective, Optimization, PathLimit, PathQuantity, Target,
    DEFAULT_MAX_OPTIMIZATION_FLIGHTS, DEFAULT_OPTIMIZATION_STEP, DEFAULT_OPTIMIZATION_TOLERANCE,
    PAYLOAD_MASS_FIELD,
};
use crate::params::{as_f64, key_in_table, KeyPath, KeySegment, Parameter};
use toml::Value;

/// `[optimization]` as the file gives it.
pub(super) fn build_optimization(
    ck: &Checker,
    o: &OptimizationConfig,
    doc: &Value,
    target: Option<&Target>,
) -> Result<Optimization, MissionError> {
    // Every bounds entry must name a field of the mission (a misspelt one would never apply).
    for name in o.bounds.keys() {
        let key = key_in_table("optimization.bounds", name);
        let path = Parameter::parse(name)
            .and_then(|p| p.key_path(doc))
            .map_err(|e| ck.err(&key, e.to_string()))?;
        if path.get(doc).is_none() {
            return Err(ck.err(&key, format!("{path}: no such field in the mission")));
        }
    }
    let mut free: Vec<FreeSpec> = Vec::new();
    for name in &o.free {
        let path = Parameter::parse(name)
            .and_then(|p| p.key_path(doc))
            .map_err(|e| ck.err("optimization.free", e.to_string()))?;
        let entries: Vec<(KeyPath, Option<&BoundsConfig>)> = match path.get(doc) {
            Some(Value::Array(items)) => (0..items.len())
                .map(|i| {
                    let mut p = path.clone();
                    p.0.push(KeySegment::Index(i));
                    let own = o.bounds.get(&p.to_string());
                    (p, own.or_else(|| bounds_of(o, name, &path)))
                })
                .collect(),
            _ => vec![(path.clone(), bounds_of(o, name, &path))],
        };
        for (p, b) in entries {
            let start = p.get(doc).and_then(as_f64).ok_or_else(|| {
                ck.err(
                    "optimization.free",
                    format!("{name}: {p} is not a numeric field of the mission"),
                )
            })?;
            if free.iter().any(|f| f.path == p) {
                return Err(ck.err("optimization.free", format!("{name}: {p} is free twice")));
            }
            let b = b.ok_or_else(|| {
                ck.err(
                    &key_in_table("optimization.bounds", name),
                    format!(
                        "free field {p} has no bounds: add `\"{name}\" = {{ lower = ..., upper = \
                         ... }}` under [optimization.bounds] (in the unit of {p})"
                    ),
                )
            })?;
            let key = key_in_table("optimization.bounds", name);
            if !(b.lower.is_finite() && b.upper.is_finite() && b.lower < b.upper) {
                return Err(ck.err(
                    &key,
                    format!("needs finite lower < upper, got [{}, {}]", b.lower, b.upper),
                ));
            }
            if !(b.lower..=b.upper).contains(&start) {
                return Err(ck.err(
                    &key,
                    format!(
                        "{p} starts at {start}, outside its bounds [{}, {}]",
                        b.lower, b.upper
                    ),
                ));
            }
            let scale = b.scale.unwrap_or((b.upper - b.lower) / 10.0);
            if !(scale.is_finite() && scale > 0.0) {
                return Err(ck.err(&format!("{key}.scale"), format!("must be > 0, got {scale}")));
            }
            free.push(FreeSpec {
                name: p.to_string(),
                path: p,
                start,
                lower: b.lower,
                upper: b.upper,
                scale,
            });
        }
    }
    if free.is_empty() {
        return Err(ck.err("optimization.free", "no free fields"));
    }
    let goals = goals(
        ck,
        &goal_requests(&o.goals),
        "optimization.goals",
        None,
        target,
    )?;
    let mut limits = Vec::new();
    for (quantity, max) in [
        (PathQuantity::MaxQbarPa, o.limits.max_qbar_pa),
        (PathQuantity::MaxQalphaPaDeg, o.limits.max_qalpha_pa_deg),
        (PathQuantity::MaxAxialAccelG, o.limits.max_axial_accel_g),
        (
            PathQuantity::MaxAttitudeRateDegS,
            o.limits.max_attitude_rate_deg_s,
        ),
    ] {
        if let Some(max) = max {
            let key = format!("optimization.limits.{}", quantity.name());
            if !(max.is_finite() && max > 0.0) {
                return Err(ck.err(&key, format!("must be > 0, got {max}")));
            }
            limits.push(PathLimit { quantity, max });
        }
    }
    let max_flights = o.max_flights.unwrap_or(DEFAULT_MAX_OPTIMIZATION_FLIGHTS);
    let least = 2 * free.len() + 2;
    if max_flights < least {
        return Err(ck.err(
            "optimization.max_flights",
            format!(
                "{max_flights} flights cannot take one step with {} free fields (at least {least})",
                free.len()
            ),
        ));
    }
    let relative_step = ck.range(
        "optimization.relative_step",
        o.relative_step.unwrap_or(DEFAULT_OPTIMIZATION_STEP),
        1e-8,
        0.5,
    )?;
    let tolerance = ck.range(
        "optimization.tolerance",
        o.tolerance.unwrap_or(DEFAULT_OPTIMIZATION_TOLERANCE),
        1e-12,
        1e-1,
    )?;
    let optimization = Optimization {
        objective: o.objective,
        free,
        goals,
        limits,
        max_flights,
        relative_step,
        tolerance,
    };
    if o.objective == Objective::MaxPayload && optimization.payload_index().is_none() {
        return Err(ck.err(
            "optimization.objective",
            format!("max_payload needs {PAYLOAD_MASS_FIELD} among the free fields"),
        ));
    }
    Ok(optimization)
}

/// The bounds written for `name` (as in `free`), else for its key path.
fn bounds_of<'a>(
    o: &'a OptimizationConfig,
    name: &str,
    path: &KeyPath,
) -> Option<&'a BoundsConfig> {
    o.bounds
        .get(name)
        .or_else(|| o.bounds.get(&path.to_string()))
}
