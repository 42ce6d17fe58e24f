//! `lvs optimize`: make the mission's `[optimization]` objective best within the bounds of
//! its free fields while meeting its goals and limits, and write the tuned mission.

use crate::output::write_atomically;
use crate::BadInput;
use anyhow::Result;
use lv_core::dynamics::Dof;
use lv_core::model::{short_number, Optimization};
use lv_sens::optimize::{optimize, problem_of, Optimized};
use std::io::{self, Write};
use std::path::PathBuf;

/// `lvs optimize`'s arguments.
#[derive(clap::Args, Debug)]
pub struct OptimizeArgs {
    /// Mission TOML file (with an [optimization] section).
    pub mission: Option<PathBuf>,
    /// Write the tuned mission here (comments kept, tuned values noted); when the goals
    /// or limits are not met, the best point is written, marked NOT MET.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Degrees of freedom of the flights: 6 or 3.
    #[arg(long, default_value = "3", value_parser = super::parse_dof)]
    pub dof: Dof,
    /// Most flights, finite differences included (default: [optimization] max_flights).
    #[arg(long)]
    pub max_flights: Option<usize>,
    /// NAME=VALUE changes applied before optimizing (and kept in the tuned mission).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

pub fn run(a: &OptimizeArgs) -> Result<()> {
    let mut doc = super::load_document(a.mission.as_deref())?;
    super::run::apply_sets(&mut doc, &a.set)?;
    let problem = problem_of(&doc, a.max_flights)?;
    let out = &mut io::stdout().lock();
    print_problem(out, &problem, a.dof)?;
    out.flush()?;
    let r = optimize(&doc, &problem, a.dof).map_err(|e| BadInput(e.to_string()))?;
    print_result(out, &problem, &r)?;
    let met = r.point.meets(&problem);
    let converged = r.outcome.converged();
    match &a.out {
        Some(path) => {
            let text = r.tuned_text(&problem, &command_line(a))?;
            write_atomically(path, |w| w.write_all(text.as_bytes()))?;
            writeln!(
                out,
                "\nwrote {}{}",
                path.display(),
                if met {
                    ""
                } else {
                    " (NOT MET: the best point found)"
                }
            )?;
        }
        None => writeln!(out, "\n(give --out TUNED.toml to write the tuned mission)")?,
    }
    if met && converged {
        return Ok(());
    }
    out.flush()?;
    let violated = violated(&problem, &r);
    Err(crate::error::GoalNotMet(format!(
        "optimization ended {} ({}){}",
        r.outcome.name(),
        r.solver_status,
        if violated.is_empty() {
            " with every goal and limit met, but not converged".to_string()
        } else {
            format!("; not met: {}", violated.join(", "))
        }
    ))
    .into())
}

/// The goals and limits the point misses, with their values.
fn violated(p: &Optimization, r: &Optimized) -> Vec<String> {
    if r.point.objective.is_none() {
        return vec![format!("insertion (the flight ended {})", r.point.status)];
    }
    let goals = p
        .goals
        .iter()
        .zip(&r.point.misses)
        .filter(|(g, m)| m.abs() > g.tolerance)
        .map(|(g, m)| {
            format!(
                "{} (miss {}, tolerance {})",
                g.quantity.name(),
                short_number(*m),
                g.tolerance
            )
        });
    let limits = p
        .limits
        .iter()
        .zip(&r.point.limit_values)
        .filter(|(l, v)| **v > l.max)
        .map(|(l, v)| format!("{} ({} > {})", l.quantity.name(), short_number(*v), l.max));
    goals.chain(limits).collect()
}

/// The invocation, for the note in the tuned file.
fn command_line(a: &OptimizeArgs) -> String {
    let mut s = String::from("lvs optimize");
    if let Some(m) = &a.mission {
        s += &format!(" {}", m.display());
    }
    for set in &a.set {
        s += &format!(" --set {set}");
    }
    if a.dof == Dof::Six {
        s += " --dof 6";
    }
    s
}

fn print_problem(out: &mut dyn Write, p: &Optimization, dof: Dof) -> io::Result<()> {
    writeln!(
        out,
        "objective: {} ({})",
        p.objective.name(),
        p.objective.quantity()
    )?;
    writeln!(out, "free fields (start, bounds, scale): {}", p.free.len())?;
    super::target::print_free_and_goals(out, &p.free, &p.goals)?;
    if !p.limits.is_empty() {
        writeln!(out, "limits:")?;
        for l in &p.limits {
            writeln!(out, "  {} <= {}", l.quantity.name(), l.max)?;
        }
    }
    writeln!(
        out,
        "{dof} flights, at most {}; central differences of {} x scale; KKT tolerance {}",
        p.max_flights, p.relative_step, p.tolerance
    )
}

fn print_result(out: &mut dyn Write, p: &Optimization, r: &Optimized) -> io::Result<()> {
    let value = |v: Option<f64>| v.map_or("none".to_string(), short_number);
    writeln!(
        out,
        "\n{} ({}) after {} iterations, {} flights, {:.1} s",
        r.outcome.name(),
        r.solver_status,
        r.iterations,
        r.flights,
        r.wall_time_s
    )?;
    if let Some(f) = &r.solver_fallback {
        writeln!(
            out,
            "(the solver's interior point method failed; its fallback {f} ran)"
        )?;
    }
    writeln!(
        out,
        "{}: {} (start {})",
        p.objective.quantity(),
        value(r.point.objective),
        value(r.start.objective)
    )?;
    writeln!(
        out,
        "KKT (scaled): dual infeasibility {:.2e}, primal infeasibility {:.2e}, complementarity {:.2e}",
        r.kkt_dual_infeasibility, r.kkt_primal_infeasibility, r.kkt_complementarity
    )?;
    writeln!(
        out,
        "\n  {:<22} {:>16} {:>14} {:>12} {:>22}",
        "goal", "value", "miss", "tolerance", "d objective / d goal"
    )?;
    for ((g, m), s) in p
        .goals
        .iter()
        .zip(&r.point.misses)
        .zip(&r.goal_sensitivities)
    {
        writeln!(
            out,
            "  {:<22} {:>16} {:>14.3e} {:>12} {:>22.6}",
            g.quantity.name(),
            short_number(g.value + m),
            m,
            g.tolerance,
            s
        )?;
    }
    for (l, v) in p.limits.iter().zip(&r.point.limit_values) {
        writeln!(
            out,
            "  {:<22} {:>16} (limit {})",
            l.quantity.name(),
            short_number(*v),
            l.max
        )?;
    }
    writeln!(
        out,
        "\n  {:<44} {:>14} {:>14}",
        "free field", "start", "optimum"
    )?;
    for ((f, s), x) in p.free.iter().zip(&r.start.x).zip(&r.point.x) {
        writeln!(out, "  {:<44} {s:>14.6} {x:>14.6}", f.path.to_string())?;
    }
    Ok(())
}
