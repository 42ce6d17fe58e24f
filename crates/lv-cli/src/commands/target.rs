//! `lvs target`: adjust free fields of a mission within their bounds until the insertion
//! meets the goals, and write the tuned mission.

use crate::output::write_atomically;
use crate::BadInput;
use anyhow::Result;
use lv_core::dynamics::Dof;
use lv_core::model::{FreeSpec, GoalRequest, GoalSpec};
use lv_sens::problem::{insertion_values, Overrides, Targeted, TargetingProblem};
use lv_sens::targeting::{Iteration, TargetingError};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// `lvs target`'s arguments.
#[derive(clap::Args, Debug)]
pub struct TargetArgs {
    /// Mission TOML file.
    pub mission: Option<PathBuf>,
    /// Free parameters, comma-separated: names from `lvs params` or key paths, each with
    /// bounds in [targeting.bounds].
    #[arg(long, value_delimiter = ',')]
    pub free: Option<Vec<String>>,
    /// Goals, comma-separated QUANTITY[=VALUE[+-TOL]]: alt_geodetic_m, radial_alt_m,
    /// mean_alt_m, v_inertial_mps, gamma_inertial_deg, inclination_deg, ecc,
    /// perigee_alt_m, apogee_alt_m (orbit altitudes above the equatorial radius; value
    /// default: [target]; tolerance default: 50 m, 0.5 m/s, 0.005 deg, 0.0005, 100 m).
    #[arg(long, allow_hyphen_values = true, value_delimiter = ',')]
    pub goal: Option<Vec<String>>,
    /// Write the tuned mission here (comments kept, tuned values marked); when the goals
    /// are not met, the best point found, marked NOT MET.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Most flights, finite differences included (default: [targeting] max_flights).
    #[arg(long)]
    pub max_flights: Option<usize>,
    /// Degrees of freedom of the flights: 6 or 3.
    #[arg(long, default_value = "6", value_parser = super::parse_dof)]
    pub dof: Dof,
    /// NAME=VALUE changes applied before targeting (and kept in the tuned mission).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

/// `--goal radial_alt_m=741300+-50,ecc=0,inclination_deg`: quantity, optional value, optional
/// tolerance after `+-` (or `±`).
pub fn parse_goals(items: &[String]) -> Result<Vec<GoalRequest>> {
    items
        .iter()
        .map(|s| s.trim())
        .filter(|s| !s.is_empty())
        .map(|item| {
            let bad = |why: &str| BadInput(format!("--goal {item}: {why}"));
            let (quantity, rest) = match item.split_once('=') {
                Some((q, r)) => (q.trim(), Some(r.trim())),
                None => (item, None),
            };
            let number = |s: &str| {
                s.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(&format!("{s:?} is not a number")))
            };
            let (value, tolerance) = match rest {
                None => (None, None),
                Some(r) => match r.split_once("+-").or_else(|| r.split_once('±')) {
                    Some((v, t)) => (Some(number(v)?), Some(number(t)?)),
                    None => (Some(number(r)?), None),
                },
            };
            Ok(GoalRequest {
                quantity: quantity.to_string(),
                value,
                tolerance,
            })
        })
        .collect()
}

/// The names of `--free a,b` (clap splits at the commas).
pub fn parse_free(items: &[String]) -> Vec<String> {
    items
        .iter()
        .map(|s| s.trim())
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect()
}

pub fn run(a: &TargetArgs) -> Result<()> {
    let dof = a.dof;
    let mut doc = super::load_document(a.mission.as_deref())?;
    super::run::apply_sets(&mut doc, &a.set)?;
    let overrides = Overrides {
        free: a.free.as_deref().map(parse_free),
        goals: a.goal.as_deref().map(parse_goals).transpose()?,
    };
    let mut problem = TargetingProblem::from_document(&doc, &overrides, dof)?;
    if let Some(n) = a.max_flights {
        // One Jacobian (a flight per free parameter) after the start, and one step.
        let least = problem.free.len() + 2;
        if n < least {
            return Err(BadInput(format!(
                "--max-flights {n}: too few for one step with {} free parameters (at least {least})",
                problem.free.len()
            ))
            .into());
        }
        problem.max_flights = n;
    }
    let out = &mut io::stdout().lock();
    print_problem(out, &problem)?;
    match problem.solve(&doc) {
        Ok(t) => {
            print_iterations(out, &problem, &t.solution.iterations)?;
            writeln!(
                out,
                "\ngoals met in {} flights ({})",
                t.solution.evaluations, dof
            )?;
            print_point(out, &problem, &t)?;
            write_tuned(out, a, &problem, t)?;
            Ok(())
        }
        Err(failed) => {
            if let TargetingError::NotMet { iterations, .. } = failed.error.as_ref() {
                print_iterations(out, &problem, iterations)?;
            }
            if let Some(best) = failed.best_point(&problem, &doc) {
                writeln!(
                    out,
                    "\nNOT MET after {} flights ({}); the best point found:",
                    best.solution.evaluations, dof
                )?;
                print_point(out, &problem, &best)?;
                write_tuned(out, a, &problem, best)?;
            }
            out.flush()?;
            Err(anyhow::Error::new(*failed.error)
                .context(crate::error::GoalNotMet("targeting failed".into())))
        }
    }
}

/// Each free parameter from its start to the point, and each goal's value there.
fn print_point(out: &mut dyn Write, problem: &TargetingProblem, t: &Targeted) -> Result<()> {
    let start = &t.solution.iterations[0].x;
    for ((f, s), x) in problem.free.iter().zip(start).zip(&t.solution.x) {
        writeln!(
            out,
            "  {:<44} {s:>14.6} -> {x:>14.6}  ({:+.6})",
            f.path.to_string(),
            x - s
        )?;
    }
    let values = insertion_values(&t.insertion);
    for g in &problem.goals {
        writeln!(
            out,
            "  {:<22} {:>16.6}  goal {}",
            g.quantity.name(),
            values(g.quantity),
            g.wanted()
        )?;
    }
    Ok(())
}

/// With `--out`, the mission at the point `t` (marked NOT MET when it is a failed run's
/// best point), and the tables it names written beside it.
fn write_tuned(
    out: &mut dyn Write,
    a: &TargetArgs,
    problem: &TargetingProblem,
    mut t: Targeted,
) -> Result<()> {
    let Some(path) = &a.out else {
        writeln!(out, "\n(give --out TUNED.toml to write the tuned mission)")?;
        return Ok(());
    };
    let tables = relocate(&mut t, path)?;
    let text = t.tuned_text(problem, &command_line(a))?;
    write_atomically(path, |w| w.write_all(text.as_bytes()))?;
    for table in tables {
        writeln!(
            out,
            "\nwrote {} (a table the mission names)",
            table.display()
        )?;
    }
    writeln!(
        out,
        "\nwrote {}{}",
        path.display(),
        if t.met {
            ""
        } else {
            " (NOT MET: the best point found)"
        }
    )?;
    Ok(())
}

/// Makes the tuned document fly from where `path` puts it: its table paths relative to
/// that folder, and the tables that exist only inside lvs (the embedded mission's) written
/// beside it; returns those written. A table already there with other content is bad input.
fn relocate(t: &mut Targeted, path: &Path) -> Result<Vec<PathBuf>> {
    use lv_sens::mission_file::{prepare, WriteMissionError};
    let (moved, written) = prepare(&t.document, path).map_err(|e| match e {
        WriteMissionError::Mission(m) => anyhow::Error::new(m),
        WriteMissionError::Conflict(_) => BadInput(format!("--out {}: {e}", path.display())).into(),
        WriteMissionError::Io(..) => anyhow::Error::new(e),
    })?;
    t.document = moved;
    Ok(written)
}

/// The invocation, for the note in the tuned file (paths as given, no absolute folders).
fn command_line(a: &TargetArgs) -> String {
    let mut s = String::from("lvs target");
    if let Some(m) = &a.mission {
        s += &format!(" {}", m.display());
    }
    for set in &a.set {
        s += &format!(" --set {set}");
    }
    if let Some(f) = &a.free {
        s += &format!(" --free {}", f.join(","));
    }
    if let Some(g) = &a.goal {
        s += &format!(" --goal {}", g.join(","));
    }
    if let Some(n) = a.max_flights {
        s += &format!(" --max-flights {n}");
    }
    if a.dof == Dof::Three {
        s += " --dof 3";
    }
    s
}

/// The problem: free parameters with start, bounds and scale, goals, and how the
/// remaining freedom is used.
pub fn print_problem(out: &mut dyn Write, p: &TargetingProblem) -> io::Result<()> {
    writeln!(out, "free parameters (start, bounds, scale):")?;
    print_free_and_goals(out, &p.free, &p.goals)?;
    writeln!(
        out,
        "{}; at most {} flights",
        p.freedom().describe(),
        p.max_flights
    )
}

/// One line per free field (its key path, the name it was given when that differs, start,
/// bounds and scale), then the goals: the part `lvs target` and `lvs optimize` print alike.
pub fn print_free_and_goals(
    out: &mut dyn Write,
    free: &[FreeSpec],
    goals: &[GoalSpec],
) -> io::Result<()> {
    for f in free {
        let alias = if f.name == f.path.to_string() {
            String::new()
        } else {
            format!(" ({})", f.name)
        };
        writeln!(
            out,
            "  {}{alias}: {} in [{}, {}], scale {}",
            f.path, f.start, f.lower, f.upper, f.scale
        )?;
    }
    writeln!(out, "goals:")?;
    for g in goals {
        writeln!(out, "  {g}")?;
    }
    Ok(())
}

fn print_iterations(
    out: &mut dyn Write,
    p: &TargetingProblem,
    iterations: &[Iteration],
) -> io::Result<()> {
    write!(
        out,
        "\n{:>4} {:>7} {:>10} {:>9}",
        "iter", "flights", "worst/tol", "step"
    )?;
    for g in &p.goals {
        write!(out, " {:>18}", format!("d_{}", g.quantity.name()))?;
    }
    writeln!(out)?;
    for (k, it) in iterations.iter().enumerate() {
        write!(
            out,
            "{k:>4} {:>7} {:>10.3} {:>9.4}",
            it.evaluations, it.worst_ratio, it.step
        )?;
        for r in &it.residuals {
            write!(out, " {r:>18.6e}")?;
        }
        writeln!(out)?;
    }
    Ok(())
}
