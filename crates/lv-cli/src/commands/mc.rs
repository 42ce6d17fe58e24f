//! `lvs mc`: Monte Carlo dispersions from the mission's `[dispersions]`; writes `mc.csv`
//! (one row per sample, sample 0 the nominal) and `mc_summary.json`.

use super::study::{RetargetFlags, StudyFlags};
use crate::output::write_atomically;
use crate::output::StudyTable;
use crate::BadInput;
use anyhow::Result;
use lv_core::params::Distribution;
use lv_sens::problem::TargetingProblem;
use lv_sens::record::{mc_columns, mc_row, INSERTION_COLUMNS};
use lv_sens::retarget::{retarget_cells, retarget_columns, Retarget};
use lv_sens::MonteCarlo;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;

pub fn run(
    path: Option<&Path>,
    samples: usize,
    seed: u64,
    retarget: &RetargetFlags,
    flags: &StudyFlags,
) -> Result<()> {
    let (doc, options) = flags.prepare(path)?;
    let mission = doc.build()?;
    if mission.dispersions.is_empty() {
        return Err(BadInput(format!(
            "{}: the mission has no [dispersions] table to draw from",
            super::source_label(path)
        ))
        .into());
    }
    if samples == 0 {
        return Err(BadInput("--samples must be at least 1".into()).into());
    }
    let study = MonteCarlo {
        dispersions: mission.dispersions.clone(),
        seed,
        samples,
    };
    let n_params = study.dispersions.len();
    let problem = retarget.problem(&doc, options.dof)?;
    let outcome = match &problem {
        None => flags
            .study(
                &doc,
                options,
                "mc.csv",
                mc_columns(&study.dispersions),
                format!("mc {study:?}"),
            )
            .execute(&study, |r, nominal| mc_row(r, nominal, n_params))?,
        Some(p) => {
            let mut out = io::stdout().lock();
            writeln!(out, "each sample re-targeted after its open-loop flight;")?;
            super::target::print_problem(&mut out, p)?;
            writeln!(out)?;
            out.flush()?;
            flags
                .study(
                    &doc,
                    options,
                    "mc.csv",
                    retarget_columns(&mc_columns(&study.dispersions), p),
                    format!("mc {study:?} retarget {p:?}"),
                )
                .execute_with(&study, &Retarget { problem: p }, |r, nominal| {
                    mc_row(&r.open_loop, nominal, n_params) + &retarget_cells(&r.retargeted)
                })?
        }
    };
    let table = StudyTable::read(&outcome.path)?;
    let mut summary = summarize(&table, &study, &mission.name, flags.dof.name())?;
    if let Some(p) = &problem {
        summary["retarget"] = summarize_retarget(&table, p)?;
    }
    let summary_path = flags.out.join("mc_summary.json");
    write_atomically(&summary_path, |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })?;
    let mut out = io::stdout().lock();
    if flags.resume {
        writeln!(
            out,
            "resumed: {} rows already in the file, {} run now",
            outcome.resumed_cases, outcome.run_cases
        )?;
    }
    print_summary(&mut out, &summary)?;
    writeln!(
        out,
        "\nwrote {} and {}",
        outcome.path.display(),
        summary_path.display()
    )?;
    if flags.plot {
        super::plot::after(&flags.out, mission.target.as_ref())?;
    }
    Ok(())
}

/// Mean, sample standard deviation, extremes and the 1st/99th percentiles (linear
/// interpolation between order statistics, NumPy's default).
fn statistics(values: &[f64]) -> Value {
    if values.is_empty() {
        return json!({ "count": 0 });
    }
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let std = if n > 1 {
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let percentile = |p: f64| {
        let x = p * (n - 1) as f64;
        let (lo, frac) = (x.floor() as usize, x - x.floor());
        let hi = (lo + 1).min(n - 1);
        sorted[lo] + frac * (sorted[hi] - sorted[lo])
    };
    json!({
        "count": n,
        "mean": mean,
        "std": std,
        "min": sorted[0],
        "p01": percentile(0.01),
        "p99": percentile(0.99),
        "max": sorted[n - 1],
    })
}

/// The re-targeting over the samples: status counts, the fraction met, and the statistics
/// of each free parameter's change and of the re-targeted insertion over the samples met.
fn summarize_retarget(t: &StudyTable, p: &TargetingProblem) -> Result<Value> {
    let status = t.texts("retarget_status")?;
    let met: Vec<bool> = status.iter().map(|s| *s == "met").collect();
    let over_met = |name: &str| -> Result<Vec<f64>> {
        Ok(t.numbers(name)?
            .into_iter()
            .zip(&met)
            .skip(1)
            .filter(|(_, m)| **m)
            .filter_map(|(v, _)| v)
            .collect())
    };
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for s in status.iter().skip(1) {
        *counts.entry(s).or_default() += 1;
    }
    let samples = status.len().saturating_sub(1);
    let mut changes = Map::new();
    for f in &p.free {
        let column = format!("change_{}", f.path);
        changes.insert(column.clone(), statistics(&over_met(&column)?));
    }
    let mut insertion = Map::new();
    for c in INSERTION_COLUMNS {
        let column = format!("retargeted_{c}");
        insertion.insert(column.clone(), statistics(&over_met(&column)?));
    }
    Ok(json!({
        "free": p.free.iter().map(|f| f.path.to_string()).collect::<Vec<_>>(),
        "status_counts": counts,
        "fraction_met": if samples == 0 { 0.0 } else { met.iter().skip(1).filter(|m| **m).count() as f64 / samples as f64 },
        "flights": statistics(&over_met("retarget_flights")?),
        "changes_over_met": changes,
        "insertion_over_met": insertion,
    }))
}

fn summarize(t: &StudyTable, study: &MonteCarlo, mission: &str, dof: &str) -> Result<Value> {
    // Row 0 is the nominal; the statistics are over the samples.
    let status = t.texts("status")?;
    let samples = status.len().saturating_sub(1);
    let column = |name: &str| -> Result<Vec<f64>> {
        Ok(t.numbers(name)?.into_iter().skip(1).flatten().collect())
    };
    let mut quantities = Map::new();
    for name in INSERTION_COLUMNS
        .iter()
        .chain(&["d_alt_geodetic_m", "d_v_mps", "d_incl_deg"])
    {
        quantities.insert(name.to_string(), statistics(&column(name)?));
    }
    let mut drawn = Map::new();
    for d in &study.dispersions {
        drawn.insert(d.column_name(), statistics(&column(&d.column_name())?));
    }
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for s in status.iter().skip(1) {
        *counts.entry(s).or_default() += 1;
    }
    let fraction = |n: usize| {
        if samples == 0 {
            0.0
        } else {
            n as f64 / samples as f64
        }
    };
    let within = t
        .flags("within_limits")?
        .into_iter()
        .skip(1)
        .filter(|w| *w)
        .count();
    let mut nominal = Map::new();
    for c in INSERTION_COLUMNS {
        let v = t.numbers(c)?.first().copied().flatten();
        nominal.insert(c.to_string(), v.map_or(Value::Null, Value::from));
    }
    Ok(json!({
        "mission": mission,
        "dof": dof,
        "seed": study.seed,
        "samples": samples,
        "dispersions": study.dispersions.iter().map(|d| {
            let mut e = match d.distribution {
                Distribution::Normal { mean, sigma } =>
                    json!({ "distribution": "normal", "mean": mean, "sigma": sigma }),
                Distribution::Uniform { min, max } =>
                    json!({ "distribution": "uniform", "min": min, "max": max }),
                Distribution::TruncatedNormal { mean, sigma, min, max } => json!({
                    "distribution": "truncated_normal", "mean": mean, "sigma": sigma,
                    "min": min, "max": max }),
            };
            e["param"] = Value::from(d.param.to_string());
            e["column"] = Value::from(d.column_name());
            e
        }).collect::<Vec<_>>(),
        "nominal": nominal,
        "status_counts": counts,
        "fraction_orbit": fraction(counts.get("orbit").copied().unwrap_or(0)),
        "fraction_within_limits": fraction(within),
        "insertion": quantities,
        "drawn": drawn,
    }))
}

/// One line of statistics: name (in `width` columns), count, mean, std, p01, p99.
fn print_statistics(out: &mut dyn Write, name: &str, e: &Value, width: usize) -> io::Result<()> {
    let f = |k: &str| e[k].as_f64().map_or("-".to_string(), |v| format!("{v:.6}"));
    writeln!(
        out,
        "{name:<width$} {:>8} {:>14} {:>12} {:>14} {:>14}",
        e["count"].to_string(),
        f("mean"),
        f("std"),
        f("p01"),
        f("p99")
    )
}

fn print_summary(out: &mut dyn Write, s: &Value) -> io::Result<()> {
    writeln!(
        out,
        "{} samples (seed {}): {:.1} % reach orbit, {:.1} % within the accuracy limits",
        s["samples"],
        s["seed"],
        100.0 * s["fraction_orbit"].as_f64().unwrap_or(0.0),
        100.0 * s["fraction_within_limits"].as_f64().unwrap_or(0.0)
    )?;
    writeln!(
        out,
        "\n{:<22} {:>8} {:>14} {:>12} {:>14} {:>14}",
        "quantity", "count", "mean", "std", "p01", "p99"
    )?;
    let q = &s["insertion"];
    for name in INSERTION_COLUMNS
        .iter()
        .chain(&["d_alt_geodetic_m", "d_v_mps", "d_incl_deg"])
    {
        print_statistics(out, name, &q[*name], 22)?;
    }
    let r = &s["retarget"];
    if !r.is_null() {
        writeln!(
            out,
            "\nre-targeted: {:.1} % of the samples met every goal ({} flights per sample on average); over those:",
            100.0 * r["fraction_met"].as_f64().unwrap_or(0.0),
            r["flights"]["mean"].as_f64().map_or("-".into(), |v| format!("{v:.1}"))
        )?;
        let groups = [&r["changes_over_met"], &r["insertion_over_met"]];
        for (name, e) in groups.iter().filter_map(|g| g.as_object()).flatten() {
            print_statistics(out, name, e, 48)?;
        }
    }
    Ok(())
}
