//! `wbv`: whole-body vibration of vehicle occupants, from the command line.
//!
//! A thin face over the `wbv` core and the `wbv-iso2631` standard: argument parsing, file
//! formats, tables, JSON and output folders live here; physics does not.

mod commands;
mod outcome;
mod output;
mod plot;
mod render;
mod report;
mod table;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Whole-body vibration of vehicle occupants: models, roads, simulation and ISO 2631.
#[derive(Parser)]
#[command(name = "wbv", version, about = "Whole-body vibration of vehicle occupants: models, roads, simulation and ISO 2631", long_about = None, after_help = "Start with `wbv run`: the paper's tractor and driver, judged by ISO 2631.")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The main job: the paper's half car over the default road, with its report folder.
    Run(commands::run::RunArgs),
    /// Simulate a model over a road and tabulate r.m.s. and peak accelerations.
    Simulate(commands::simulate::SimulateArgs),
    /// Print a model's equations of motion (and with --matrices its M, C, K, B).
    Equations(commands::equations::EquationsArgs),
    /// List the built-in models, or print one as TOML.
    Presets(commands::presets::PresetsArgs),
    /// Assess a measured record (CSV or WAV) by ISO 2631-1: metrics, A(8), zones and a verdict.
    Assess(commands::assess::AssessArgs),
    /// Combine a day's operations (a_w and duration) into A(8) against Directive 2002/44/EC.
    Exposure(commands::exposure::ExposureArgs),
    /// List a model's damped modes (frequency, damping ratio, shape) and undamped frequencies.
    Modes(commands::modes::ModesArgs),
    /// Frequency response: road-to-DOF transmissibility, link deflection and force, occupant figures.
    Frf(commands::frf::FrfArgs),
    /// r.m.s. response to an ISO 8608 random road, without a time run (frequency integral or Lyapunov).
    Random(commands::random::RandomArgs),
    /// Optimise seat and suspension parameters for the occupant's exposure (GA or NSGA-II).
    Optimize(commands::optimize::OptimizeArgs),
    /// Generate a road profile for inspection: heights (CSV), PSD against the ISO 8608 classes (SVG) and r.m.s. height
    Road(commands::road::RoadArgs),
    /// Static equilibrium under gravity: every link's static force and deflection, every body's sag.
    Statics(commands::statics::StaticsArgs),
    /// The laboratory seat test (ISO 10326-1): SEAT values of a seat model for an input class, the damping test; or the SEAT of a measured pair
    SeatTest(commands::seat_test::SeatTestArgs),
}

fn main() -> ExitCode {
    // `wbv … | head` should end quietly, as Unix tools do, not panic on a closed pipe.
    #[cfg(unix)]
    // SAFETY: restoring the default action of a signal at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Every matrix wbv decomposes is small (16 to 60 rows): faer's threads would cost more to
    // start (a pool of them, at the first decomposition) than they could save.
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(a) => commands::run::run(a),
        Command::Simulate(a) => commands::simulate::run(a),
        Command::Equations(a) => commands::equations::run(a),
        Command::Presets(a) => commands::presets::run(a),
        Command::Assess(a) => commands::assess::run(a),
        Command::Exposure(a) => commands::exposure::run(a),
        Command::Modes(a) => commands::modes::run(a),
        Command::Frf(a) => commands::frf::run(a),
        Command::Random(a) => commands::random::run(a),
        Command::Optimize(a) => commands::optimize::run(a),
        Command::Road(a) => commands::road::run(a),
        Command::Statics(a) => commands::statics::run(a),
        Command::SeatTest(a) => commands::seat_test::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
