//! `lvs params`: the named parameters of a mission.

use anyhow::Result;
use lv_core::params::{field_unit, Parameter};
use std::io::{self, Write};
use std::path::Path;

pub fn run(path: Option<&Path>) -> Result<()> {
    let doc = super::load_document(path)?;
    let mission = doc.build()?;
    let mut out = io::stdout().lock();
    writeln!(
        out,
        "{:<16} {:<36} {:>10} {:<5} {:>16} {:>6}  meaning",
        "name", "field (key path)", "nominal", "unit", "default range", "points"
    )?;
    for range in &mission.sensitivity {
        let p = Parameter::Named(range.param);
        let key = p.key_path(&doc.value)?;
        let nominal = p.nominal(&doc.value)?;
        writeln!(
            out,
            "{:<16} {:<36} {:>10} {:<5} {:>16} {:>6}  {}",
            range.param.name(),
            key.to_string(),
            nominal,
            field_unit(&key.to_string()),
            format!("{} .. {} {}", range.from, range.to, range.param.unit()),
            range.steps,
            range.param.description()
        )?;
    }
    writeln!(
        out,
        "\nAny numeric field can also be swept by its key path (change added in the field's own unit), e.g. vehicle.stage[2].motor.burn_time_s; indices are zero-based."
    )?;
    Ok(())
}
