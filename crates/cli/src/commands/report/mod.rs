//! `ltgad report [FILE.mcap...] [--data DIR...] [--out report.html] [--json]`: the gait
//! parameters of walks (recorded by `ltgad run --record`, or LTGAD recordings tracked in batch), as
//! one self-contained HTML page a physiotherapist reads (summary against typical ranges, leg
//! trajectories, phase timeline, per-stride table with the turns, variability and symmetry, data
//! quality) and as JSON with the same numbers. Several walks at once are compared side by side.

mod compare;
mod html;
mod mcap;
mod svg;
mod tables;
mod walk;

use crate::models_args::ModelArgs;
use anyhow::{bail, Context, Result};
use gait::{ChainConfig, Config};
use serde::Serialize;
use std::path::PathBuf;
pub use walk::{Decoder, Phases};

/// Options.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// MCAP recordings of `ltgad run --record` (their recorded predictions are analysed).
    #[arg(value_name = "FILE.mcap")]
    pub files: Vec<PathBuf>,
    /// LTGAD recording folders, or folders of recordings (each tracked in batch).
    #[arg(long, num_args = 1.., value_name = "DIR")]
    pub data: Vec<PathBuf>,
    /// Write the HTML report here.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print the numbers as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// How phases are decoded from the gait network's probabilities.
    #[arg(long, value_enum, default_value_t = Phases::Offline)]
    pub phases: Phases,
    /// Lag of the online smoother, frames.
    #[arg(long, default_value_t = 8)]
    pub lag: usize,
    /// Decode the network's probabilities as they are, without undoing the class weights of its
    /// training (which favour the double supports).
    #[arg(long)]
    pub keep_class_weights: bool,
    /// Time between frames of LTGAD recordings, ms (they carry no times; the LTGAD database is
    /// 40 Hz). MCAP recordings use their sensor's scan period, as the live analysis does.
    #[arg(long, default_value_t = 25.0)]
    pub period_ms: f64,
    #[command(flatten)]
    pub models: ModelArgs,
    /// Tracking threads (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
}

/// The JSON document.
#[derive(Serialize)]
struct Document<'a> {
    generator: String,
    models: String,
    decoder: Decoder,
    /// The decoder's name in each walk's `vs_annotations.decoders`.
    decoder_key: String,
    period_s: f64,
    config: Config,
    walks: Vec<WalkJson<'a>>,
}

/// One walk in the JSON document.
#[derive(Serialize)]
struct WalkJson<'a> {
    name: &'a str,
    source: String,
    duration_s: f64,
    summary: &'a gait::Summary,
    data_quality: &'a walk::Quality,
    bouts: &'a [gait::Bout],
    turns: &'a [gait::Turn],
    strides: &'a [gait::Stride],
    steps: &'a [gait::Step],
    vs_annotations: &'a Option<compare::Comparison>,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if args.files.is_empty() && args.data.is_empty() {
        bail!("no walks named: give FILE.mcap recordings, --data DIR (LTGAD recordings), or both");
    }
    if args.out.is_none() && !args.json {
        bail!("nothing to write: give --out FILE.html, --json, or both");
    }
    if !(args.period_ms.is_finite() && args.period_ms > 0.0) {
        bail!("--period-ms {} is not a positive number", args.period_ms);
    }
    // MCAP recordings carry their predictions: models are needed for LTGAD recordings only.
    let (dir, class_weights) = if args.data.is_empty() {
        (PathBuf::from("(recorded predictions)"), None)
    } else {
        let dir = args.models.dir()?;
        let w = crate::models_args::class_weights(&dir)?;
        (dir, w)
    };
    let period_s = args.period_ms / 1000.0;
    let settings = walk::Settings {
        models: &dir,
        runtime: args.models.runtime(),
        threads: args
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        period_s,
        decoder: Decoder {
            phases: args.phases,
            lag_frames: args.lag,
            class_weights: class_weights.filter(|_| !args.keep_class_weights),
            chain: ChainConfig {
                period_s,
                ..ChainConfig::default()
            },
        },
        config: Config::default(),
        class_weights,
        unweight: !args.keep_class_weights,
    };
    let mut walks = Vec::new();
    for file in &args.files {
        walks.push(mcap::walk(file, &settings)?);
    }
    if !args.data.is_empty() {
        walks.extend(walk::walks(&args.data, &settings)?);
    }
    if let Some(out) = &args.out {
        let page = html::page(&walks, &settings);
        std::fs::write(out, page).with_context(|| format!("writing {}", out.display()))?;
        eprintln!("wrote {}", out.display());
    }
    if args.json {
        let doc = Document {
            generator: format!("ltgad report {}", env!("CARGO_PKG_VERSION")),
            models: dir.display().to_string(),
            decoder: settings.decoder,
            decoder_key: settings.decoder.key(),
            period_s,
            config: settings.config,
            walks: walks
                .iter()
                .map(|w| WalkJson {
                    name: &w.name,
                    source: w.source.display().to_string(),
                    duration_s: w.duration_s,
                    summary: &w.analysis.summary,
                    data_quality: &w.quality,
                    bouts: &w.analysis.bouts,
                    turns: &w.analysis.turns,
                    strides: &w.analysis.strides,
                    steps: &w.analysis.steps,
                    vs_annotations: &w.vs_annotations,
                })
                .collect(),
        };
        println!("{}", serde_json::to_string_pretty(&doc)?);
    }
    Ok(())
}
