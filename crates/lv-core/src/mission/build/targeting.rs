//! `[targeting]`: the bounds of the fields `lvs target` may free, the default free list and
//! goals; and the same lists given on the command line in their place (`--free`, `--goal`),
//! whose errors name the flag instead of a key path.

use super::Checker;
use crate::error::MissionError;
use crate::mission::config::TargetingConfig;
use crate::model::{
    FreeSpec, GoalQuantity, GoalRequest, GoalSpec, Target, Targeting, DEFAULT_MAX_FLIGHTS,
};
use crate::params::{key_in_table, Parameter};
use toml::Value;

/// `[targeting]` as the file gives it. Every bounds entry must name a numeric field (also
/// those not free in the file, kept for `--free`: a misspelt key would otherwise never
/// apply).
pub(super) fn build_targeting(
    ck: &Checker,
    t: &TargetingConfig,
    doc: &Value,
    target: Option<&Target>,
) -> Result<Targeting, MissionError> {
    let mut bounds = Vec::with_capacity(t.bounds.len());
    for (name, b) in &t.bounds {
        let key = key_in_table("targeting.bounds", name);
        let path = Parameter::parse(name)
            .and_then(|p| p.key_path(doc))
            .map_err(|e| ck.err(&key, e.to_string()))?;
        let start = Parameter::Path(path.clone())
            .nominal(doc)
            .map_err(|e| ck.err(&key, e.to_string()))?;
        if !(b.lower.is_finite() && b.upper.is_finite() && b.lower < b.upper) {
            return Err(ck.err(
                &key,
                format!("needs finite lower < upper, got [{}, {}]", b.lower, b.upper),
            ));
        }
        let scale = b.scale.unwrap_or((b.upper - b.lower) / 10.0);
        if !(scale.is_finite() && scale > 0.0) {
            return Err(ck.err(&format!("{key}.scale"), format!("must be > 0, got {scale}")));
        }
        bounds.push(FreeSpec {
            name: name.clone(),
            path,
            start,
            lower: b.lower,
            upper: b.upper,
            scale,
        });
    }
    let mut targeting = Targeting {
        bounds,
        free: Vec::new(),
        goals: Vec::new(),
        max_flights: t.max_flights.unwrap_or(DEFAULT_MAX_FLIGHTS),
    };
    targeting.free = free_parameters(ck, &targeting, &t.free, "targeting.free", doc)?;
    let requests = goal_requests(&t.goals);
    targeting.goals = goals(ck, &requests, "targeting.goals", None, target)?;
    if !targeting.free.is_empty() {
        check_max_flights(ck, &targeting)?;
    }
    Ok(targeting)
}

/// A file's goals table (`[targeting.goals]`, `[optimization.goals]`) as requests.
pub(super) fn goal_requests(
    table: &std::collections::BTreeMap<String, crate::mission::config::GoalConfig>,
) -> Vec<GoalRequest> {
    table
        .iter()
        .map(|(q, g)| GoalRequest {
            quantity: q.clone(),
            value: g.value,
            tolerance: g.tolerance,
        })
        .collect()
}

/// The free parameters named in `names` (from `free_key`: `targeting.free` or `--free`),
/// each with its bounds entry.
pub(super) fn free_parameters(
    ck: &Checker,
    targeting: &Targeting,
    names: &[String],
    free_key: &str,
    doc: &Value,
) -> Result<Vec<FreeSpec>, MissionError> {
    let mut free: Vec<FreeSpec> = Vec::with_capacity(names.len());
    for name in names {
        let path = Parameter::parse(name)
            .and_then(|p| p.key_path(doc))
            .map_err(|e| ck.err(free_key, e.to_string()))?;
        let start = Parameter::Path(path.clone())
            .nominal(doc)
            .map_err(|e| ck.err(free_key, format!("{name}: {e}")))?;
        if free.iter().any(|f| f.path == path) {
            return Err(ck.err(free_key, format!("{name}: {path} is free twice")));
        }
        let b = targeting.bounds_of(name, &path).ok_or_else(|| {
            let key = key_in_table("targeting.bounds", name);
            ck.err(
                &key,
                format!(
                    "free parameter {name} has no bounds: add `{} = {{ lower = ..., upper = ... \
                     }}` under [targeting.bounds] (in the unit of {path})",
                    &key["targeting.bounds.".len()..]
                ),
            )
        })?;
        free.push(FreeSpec {
            name: name.clone(),
            path,
            start,
            ..b.clone()
        });
    }
    Ok(free)
}

/// The goals asked for in `requests`: from the file's `table` (`targeting.goals`) when
/// `flag` is `None`, else
/// from the command-line flag named (`--goal`). A value left out is the `[target]` one, a
/// tolerance left out the quantity's default.
pub(super) fn goals(
    ck: &Checker,
    requests: &[GoalRequest],
    table: &str,
    flag: Option<&str>,
    target: Option<&Target>,
) -> Result<Vec<GoalSpec>, MissionError> {
    let mut goals: Vec<GoalSpec> = Vec::with_capacity(requests.len());
    for r in requests {
        let key = flag.map_or_else(|| key_in_table(table, &r.quantity), String::from);
        let names = GoalQuantity::ALL.map(GoalQuantity::name).join(", ");
        let quantity = GoalQuantity::from_name(&r.quantity).ok_or_else(|| {
            ck.err(
                &key,
                format!("unknown quantity {:?}; one of {names}", r.quantity),
            )
        })?;
        if goals.iter().any(|g| g.quantity == quantity) {
            return Err(ck.err(&key, format!("{} is a goal twice", r.quantity)));
        }
        let value = r
            .value
            .or_else(|| quantity.target_value(target))
            .ok_or_else(|| {
                ck.err(
                    &key,
                    format!("{} needs a value ([target] gives none)", r.quantity),
                )
            })?;
        let tolerance = r.tolerance.unwrap_or(quantity.default_tolerance());
        if !(value.is_finite() && tolerance.is_finite() && tolerance > 0.0) {
            return Err(ck.err(
                &key,
                format!("needs a finite value and a tolerance > 0, got {value} ± {tolerance}"),
            ));
        }
        goals.push(GoalSpec {
            quantity,
            value,
            tolerance,
        });
    }
    Ok(goals)
}

/// A targeting run needs at least the first flight and one finite difference per free
/// parameter, and one step after them.
pub(super) fn check_max_flights(ck: &Checker, t: &Targeting) -> Result<(), MissionError> {
    let least = t.free.len() + 2;
    if t.max_flights < least {
        return Err(ck.err(
            "targeting.max_flights",
            format!(
                "{} flights cannot take one step with {} free parameters (at least {least})",
                t.max_flights,
                t.free.len(),
            ),
        ));
    }
    Ok(())
}

/// The problem `lvs target` solves: the mission's `[targeting]` with the command line's
/// lists in place of the file's (`free`, `goals`: `--free`, `--goal`), complete (at least
/// one free parameter and one goal) and starting within its bounds.
pub(super) fn targeting_problem(
    ck: &Checker,
    mission: &crate::model::Mission,
    free: Option<&[String]>,
    goal_requests: Option<&[GoalRequest]>,
    doc: &Value,
) -> Result<Targeting, MissionError> {
    let mut t = mission.targeting.clone().unwrap_or_else(|| Targeting {
        max_flights: DEFAULT_MAX_FLIGHTS,
        ..Targeting::default()
    });
    let free_key = if free.is_some() {
        "--free"
    } else {
        "targeting.free"
    };
    if let Some(names) = free {
        t.free = free_parameters(ck, &t, names, free_key, doc)?;
    }
    if t.free.is_empty() {
        return Err(ck.err(
            free_key,
            "no free parameters: give --free NAME[,NAME...] or `free = [...]` under [targeting]",
        ));
    }
    for f in &t.free {
        if !(f.lower..=f.upper).contains(&f.start) {
            return Err(ck.err(
                &key_in_table("targeting.bounds", &f.name),
                format!(
                    "{} starts at {}, outside its bounds [{}, {}]",
                    f.path, f.start, f.lower, f.upper
                ),
            ));
        }
    }
    if let Some(requests) = goal_requests {
        t.goals = goals(
            ck,
            requests,
            "targeting.goals",
            Some("--goal"),
            mission.target.as_ref(),
        )?;
    }
    if t.goals.is_empty() {
        return Err(ck.err(
            if goal_requests.is_some() {
                "--goal"
            } else {
                "targeting.goals"
            },
            "no goals: give --goal QUANTITY=VALUE[,...] or [targeting.goals]",
        ));
    }
    check_max_flights(ck, &t)?;
    Ok(t)
}
