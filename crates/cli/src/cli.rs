//! The command-line grammar (clap derive). Each command's options live with its module.

use crate::commands::{
    bench, config_cmd, dataset_generate, dataset_info, doctor, eval, export, generate, import,
    recording_info, replay, report, run, sensor, sim_sensor,
};
use clap::{Parser, Subcommand};

/// Leg tracking and gait analysis for robotic walkers from a 2D LiDAR.
#[derive(Debug, Parser)]
#[command(name = "ltgad", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Top-level commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The live pipeline: stream the sensor (or, with none named, a simulated walking user) and
    /// track both legs and the gait phase in every scan.
    Run(run::Args),
    /// Per-stage latency of the live pipeline and offline throughput on this machine.
    Bench(bench::Args),
    /// Tracking and gait accuracy of the models on LTGAD recordings.
    Eval(eval::Args),
    /// Gait parameters of recorded walks: an HTML report for a physiotherapist and/or JSON.
    Report(report::Args),
    /// Run a recording's scans through the pipeline again (same models: same predictions).
    Replay(replay::Args),
    /// MCAP recordings of `ltgad run --record`: inspect.
    #[command(subcommand)]
    Recording(RecordingCommand),
    /// An LTGAD-format recording (points) as an MCAP recording (scans of a nominal sensor).
    Import(import::Args),
    /// An MCAP recording's scans (and predictions, as starting labels) as an LTGAD recording.
    Export(export::Args),
    /// Simulators: a Hokuyo sensor speaking SCIP 2.0.
    #[command(subcommand)]
    Sim(SimCommand),
    /// Talk to a real (or simulated) Hokuyo sensor.
    #[command(subcommand)]
    Sensor(SensorCommand),
    /// LTGAD-format recordings: inspect and generate.
    #[command(subcommand)]
    Dataset(DatasetCommand),
    /// What is wrong with this installation and how to fix it: ONNX Runtime, models, config,
    /// sensor, permissions, disk, live-view port, clock.
    Doctor(doctor::Args),
    /// The config file: the settings in effect and where each came from.
    #[command(subcommand)]
    Config(ConfigCommand),
    /// The man page and shell completions.
    #[command(subcommand, hide = true)]
    Generate(generate::What),
}

/// `ltgad config ...`
#[derive(Debug, Subcommand)]
pub enum ConfigCommand {
    /// Print the effective settings, each with where it came from (file and line, or default).
    Show(config_cmd::Args),
    /// Check the config file and say whether it is valid.
    Check(config_cmd::Args),
}

/// `ltgad sim ...`
#[derive(Debug, Subcommand)]
pub enum SimCommand {
    /// Serve a simulated Hokuyo on TCP or a pseudo-terminal until interrupted.
    Sensor(sim_sensor::Args),
}

/// `ltgad sensor ...`
#[derive(Debug, Subcommand)]
pub enum SensorCommand {
    /// Print the sensor's version, parameters and status.
    Info(sensor::InfoArgs),
    /// Stream scans and print them.
    Scan(sensor::ScanArgs),
}

/// `ltgad dataset ...`
#[derive(Debug, Subcommand)]
pub enum DatasetCommand {
    /// Frames, segments and gait-class shares of recordings.
    Info(dataset_info::Args),
    /// Generate a labelled LTGAD recording with the walker simulator.
    Generate(Box<dataset_generate::Args>),
}

/// `ltgad recording ...`
#[derive(Debug, Subcommand)]
pub enum RecordingCommand {
    /// Duration, scans, gaps, sensor, models and size per minute of recordings.
    Info(recording_info::Args),
}
