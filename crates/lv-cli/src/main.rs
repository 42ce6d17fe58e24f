//! `lvs`: launch-vehicle trajectory and sensitivity analysis.
//!
//! Exit codes: see [`error`] (0 done, 1 a goal not met, 2 bad input, 3 a flight that ended
//! early, 4 any other failure).

mod commands;
mod error;
mod output;
mod plot;

use clap::{Parser, Subcommand};
pub use error::BadInput;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "lvs",
    version,
    about = "Launch-vehicle trajectory and sensitivity analysis",
    after_help = error::EXIT_CODES_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fly a mission (the embedded Minotaur-I mission when none is given) and write
    /// trajectory.csv and summary.json.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Run(Deferred<RunArgs>),
    /// One-at-a-time sensitivity sweep (the paper's Section 4): writes sweep.csv.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Sweep(Deferred<commands::sweep::SweepArgs>),
    /// Monte Carlo dispersions drawn from the mission's [dispersions]: writes mc.csv and
    /// mc_summary.json.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Mc(Deferred<McArgs>),
    /// Targeting: adjust free fields within the bounds of [targeting.bounds] until the
    /// insertion meets the goals (the mission's [targeting] when --free / --goal are not
    /// given), and write the tuned mission with --out.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Target(Deferred<commands::target::TargetArgs>),
    /// Optimization: make the mission's [optimization] objective best (maximum final mass
    /// or payload, least propellant or time) within the bounds of its free fields, meeting
    /// its goals on the insertion and its limits along the flight; direct shooting with an
    /// interior point solver on central differences.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Optimize(Deferred<commands::optimize::OptimizeArgs>),
    /// Fly a verification suite and compare with its reference tools: `lvs verify nesc`
    /// (NASA's 6DOF check cases); writes nesc_comparison.csv.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Verify(Deferred<VerifyArgs>),
    /// Draw the figures (SVG and PNG) of a results folder: a flight's (trajectory.csv and
    /// summary.json), a sweep's (sweep.csv) and a Monte Carlo's (mc.csv).
    #[command(after_help = error::EXIT_CODES_HELP)]
    Plot(Deferred<ResultsFolderArgs>),
    /// Write DIR/report.html: the folder's tables and figures in one page that opens offline.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Report(Deferred<ResultsFolderArgs>),
    /// Write DIR/lvs.geojson and DIR/lvs.kml: the ground track, the IIP track and the impact
    /// points of a flight, and a Monte Carlo's impact points and dispersion ellipses
    /// (`lvs mc --impacts`), for QGIS, web maps and Google Earth.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Export(Deferred<ExportArgs>),
    /// Report the Earth models at the launch site.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Site(Deferred<MissionArg>),
    /// Validate a mission and print its vehicle: masses, Δv budget, thrusts, estimates.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Check(Deferred<MissionArg>),
    /// List the named sensitivity parameters with nominal value, unit and range.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Params(Deferred<MissionArg>),
    /// Print the US Standard Atmosphere 1976 as CSV on stdout.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Atmosphere(Deferred<AtmosphereArgs>),
}

/// A subcommand's arguments, built only when that subcommand is the one given or its help
/// is asked for (clap's [`clap::Command::defer`]): `lvs run` does not build the arguments
/// of the twelve other commands, which took 0.2-0.3 ms of a cold start.
struct Deferred<T>(T);

impl<T: clap::FromArgMatches> clap::FromArgMatches for Deferred<T> {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        T::from_arg_matches(matches).map(Self)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        self.0.update_from_arg_matches(matches)
    }
}

impl<T: clap::Args> clap::Args for Deferred<T> {
    fn group_id() -> Option<clap::Id> {
        T::group_id()
    }

    fn augment_args(cmd: clap::Command) -> clap::Command {
        cmd.defer(|cmd| keeping_about(cmd, T::augment_args))
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        cmd.defer(|cmd| keeping_about(cmd, T::augment_args_for_update))
    }
}

/// `augment(cmd)` with `cmd`'s description kept: the subcommand's (its variant's doc),
/// which an argument struct's own doc would replace when added after it.
fn keeping_about(
    cmd: clap::Command,
    augment: impl FnOnce(clap::Command) -> clap::Command,
) -> clap::Command {
    let about = cmd.get_about().cloned();
    let long_about = cmd.get_long_about().cloned();
    let cmd = augment(cmd);
    let cmd = match about {
        Some(a) => cmd.about(a),
        None => cmd.about(None::<&str>),
    };
    match long_about {
        Some(a) => cmd.long_about(a),
        None => cmd.long_about(None::<&str>),
    }
}

/// `lvs run`'s arguments.
#[derive(clap::Args)]
struct RunArgs {
    /// Mission TOML file.
    mission: Option<PathBuf>,
    /// Degrees of freedom: 6 (rigid body with autopilot) or 3 (point mass).
    #[arg(long, default_value = "6", value_parser = commands::parse_dof)]
    dof: lv_core::dynamics::Dof,
    /// Output folder.
    #[arg(long, default_value = "lvs-output")]
    out: PathBuf,
    /// NAME=VALUE: a named parameter's change from nominal (e.g. stage3_ignition=5), or a
    /// key path's new value (e.g. vehicle.payload.mass_kg=310). Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Also draw the figures (SVG and PNG) into the output folder, as `lvs plot`.
    #[arg(long)]
    plot: bool,
    /// Also write each dropped body's fall as DIR/fall_<body>.csv (the trajectory
    /// columns, in mission time).
    #[arg(long)]
    fall_trajectories: bool,
}

/// `lvs mc`'s arguments.
#[derive(clap::Args)]
struct McArgs {
    /// Mission TOML file.
    mission: Option<PathBuf>,
    /// Number of samples (the nominal, sample 0, is run besides).
    #[arg(long, default_value_t = 1000)]
    samples: usize,
    /// Seed: sample i's draws depend on (seed, i) alone.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    retarget: commands::study::RetargetFlags,
    #[command(flatten)]
    study: commands::study::StudyFlags,
}

/// `lvs verify`'s arguments.
#[derive(clap::Args)]
struct VerifyArgs {
    /// The suite: `nesc`.
    suite: String,
    /// Output folder.
    #[arg(long, default_value = "lvs-output")]
    out: PathBuf,
}

/// The arguments of `lvs plot` and `lvs report`.
#[derive(clap::Args)]
struct ResultsFolderArgs {
    /// The folder `lvs run`, `lvs sweep` or `lvs mc` wrote.
    dir: PathBuf,
    /// The mission whose target gives the accuracy limits drawn (default: embedded).
    #[arg(long)]
    mission: Option<PathBuf>,
}

/// `lvs export`'s arguments.
#[derive(clap::Args)]
struct ExportArgs {
    /// The folder `lvs run` or `lvs mc` wrote.
    dir: PathBuf,
}

/// The argument of `lvs site`, `lvs check` and `lvs params`.
#[derive(clap::Args)]
struct MissionArg {
    /// Mission TOML file.
    mission: Option<PathBuf>,
}

/// `lvs atmosphere`'s arguments.
#[derive(clap::Args)]
struct AtmosphereArgs {
    /// First altitude, km.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    from_km: f64,
    /// Last altitude, km.
    #[arg(long, default_value_t = 1000.0)]
    to_km: f64,
    /// Altitude step, km.
    #[arg(long, default_value_t = 10.0)]
    step_km: f64,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(Deferred(a)) => commands::run::run(
            a.mission.as_deref(),
            a.dof,
            &a.out,
            &a.set,
            a.plot,
            a.fall_trajectories,
        ),
        Command::Site(Deferred(a)) => commands::site::run(a.mission.as_deref()),
        Command::Sweep(Deferred(args)) => commands::sweep::run(&args),
        Command::Mc(Deferred(a)) => commands::mc::run(
            a.mission.as_deref(),
            a.samples,
            a.seed,
            &a.retarget,
            &a.study,
        ),
        Command::Target(Deferred(args)) => commands::target::run(&args),
        Command::Optimize(Deferred(args)) => commands::optimize::run(&args),
        Command::Check(Deferred(a)) => commands::check::run(a.mission.as_deref()),
        Command::Plot(Deferred(a)) => commands::plot::run(&a.dir, a.mission.as_deref()),
        Command::Report(Deferred(a)) => commands::plot::report(&a.dir, a.mission.as_deref()),
        Command::Export(Deferred(a)) => commands::export::run(&a.dir),
        Command::Verify(Deferred(a)) => commands::verify::run(&a.suite, &a.out),
        Command::Params(Deferred(a)) => commands::params::run(a.mission.as_deref()),
        Command::Atmosphere(Deferred(a)) => {
            commands::atmosphere::run(a.from_km, a.to_km, a.step_km)
        }
    };
    if let Err(e) = &result {
        if !error::is_broken_pipe(e) {
            eprintln!("lvs: error: {e:#}");
        }
    }
    error::exit_code(&result)
}
