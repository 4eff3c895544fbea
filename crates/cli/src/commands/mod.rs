//! One module per command; [`dispatch`] routes a parsed command to it.

pub mod bench;
pub mod config_cmd;
pub mod dataset_generate;
pub mod dataset_info;
pub mod doctor;
pub mod eval;
pub mod export;
pub mod generate;
pub mod import;
pub mod recording_info;
pub mod replay;
pub mod report;
pub mod run;
pub mod sensor;
pub mod sim_sensor;

use crate::cli::{
    Command, ConfigCommand, DatasetCommand, RecordingCommand, SensorCommand, SimCommand,
};

/// Commands that only read files and print: a reader that stops early (`| head`) ends them
/// quietly, as it ends `cat` (the default action of SIGPIPE, which Rust's runtime turns off so
/// that sockets report a closed peer as an error instead; the other commands talk to sensors and
/// live-view clients and keep it off).
fn quiet_on_closed_stdout(command: &Command) {
    let prints_only = matches!(
        command,
        Command::Recording(_)
            | Command::Dataset(DatasetCommand::Info(_))
            | Command::Config(_)
            | Command::Eval(_)
            | Command::Bench(_)
            | Command::Generate(_)
    );
    if prints_only {
        // SAFETY: setting a signal's disposition to its default has no preconditions.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        }
    }
}

/// Runs one parsed command.
pub fn dispatch(command: Command) -> anyhow::Result<()> {
    quiet_on_closed_stdout(&command);
    match command {
        Command::Run(args) => run::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Report(args) => report::run(args),
        Command::Replay(args) => replay::run(args),
        Command::Import(args) => import::run(args),
        Command::Export(args) => export::run(args),
        Command::Recording(RecordingCommand::Info(args)) => recording_info::run(args),
        Command::Sim(SimCommand::Sensor(args)) => sim_sensor::run(args),
        Command::Sensor(SensorCommand::Info(args)) => sensor::info(args),
        Command::Sensor(SensorCommand::Scan(args)) => sensor::scan(args),
        Command::Dataset(DatasetCommand::Info(args)) => dataset_info::run(args),
        Command::Dataset(DatasetCommand::Generate(args)) => dataset_generate::run(*args),
        Command::Doctor(args) => doctor::run(args),
        Command::Config(ConfigCommand::Show(args)) => config_cmd::show(args),
        Command::Config(ConfigCommand::Check(args)) => config_cmd::check(args),
        Command::Generate(what) => generate::run(what),
    }
}
