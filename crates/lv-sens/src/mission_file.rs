//! Writing a mission where it will fly: its table paths made valid from the folder it is
//! written to ([`MissionDocument::relocated`]), and the tables that exist only inside lvs
//! (the embedded mission's) written beside it. Shared by `lvs target --out` and Python's
//! `Mission.to_toml(path)`.

use lv_core::mission::MissionDocument;
use lv_core::MissionError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a mission could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteMissionError {
    /// The document could not be relocated or written as text.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// A table the mission names already exists there with other content.
    #[error("{0} exists with other content; the mission written beside it names it")]
    Conflict(PathBuf),
    /// A file could not be written.
    #[error("cannot write {0}: {1}")]
    Io(PathBuf, std::io::Error),
}

/// The folder a file at `path` is in (`.` for a bare file name).
pub fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The buffer between a writer and its file, bytes: a trajectory of 1000 rows (640 kB) in
/// ten system calls rather than eighty.
const WRITE_BUFFER_BYTES: usize = 64 * 1024;

/// Writes `path` through a hidden temporary file in the same folder (`.NAME.partial`),
/// renamed when complete, so that an interrupted or failed write never leaves a truncated
/// file behind. The one way lvs writes a whole file (the CLI's outputs, tuned missions,
/// tables). The file is not forced to the disk before the rename (no fsync, which cost
/// 2-3 ms a file on this project's machines, a quarter of a short run's wall time): a crash
/// of the machine itself, not of lvs, can lose an output just written, which a rerun
/// makes again.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path.file_name().ok_or_else(|| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path has no file name",
        )
    })?;
    let tmp = dir.join(format!(".{}.partial", name.to_string_lossy()));
    let result = (|| -> std::io::Result<()> {
        let mut file =
            std::io::BufWriter::with_capacity(WRITE_BUFFER_BYTES, std::fs::File::create(&tmp)?);
        write(&mut file)?;
        file.into_inner().map_err(|e| e.into_error())?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `doc` prepared to be written as the file `path`: the folder is created, the document
/// relocated there, and the tables it needs beside it written (a table already there with
/// the same content is left alone). Returns the relocated document and the tables written.
pub fn prepare(
    doc: &MissionDocument,
    path: &Path,
) -> Result<(MissionDocument, Vec<PathBuf>), WriteMissionError> {
    let dir = folder_of(path);
    std::fs::create_dir_all(&dir).map_err(|e| WriteMissionError::Io(dir.clone(), e))?;
    let (moved, tables) = doc.relocated(&dir)?;
    let mut written = Vec::new();
    for (file, text) in tables {
        match std::fs::read_to_string(&file) {
            Ok(existing) if existing == *text => continue,
            Ok(_) => return Err(WriteMissionError::Conflict(file)),
            Err(_) => {
                if let Some(parent) = file.parent() {
                    std::fs::create_dir_all(parent)
                        .map_err(|e| WriteMissionError::Io(parent.to_path_buf(), e))?;
                }
                write_atomically(&file, |w| w.write_all(text.as_bytes()))
                    .map_err(|e| WriteMissionError::Io(file.clone(), e))?;
                written.push(file);
            }
        }
    }
    Ok((moved, written))
}
