//! `ltgad report [FILE.mcap...] [--data DIR...] [--out report.html] [--json]`: the gait
//! parameters of walks (recorded by `ltgad run --record`, or LTGAD recordings tracked in batch),
//! as one self-contained HTML page a physiotherapist reads (summary against typical ranges, leg
//! trajectories, phase timeline, per-stride table with the turns, variability and symmetry, data
//! quality) and as JSON with the same numbers. Several walks at once are compared side by side.
//! The numbers are the `analysis` crate's; this module reads the options and renders.

mod html;
mod svg;
mod tables;

use crate::models_args::ModelArgs;
use analysis::{Decoder, FramePeriod, Inputs, Settings};
use anyhow::{bail, Context, Result};
use gait::{ChainConfig, Config};
use std::io::Write as _;
use std::path::PathBuf;

/// How phases are decoded from the gait network's probabilities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Phases {
    /// The most probable phase of each frame.
    Raw,
    /// The fixed-lag chain smoother of the live pipeline.
    Online,
    /// The offline Viterbi path along the chain.
    Offline,
}

impl From<Phases> for analysis::Phases {
    fn from(p: Phases) -> Self {
        match p {
            Phases::Raw => analysis::Phases::Raw,
            Phases::Online => analysis::Phases::Online,
            Phases::Offline => analysis::Phases::Offline,
        }
    }
}

/// Options.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("walks").required(true).multiple(true).args(["files", "data"])))]
#[command(group(clap::ArgGroup::new("output").required(true).multiple(true).args(["out", "json"])))]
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
    /// Time between frames of LTGAD recordings, ms, overriding their period.txt (default: each
    /// recording's period.txt; 25 ms, the LTGAD database's 40 Hz, where it has none, and the
    /// report says so). MCAP recordings use their sensor's scan period.
    #[arg(long, value_name = "MS", value_parser = positive_ms)]
    pub period_ms: Option<f64>,
    #[command(flatten)]
    pub models: ModelArgs,
    /// Tracking threads (default: every core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..4096))]
    pub threads: Option<u64>,
    /// The patient, printed at the top of the report (default: each recording's `--patient`).
    #[arg(long, value_name = "ID", value_parser = crate::values::label)]
    pub patient: Option<String>,
    /// The session, printed at the top of the report (default: each recording's `--session`).
    #[arg(long, value_name = "TEXT", value_parser = crate::values::label)]
    pub session: Option<String>,
}

/// `--period-ms`: milliseconds from 1 to 10000 (`dataset::files::PERIOD_RANGE_MS`).
pub fn positive_ms(text: &str) -> Result<f64, String> {
    let ms: f64 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number of milliseconds"))?;
    FramePeriod::given(ms, "")
        .map(|p| p.ms)
        .map_err(|_| format!("{text}: expected milliseconds from 1 to 10000"))
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if args.files.is_empty() && args.data.is_empty() {
        bail!("no walks named: give FILE.mcap recordings, --data DIR (LTGAD recordings), or both");
    }
    // MCAP recordings carry their predictions: models are needed for LTGAD recordings only.
    let (dir, class_weights) = if args.data.is_empty() {
        (PathBuf::from("(recorded predictions)"), None)
    } else {
        let dir = args.models.dir()?;
        let w = analysis::decode::class_weights(&dir)?;
        (dir, w)
    };
    let period = args
        .period_ms
        .map(|ms| FramePeriod::given(ms, "--period-ms"))
        .transpose()?;
    let settings = Settings {
        models: dir,
        runtime: args.models.runtime(),
        threads: args.threads.map_or_else(
            || std::thread::available_parallelism().map_or(1, |n| n.get()),
            |n| n as usize,
        ),
        period,
        decoder: Decoder {
            phases: args.phases.into(),
            lag_frames: args.lag,
            class_weights: class_weights.filter(|_| !args.keep_class_weights),
            // Set per recording to its frame period.
            chain: ChainConfig::at(analysis::period::LTGAD_DEFAULT_MS / 1000.0),
        },
        config: Config::default(),
        class_weights,
        unweight: !args.keep_class_weights,
    };
    let inputs = Inputs {
        files: args.files,
        dirs: args.data,
        patient: args.patient,
        session: args.session,
    };
    let walks = analysis::analyse(&inputs, &settings)?;
    for w in &walks {
        for note in &w.notes {
            eprintln!("ltgad: note: {}: {note}", w.name);
        }
    }
    if let Some(out) = &args.out {
        let page = html::page(&walks, &settings);
        std::fs::write(out, page).with_context(|| format!("writing {}", out.display()))?;
        eprintln!("wrote {}", out.display());
    }
    if args.json {
        let doc = analysis::Document::new(
            format!("ltgad report {}", env!("CARGO_PKG_VERSION")),
            &walks,
            &settings,
        );
        let text = serde_json::to_string_pretty(&doc)?;
        // A reader that stops early (`| head`) is not an error.
        let mut stdout = std::io::stdout().lock();
        match writeln!(stdout, "{text}").and_then(|()| stdout.flush()) {
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
            other => other.context("writing the JSON to stdout")?,
        }
    }
    Ok(())
}
