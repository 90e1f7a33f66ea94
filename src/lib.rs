//! # adhfit-cli
//!
//! The `adhfit` command-line tool over the facade crate `adhfit`: [`run`] parses the arguments,
//! dispatches to one command's runner in `cli/` (a file per command, or a few for `fit` and
//! `synth`) and turns an error into its message and exit code; `bench/` holds the
//! work–precision measurements behind `adhfit bench`. `src/main.rs` only calls [`run`].
//!
//! The README's code blocks are compiled and run as doctests of this crate (from the
//! repository's root, where the shipped data are).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod bench;
mod cli;

use cli::critical::CriticalArgs;
use cli::simulate::SimulateArgs;

/// Simulate and calibrate the adhesive–dissipative contact model of microparticles.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Replace output files that exist already (inputs are never overwritten).
    #[arg(long, global = true)]
    force: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate an impact: characteristic points, rebound, energy.
    Simulate(SimulateArgs),
    /// Find the critical sticking velocity by bisection on simulated impacts.
    CriticalVelocity(CriticalArgs),
    /// Fit free contact parameters to force curves, a critical velocity, impact data.
    Fit(Box<cli::fit_args::FitArgs>),
    /// Write a synthetic approach/retract force curve from a scenario's parameters.
    Synth(cli::synth::SynthArgs),
    /// Work–precision report: error against cost for every method and setting, targets.
    Bench(cli::bench::BenchArgs),
    /// The curves of a file with their metadata (calibration, position, segments), checking
    /// that each curve's data are there (exit 2 if a channel is missing or truncated).
    Info(cli::info::InfoArgs),
    /// Write a file's curves as CSV that adhfit reads back (time, heights, force, tip).
    Convert(cli::convert::ConvertArgs),
    /// Hand a calibration to a DEM engine: LAMMPS input for the exact law (plugins/lammps)
    /// with the nearest built-in models, or the nearest LIGGGHTS/Yade models at a load.
    Export(Box<cli::export::ExportArgs>),
}

/// Runs the command line of this process and returns its exit code.
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let run = match cli.command {
        Command::Simulate(a) => cli::simulate::run_simulate(a, cli.force),
        Command::CriticalVelocity(a) => cli::critical::run_critical(a),
        Command::Fit(a) => cli::fit::run_fit(*a, cli.force),
        Command::Synth(a) => cli::synth::run_synth(a, cli.force),
        Command::Bench(a) => cli::bench::run_bench(a, cli.force),
        Command::Info(a) => cli::info::run_info(a),
        Command::Convert(a) => cli::convert::run_convert(a, cli.force),
        Command::Export(a) => cli::export::run_export(*a, cli.force),
    };
    match run {
        Ok(code) => code,
        Err(e) => {
            // The context chain, without causes whose text a message already includes.
            let mut msg = e.to_string();
            for cause in e.chain().skip(1) {
                let c = cause.to_string();
                if !msg.contains(&c) {
                    msg = format!("{msg}: {c}");
                }
            }
            eprintln!("error: {msg}");
            // 1: the simulation itself failed; 2: usage, input or a refused setting.
            match e.downcast_ref::<adhfit::Error>() {
                Some(e) if e.is_computation() => ExitCode::from(1),
                _ => ExitCode::from(2),
            }
        }
    }
}

#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
