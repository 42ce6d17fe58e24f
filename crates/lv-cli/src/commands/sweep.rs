//! `lvs sweep`: one-at-a-time sensitivity study.

use super::study::{RetargetFlags, StudyFlags};
use super::target::print_problem;
use crate::output::StudyTable;
use crate::BadInput;
use anyhow::Result;
use lv_core::dynamics::Dof;
use lv_core::mission::MissionDocument;
use lv_core::model::{short_number, Optimization};
use lv_core::params::Parameter;
use lv_sens::cases::{linspace, oat_cases};
use lv_sens::optimize::{optimize, problem_of, Optimized};
use lv_sens::problem::TargetingProblem;
use lv_sens::record::{sweep_columns, sweep_row};
use lv_sens::reoptimize::{fitted_ratio, reoptimize_columns, reoptimize_row, Reoptimize};
use lv_sens::retarget::{retarget_columns, retarget_row, Retarget};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// `lvs sweep`'s arguments.
#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    /// Mission TOML file.
    pub mission: Option<PathBuf>,
    /// Parameter to sweep: a name from `lvs params` or a key path; repeat it to sweep
    /// several, one at a time.
    #[arg(long)]
    pub param: Vec<String>,
    /// Sweep the mission's study set (`lvs params`), each over its default range.
    #[arg(long)]
    pub all: bool,
    /// First change from nominal, in the parameter's unit.
    #[arg(long, allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Last change from nominal.
    #[arg(long, allow_negative_numbers = true)]
    pub to: Option<f64>,
    /// Number of points (default: the mission's, 21).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Explicit changes, comma-separated.
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',')]
    pub values: Option<Vec<f64>>,
    /// `--retarget`, with its `--free` / `--goal`.
    #[command(flatten)]
    pub retarget: RetargetFlags,
    /// Optimize each case again under the mission's [optimization] after flying it as
    /// given, from the nominal optimum with the case's change: the CSV gets the optimum,
    /// its change from the nominal optimum and the exchange ratio (that change per unit of
    /// the parameter), and the summary each parameter's fitted exchange ratio.
    #[arg(long, conflicts_with = "retarget")]
    pub optimize: bool,
    /// With --optimize: most flights of each optimization (default: [optimization]
    /// max_flights).
    #[arg(long, requires = "optimize")]
    pub max_flights: Option<usize>,
    /// The flags every study takes.
    #[command(flatten)]
    pub study: StudyFlags,
}

pub fn run(a: &SweepArgs) -> Result<()> {
    let (doc, options) = a.study.prepare(a.mission.as_deref())?;
    let mission = doc.build()?;
    let range_of = |p: &Parameter| mission.sensitivity.iter().find(|r| r.param == *p).cloned();
    let mut sweeps: Vec<(Parameter, Vec<f64>)> = Vec::new();
    if a.all {
        if !a.param.is_empty() || a.values.is_some() || a.from.is_some() || a.to.is_some() {
            return Err(BadInput("--all takes no --param, --values, --from or --to".into()).into());
        }
        for r in &mission.sensitivity {
            sweeps.push((
                r.param.clone(),
                linspace(r.from, r.to, a.steps.unwrap_or(r.steps)),
            ));
        }
    } else {
        if a.param.is_empty() {
            return Err(BadInput("give --param NAME (or a key path), or --all".into()).into());
        }
        for name in &a.param {
            let p = Parameter::parse(name).map_err(|e| BadInput(format!("--param {e}")))?;
            p.nominal(&doc.value)
                .map_err(|e| BadInput(format!("--param {e}")))?;
            let deltas = match (&a.values, a.from, a.to) {
                (Some(v), None, None) => v.clone(),
                (None, Some(from), Some(to)) => {
                    let steps = a.steps.unwrap_or(21);
                    if !(from.is_finite() && to.is_finite() && from < to && steps >= 2) {
                        return Err(BadInput(format!(
                            "need --from < --to and --steps >= 2, got {from}, {to}, {steps}"
                        ))
                        .into());
                    }
                    linspace(from, to, steps)
                }
                (None, None, None) => match (range_of(&p), &p) {
                    (Some(r), _) => linspace(r.from, r.to, a.steps.unwrap_or(r.steps)),
                    (None, Parameter::Named(n)) => {
                        let (from, to) = n.paper_range();
                        linspace(from, to, a.steps.unwrap_or(n.default_steps()))
                    }
                    (None, Parameter::Path(k)) => {
                        return Err(BadInput(format!(
                            "{k} has no default range: give --from/--to or --values, or its [sensitivity.range]"
                        ))
                        .into())
                    }
                },
                _ => {
                    return Err(
                        BadInput("give either --values or both --from and --to".into()).into(),
                    )
                }
            };
            sweeps.push((p, deltas));
        }
    }
    let cases = oat_cases(&sweeps);
    let bodies = a.study.bodies(&mission);
    let n_bodies = bodies.len();
    let columns: Vec<String> = sweep_columns(&bodies);
    let mut out = io::stdout().lock();
    let retarget = a.retarget.problem(&doc, options.dof)?;
    let outcome = match retarget {
        None if a.optimize => {
            let problem = problem_of(&doc, a.max_flights)?;
            let nominal = optimize_nominal(&mut out, &doc, &problem, options.dof)?;
            let study = a.study.study(
                &nominal.document,
                options,
                "sweep.csv",
                &reoptimize_columns(columns, &problem),
                format!("sweep {cases:?} optimize {problem:?}"),
                &bodies,
            );
            let runner = Reoptimize {
                problem: &problem,
                nominal: &nominal,
                dof: options.dof,
                impacts: &bodies,
            };
            let outcome = study.execute_with(&cases, &runner, |r, nominal| {
                reoptimize_row(r, nominal, n_bodies)
            })?;
            print_reoptimized(&mut out, &problem, &nominal, &outcome.path)?;
            outcome
        }
        None => a
            .study
            .study(
                &doc,
                options,
                "sweep.csv",
                &columns,
                format!("sweep {cases:?}"),
                &bodies,
            )
            .execute(&cases, |r, nominal| sweep_row(r, nominal, n_bodies))?,
        Some(problem) => {
            writeln!(out, "each case re-targeted after its open-loop flight;")?;
            print_problem(&mut out, &problem)?;
            writeln!(out)?;
            out.flush()?;
            let study = a.study.study(
                &doc,
                options,
                "sweep.csv",
                &retarget_columns(columns, &problem),
                format!("sweep {cases:?} retarget {problem:?}"),
                &bodies,
            );
            let runner = Retarget {
                problem: &problem,
                impacts: &bodies,
            };
            let outcome = study.execute_with(&cases, &runner, |r, nominal| {
                retarget_row(r, nominal, n_bodies)
            })?;
            print_retargeted(&mut out, &problem, &outcome.path)?;
            outcome
        }
    };
    let rows = read_sweep_csv(&outcome.path)?;
    if a.study.resume {
        writeln!(
            out,
            "resumed: {} cases already in the file, {} run now",
            outcome.resumed_cases, outcome.run_cases
        )?;
    }
    print_summary(&mut out, &rows, &outcome.path)?;
    if a.study.plot {
        super::plot::after(&a.study.out, mission.target.as_ref())?;
    }
    Ok(())
}

/// Per case: the open-loop miss beside the re-targeting's outcome and cost.
fn print_retargeted(out: &mut dyn Write, p: &TargetingProblem, path: &Path) -> Result<()> {
    let t = StudyTable::read(path)?;
    let (param, status, rt_status) = (
        t.texts("param")?,
        t.texts("status")?,
        t.texts("retarget_status")?,
    );
    let [delta, d_alt, d_v, d_incl, flights, rt_alt, rt_ecc] = [
        "delta",
        "d_alt_geodetic_m",
        "d_v_mps",
        "d_incl_deg",
        "retarget_flights",
        "retargeted_mean_alt_m",
        "retargeted_ecc",
    ]
    .map(|name| t.numbers(name));
    let (delta, d_alt, d_v, d_incl, flights, rt_alt, rt_ecc) =
        (delta?, d_alt?, d_v?, d_incl?, flights?, rt_alt?, rt_ecc?);
    let changes = p
        .free
        .iter()
        .map(|f| t.numbers(&format!("change_{}", f.path)))
        .collect::<Result<Vec<_>>>()?;
    let cell =
        |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$}"));
    writeln!(out, "changes from nominal of the free parameters:")?;
    for (k, f) in p.free.iter().enumerate() {
        writeln!(out, "  c{} = {}", k + 1, f.path)?;
    }
    write!(
        out,
        "\n{:<16} {:>8} {:>10} | {:>12} {:>9} {:>10} | {:>9} {:>7}",
        "parameter",
        "delta",
        "status",
        "d_alt_geo_km",
        "d_v_mps",
        "d_incl_deg",
        "retarget",
        "flights"
    )?;
    for k in 0..p.free.len() {
        write!(out, " {:>10}", format!("c{}", k + 1))?;
    }
    writeln!(out, " {:>11} {:>9}", "mean_alt_km", "ecc")?;
    for k in 0..param.len() {
        write!(
            out,
            "{:<16} {:>8} {:>10} | {:>12} {:>9} {:>10} | {:>9} {:>7}",
            param[k],
            short(delta[k].unwrap_or(0.0)),
            status[k],
            cell(d_alt[k].map(|v| v / 1e3), 3),
            cell(d_v[k], 2),
            cell(d_incl[k], 4),
            rt_status[k],
            cell(flights[k], 0),
        )?;
        for c in &changes {
            write!(out, " {:>10}", cell(c[k], 4))?;
        }
        writeln!(
            out,
            " {:>11} {:>9}",
            cell(rt_alt[k].map(|v| v / 1e3), 3),
            cell(rt_ecc[k], 6)
        )?;
    }
    let met = rt_status.iter().filter(|s| **s == "met").count();
    writeln!(
        out,
        "\n{met} of {} cases re-targeted within every goal's tolerance",
        rt_status.len()
    )?;
    Ok(())
}

/// Optimizes the nominal: the reference of every case's optimum. Exit 1 when it does not
/// converge to a point that meets every goal and limit (there is then no reference).
fn optimize_nominal(
    out: &mut dyn Write,
    doc: &MissionDocument,
    problem: &Optimization,
    dof: Dof,
) -> Result<Optimized> {
    writeln!(
        out,
        "each case optimized again after its open-loop flight (objective {}; {} free fields, {} goals, {} limits, at most {} flights each); the nominal first:",
        problem.objective.quantity(),
        problem.free.len(),
        problem.goals.len(),
        problem.limits.len(),
        problem.max_flights
    )?;
    out.flush()?;
    let nominal = optimize(doc, problem, dof).map_err(|e| BadInput(e.to_string()))?;
    let converged = nominal.outcome.converged();
    writeln!(
        out,
        "  nominal optimum {} = {} ({}; {} flights, {} iterations, {:.1} s; KKT dual infeasibility {:.2e})\n",
        problem.objective.quantity(),
        nominal.point.objective.map_or("none".into(), short_number),
        nominal.outcome.name(),
        nominal.flights,
        nominal.iterations,
        nominal.wall_time_s,
        nominal.kkt_dual_infeasibility
    )?;
    out.flush()?;
    if !(converged && nominal.point.meets(problem)) {
        return Err(crate::error::GoalNotMet(format!(
            "the nominal optimization ended {} ({}) without an optimum that meets every goal and limit: no reference for the cases (try `lvs optimize` on it)",
            nominal.outcome.name(),
            nominal.solver_status
        ))
        .into());
    }
    Ok(nominal)
}

/// Per case the re-optimization's outcome and optimum; per parameter its exchange ratio,
/// the slope fitted through its cases' optima and the nominal's.
fn print_reoptimized(
    out: &mut dyn Write,
    p: &Optimization,
    nominal: &Optimized,
    path: &Path,
) -> Result<()> {
    let t = StudyTable::read(path)?;
    let quantity = p.objective.quantity();
    let (param, status) = (t.texts("param")?, t.texts("optimize_status")?);
    let [delta, flights, optimum, d_optimum, ratio] = [
        "delta".to_string(),
        "optimize_flights".to_string(),
        format!("optimum_{quantity}"),
        format!("d_optimum_{quantity}"),
        "exchange_ratio".to_string(),
    ]
    .map(|name| t.numbers(&name));
    let (delta, flights, optimum, d_optimum, ratio) =
        (delta?, flights?, optimum?, d_optimum?, ratio?);
    let cell =
        |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$}"));
    writeln!(
        out,
        "{:<36} {:>8} {:>17} {:>8} {:>16} {:>12} {:>14}",
        "parameter", "delta", "status", "flights", quantity, "d_optimum", "ratio"
    )?;
    for k in 0..param.len() {
        writeln!(
            out,
            "{:<36} {:>8} {:>17} {:>8} {:>16} {:>12} {:>14}",
            param[k],
            short(delta[k].unwrap_or(0.0)),
            status[k],
            cell(flights[k], 0),
            cell(optimum[k], 4),
            cell(d_optimum[k], 4),
            cell(ratio[k], 5),
        )?;
    }
    let reference = nominal.point.objective.unwrap_or(f64::NAN);
    let mut names: Vec<&str> = Vec::new();
    for name in param.iter().skip(1) {
        if !names.contains(name) {
            names.push(name);
        }
    }
    writeln!(
        out,
        "\nexchange ratios: change of the optimum {quantity} per unit of each parameter, the slope through its optima and the nominal's"
    )?;
    for name in names {
        let mut points = vec![(0.0, reference)];
        let mut missing = 0;
        for k in (1..param.len()).filter(|&k| param[k] == name) {
            match (delta[k], optimum[k]) {
                (Some(d), Some(v)) => points.push((d, v)),
                _ => missing += 1,
            }
        }
        let unit = lv_core::params::Parameter::parse(name)
            .map(|p| p.unit())
            .unwrap_or_default();
        writeln!(
            out,
            "  {:<36} {:>14} per {}{}",
            name,
            fitted_ratio(&points).map_or("-".to_string(), |r| format!("{r:.5}")),
            unit,
            if missing > 0 {
                format!(" ({missing} cases without an optimum left out)")
            } else {
                String::new()
            }
        )?;
    }
    writeln!(out)?;
    Ok(())
}

/// The columns of a `sweep.csv` row the summary needs.
struct SweepRow {
    param: String,
    delta: f64,
    alt_m: Option<f64>,
    d_alt_m: Option<f64>,
    d_alt_pct: Option<f64>,
    within_limits: bool,
    v_inertial_mps: Option<f64>,
    inclination_deg: Option<f64>,
    max_qalpha_pa_deg: Option<f64>,
}

/// The rows of the finished file.
fn read_sweep_csv(path: &Path) -> Result<Vec<SweepRow>> {
    let t = StudyTable::read(path)?;
    let (param, within) = (t.texts("param")?, t.flags("within_limits")?);
    let [delta, alt, d_alt, d_pct, v, incl, qalpha] = [
        "delta",
        "alt_geodetic_m",
        "d_alt_geodetic_m",
        "d_alt_geodetic_pct",
        "v_inertial_mps",
        "inclination_deg",
        "max_qalpha_pa_deg",
    ]
    .map(|name| t.numbers(name));
    let (delta, alt, d_alt, d_pct, v, incl, qalpha) =
        (delta?, alt?, d_alt?, d_pct?, v?, incl?, qalpha?);
    Ok((0..param.len())
        .map(|k| SweepRow {
            param: param[k].to_string(),
            delta: delta[k].unwrap_or(f64::NAN),
            alt_m: alt[k],
            d_alt_m: d_alt[k],
            d_alt_pct: d_pct[k],
            within_limits: within[k],
            v_inertial_mps: v[k],
            inclination_deg: incl[k],
            max_qalpha_pa_deg: qalpha[k],
        })
        .collect())
}

fn print_summary(out: &mut dyn Write, rows: &[SweepRow], path: &Path) -> io::Result<()> {
    let Some((n_alt, n_v, n_i)) = rows.first().and_then(|n| {
        n.alt_m
            .zip(n.v_inertial_mps)
            .zip(n.inclination_deg)
            .map(|((a, v), i)| (a, v, i))
    }) else {
        writeln!(out, "the nominal case did not reach insertion: no deltas")?;
        writeln!(out, "\nwrote {}", path.display())?;
        return Ok(());
    };
    writeln!(
        out,
        "nominal insertion: geodetic altitude {:.3} km, {:.2} m/s, i {:.3} deg",
        n_alt / 1e3,
        n_v,
        n_i
    )?;
    writeln!(
        out,
        "\n{:<36} {:>7} {:>14} {:>12} {:>9}  within the accuracy limits",
        "parameter", "cases", "max |dalt| km", "max |dalt| %", "failed"
    )?;
    let mut names: Vec<&str> = Vec::new();
    for r in rows.iter().skip(1) {
        if !names.contains(&r.param.as_str()) {
            names.push(&r.param);
        }
    }
    for &name in &names {
        let group: Vec<&SweepRow> = rows.iter().skip(1).filter(|r| r.param == name).collect();
        let mut max_km: f64 = 0.0;
        let mut max_pct: f64 = 0.0;
        let mut failed = 0;
        let mut within: Vec<(f64, bool)> = Vec::new();
        for r in &group {
            match r.d_alt_m.zip(r.d_alt_pct) {
                Some((d_alt, d_pct)) => {
                    max_km = max_km.max(d_alt.abs() / 1e3);
                    max_pct = max_pct.max(d_pct.abs());
                    within.push((r.delta, r.within_limits));
                }
                None => {
                    failed += 1;
                    within.push((r.delta, false));
                }
            }
        }
        let range = match within_band(&mut within) {
            Some((lo, hi)) => format!("{} .. {}", short(lo), short(hi)),
            None => "none".to_string(),
        };
        writeln!(
            out,
            "{:<36} {:>7} {:>14.2} {:>12.2} {:>9}  {}",
            name,
            group.len(),
            max_km,
            max_pct,
            failed,
            range
        )?;
    }
    // The worst load case of each parameter.
    let nominal_qalpha = rows[0].max_qalpha_pa_deg;
    writeln!(
        out,
        "\n{:<36} {:>20} {:>12}  (max q·alpha: dynamic pressure × total angle of attack; nominal {})",
        "parameter",
        "worst kPa·deg",
        "at change",
        nominal_qalpha.map_or("-".to_string(), |q| format!("{:.1} kPa·deg", q / 1e3))
    )?;
    for name in names {
        let worst = rows
            .iter()
            .skip(1)
            .filter(|r| r.param == name)
            .filter_map(|r| r.max_qalpha_pa_deg.map(|q| (q, r.delta)))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((q, delta)) = worst {
            writeln!(out, "{:<36} {:>20.1} {:>12}", name, q / 1e3, short(delta))?;
        }
    }
    writeln!(out, "\nwrote {}", path.display())?;
    Ok(())
}

/// A value with at most six decimals and no trailing zeros.
/// The contiguous band of changes within the limits around the change nearest zero (a grid
/// need not hold zero itself: GLOW's steps of 7.5 kg from −100 kg do not), as its lowest and
/// highest change; `None` when that change is outside the limits. `within`: (change, within
/// the limits) per case, in any order.
fn within_band(within: &mut [(f64, bool)]) -> Option<(f64, f64)> {
    within.sort_by(|a, b| a.0.total_cmp(&b.0));
    let centre =
        (0..within.len()).min_by(|&i, &j| within[i].0.abs().total_cmp(&within[j].0.abs()))?;
    if !within[centre].1 {
        return None;
    }
    let mut lo = centre;
    while lo > 0 && within[lo - 1].1 {
        lo -= 1;
    }
    let mut hi = centre;
    while hi + 1 < within.len() && within[hi + 1].1 {
        hi += 1;
    }
    Some((within[lo].0, within[hi].0))
}

fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::within_band;

    #[test]
    fn the_band_centres_on_the_change_nearest_zero_when_the_grid_has_none() {
        // GLOW's grid: -100 .. 50 kg by 7.5 kg; -2.5 within, +5 outside.
        let mut w: Vec<(f64, bool)> = (0..21)
            .map(|k| {
                let d = -100.0 + 7.5 * f64::from(k);
                (d, d < 0.0)
            })
            .rev()
            .collect();
        assert_eq!(within_band(&mut w), Some((-100.0, -2.5)));
        let mut w = vec![(1.0, true), (-1.0, false), (0.0, true), (2.0, false)];
        assert_eq!(within_band(&mut w), Some((0.0, 1.0)));
        let mut w = vec![(-1.0, true), (0.0, false), (1.0, true)];
        assert_eq!(within_band(&mut w), None);
        assert_eq!(within_band(&mut []), None);
    }
}
