//! `lvs run`: fly a mission and write `trajectory.csv` and `summary.json`.

use crate::output::{summary_json, write_atomically, write_impacts, write_trajectory};
use crate::BadInput;
use anyhow::{Context, Result};
use lv_core::dynamics::Dof;
use lv_core::flight::FlightOptions;
use lv_core::impact::FallRows;
use lv_core::params::Parameter;
use lv_sens::flight_output::{falls, fly_writing_trajectory, WrittenRows};
use std::io::{self, Write};
use std::path::Path;

/// Applies `--set NAME=VALUE` (a named parameter's change from nominal, or a key path's new
/// value: a number, or text for a text field such as `flight.ignition[2].trigger=apogee`) to
/// the document.
pub fn apply_sets(doc: &mut lv_core::mission::MissionDocument, sets: &[String]) -> Result<()> {
    for s in sets {
        let (name, value) = s
            .split_once('=')
            .ok_or_else(|| BadInput(format!("--set {s}: expected NAME=VALUE")))?;
        let param =
            Parameter::parse(name.trim()).map_err(|e| BadInput(format!("--set {s}: {e}")))?;
        let value: f64 = match (value.trim().parse(), &param) {
            (Ok(v), _) => v,
            // Text for a key path: a mode such as an ignition trigger.
            (Err(_), Parameter::Path(path)) => {
                doc.set_text(path, value.trim())?;
                continue;
            }
            (Err(_), Parameter::Named(_)) => {
                return Err(BadInput(format!("--set {s}: {value:?} is not a number")).into())
            }
        };
        match &param {
            Parameter::Named(_) => {
                doc.apply(&param, value)?;
            }
            Parameter::Path(path) => doc.set_value(path, value)?,
        }
    }
    Ok(())
}

pub fn run(
    path: Option<&Path>,
    dof: Dof,
    out_dir: &Path,
    sets: &[String],
    plot: bool,
    fall_trajectories: bool,
) -> Result<()> {
    let mut doc = super::load_document(path)?;
    apply_sets(&mut doc, sets)?;
    let mission = doc.build()?;
    std::fs::create_dir_all(out_dir)
        .map_err(|e| BadInput(format!("--out {}: {e}", out_dir.display())))?;
    // The trajectory's text is written on a second thread while the flight goes on; what
    // follows needs the flight's events and summary, not its rows.
    let trajectory_path = out_dir.join("trajectory.csv");
    let (flight, written) = fly_writing_trajectory(
        &mission,
        FlightOptions { dof },
        &trajectory_path,
        WrittenRows::Dropped,
    );
    written.with_context(|| format!("writing {}", trajectory_path.display()))?;
    let fall_rows = if fall_trajectories {
        FallRows::EveryInterval
    } else {
        FallRows::Ends
    };
    let falls = falls(&mission, &flight, fall_rows);
    write_atomically(&out_dir.join("impacts.csv"), |w| {
        Ok(write_impacts(w, &falls)?)
    })?;
    if fall_trajectories {
        for fall in &falls {
            let f = fall.flight_in_mission_time(&mission);
            write_atomically(&out_dir.join(format!("fall_{}.csv", fall.body)), |w| {
                write_trajectory(w, &f)
            })?;
        }
    }
    let summary = summary_json(&mission, &flight, &falls, dof);
    write_atomically(&out_dir.join("summary.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })?;
    // One write for the whole summary (stdout writes a line at a time: 25 system calls).
    let mut out = io::BufWriter::new(io::stdout().lock());
    print_summary(&mut out, &mission, &flight, &falls, dof, out_dir, path)?;
    out.flush()?;
    drop(out);
    if plot {
        super::plot::after(out_dir, mission.target.as_ref())?;
    }
    ended_as_planned(&flight)
}

/// Exit code 3 for a flight that ended in `impact` before its plan ended, `diverged` or
/// `guidance_failed`.
pub fn ended_as_planned(flight: &lv_core::flight::Flight) -> Result<()> {
    use lv_core::flight::FlightStatus;
    if flight.status.ended_as_planned() {
        return Ok(());
    }
    let why = match &flight.status {
        FlightStatus::Diverged { reason } => format!("the flight diverged: {reason}"),
        FlightStatus::GuidanceFailed { reason } => format!("guidance failed: {reason}"),
        _ => format!(
            "the flight ended in impact at {} s, before its plan ended",
            flight.events.last().map_or(f64::NAN, |e| e.t_s)
        ),
    };
    Err(crate::error::FlightEndedEarly(format!("{why} (outputs written)")).into())
}

fn print_summary(
    out: &mut dyn Write,
    m: &lv_core::mission::Mission,
    f: &lv_core::flight::Flight,
    falls: &[lv_core::impact::Fall],
    dof: Dof,
    out_dir: &Path,
    path: Option<&Path>,
) -> io::Result<()> {
    writeln!(
        out,
        "mission   {} ({}), {dof}",
        m.name,
        super::source_label(path)
    )?;
    if m.vehicle.stages.len() > 1 {
        writeln!(out, "ignition  {}", super::ignition_rules(m))?;
    }
    writeln!(out, "status    {}", f.status.name())?;
    if let Some(reason) = f.status.reason() {
        writeln!(out, "reason    {reason}")?;
    }
    if let Some(g) = &f.guidance {
        let surplus_s = g.last.map_or(0.0, |s| s.surplus_s);
        let solid_top = m
            .vehicle
            .stages
            .last()
            .is_some_and(|s| s.propulsion.solid().is_some());
        let ending = match (g.cut_off_on_target, g.shortfall_kg()) {
            (true, _) if solid_top => "burnt out on the target".to_string(),
            (true, _) => "cut off on the target's energy".to_string(),
            (false, s) if s > 0.0 => {
                format!("out of reach: {s:.1} kg of propellant short, burnt to depletion")
            }
            (false, _) if surplus_s > 0.0 => format!(
                "within reach at the edge: the optimal law flown to depletion, {:.1} ms of burn to spare unspent",
                surplus_s * 1e3
            ),
            (false, _) => "no guided cutoff".to_string(),
        };
        writeln!(
            out,
            "guidance  phase {}: {} cycles ({} without a solution), {} predictions; {ending}",
            g.phase, g.cycles, g.failed_cycles, g.predictions
        )?;
        match g.propellant_margin_kg {
            Some(margin) if margin < 0.0 => writeln!(
                out,
                "margin    ran out: {:.2} kg of top-stage propellant short",
                -margin
            )?,
            Some(margin) => writeln!(
                out,
                "margin    {margin:.2} kg of top-stage propellant to spare"
            )?,
            None => {}
        }
        if let Some(n) = &g.navigation_error {
            writeln!(
                out,
                "nav error {:.1} m, {:.3} m/s at the end of guidance",
                n.dr_eci_m.norm(),
                n.dv_eci_mps.norm()
            )?;
        }
    }
    writeln!(
        out,
        "\n{:>9}  {:<44} {:>11} {:>10} {:>10}",
        "t_s", "event", "geod_alt_km", "v_rel_mps", "v_in_mps"
    )?;
    for e in &f.events {
        writeln!(
            out,
            "{:>9.2}  {:<44} {:>11.2} {:>10.1} {:>10.1}",
            e.t_s,
            e.name(),
            e.alt_geodetic_m / 1e3,
            e.v_rel_mps,
            e.v_inertial_mps
        )?;
    }
    writeln!(
        out,
        "\nmax q {:.1} kPa at {:.1} s; max axial acceleration {:.2} g at {:.1} s",
        f.max_qbar.0 / 1e3,
        f.max_qbar.1,
        f.max_axial_accel_g.0,
        f.max_axial_accel_g.1
    )?;
    writeln!(
        out,
        "max q·alpha {:.1} kPa·deg at {:.1} s (dynamic pressure × total angle of attack)",
        f.max_qalpha_pa_deg.0 / 1e3,
        f.max_qalpha_pa_deg.1
    )?;
    if let Some(i) = &f.insertion {
        let e = &i.elements;
        writeln!(out, "\ninsertion at {:.2} s", i.t_s)?;
        writeln!(
            out,
            "  geodetic altitude   {:>12.3} km",
            i.alt_geodetic_m / 1e3
        )?;
        writeln!(out, "  inertial velocity   {:>12.2} m/s", i.v_inertial_mps)?;
        writeln!(
            out,
            "  flight-path angle   {:>12.4} deg (inertial)",
            i.gamma_inertial_rad.to_degrees()
        )?;
        writeln!(
            out,
            "  inclination         {:>12.4} deg",
            e.inclination_rad.to_degrees()
        )?;
        writeln!(
            out,
            "  orbit altitude      {:>12.3} km mean, {:.3} x {:.3} km (perigee x apogee, above the equatorial radius)",
            e.mean_altitude_m() / 1e3,
            e.perigee_altitude_m() / 1e3,
            e.apogee_altitude_m() / 1e3
        )?;
        writeln!(
            out,
            "  a, e                {:>12.1} km, {:.5}",
            e.semi_major_axis_m / 1e3,
            e.eccentricity
        )?;
        if let Some(t) = &m.target {
            let d_incl = (e.inclination_rad - t.inclination_rad).to_degrees();
            let ok = lv_sens::flight_output::within_limits(t, f);
            writeln!(
                out,
                "  against target      Δperigee {:+.2} km, Δapogee {:+.2} km, Δv {:+.1} m/s, Δi {:+.3} deg: {}",
                (e.perigee_altitude_m() - t.perigee_altitude_m()) / 1e3,
                (e.apogee_altitude_m() - t.apogee_altitude_m()) / 1e3,
                i.v_inertial_mps - t.velocity_mps,
                d_incl,
                if ok {
                    "within the injection accuracy limits"
                } else {
                    "OUTSIDE the injection accuracy limits"
                }
            )?;
        }
    }
    if !falls.is_empty() {
        writeln!(
            out,
            "\nwhere the dropped bodies fall (3DOF with their own drag; vacuum IIP of the separation state beside)"
        )?;
        for fall in falls {
            let iip = fall.iip_at_separation.map_or("none".to_string(), |i| {
                format!(
                    "{:.4} deg, {:.4} deg",
                    i.position.lat_rad.to_degrees(),
                    i.position.lon_rad.to_degrees()
                )
            });
            writeln!(
                out,
                "  {:<8} {:>7.0} kg  separated {:7.2} s  {} at {:8.2} s: {:9.4} deg, {:9.4} deg, {:7.1} m/s  (IIP {iip})",
                fall.body,
                fall.mass_kg,
                fall.separation_t_s,
                fall.status.name(),
                fall.end_t_s,
                fall.end.lat_rad.to_degrees(),
                fall.end.lon_rad.to_degrees(),
                fall.end_v_rel_mps
            )?;
        }
        for fall in falls {
            if let Some(reason) = fall.status.reason() {
                writeln!(
                    out,
                    "\nwarning: the fall of {} stopped at {:.2} s: {reason}",
                    fall.body, fall.end_t_s
                )?;
            }
        }
    }
    if f.aero_outside_table_count > 0 {
        writeln!(
            out,
            "\nwarning: Mach, angle of attack or sideslip left the aerodynamic tables for about \
             {:.1} s of flight ({} steps ended outside; coefficients held at the edge)",
            f.aero_outside_table_s, f.aero_outside_table_count
        )?;
    }
    if f.steps_above_tolerance > 0 {
        writeln!(
            out,
            "\nwarning: {} adaptive steps were taken at the shortest step ({} s) with the error \
             still above integrator.relative_tolerance (a discontinuity no event lands on)",
            f.steps_above_tolerance,
            lv_core::flight::ADAPTIVE_MIN_STEP_S
        )?;
    }
    writeln!(
        out,
        "\nwrote {}, {} and {}",
        out_dir.join("trajectory.csv").display(),
        out_dir.join("summary.json").display(),
        out_dir.join("impacts.csv").display()
    )?;
    Ok(())
}
