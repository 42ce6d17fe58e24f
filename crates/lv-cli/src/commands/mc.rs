//! `lvs mc`: Monte Carlo dispersions from the mission's `[dispersions]`; writes `mc.csv`
//! (one row per sample, sample 0 the nominal) and `mc_summary.json`.

use super::study::{RetargetFlags, StudyFlags};
use crate::output::mc_summary::{McSummary, Statistics, DELTA_COLUMNS};
use crate::output::write_atomically;
use crate::BadInput;
use anyhow::Result;
use lv_sens::record::{insertion_columns, mc_columns, mc_row, LOAD_COLUMNS};
use lv_sens::retarget::{retarget_cells, retarget_columns, Retarget, RetargetRow};
use lv_sens::MonteCarlo;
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
    let bodies = flags.bodies(&mission);
    let n_bodies = bodies.len();
    let columns = mc_columns(&study.dispersions, &bodies);
    let problem = retarget.problem(&doc, options.dof)?;
    let outcome = match &problem {
        None => flags
            .study(
                &doc,
                options,
                "mc.csv",
                &columns,
                format!("mc {study:?}"),
                &bodies,
            )
            .execute(&study, |r, nominal| mc_row(r, nominal, n_params, n_bodies))?,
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
                    &retarget_columns(columns, p),
                    format!("mc {study:?} retarget {p:?}"),
                    &bodies,
                )
                .execute_with(
                    &study,
                    &Retarget {
                        problem: p,
                        impacts: &bodies,
                    },
                    |r, nominal| {
                        RetargetRow(
                            mc_row(&r.open_loop, nominal, n_params, n_bodies),
                            retarget_cells(&r.retargeted),
                        )
                    },
                )?
        }
    };
    let summary = McSummary::of(
        &outcome.path,
        &study,
        &mission.name,
        &mission.shape,
        flags.dof,
        problem.as_ref(),
    )?;
    let summary_path = flags.out.join("mc_summary.json");
    write_atomically(&summary_path, |w| {
        serde_json::to_writer_pretty(&mut *w, &summary.to_json())?;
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

/// One line of statistics: name (in `width` columns), count, mean, std, p01, p99.
fn print_statistics(
    out: &mut dyn Write,
    name: &str,
    e: &Statistics,
    width: usize,
) -> io::Result<()> {
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
    writeln!(
        out,
        "{name:<width$} {:>8} {:>14} {:>12} {:>14} {:>14}",
        e.count,
        f(e.mean),
        f(e.std),
        f(e.p01),
        f(e.p99)
    )
}

fn print_summary(out: &mut dyn Write, s: &McSummary) -> io::Result<()> {
    writeln!(
        out,
        "{} samples (seed {}): {:.1} % reach orbit, {:.1} % within the accuracy limits",
        s.samples,
        s.seed,
        100.0 * s.fraction_orbit,
        100.0 * s.fraction_within_limits
    )?;
    writeln!(
        out,
        "\n{:<22} {:>8} {:>14} {:>12} {:>14} {:>14}",
        "quantity", "count", "mean", "std", "p01", "p99"
    )?;
    let columns = insertion_columns();
    for name in columns.iter().map(String::as_str).chain(DELTA_COLUMNS) {
        if let Some(e) = s.insertion.get(name) {
            print_statistics(out, name, e, 22)?;
        }
    }
    for name in LOAD_COLUMNS {
        if let Some(e) = s.loads.get(name) {
            print_statistics(out, name, e, 22)?;
        }
    }
    if let Some(g) = &s.guidance {
        writeln!(
            out,
            "\nguided: {} samples on target, the margin ran out in {} ({:.1} %)",
            g.on_target,
            g.margin_ran_out,
            100.0 * g.fraction_margin_ran_out
        )?;
        for (name, e) in &g.columns {
            print_statistics(out, name, e, 22)?;
        }
    }
    if !s.impacts.is_empty() {
        writeln!(
            out,
            "\n{:<9} {:>7} {:>10} {:>11} {:>9} {:>9} {:>7} {:>9} {:>9}",
            "impacts",
            "count",
            "mean lat",
            "mean lon",
            "3σ a km",
            "3σ b km",
            "az deg",
            "97% a km",
            "97% b km"
        )?;
        for (body, d) in &s.impacts {
            let f = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
            let e = |name: &str| d.ellipses.get(name);
            writeln!(
                out,
                "{body:<9} {:>7} {:>10} {:>11} {:>9} {:>9} {:>7} {:>9} {:>9}",
                d.impacts,
                f(d.mean_lat_lon_deg.map(|p| p[0]), 4),
                f(d.mean_lat_lon_deg.map(|p| p[1]), 4),
                f(e("sigma_3").map(|e| e.semi_major_m / 1e3), 2),
                f(e("sigma_3").map(|e| e.semi_minor_m / 1e3), 2),
                f(e("sigma_3").map(|e| e.major_azimuth_deg), 1),
                f(e("containment_97").map(|e| e.semi_major_m / 1e3), 2),
                f(e("containment_97").map(|e| e.semi_minor_m / 1e3), 2),
            )?;
        }
    }
    if let Some(r) = &s.retarget {
        writeln!(
            out,
            "\nre-targeted: {:.1} % of the samples met every goal ({} flights per sample on average); over those:",
            100.0 * r.fraction_met,
            r.flights.mean.map_or("-".into(), |v| format!("{v:.1}"))
        )?;
        for (name, e) in r.changes_over_met.iter().chain(&r.insertion_over_met) {
            print_statistics(out, name, e, 48)?;
        }
    }
    Ok(())
}
