//! Helpers for the CLI tests (included with `mod common;`).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The committed missions folder.
pub fn missions_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../missions")
        .canonicalize()
        .unwrap()
}

/// A committed mission's path (relative to the missions folder), as an argument.
pub fn mission_arg(file: &str) -> String {
    missions_dir().join(file).to_str().unwrap().to_string()
}

/// The standard output of a run that must have succeeded (both streams shown if not).
pub fn stdout_of(o: &Output) -> String {
    assert!(
        o.status.success(),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The committed Minotaur-I mission's path, as an argument.
pub fn minotaur_mission() -> String {
    missions_dir()
        .join("minotaur1_sso.toml")
        .to_str()
        .unwrap()
        .to_string()
}

/// The Minotaur-I mission text with its table paths made absolute, so that a mutated copy
/// written anywhere still finds them.
pub fn default_text() -> String {
    let text = std::fs::read_to_string(missions_dir().join("minotaur1_sso.toml")).unwrap();
    text.replace(
        "\"minotaur1/",
        &format!("\"{}/minotaur1/", missions_dir().display()),
    )
}

/// A fresh, empty temporary directory for one test, removed with everything in it when the
/// test is done with it (so that repeated test runs leave nothing behind).
pub struct ScratchDir(PathBuf);

impl std::ops::Deref for ScratchDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for ScratchDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A fresh, empty temporary directory for one test (see [`ScratchDir`]).
pub fn temp_dir(name: &str) -> ScratchDir {
    let dir = std::env::temp_dir().join(format!("lvs-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    ScratchDir(dir)
}

/// Runs `lvs` with `args` in working directory `cwd`.
pub fn lvs_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lvs"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run lvs")
}

/// Runs `lvs` with `args` in the system temporary directory.
pub fn lvs(args: &[&str]) -> Output {
    lvs_in(&std::env::temp_dir(), args)
}
