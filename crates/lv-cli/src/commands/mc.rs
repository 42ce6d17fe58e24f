//! `lvs mc`: Monte Carlo dispersions from the mission's `[dispersions]`; writes `mc.csv`
//! (one row per sample, sample 0 the nominal) and `mc_summary.json`.

use super::study::{StudyFlags, StudyTable};
use crate::output::write_atomically;
use crate::BadInput;
use anyhow::Result;
use lv_core::params::Distribution;
use lv_sens::record::{mc_columns, mc_row, INSERTION_COLUMNS};
use lv_sens::MonteCarlo;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;

pub fn run(path: Option<&Path>, samples: usize, seed: u64, flags: &StudyFlags) -> Result<()> {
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
    let run = flags.study(
        &doc,
        options,
        "mc.csv",
        mc_columns(&study.dispersions),
        format!("mc {study:?}"),
    );
    let outcome = run.execute(&study, |r, nominal| mc_row(r, nominal, n_params))?;
    let table = StudyTable::read(&outcome.path)?;
    let dof_name = if flags.dof == 3 { "3dof" } else { "6dof" };
    let summary = summarize(&table, &study, &mission.name, dof_name)?;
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
        .chain(&["d_alt_m", "d_v_mps", "d_incl_deg"])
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
        .chain(&["d_alt_m", "d_v_mps", "d_incl_deg"])
    {
        let e = &q[*name];
        let f = |k: &str| e[k].as_f64().map_or("-".to_string(), |v| format!("{v:.6}"));
        writeln!(
            out,
            "{:<22} {:>8} {:>14} {:>12} {:>14} {:>14}",
            name,
            e["count"],
            f("mean"),
            f("std"),
            f("p01"),
            f("p99")
        )?;
    }
    Ok(())
}
