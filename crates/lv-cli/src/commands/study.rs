//! Running a study (sweep or Monte Carlo) into one CSV file: rows streamed and flushed as
//! cases finish, into `NAME.partial` until the last case, then renamed to `NAME`; `--resume`
//! continues from the partial file; a progress bar on a terminal; optional trajectories.
//!
//! A hidden stamp `.NAME.study` beside the output holds a fingerprint of the study (lvs
//! version, mission document, cases, model), so that `--resume` never appends the rows of
//! one study to the file of another.

use crate::output::{write_atomically, write_trajectory};
use crate::BadInput;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use lv_core::dynamics::Dof;
use lv_core::mission::MissionDocument;
use lv_sens::monte_carlo::fnv1a64;
use lv_sens::problem::{Overrides, TargetingProblem};
use lv_sens::record::{CaseRecord, InsertionRecord};
use lv_sens::{
    run_cases_against_nominal, Case, CaseRunner, CaseSource, ExecutorOptions, FlightHook, Hooks,
    OpenLoop,
};
use serde::Serialize;
use std::fs::OpenOptions;
use std::io::{self, IsTerminal};
use std::path::{Path, PathBuf};

/// The flags `lvs sweep` and `lvs mc` share.
#[derive(clap::Args, Debug, Clone)]
pub struct StudyFlags {
    /// Degrees of freedom: 6 or 3.
    #[arg(long, default_value = "6", value_parser = super::parse_dof)]
    pub dof: Dof,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Output folder.
    #[arg(long, default_value = "lvs-output")]
    pub out: PathBuf,
    /// NAME=VALUE applied to the nominal before the study (as in `lvs run --set`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Continue an interrupted study from its partial output file, skipping the cases
    /// already there; the finished file is the same bytes as an uninterrupted run.
    #[arg(long)]
    pub resume: bool,
    /// Write each case's trajectory as DIR/case_NNNNNN.csv (none are kept otherwise).
    #[arg(long, value_name = "DIR")]
    pub keep_trajectories: Option<PathBuf>,
    /// Also draw the study's figures (SVG and PNG) into the output folder, as `lvs plot`.
    #[arg(long)]
    pub plot: bool,
    /// Also fly every body each case drops (spent stages, the fairing) to the ground, as
    /// `lvs run` does: `impact_<body>_*` columns (status, time, latitude, longitude, speed)
    /// in the CSV, and for `lvs mc` each body's impact dispersion in mc_summary.json.
    #[arg(long)]
    pub impacts: bool,
}

/// `--retarget` and its lists, shared by `lvs sweep` and `lvs mc`.
#[derive(clap::Args, Debug, Clone)]
pub struct RetargetFlags {
    /// Re-target each case with the mission's [targeting] problem (or --free / --goal)
    /// after flying it as given: the CSV gets the re-targeting's status, flights, the free
    /// parameters' changes from nominal and the re-targeted insertion.
    #[arg(long)]
    pub retarget: bool,
    /// With --retarget: free parameters in place of [targeting]'s (as in `lvs target`).
    #[arg(long, requires = "retarget", value_delimiter = ',')]
    pub free: Option<Vec<String>>,
    /// With --retarget: goals in place of [targeting]'s (as in `lvs target`).
    #[arg(
        long,
        allow_hyphen_values = true,
        requires = "retarget",
        value_delimiter = ','
    )]
    pub goal: Option<Vec<String>>,
}

impl RetargetFlags {
    /// The targeting problem each case is re-targeted with, when `--retarget` is given.
    pub fn problem(&self, doc: &MissionDocument, dof: Dof) -> Result<Option<TargetingProblem>> {
        if !self.retarget {
            return Ok(None);
        }
        let overrides = Overrides {
            free: self.free.as_deref().map(super::target::parse_free),
            goals: self
                .goal
                .as_deref()
                .map(super::target::parse_goals)
                .transpose()?,
        };
        Ok(Some(TargetingProblem::from_document(doc, &overrides, dof)?))
    }
}

impl StudyFlags {
    /// The nominal document with `--set` applied, and the executor options.
    pub fn prepare(&self, mission: Option<&Path>) -> Result<(MissionDocument, ExecutorOptions)> {
        let dof = self.dof;
        let mut doc = super::load_document(mission)?;
        super::run::apply_sets(&mut doc, &self.set)?;
        Ok((
            doc,
            ExecutorOptions {
                dof,
                threads: self.threads,
            },
        ))
    }

    /// The bodies whose falls each case flies: every droppable body of `mission` with
    /// `--impacts`, none otherwise.
    pub fn bodies(&self, mission: &lv_core::model::Mission) -> Vec<String> {
        if self.impacts {
            lv_core::impact::droppable_bodies(mission)
        } else {
            Vec::new()
        }
    }

    /// The study writing `file_name` with these flags, flying the falls of `bodies`.
    pub fn study<'a>(
        &'a self,
        doc: &'a MissionDocument,
        options: ExecutorOptions,
        file_name: &'a str,
        columns: &[String],
        description: String,
        bodies: &[String],
    ) -> Study<'a> {
        Study {
            bodies: bodies.to_vec(),
            doc,
            out_dir: &self.out,
            file_name,
            header: lv_sens::table::header_line(columns),
            description,
            resume: self.resume,
            options,
            keep_trajectories: self.keep_trajectories.as_deref(),
        }
    }
}

/// One study's output settings.
pub struct Study<'a> {
    /// The nominal mission document.
    pub doc: &'a MissionDocument,
    /// Output folder.
    pub out_dir: &'a Path,
    /// File name in it (`sweep.csv`, `mc.csv`).
    pub file_name: &'a str,
    /// CSV header line.
    pub header: String,
    /// What identifies the study beyond the mission document (cases, model, seed).
    pub description: String,
    /// Continue from `NAME.partial`.
    pub resume: bool,
    /// Executor settings.
    pub options: ExecutorOptions,
    /// Folder for one trajectory CSV per case.
    pub keep_trajectories: Option<&'a Path>,
    /// The bodies whose falls each case flies (empty: none).
    pub bodies: Vec<String>,
}

/// What a study produced.
pub struct StudyOutcome {
    /// The complete CSV file.
    pub path: PathBuf,
    /// Cases found already done by `--resume`.
    pub resumed_cases: usize,
    /// Cases run now.
    pub run_cases: usize,
}

impl Study<'_> {
    /// Runs every case not yet in the output and completes the file.
    pub fn execute<S: CaseSource, T: Serialize>(
        &self,
        source: &S,
        row: impl Fn(&CaseRecord, Option<&InsertionRecord>) -> T,
    ) -> Result<StudyOutcome> {
        let runner = OpenLoop {
            impacts: self.bodies.clone(),
        };
        self.execute_with(source, &runner, row)
    }

    /// [`Study::execute`] with each case run by `runner` (re-targeted cases, say); `row`
    /// gets the case's record and the nominal's open-loop insertion.
    pub fn execute_with<S: CaseSource, R: CaseRunner, T: Serialize>(
        &self,
        source: &S,
        runner: &R,
        row: impl Fn(&R::Record, Option<&InsertionRecord>) -> T,
    ) -> Result<StudyOutcome> {
        std::fs::create_dir_all(self.out_dir)
            .map_err(|e| BadInput(format!("--out {}: {e}", self.out_dir.display())))?;
        if let Some(dir) = self.keep_trajectories {
            std::fs::create_dir_all(dir)
                .map_err(|e| BadInput(format!("--keep-trajectories {}: {e}", dir.display())))?;
        }
        let path = self.out_dir.join(self.file_name);
        let partial = self.out_dir.join(format!("{}.partial", self.file_name));
        let stamp_path = self.out_dir.join(format!(".{}.study", self.file_name));
        let stamp = self.stamp();
        let done = if self.resume {
            self.resumable_rows(&path, &partial, &stamp_path, &stamp)?
        } else {
            None
        };
        let total = source.len();
        let done = match done {
            // The study is already complete.
            Some(n) if n == total && !partial.exists() => {
                return Ok(StudyOutcome {
                    path,
                    resumed_cases: n,
                    run_cases: 0,
                })
            }
            Some(n) => n,
            None => {
                write_atomically(&stamp_path, |w| writeln!(w, "{stamp}"))?;
                std::fs::write(&partial, format!("{}\n", self.header))
                    .with_context(|| format!("writing {}", partial.display()))?;
                0
            }
        };
        let mut file = lv_sens::table::writer(io::BufWriter::new(
            OpenOptions::new()
                .append(true)
                .open(&partial)
                .with_context(|| format!("opening {}", partial.display()))?,
        ));
        let progress = progress_bar(total as u64, done as u64);
        let tick = || progress.inc(1);
        let write_trajectory = |case: &Case, flight: &lv_core::flight::Flight| -> io::Result<()> {
            let dir = self.keep_trajectories.expect("hook set only with a folder");
            write_atomically(&dir.join(format!("case_{:06}.csv", case.index)), |w| {
                write_trajectory(w, flight)
            })
            .map_err(|e| io::Error::other(format!("{e:#}")))
        };
        let hooks = Hooks {
            on_flight: self
                .keep_trajectories
                .map(|_| &write_trajectory as &FlightHook),
            on_case_done: Some(&tick),
        };
        // The deltas need the nominal's insertion even when its row was written before.
        run_cases_against_nominal(
            self.doc,
            source,
            done,
            self.options,
            runner,
            hooks,
            |r, nominal| {
                file.serialize(row(r, nominal))?;
                file.flush()
            },
        )
        .with_context(|| format!("writing {}", partial.display()))?;
        progress.finish_and_clear();
        let file = file
            .into_inner()
            .map_err(|e| e.into_error())?
            .into_inner()
            .map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&partial, &path)
            .with_context(|| format!("renaming {} to {}", partial.display(), path.display()))?;
        Ok(StudyOutcome {
            path,
            resumed_cases: done,
            run_cases: total - done,
        })
    }

    /// The study's fingerprint line.
    fn stamp(&self) -> String {
        let text = format!(
            "lvs {}\n{}\n{}\n{:?}\n{}",
            env!("CARGO_PKG_VERSION"),
            self.header,
            self.description,
            self.options.dof,
            self.doc.value
        );
        format!("study {:016x}", fnv1a64(text.as_bytes()))
    }

    /// With `--resume`: the number of complete rows to keep (the partial file truncated to
    /// them), or `None` to start afresh when there is nothing to resume.
    fn resumable_rows(
        &self,
        path: &Path,
        partial: &Path,
        stamp_path: &Path,
        stamp: &str,
    ) -> Result<Option<usize>> {
        let has_output = partial.exists() || path.exists();
        if !has_output {
            return Ok(None);
        }
        let recorded = std::fs::read_to_string(stamp_path).unwrap_or_default();
        if recorded.trim() != stamp {
            return Err(BadInput(format!(
                "--resume: {} was written by a different study (mission, parameters, samples, \
                 seed or --dof differ, or no {} stamp): run without --resume to start again",
                if partial.exists() { partial } else { path }.display(),
                stamp_path.display()
            ))
            .into());
        }
        if !partial.exists() {
            // Complete: count its rows (streamed: a million-row file is not held).
            return Ok(Some(count_lines(path)?.saturating_sub(1)));
        }
        let bytes =
            std::fs::read(partial).with_context(|| format!("reading {}", partial.display()))?;
        let text = String::from_utf8_lossy(&bytes);
        // Keep the header and the complete rows numbered 0, 1, 2, … in order; drop a row cut
        // short by the interruption and anything after it.
        let mut keep = 0_usize;
        let mut rows = 0_usize;
        for (n, line) in text.split_inclusive('\n').enumerate() {
            if !line.ends_with('\n') {
                break;
            }
            let body = line.trim_end_matches('\n');
            let ok = if n == 0 {
                body == self.header
            } else {
                body.split(',').next() == Some(rows.to_string().as_str())
            };
            if !ok {
                if n == 0 {
                    return Err(BadInput(format!(
                        "--resume: {} does not start with the expected header",
                        partial.display()
                    ))
                    .into());
                }
                break;
            }
            if n > 0 {
                rows += 1;
            }
            keep += line.len();
        }
        let file = OpenOptions::new()
            .write(true)
            .open(partial)
            .with_context(|| format!("opening {}", partial.display()))?;
        file.set_len(keep as u64)?;
        Ok(Some(rows))
    }
}

/// A bar on stderr when it is a terminal; hidden otherwise (pipes, CI logs, tests).
fn progress_bar(total: u64, done: u64) -> ProgressBar {
    if !io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total).with_position(done);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:40} {pos}/{len} cases  {per_sec:.1}  elapsed {elapsed}  left {eta}",
        )
        .expect("a valid template"),
    );
    bar.reset_eta();
    bar
}

/// The number of lines of `path` (a last line without its line end counted too).
fn count_lines(path: &Path) -> Result<usize> {
    use std::io::Read;
    let context = || format!("reading {}", path.display());
    let mut file = std::fs::File::open(path).with_context(context)?;
    let mut buffer = vec![0_u8; 1 << 16];
    let (mut lines, mut last) = (0_usize, b'\n');
    loop {
        let n = file.read(&mut buffer).with_context(context)?;
        if n == 0 {
            break;
        }
        lines += buffer[..n].iter().filter(|&&b| b == b'\n').count();
        last = buffer[n - 1];
    }
    Ok(lines + usize::from(last != b'\n'))
}
