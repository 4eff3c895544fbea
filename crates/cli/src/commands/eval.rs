//! `ltgad eval`: accuracy of the models on LTGAD recordings, computed by the runtime with the
//! definitions of `python -m ltgad_train evaluate` (same frames, same metrics, same JSON).

use crate::models_args::ModelArgs;
use std::path::PathBuf;

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Recording folders, or folders of recordings.
    #[arg(long, required = true, num_args = 1.., value_name = "DIR")]
    pub data: Vec<PathBuf>,
    #[command(flatten)]
    pub models: ModelArgs,
    /// Add per-recording metrics.
    #[arg(long)]
    pub per_recording: bool,
    /// Compact JSON on one line (default: indented).
    #[arg(long)]
    pub json: bool,
    /// Tracking threads (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let dir = args.models.dir()?;
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let report = evaluate::evaluate(
        &args.data,
        &dir,
        &args.models.runtime(),
        args.per_recording,
        threads,
    )
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    let text = if args.json {
        serde_json::to_string(&report)?
    } else {
        serde_json::to_string_pretty(&report)?
    };
    println!("{text}");
    Ok(())
}
