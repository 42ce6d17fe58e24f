//! Results files: writing them so that they appear only when whole, and reading a finished
//! one back by column name (for summaries, plots and reports). The rows and records
//! themselves (trajectory CSV, summary JSON) are `lv_sens::flight_output`'s, shared with
//! Python.

pub mod gis;
pub mod impact_dispersion;
pub mod mc_summary;

use anyhow::{Context, Result};
pub use lv_sens::flight_output::{summary_json, write_impacts, write_trajectory};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `path` whole or not at all ([`lv_sens::mission_file::write_atomically`]), with
/// the path in the error.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    lv_sens::mission_file::write_atomically(path, write)
        .with_context(|| format!("writing {}", path.display()))
}

/// A results JSON file (`summary.json`, `mc_summary.json`) read back as its type.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("reading {}", path.display()))
}

/// A finished study file read back by column name: the summaries are computed from the
/// file itself, whether or not the run was resumed.
pub struct StudyTable {
    path: PathBuf,
    headers: Vec<String>,
    rows: Vec<csv::StringRecord>,
}

impl StudyTable {
    /// Reads `path` whole.
    pub fn read(path: &Path) -> Result<Self> {
        let context = || format!("reading {}", path.display());
        let mut reader = csv::Reader::from_path(path).with_context(context)?;
        let headers = reader
            .headers()
            .with_context(context)?
            .iter()
            .map(str::to_string)
            .collect();
        let rows = reader
            .records()
            .collect::<Result<Vec<_>, _>>()
            .with_context(context)?;
        Ok(Self {
            path: path.to_path_buf(),
            headers,
            rows,
        })
    }

    /// The column names.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// The column's text, row by row.
    pub fn texts(&self, name: &str) -> Result<Vec<&str>> {
        let i = self
            .headers
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("{}: no column {name}", self.path.display()))?;
        Ok(self
            .rows
            .iter()
            .map(|r| r.get(i).unwrap_or_default())
            .collect())
    }

    /// The column's numbers, row by row (`None` where empty or not a number).
    pub fn numbers(&self, name: &str) -> Result<Vec<Option<f64>>> {
        Ok(self.texts(name)?.iter().map(|v| v.parse().ok()).collect())
    }

    /// The column's `true`/`false` flags, row by row.
    pub fn flags(&self, name: &str) -> Result<Vec<bool>> {
        Ok(self.texts(name)?.iter().map(|v| *v == "true").collect())
    }
}
