//! Writing results: files that appear only when whole. The rows and records themselves
//! (trajectory CSV, summary JSON) are `lv_sens::flight_output`'s, shared with Python.

use anyhow::{Context, Result};
pub use lv_sens::flight_output::{summary_json, trajectory_line, TRAJECTORY_COLUMNS};
use std::io::Write;
use std::path::Path;

/// Writes `path` through a temporary file in the same folder, renamed when complete, so that
/// an interrupted run never leaves a truncated file behind.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().context("output path has no file name")?;
    let tmp = dir.join(format!(".{}.partial", name.to_string_lossy()));
    let result = (|| -> std::io::Result<()> {
        let mut file = std::io::BufWriter::new(std::fs::File::create(&tmp)?);
        write(&mut file)?;
        file.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("writing {}", path.display()))
}
