//! `ltgad`: the command-line entry point. The only place that picks exit codes:
//! 0 success, 1 runtime error (message on stderr), 2 usage error (clap's own).

mod agreement;
mod cli;
mod commands;
mod config;
mod continuity;
mod live_gait;
mod live_run;
mod logger;
mod models_args;
mod outputs;
mod presence;
mod reach;
mod recording;
mod retention;
mod scene;
mod sim_truth;
mod status;
mod values;

use clap::Parser;

fn main() {
    let cli = cli::Cli::parse();
    logger::init();
    if let Err(err) = commands::dispatch(cli.command) {
        eprintln!("ltgad: error: {}", message(&err));
        std::process::exit(1);
    }
}

/// The error and its causes, each said once: a cause whose text the message already holds (an
/// error that names its file and its OS error, wrapped by one that does too) is not repeated.
fn message(err: &anyhow::Error) -> String {
    let mut text = err.to_string();
    for cause in err.chain().skip(1) {
        let cause = cause.to_string();
        if !text.contains(&cause) {
            text.push_str(": ");
            text.push_str(&cause);
        }
    }
    text
}
