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
/// put in place when complete ([`put_in_place`]), so that an interrupted or failed write
/// never leaves a truncated file behind. The one way lvs writes a whole file (the CLI's
/// outputs, tuned missions, tables). The file is not forced to the disk (no fsync, which cost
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
        put_in_place(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Puts the complete file `tmp` at `path`, atomically: a reader of `path` sees the old file
/// whole or the new one whole, never neither. Over an existing file this exchanges the two
/// (Linux's `renameat2(RENAME_EXCHANGE)`) and deletes the old one from `tmp`, rather than
/// renaming over it: ext4 starts writing a file renamed over another to the disk at once
/// (its `auto_da_alloc` heuristic), which took 0.3-0.8 ms for a 640 kB trajectory, a tenth
/// of a short run's wall time; the exchange took 0.05 ms with the deletion. (Deleting the
/// old file on a thread of its own was tried and measured slower: the thread's start cost
/// more than the deletion.) Where there is no old file, or the file system cannot
/// exchange, a plain rename.
fn put_in_place(tmp: &Path, path: &Path) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    if exchange(tmp, path).is_ok() {
        // `tmp` now holds the old file.
        return std::fs::remove_file(tmp);
    }
    std::fs::rename(tmp, path)
}

/// Swaps the files at `a` and `b` atomically; an error if either is missing or the file
/// system cannot.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let text = |p: &Path| {
        CString::new(p.as_os_str().as_bytes())
            .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))
    };
    let (a, b) = (text(a)?, text(b)?);
    // SAFETY: both are NUL-terminated paths that outlive the call; renameat2 reads them only.
    let status = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if status == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder of its own under the system's temporary folder.
    fn fresh_folder(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lvs-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_new_file_and_a_file_over_an_old_one_leave_only_the_new_content() {
        let dir = fresh_folder("atomic-over");
        let path = dir.join("trajectory.csv");
        write_atomically(&path, |w| w.write_all(b"old\n")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"old\n");
        let long = "1,2,3\n".repeat(50_000);
        write_atomically(&path, |w| w.write_all(long.as_bytes())).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), long);
        write_atomically(&path, |w| w.write_all(b"short\n")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"short\n");
        assert_eq!(names_in(&dir), ["trajectory.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_whole_and_leaves_no_partial_file() {
        let dir = fresh_folder("atomic-failed");
        let path = dir.join("summary.json");
        write_atomically(&path, |w| w.write_all(b"{\"kept\": true}\n")).unwrap();
        let failed = write_atomically(&path, |w| {
            w.write_all(b"{\"half")?;
            Err(std::io::Error::other("the writer failed"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"{\"kept\": true}\n");
        assert_eq!(names_in(&dir), ["summary.json"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
