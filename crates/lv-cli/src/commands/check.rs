//! `lvs check`: validate a mission and print its vehicle.

use anyhow::Result;
use lv_core::mission::Mission;
use std::io::{self, Write};
use std::path::Path;

/// Stages that carry the fairing in the budget: those ignited on the clock before its
/// jettison when the jettison is by time, else stages 1 and 2 (an altitude or q condition is met during the
/// stage-2 burn on a typical ascent).
fn fairing_stages(m: &Mission) -> usize {
    match m.flight.fairing_jettison.and_then(|j| j.time_s) {
        Some(t) => m
            .flight
            .clock_ignition_s()
            .iter()
            .filter(|ig| ig.is_some_and(|ig| ig < t))
            .count(),
        None => 2.min(m.vehicle.stages.len()),
    }
}

pub fn run(path: Option<&Path>) -> Result<()> {
    let doc = super::load_document(path)?;
    let m = doc.build()?;
    // The file's targeting problem is checked whole (free values within their bounds, at
    // least one free parameter and one goal), as `lvs target` without --free / --goal would.
    let targeting = m
        .targeting
        .as_ref()
        .map(|_| doc.targeting_problem(&m, None, None))
        .transpose()?;
    let source = super::source_label(path);
    let v = &m.vehicle;
    let carried = fairing_stages(&m);
    let budget = v.budget(carried);
    let mut out = io::stdout().lock();
    writeln!(out, "mission   {}  ({source}): valid", m.name)?;
    writeln!(
        out,
        "GLOW      {:.1} kg = stages {:.1} + payload {:.1} + fairing {:.1}{}",
        v.glow_kg(),
        v.stages.iter().map(|s| s.gross_mass_kg).sum::<f64>(),
        v.payload.mass_kg,
        v.fairing.as_ref().map_or(0.0, |f| f.properties.mass_kg),
        if v.boosters.is_empty() {
            String::new()
        } else {
            format!(
                " + boosters {:.1}",
                v.boosters
                    .iter()
                    .map(|b| f64::from(b.count) * b.gross_mass_kg)
                    .sum::<f64>()
            )
        }
    )?;
    for (g, b) in v.boosters.iter().enumerate() {
        writeln!(
            out,
            "booster   group {}: {} x {} of {:.1} kg ({:.1} kg propellant, {:.1} kg inert), Isp {:.2} s, {:.2} kN vacuum each at ignition; burns {:.2} to {:.2} s, jettisoned at {:.2} s",
            g + 1,
            b.count,
            b.name,
            b.gross_mass_kg,
            b.propulsion.propellant_mass_kg(),
            b.inert_mass_kg(),
            b.propulsion.isp_vac_s(),
            b.propulsion.thrust_n(0.0, 0.0) / 1e3,
            b.ignition_s,
            b.burnout_s(),
            b.jettison_s()
        )?;
    }
    if !v.boosters.is_empty() {
        writeln!(
            out,
            "          (the stage table's stage-1 masses and dv are the core's alone; the boosters ride on stage 1, and the budget by phase below counts them)"
        )?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "stage name          gross_kg    prop_kg  inert_kg  isp_s  burn_s   m0_kg      mf_kg      dv_ideal_mps  T_avg_vac_kN  T_peak_vac_kN  T_avg_SL_kN  quoted_kN"
    )?;
    for ((stage, s), b) in v.numbered_stages().zip(&budget) {
        // A stage without a motor prints zeros for its motor columns.
        let p = &s.propulsion;
        let (prop_kg, isp_s, burn_s) = (
            p.propellant_mass_kg(),
            p.isp_vac_s(),
            p.nominal_burn_time_s().unwrap_or(0.0),
        );
        writeln!(
            out,
            "{:<5} {:<12} {:>9.1} {:>10.1} {:>9.1} {:>6.1} {:>7.1} {:>9.1} {:>10.1} {:>13.1} {:>13.2} {:>14.2} {:>12.2} {:>10}",
            stage,
            s.name,
            s.gross_mass_kg,
            prop_kg,
            s.inert_mass_kg(),
            isp_s,
            burn_s,
            b.initial_mass_kg,
            b.burnout_mass_kg,
            b.ideal_delta_v_mps,
            b.average_vacuum_thrust_n / 1e3,
            b.peak_vacuum_thrust_n / 1e3,
            b.average_sea_level_thrust_n / 1e3,
            b.quoted_thrust_n
                .map_or("-".to_string(), |q| format!("{:.2}", q / 1e3)),
        )?;
    }
    let total: f64 = budget.iter().map(|b| b.ideal_delta_v_mps).sum();
    let fairing = if v.fairing.is_some() {
        format!("fairing carried by stages 1..={carried}; ")
    } else {
        String::new()
    };
    writeln!(
        out,
        "total ideal dv {total:.1} m/s ({fairing}no gravity, drag or pressure losses)"
    )?;
    if !v.boosters.is_empty() {
        write_phase_budget(&mut out, &m, carried)?;
    }
    if let Some(init) = &m.flight.initial_state {
        let v = init.v_ned_mps;
        writeln!(
            out,
            "starts in the air at {:.6} deg, {:.6} deg, {:.1} m: v_ned ({:.2}, {:.2}, {:.2}) m/s",
            m.launch_site.lat_rad.to_degrees(),
            m.launch_site.lon_rad.to_degrees(),
            m.launch_site.alt_m,
            v.x,
            v.y,
            v.z
        )?;
    } else {
        // Lift-off thrust-to-weight at the pad's pressure.
        let pad = m.atmosphere.state_at(m.launch_site.alt_m)?;
        let s1 = &v.stages[0];
        let thrust0 = s1.propulsion.thrust_n(0.0, pad.pressure_pa)
            + v.boosters
                .iter()
                .map(|b| b.thrust_n(0.0, pad.pressure_pa))
                .sum::<f64>();
        let avg = budget[0].average_vacuum_thrust_n
            + v.boosters
                .iter()
                .filter(|b| b.ignition_s == 0.0)
                .map(|b| b.thrust_n(0.0, 0.0))
                .sum::<f64>()
            - pad.pressure_pa * s1.propulsion.nozzle_exit_area_m2();
        let weight = v.glow_kg() * lv_core::vehicle::G0_M_S2;
        writeln!(
            out,
            "lift-off thrust/weight {:.3} at ignition, {:.3} on average thrust (pad pressure {:.0} Pa)",
            thrust0 / weight,
            avg / weight,
            pad.pressure_pa
        )?;
    }
    if let Some(t) = &m.target {
        writeln!(
            out,
            "target    mean altitude {:.1} km (above the equatorial radius), {:.1} m/s, i = {:.2} deg, e = {}; accuracy ±{:.1} km in perigee and apogee, ±{:.2} deg",
            t.mean_altitude_m / 1e3,
            t.velocity_mps,
            t.inclination_rad.to_degrees(),
            t.eccentricity,
            t.altitude_tolerance_m / 1e3,
            t.inclination_tolerance_rad.to_degrees()
        )?;
    }
    writeln!(
        out,
        "planet    {}, turning at {:e} rad/s; gravity {}; atmosphere {}",
        m.shape, m.earth_rotation.omega_rad_s, m.gravity, m.atmosphere
    )?;
    for (stage, s) in v.numbered_stages() {
        if let Some(e) = s.propulsion.liquid() {
            writeln!(out, "engines   stage {stage}: {}", describe_engines(e))?;
        }
    }
    for (stage, s) in v.numbered_stages() {
        if let Some(f) = &s.fins {
            writeln!(out, "fins      stage {stage}: {}", describe_fins(f))?;
        }
    }
    if !m.wind.is_calm() {
        writeln!(out, "wind      {}", describe_wind(&m.wind))?;
    }
    if m.vehicle.stages.len() > 1 {
        writeln!(out, "ignition  {}", super::ignition_rules(&m))?;
    }
    if !m.flight.restarts.is_empty() {
        writeln!(out, "restarts  stage {}: {}", v.stages.len(), restarts(&m))?;
    }
    if !m.flight.steering.is_empty() {
        writeln!(out, "steering  {}", steering_phases(&m))?;
    }
    if !m.dispersions.is_empty() {
        writeln!(
            out,
            "dispersions ({} for lvs mc): {}",
            m.dispersions.len(),
            m.dispersions
                .iter()
                .map(|d| d.param.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )?;
    }
    if let Some(p) = &targeting {
        let goals: Vec<String> = p.goals.iter().map(|g| g.to_string()).collect();
        writeln!(
            out,
            "targeting (lvs target, lvs sweep --retarget): free {}; goals {}; at most {} flights",
            p.free
                .iter()
                .map(|f| f.path.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            goals.join(", "),
            p.max_flights
        )?;
    }
    writeln!(out)?;
    if m.estimates.is_empty() {
        writeln!(out, "estimated values: none listed in [estimates]")?;
    } else {
        writeln!(out, "estimated values ([estimates]):")?;
        for (key, why) in &m.estimates {
            writeln!(out, "  {key}: {why}")?;
        }
    }
    Ok(())
}

/// One line on a liquid stage's engines: count, thrust, mass flow, Isp, throttle and
/// cutoff.
fn describe_engines(e: &lv_core::vehicle::LiquidEngine) -> String {
    let mut line = format!(
        "{} x {:.2} kN vacuum, {:.3} kg/s, Isp {:.2} s, exit area {:.4} m^2 in all; throttle peak {:.2}; usable {:.1} of {:.1} kg",
        e.engine_count,
        e.thrust_vac_n / f64::from(e.engine_count) / 1e3,
        e.mass_flow_kg_s,
        e.isp_vac_s(),
        e.nozzle_exit_area_m2,
        e.throttle_peak_level(),
        e.usable_propellant_kg,
        e.propellant_mass_kg
    );
    if let Some(t) = e.cutoff_time_s {
        line += &format!("; cutoff at {t} s");
    }
    if let Some(c) = e.cutoff_condition {
        line += &format!("; cutoff at {}", describe_condition(c));
    }
    line + &format!("; burns {:.3} s unless cut off sooner", e.burn_time_s())
}

/// One line on a stage's fins: limits, reference quantities and the derivatives per
/// degree at zero angle of attack at the table's lowest and highest Mach.
fn describe_fins(f: &lv_core::vehicle::Fins) -> String {
    let t = &f.derivatives;
    let nodes = t.mach_nodes();
    let at = |mach: f64| {
        let [cn, cm, cl] = f.derivatives_per_rad(mach, 0.0).map(|d| d.to_radians());
        format!("Mach {mach}: CN_d {cn:.5}, Cm_d {cm:.5}, Cl_d {cl:.5}")
    };
    format!(
        "pitch, yaw and roll channels to ±{:.1} deg at {:.1} deg/s; S {} m^2, L {} m, moment reference at x {} m; per deg at alpha 0, {}; {}",
        f.max_rad.to_degrees(),
        f.rate_max_rad_s.to_degrees(),
        t.reference_area_m2,
        t.reference_length_m,
        t.moment_reference_body_m.x,
        at(nodes[0]),
        at(nodes[nodes.len() - 1])
    )
}

/// A cutoff condition, for printing.
fn describe_condition(c: lv_core::vehicle::CutoffCondition) -> String {
    use lv_core::vehicle::CutoffCondition;
    match c {
        CutoffCondition::InertialVelocity { mps } => format!("inertial speed {mps} m/s"),
        CutoffCondition::ApogeeAltitude { m } => format!("apogee altitude {:.3} km", m / 1e3),
        CutoffCondition::PerigeeAltitude { m } => {
            format!("perigee altitude {:.3} km", m / 1e3)
        }
        CutoffCondition::OrbitalEnergy { j_kg } => format!("orbital energy {j_kg} J/kg"),
    }
}

/// The top stage's later burns, for printing: `burn 2 at 0 s from apogee, cutoff at
/// perigee altitude 621.000 km; ...`.
fn restarts(m: &Mission) -> String {
    use lv_core::model::RestartRule;
    m.flight
        .restarts
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let mut line = match r.rule {
                RestartRule::AfterCutoff { coast_s } => {
                    format!("burn {} after a {coast_s} s coast", i + 2)
                }
                RestartRule::Apogee { offset_s } => {
                    format!("burn {} at {offset_s} s from apogee", i + 2)
                }
            };
            if let Some(t) = r.cutoff_time_s {
                line += &format!(", for at most {t} s");
            }
            if let Some(c) = r.cutoff_condition {
                line += &format!(", cutoff at {}", describe_condition(c));
            }
            line
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// One line on the wind: its steady part, gust and turbulence.
fn describe_wind(w: &lv_core::environment::WindModel) -> String {
    use lv_core::environment::wind::{GustShape, SteadyWind};
    let mut parts = Vec::new();
    match &w.steady {
        SteadyWind::None => {}
        SteadyWind::Constant(v) => parts.push(format!(
            "constant {:.2} m/s toward the east, {:.2} toward the north, {:.2} up",
            v.y, v.x, -v.z
        )),
        SteadyWind::Profile(p) => {
            let h = p.altitudes_m();
            let (at_m, speed) = p.strongest();
            parts.push(format!(
                "profile of {} rows from {:.1} to {:.1} km, strongest {:.1} m/s at {:.1} km",
                h.len(),
                h[0] / 1e3,
                h[h.len() - 1] / 1e3,
                speed,
                at_m / 1e3
            ));
        }
    }
    if !matches!(w.steady, SteadyWind::None) {
        parts.push(format!("scaled by {}", w.scale));
    }
    if w.rotation_rad != 0.0 {
        parts.push(format!("turned {}°", w.rotation_rad.to_degrees()));
    }
    if let Some(g) = &w.gust {
        let a = g.amplitude_ned_mps;
        parts.push(format!(
            "gust of {:.1} m/s toward {:.1}° from {:.1} km, {} over {} m",
            a.norm(),
            lv_core::frames::heading_rad(&a).to_degrees(),
            g.base_altitude_m / 1e3,
            match g.shape {
                GustShape::Ramp => "rising",
                GustShape::Pulse => "rising and falling",
            },
            g.length_m
        ));
    }
    if let Some(t) = &w.turbulence {
        let s = &t.spec;
        parts.push(format!(
            "Dryden turbulence sigma {} m/s, L {} m, {:.1} to {:.1} km, seed {}",
            s.sigma_mps,
            s.scale_length_m,
            s.altitude_min_m / 1e3,
            s.altitude_max_m / 1e3,
            s.seed
        ));
    }
    parts.join("; ")
}

/// The ideal Δv by phase: stage 1's burn cut at each booster group's events, then one
/// phase per upper stage (its times from its own ignition).
fn write_phase_budget(out: &mut impl Write, m: &Mission, carried: usize) -> Result<()> {
    let v = &m.vehicle;
    let t1_s = m
        .flight
        .ignition
        .first()
        .and_then(|r| r.clock_time_s())
        .unwrap_or(0.0);
    let phases = v.phase_budget(carried, t1_s);
    writeln!(out)?;
    writeln!(
        out,
        "phase burning                                            from_s     to_s     m0_kg      mf_kg  dv_ideal_mps"
    )?;
    for (i, p) in phases.iter().enumerate() {
        let mut burning: Vec<String> = Vec::new();
        if p.stage_burning {
            burning.push(format!("stage {}", p.stage));
        }
        burning.extend(
            p.boosters_burning
                .iter()
                .map(|&g| format!("{} x {}", v.boosters[g].count, v.boosters[g].name)),
        );
        // An upper stage's times count from its ignition: "+0.0".
        let time = |t: f64| {
            if p.stage.index() == 0 {
                format!("{t:.1}")
            } else {
                format!("+{t:.1}")
            }
        };
        writeln!(
            out,
            "{:<5} {:<48} {:>8} {:>8} {:>9.1} {:>10.1} {:>13.1}",
            i + 1,
            burning.join(" + "),
            time(p.start_s),
            time(p.end_s),
            p.initial_mass_kg,
            p.final_mass_kg,
            p.ideal_delta_v_mps
        )?;
    }
    let total: f64 = phases.iter().map(|p| p.ideal_delta_v_mps).sum();
    writeln!(
        out,
        "total ideal dv by phase {total:.1} m/s (stage 1's phases on the mission clock, an upper stage's from its ignition (+); each burn as planned, a cutoff on a condition not counted)"
    )?;
    Ok(())
}

/// A closed-loop law's target and cycle, for printing.
fn closed_loop_summary(law: &lv_core::closed_loop::ClosedLoopLaw) -> String {
    use lv_core::closed_loop::TargetPlane;
    let t = &law.target;
    let plane = match t.plane {
        TargetPlane::Inclination { inclination_rad } => {
            format!("inclination {:.4} deg", inclination_rad.to_degrees())
        }
        TargetPlane::Launch => "the launch plane".to_string(),
        TargetPlane::Fixed { normal_eci } => {
            let n = normal_eci;
            format!(
                "inclination {:.4} deg, node {:.4} deg",
                n.z.clamp(-1.0, 1.0).acos().to_degrees(),
                n.x.atan2(-n.y).to_degrees().rem_euclid(360.0)
            )
        }
    };
    format!(
        "closed_loop to {:.3} km, {:.3} m/s, flight path {:.3} deg, {plane} (every {} s, held for the last {} s)",
        t.altitude_m / 1e3,
        t.speed_mps,
        t.flight_path_rad.to_degrees(),
        law.cycle_s,
        law.hold_s
    )
}

/// The steering phases, for printing: `phase 1 at 24 s: gravity_turn; phase 2 0 s after
/// stage 3 ignition: pitch_program (times from the phase start); …`.
fn steering_phases(m: &Mission) -> String {
    use lv_core::mission::{PhaseStart, SteeringLaw};
    m.flight
        .steering
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let law = match (&p.law, p.start) {
                (SteeringLaw::GravityTurn, _) => "gravity_turn",
                (SteeringLaw::InertialHold, _) => "inertial_hold",
                (SteeringLaw::LocalHorizontal { .. }, _) => "local_horizontal",
                (SteeringLaw::PitchProgram { .. }, PhaseStart::Clock { .. }) => "pitch_program",
                (SteeringLaw::PitchProgram { .. }, _) => {
                    "pitch_program (times from the phase start)"
                }
                (SteeringLaw::InertialProgram { .. }, PhaseStart::Clock { .. }) => {
                    "inertial_program"
                }
                (SteeringLaw::InertialProgram { .. }, _) => {
                    "inertial_program (times from the phase start)"
                }
                (SteeringLaw::BilinearTangent { .. }, _) => "bilinear_tangent",
                (SteeringLaw::ClosedLoop(law), _) => {
                    return format!("phase {} {}: {}", i + 1, p.start, closed_loop_summary(law))
                }
            };
            format!("phase {} {}: {law}", i + 1, p.start)
        })
        .collect::<Vec<_>>()
        .join("; ")
}
