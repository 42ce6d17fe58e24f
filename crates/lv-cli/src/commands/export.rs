//! `lvs export DIR`: the folder's track, impact points and dispersion ellipses as GIS files,
//! `DIR/lvs.geojson` and `DIR/lvs.kml` ([`crate::output::gis`]).

use crate::output::{gis, write_atomically};
use crate::BadInput;
use anyhow::Result;
use std::io::Write;
use std::path::Path;

pub fn run(dir: &Path) -> Result<()> {
    let gis::Layers { mission, layers } = gis::layers(dir)?;
    if layers.is_empty() {
        return Err(BadInput(format!(
            "{}: nothing to export (no trajectory.csv, summary.json, or mc.csv with impact columns)",
            dir.display()
        ))
        .into());
    }
    let geojson_path = dir.join("lvs.geojson");
    let collection = gis::geojson(&layers);
    write_atomically(&geojson_path, |w| {
        serde_json::to_writer(&mut *w, &collection)?;
        writeln!(w)
    })?;
    let kml_path = dir.join("lvs.kml");
    let text = gis::kml_text(&gis::kml(&layers, &format!("lvs: {mission}")))?;
    write_atomically(&kml_path, |w| w.write_all(text.as_bytes()))?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{} layers", layers.len())?;
    writeln!(out, "wrote {}", geojson_path.display())?;
    writeln!(out, "wrote {}", kml_path.display())?;
    Ok(())
}
