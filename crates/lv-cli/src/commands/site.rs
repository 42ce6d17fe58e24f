//! `lvs site`: the Earth models at the launch site.

use anyhow::Result;
use std::io::{self, Write};
use std::path::Path;

pub fn run(path: Option<&Path>) -> Result<()> {
    let m = super::load_document(path)?.build()?;
    let source = super::source_label(path);
    let site = &m.launch_site;
    let r_ecef = m.shape.geodetic_to_ecef(site);
    let c_ned_ecef = m.shape.dcm_ned_from_ecef(site.lat_rad, site.lon_rad);
    let g_ecef = m
        .gravity
        .acceleration_ecef(&r_ecef, &c_ned_ecef.row(2).transpose())?;
    let g_ned = c_ned_ecef * g_ecef;
    let air = m.atmosphere.state_at(site.alt_m)?;
    let mut out = io::stdout().lock();
    writeln!(out, "mission        {}  ({source})", m.name)?;
    writeln!(
        out,
        "launch site    lat {:.6} deg, lon {:.6} deg, alt {:.1} m ({})",
        site.lat_rad.to_degrees(),
        site.lon_rad.to_degrees(),
        site.alt_m,
        m.shape
    )?;
    writeln!(
        out,
        "r_ecef_m       [{:.3}, {:.3}, {:.3}]",
        r_ecef.x, r_ecef.y, r_ecef.z
    )?;
    writeln!(
        out,
        "earth rotation angle at epoch {:.9} rad",
        m.earth_rotation.angle_at_epoch_rad
    )?;
    writeln!(out, "gravity        {}", m.gravity)?;
    writeln!(
        out,
        "g_ned_m_s2     [{:.6e}, {:.6e}, {:.6}]  |g| = {:.6} m/s^2",
        g_ned.x,
        g_ned.y,
        g_ned.z,
        g_ned.norm()
    )?;
    writeln!(out, "atmosphere     {}", m.atmosphere)?;
    writeln!(
        out,
        "air at pad     T = {:.3} K, p = {:.2} Pa, rho = {:.5} kg/m^3, a = {:.3} m/s",
        air.temperature_k, air.pressure_pa, air.density_kg_m3, air.speed_of_sound_m_s
    )?;
    writeln!(
        out,
        "note           `lvs run` flies the mission; `lvs check` prints the vehicle"
    )?;
    Ok(())
}
