//! `lvs plot DIR` (and `--plot` on `run`, `sweep`, `mc`): the figures of what DIR holds;
//! `lvs report DIR`: one offline HTML page with the run's tables and those figures inline.

use crate::output::write_atomically;
use crate::plot;
use crate::BadInput;
use anyhow::{Context, Result};
use lv_core::mission::Target;
use serde_json::Value;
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

/// "mean, perigee / apogee" of a record with `mean_alt_m`, `perigee_alt_m` and
/// `apogee_alt_m` (an insertion or a target), km.
fn orbit_altitudes_km(record: &Value) -> String {
    let km = |key: &str| number(&(record[key].as_f64().map(|v| v / 1e3).into()), 3);
    format!(
        "{}, {} / {}",
        km("mean_alt_m"),
        km("perigee_alt_m"),
        km("apogee_alt_m")
    )
}

/// A number for a table, `-` when missing.
fn number(v: &Value, digits: usize) -> String {
    v.as_f64()
        .map_or("-".to_string(), |x| format!("{x:.digits$}"))
}

fn flight_section(dir: &Path) -> Result<String> {
    let path = dir.join("summary.json");
    let s: Value = serde_json::from_str(
        &std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?,
    )
    .with_context(|| format!("reading {}", path.display()))?;
    let i = &s["insertion"];
    let t = &s["target"];
    let mut rows = vec![
        (
            "mission".to_string(),
            s["mission"].as_str().unwrap_or("").to_string(),
        ),
        ("model".into(), s["dof"].as_str().unwrap_or("").to_string()),
        (
            "status".into(),
            s["status"].as_str().unwrap_or("").to_string(),
        ),
        ("insertion time (s)".into(), number(&i["t_s"], 2)),
        (
            "geodetic altitude at insertion (km)".into(),
            number(&(i["alt_geodetic_m"].as_f64().map(|v| v / 1e3).into()), 3),
        ),
        (
            "inertial velocity (m/s)".into(),
            number(&i["v_inertial_mps"], 2),
        ),
        (
            "inertial flight-path angle (deg)".into(),
            number(&i["gamma_inertial_deg"], 4),
        ),
        ("eccentricity".into(), number(&i["eccentricity"], 6)),
        ("inclination (deg)".into(), number(&i["inclination_deg"], 4)),
        (
            "orbit: mean, perigee / apogee altitude above the equatorial radius (km)".into(),
            orbit_altitudes_km(i),
        ),
        (
            "max dynamic pressure (kPa) at (s)".into(),
            format!(
                "{} at {}",
                number(&(s["max_qbar_pa"].as_f64().map(|v| v / 1e3).into()), 1),
                number(&s["max_qbar_t_s"], 1)
            ),
        ),
        (
            "max axial acceleration (g0) at (s)".into(),
            format!(
                "{} at {}",
                number(&s["max_axial_accel_g"], 2),
                number(&s["max_axial_accel_t_s"], 1)
            ),
        ),
    ];
    if !t.is_null() {
        rows.push((
            "target: mean, perigee / apogee altitude (km)".into(),
            orbit_altitudes_km(t),
        ));
        rows.push((
            "miss: perigee, apogee altitude (m), inclination (deg)".into(),
            format!(
                "{}, {}, {}",
                number(&t["d_perigee_alt_m"], 1),
                number(&t["d_apogee_alt_m"], 1),
                number(&t["d_incl_deg"], 4)
            ),
        ));
        rows.push((
            "within the accuracy limits".into(),
            t["within_limits"].to_string(),
        ));
    }
    let mut h = String::from("<h2>Flight</h2>\n");
    h += &table(&rows);
    h += "<h3>Events</h3>\n<table>\n<tr><th>t (s)</th><th>event</th><th>altitude (km)</th><th>inertial velocity (m/s)</th></tr>\n";
    for e in s["events"].as_array().into_iter().flatten() {
        h += &format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            number(&e["t_s"], 2),
            escape(e["name"].as_str().unwrap_or("")),
            number(&(e["alt_geodetic_m"].as_f64().map(|v| v / 1e3).into()), 2),
            number(&e["v_inertial_mps"], 1)
        );
    }
    h += "</table>\n";
    let mut stems = vec!["altitude", "velocity", "flight_path_angle", "loads"];
    if s["dof"] == "6dof" {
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
    if let Ok(text) = std::fs::read_to_string(&path) {
        let s: Value =
            serde_json::from_str(&text).with_context(|| format!("reading {}", path.display()))?;
        h += "<table>\n<tr><th>quantity</th><th>mean</th><th>std</th><th>p01</th><th>p99</th></tr>\n";
        if let Some(q) = s["insertion"].as_object() {
            for (name, v) in q {
                h += &format!(
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                    escape(name),
                    number(&v["mean"], 4),
                    number(&v["std"], 4),
                    number(&v["p01"], 4),
                    number(&v["p99"], 4)
                );
            }
        }
        h += "</table>\n";
    }
    h += &inline_svg(dir, "mc_histograms")?;
    h += &inline_svg(dir, "mc_perigee_apogee")?;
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
