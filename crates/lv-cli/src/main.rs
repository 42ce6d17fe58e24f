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
    Run {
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
    },
    /// One-at-a-time sensitivity sweep (the paper's Section 4): writes sweep.csv.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Sweep(commands::sweep::SweepArgs),
    /// Monte Carlo dispersions drawn from the mission's [dispersions]: writes mc.csv and
    /// mc_summary.json.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Mc {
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
    },
    /// Targeting: adjust free fields within the bounds of [targeting.bounds] until the
    /// insertion meets the goals (the mission's [targeting] when --free / --goal are not
    /// given), and write the tuned mission with --out.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Target(commands::target::TargetArgs),
    /// Optimization: make the mission's [optimization] objective best (maximum final mass
    /// or payload, least propellant or time) within the bounds of its free fields, meeting
    /// its goals on the insertion and its limits along the flight; direct shooting with an
    /// interior point solver on central differences.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Optimize(commands::optimize::OptimizeArgs),
    /// Fly a verification suite and compare with its reference tools: `lvs verify nesc`
    /// (NASA's 6DOF check cases); writes nesc_comparison.csv.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Verify {
        /// The suite: `nesc`.
        suite: String,
        /// Output folder.
        #[arg(long, default_value = "lvs-output")]
        out: PathBuf,
    },
    /// Draw the figures (SVG and PNG) of a results folder: a flight's (trajectory.csv and
    /// summary.json), a sweep's (sweep.csv) and a Monte Carlo's (mc.csv).
    #[command(after_help = error::EXIT_CODES_HELP)]
    Plot {
        /// The folder `lvs run`, `lvs sweep` or `lvs mc` wrote.
        dir: PathBuf,
        /// The mission whose target gives the accuracy limits drawn (default: embedded).
        #[arg(long)]
        mission: Option<PathBuf>,
    },
    /// Write DIR/report.html: the folder's tables and figures in one page that opens offline.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Report {
        /// The folder `lvs run`, `lvs sweep` or `lvs mc` wrote.
        dir: PathBuf,
        /// The mission whose target gives the accuracy limits drawn (default: embedded).
        #[arg(long)]
        mission: Option<PathBuf>,
    },
    /// Write DIR/lvs.geojson and DIR/lvs.kml: the ground track, the IIP track and the impact
    /// points of a flight, and a Monte Carlo's impact points and dispersion ellipses
    /// (`lvs mc --impacts`), for QGIS, web maps and Google Earth.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Export {
        /// The folder `lvs run` or `lvs mc` wrote.
        dir: PathBuf,
    },
    /// Report the Earth models at the launch site.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Site {
        /// Mission TOML file.
        mission: Option<PathBuf>,
    },
    /// Validate a mission and print its vehicle: masses, Δv budget, thrusts, estimates.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Check {
        /// Mission TOML file.
        mission: Option<PathBuf>,
    },
    /// List the named sensitivity parameters with nominal value, unit and range.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Params {
        /// Mission TOML file.
        mission: Option<PathBuf>,
    },
    /// Print the US Standard Atmosphere 1976 as CSV on stdout.
    #[command(after_help = error::EXIT_CODES_HELP)]
    Atmosphere {
        /// First altitude, km.
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        from_km: f64,
        /// Last altitude, km.
        #[arg(long, default_value_t = 1000.0)]
        to_km: f64,
        /// Altitude step, km.
        #[arg(long, default_value_t = 10.0)]
        step_km: f64,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            mission,
            dof,
            out,
            set,
            plot,
            fall_trajectories,
        } => commands::run::run(mission.as_deref(), dof, &out, &set, plot, fall_trajectories),
        Command::Site { mission } => commands::site::run(mission.as_deref()),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Mc {
            mission,
            samples,
            seed,
            retarget,
            study,
        } => commands::mc::run(mission.as_deref(), samples, seed, &retarget, &study),
        Command::Target(args) => commands::target::run(&args),
        Command::Optimize(args) => commands::optimize::run(&args),
        Command::Check { mission } => commands::check::run(mission.as_deref()),
        Command::Plot { dir, mission } => commands::plot::run(&dir, mission.as_deref()),
        Command::Report { dir, mission } => commands::plot::report(&dir, mission.as_deref()),
        Command::Export { dir } => commands::export::run(&dir),
        Command::Verify { suite, out } => commands::verify::run(&suite, &out),
        Command::Params { mission } => commands::params::run(mission.as_deref()),
        Command::Atmosphere {
            from_km,
            to_km,
            step_km,
        } => commands::atmosphere::run(from_km, to_km, step_km),
    };
    if let Err(e) = &result {
        if !error::is_broken_pipe(e) {
            eprintln!("lvs: error: {e:#}");
        }
    }
    error::exit_code(&result)
}
