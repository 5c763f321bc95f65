//! `snn-nav`: the project's command line.

mod record;
mod replay;
mod run;

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use snn_nav_commands::{experiment, figures, params, probe, sweep, transfer};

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
    /// The main job: train and test the robot with the simulator and brain
    /// nodes in one process over DDS; prints the results table and writes
    /// results and figures.
    Run(run::RunArgs),
    /// Record nodes run by hand (`node simulator`, `node brain`, or a real
    /// robot's) into MCAP, and/or serve them live to Foxglove, until
    /// Ctrl-C.
    Record(record::RecordArgs),
    /// The experiment's figures (PNG and SVG) from `experiment --json`, or
    /// from a recording (`run --record RUN.mcap`).
    Figures(figures::FiguresArgs),
    /// Run one node as this process: `snn-nav node
    /// simulator|brain|reward|scan_to_range [--dds-interfaces ...]
    /// [--ros-args ...]` (the same as the `snn-nav-simulator`,
    /// `snn-nav-brain`, `snn-nav-reward` and `snn-nav-scan-to-range`
    /// binaries; `snn-nav node brain --help` is the node's own help).
    #[command(disable_help_flag = true)]
    Node {
        /// Which node.
        #[arg(value_parser = ["simulator", "brain", "reward", "scan_to_range"])]
        which: String,
        /// Its arguments, `--ros-args` included.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
    /// Probe the spiking network's building blocks: a neuron's spike
    /// train, a synapse's weight trajectory.
    Probe(probe::ProbeArgs),
    /// Every node's parameters (type, unit, shipped value, dynamic or
    /// read-only, range, description) as a table or Markdown, or a node's
    /// merged parameters as a ROS 2 parameter file (`--yaml NODE`).
    Params(params::ParamsArgs),
    /// Train and test the robot in-process, without DDS (same seeds, same
    /// outcomes as `run`).
    Experiment(experiment::ExperimentArgs),
    /// The in-process experiment over many training seeds in parallel:
    /// mean and 95 % confidence interval. A study is the grid of settings
    /// (--grid) x the seeds; `--shard K/N --out FILE` runs one share of it
    /// (on another machine, a cluster task) and `--merge FILE...` combines
    /// the shares into the whole study's table and --json.
    Sweep(sweep::SweepArgs),
    /// From one robot to another: for every ordered pair of robot profiles,
    /// the network trained on A tested on B frozen, fine-tuned on B by the
    /// reward node, learned on B from scratch, and the Braitenberg vehicle
    /// of A, over many seeds (mean and 95 % CI).
    Transfer(transfer::TransferArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(args) => run::run(args, &mut std::io::stdout().lock()),
        Command::Record(args) => record::run(args, &mut std::io::stdout().lock()),
        Command::Figures(args) if replay::is_recording(&args.from) => {
            replay::figures(args, &mut std::io::stdout().lock())
        }
        Command::Figures(args) => figures::run(args, &mut std::io::stdout().lock()),
        Command::Node { which, args } => match which.as_str() {
            "simulator" => snn_nav_simulator_node::process::run_process(args.clone()),
            "brain" => snn_nav_brain_node::process::run_process(args.clone()),
            "reward" => snn_nav_reward_node::process::run_process(args.clone()),
            _ => snn_nav_scan_node::process::run_process(args.clone()),
        },
        Command::Probe(args) => probe::run(args, &mut std::io::stdout().lock()),
        Command::Params(args) => params::run(args, &mut std::io::stdout().lock()),
        Command::Experiment(args) => experiment::run(args, &mut std::io::stdout().lock()),
        Command::Sweep(args) => sweep::run(args, &mut std::io::stdout().lock()),
        Command::Transfer(args) => transfer::run(args, &mut std::io::stdout().lock()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("snn-nav: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
