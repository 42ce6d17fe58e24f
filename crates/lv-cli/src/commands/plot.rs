//! `lvs plot DIR` (and `--plot` on `run`, `sweep`, `mc`): the figures of what DIR holds;
//! `lvs report DIR`: one offline HTML page with the run's tables and those figures inline.

use crate::output::mc_summary::McSummary;
use crate::output::{read_json, write_atomically};
use crate::plot;
use crate::BadInput;
use anyhow::{Context, Result};
use lv_core::dynamics::Dof;
use lv_core::mission::Target;
use lv_sens::flight_output::FlightSummary;
use lv_sens::record::InsertionRecord;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What a results folder holds.
struct Contents {
    flight: bool,
    sweep: bool,
    mc: bool,
}

impl Contents {
    fn of(dir: &Path) -> Self {
        Self {
            flight: dir.join("trajectory.csv").is_file() && dir.join("summary.json").is_file(),
            sweep: dir.join("sweep.csv").is_file(),
            mc: dir.join("mc.csv").is_file(),
        }
    }
}

/// The target of `mission` (the embedded one when `None`), for the accuracy limits.
fn target_of(mission: Option<&Path>) -> Result<Option<Target>> {
    Ok(super::load_document(mission)?.build()?.target)
}

/// Draws every figure `dir` has data for; returns the files written.
pub fn figures(dir: &Path, target: Option<&Target>) -> Result<Vec<PathBuf>> {
    let c = Contents::of(dir);
    if !(c.flight || c.sweep || c.mc) {
        return Err(BadInput(format!(
            "{}: no trajectory.csv with summary.json, sweep.csv or mc.csv to plot",
            dir.display()
        ))
        .into());
    }
    let mut written = Vec::new();
    if c.flight {
        written.extend(plot::flight::write_all(dir)?);
    }
    if c.sweep {
        written.extend(plot::study::write_sweep(dir, target)?);
    }
    if c.mc {
        written.extend(plot::study::write_mc(dir, target)?);
    }
    Ok(written)
}

/// Prints the files written.
fn report_written(files: &[PathBuf]) -> Result<()> {
    let mut out = std::io::stdout().lock();
    for f in files {
        writeln!(out, "wrote {}", f.display())?;
    }
    Ok(())
}

/// `lvs plot DIR [MISSION]`.
pub fn run(dir: &Path, mission: Option<&Path>) -> Result<()> {
    let target = target_of(mission)?;
    report_written(&figures(dir, target.as_ref())?)
}

/// `--plot` after a command wrote its files into `dir`.
pub fn after(dir: &Path, target: Option<&Target>) -> Result<()> {
    report_written(&figures(dir, target)?)
}

/// Text made safe for HTML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A figure's SVG for inlining (the XML declaration, if any, dropped).
fn inline_svg(dir: &Path, stem: &str) -> Result<String> {
    let path = dir.join(format!("{stem}.svg"));
    let svg =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let start = svg.find("<svg").unwrap_or(0);
    Ok(format!(
        "<figure>{}<figcaption>{stem}.svg (also {stem}.png)</figcaption></figure>\n",
        &svg[start..]
    ))
}

/// A table of (name, value) rows.
fn table(rows: &[(String, String)]) -> String {
    let mut h = String::from("<table>\n");
    for (k, v) in rows {
        h += &format!("<tr><th>{}</th><td>{}</td></tr>\n", escape(k), escape(v));
    }
    h + "</table>\n"
}

/// "mean, perigee / apogee" altitudes above the equatorial radius, m → km.
fn orbit_altitudes_km(mean_alt_m: f64, perigee_alt_m: f64, apogee_alt_m: f64) -> String {
    let km = |v: f64| number(v / 1e3, 3);
    format!(
        "{}, {} / {}",
        km(mean_alt_m),
        km(perigee_alt_m),
        km(apogee_alt_m)
    )
}

/// A number for a table, `-` when there is none (not finite).
fn number(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "-".to_string()
    }
}

/// [`number`] of a value that may be missing.
fn maybe_number(v: Option<f64>, digits: usize) -> String {
    number(v.unwrap_or(f64::NAN), digits)
}

fn flight_section(dir: &Path) -> Result<String> {
    let s: FlightSummary = read_json(&dir.join("summary.json"))?;
    let i = s.insertion.as_ref();
    let at = |f: fn(&InsertionRecord) -> f64, digits: usize| maybe_number(i.map(f), digits);
    let mut rows = vec![
        ("mission".to_string(), s.mission.clone()),
        ("model".into(), s.dof.to_string()),
        ("status".into(), s.status.to_string()),
        ("insertion time (s)".into(), at(|i| i.t_insertion_s, 2)),
        (
            "geodetic altitude at insertion (km)".into(),
            at(|i| i.alt_geodetic_m / 1e3, 3),
        ),
        (
            "inertial velocity (m/s)".into(),
            at(|i| i.v_inertial_mps, 2),
        ),
        (
            "inertial flight-path angle (deg)".into(),
            at(|i| i.gamma_inertial_deg, 4),
        ),
        ("eccentricity".into(), at(|i| i.ecc, 6)),
        ("inclination (deg)".into(), at(|i| i.inclination_deg, 4)),
        (
            "orbit: mean, perigee / apogee altitude above the equatorial radius (km)".into(),
            match i {
                Some(i) => orbit_altitudes_km(i.mean_alt_m, i.perigee_alt_m, i.apogee_alt_m),
                None => "-, - / -".into(),
            },
        ),
        (
            "max dynamic pressure (kPa) at (s)".into(),
            format!(
                "{} at {}",
                number(s.max_qbar_pa / 1e3, 1),
                number(s.max_qbar_t_s, 1)
            ),
        ),
        (
            "max axial acceleration (g0) at (s)".into(),
            format!(
                "{} at {}",
                number(s.max_axial_accel_g, 2),
                number(s.max_axial_accel_t_s, 1)
            ),
        ),
        (
            "max q·alpha (kPa·deg) at (s)".into(),
            format!(
                "{} at {}",
                number(s.max_qalpha_pa_deg / 1e3, 1),
                number(s.max_qalpha_t_s, 1)
            ),
        ),
    ];
    if let Some(t) = &s.target {
        rows.push((
            "target: mean, perigee / apogee altitude (km)".into(),
            orbit_altitudes_km(t.mean_alt_m, t.perigee_alt_m, t.apogee_alt_m),
        ));
        rows.push((
            "miss: perigee, apogee altitude (m), inclination (deg)".into(),
            format!(
                "{}, {}, {}",
                number(t.d_perigee_alt_m, 1),
                number(t.d_apogee_alt_m, 1),
                number(t.d_incl_deg, 4)
            ),
        ));
        rows.push((
            "within the accuracy limits".into(),
            t.within_limits.to_string(),
        ));
    }
    let mut h = String::from("<h2>Flight</h2>\n");
    h += &table(&rows);
    h += "<h3>Events</h3>\n<table>\n<tr><th>t (s)</th><th>event</th><th>altitude (km)</th><th>inertial velocity (m/s)</th></tr>\n";
    for e in &s.events {
        h += &format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            number(e.t_s, 2),
            escape(&e.name),
            number(e.alt_geodetic_m / 1e3, 2),
            number(e.v_inertial_mps, 1)
        );
    }
    h += "</table>\n";
    let mut stems = vec!["altitude", "velocity", "flight_path_angle", "loads"];
    // Drawn from the wind and load columns, which older trajectory files lack.
    if dir.join("aero_loads.svg").exists() {
        stems.push("aero_loads");
    }
    if s.dof == Dof::Six {
        stems.push("attitude");
    }
    stems.push("ground_track");
    for stem in stems {
        h += &inline_svg(dir, stem)?;
    }
    Ok(h)
}

fn sweep_section(dir: &Path) -> Result<String> {
    let curves = plot::study::sweep_curves(&dir.join("sweep.csv"))?;
    let mut h = String::from("<h2>One-at-a-time sweep</h2>\n<table>\n<tr><th>parameter</th><th>cases with insertion</th><th>change range</th><th>Δ altitude range (km)</th></tr>\n");
    for c in &curves {
        let (lo, hi) = c.altitude_range();
        let (x0, x1) = (
            c.points.first().map_or(f64::NAN, |p| p.0),
            c.points.last().map_or(f64::NAN, |p| p.0),
        );
        h += &format!(
            "<tr><td>{}</td><td>{}</td><td>{x0} … {x1} {}</td><td>{lo:.2} … {hi:.2}</td></tr>\n",
            escape(&c.param),
            c.points.len(),
            escape(&c.unit)
        );
    }
    h += "</table>\n";
    h += &inline_svg(dir, "sweep_altitude")?;
    h += &inline_svg(dir, "sweep_tornado")?;
    Ok(h)
}

fn mc_section(dir: &Path) -> Result<String> {
    let mut h = String::from("<h2>Monte Carlo</h2>\n");
    let path = dir.join("mc_summary.json");
    if path.is_file() {
        let s: McSummary = read_json(&path)?;
        h += "<table>\n<tr><th>quantity</th><th>mean</th><th>std</th><th>p01</th><th>p99</th></tr>\n";
        for (name, v) in &s.insertion {
            h += &format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                escape(name),
                maybe_number(v.mean, 4),
                maybe_number(v.std, 4),
                maybe_number(v.p01, 4),
                maybe_number(v.p99, 4)
            );
        }
        h += "</table>\n";
    }
    h += &inline_svg(dir, "mc_histograms")?;
    h += &inline_svg(dir, "mc_perigee_apogee")?;
    if dir.join("mc_impacts.svg").is_file() {
        h += &impacts_table(dir)?;
        h += &inline_svg(dir, "mc_impacts")?;
    }
    Ok(h)
}

/// The impact dispersions of `mc_summary.json` as a table.
fn impacts_table(dir: &Path) -> Result<String> {
    let path = dir.join("mc_summary.json");
    if !path.is_file() {
        return Ok(String::new());
    }
    let s: McSummary = read_json(&path)?;
    let mut h = String::from(
        "<h3>Impact dispersions</h3>\n<table>\n<tr><th>body</th><th>impacts</th>\
         <th>mean latitude (deg)</th><th>mean longitude (deg)</th>\
         <th>3σ semi-axes (km)</th><th>97 % region semi-axes (km)</th>\
         <th>major axis azimuth (deg)</th></tr>\n",
    );
    for (body, d) in &s.impacts {
        let axes = |name: &str| {
            d.ellipses.get(name).map_or("-".to_string(), |e| {
                format!("{:.2} × {:.2}", e.semi_major_m / 1e3, e.semi_minor_m / 1e3)
            })
        };
        let mean = |k: usize| {
            d.mean_lat_lon_deg
                .map_or("-".into(), |p| format!("{:.4}", p[k]))
        };
        h += &format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(body),
            d.impacts,
            mean(0),
            mean(1),
            axes("sigma_3"),
            axes("containment_97"),
            d.ellipses
                .get("sigma_3")
                .map_or("-".into(), |e| format!("{:.1}", e.major_azimuth_deg)),
        );
    }
    h += "</table>\n";
    Ok(h)
}

/// `lvs report DIR [MISSION]`: draws the figures and writes `DIR/report.html`.
pub fn report(dir: &Path, mission: Option<&Path>) -> Result<()> {
    let target = target_of(mission)?;
    let written = figures(dir, target.as_ref())?;
    let c = Contents::of(dir);
    let mut body = String::new();
    if c.flight {
        body += &flight_section(dir)?;
    }
    if c.sweep {
        body += &sweep_section(dir)?;
    }
    if c.mc {
        body += &mc_section(dir)?;
    }
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\" />\n\
         <title>lvs report: {title}</title>\n<style>\n\
         body {{ font-family: sans-serif; max-width: 1400px; margin: 2em auto; color: #111; }}\n\
         table {{ border-collapse: collapse; margin: 1em 0; }}\n\
         th, td {{ border: 1px solid #999; padding: 0.2em 0.6em; text-align: left; }}\n\
         figure {{ margin: 1.5em 0; overflow-x: auto; }} svg {{ display: block; }}\n\
         </style>\n</head>\n<body>\n<h1>lvs report: {title}</h1>\n\
         <p>Written by lvs {version} from the files in this folder; the figures are also \
         there as SVG and PNG.</p>\n{body}</body>\n</html>\n",
        title = escape(&dir.display().to_string()),
        version = env!("CARGO_PKG_VERSION"),
    );
    let path = dir.join("report.html");
    write_atomically(&path, |w| w.write_all(page.as_bytes()))?;
    report_written(&written)?;
    writeln!(std::io::stdout().lock(), "wrote {}", path.display())?;
    Ok(())
}
