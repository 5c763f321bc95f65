//! `snn-nav`: the project's command line.

mod probe;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// A mobile robot that learns target attraction and obstacle avoidance with
/// a spiking network, as ROS 2 nodes over DDS.
#[derive(Debug, Parser)]
#[command(name = "snn-nav", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Probe the spiking network's building blocks: a neuron's spike
    /// train, a synapse's weight trajectory.
    Probe(probe::ProbeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Probe(args) => probe::run(args, &mut std::io::stdout().lock()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("snn-nav: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
