//! What the commands that write recordings share: `--format`, `--record PATH` and
//! `--split-minutes`, `--foxglove [HOST:PORT]` and the run's metadata.

use anyhow::Context;
use geom::Mounting;
use record::{Destination, Recorder, RecorderOptions, RunInfo, State};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

/// Where the frames of `run` and `replay` go: stdout (`--format`), a recording, the live view.
#[derive(Debug, Clone, clap::Args)]
pub struct OutputArgs {
    /// Output: a status line per second of (recorded) time (text) or one JSON object per scan
    /// (jsonl).
    #[arg(long, value_enum, default_value_t = crate::outputs::Format::Text)]
    pub format: crate::outputs::Format,
    #[command(flatten)]
    pub record: RecordArgs,
    #[command(flatten)]
    pub live: LiveArgs,
}

/// `--record PATH` and `--split-minutes N`.
#[derive(Debug, Clone, clap::Args)]
pub struct RecordArgs {
    /// Record to an MCAP file (a PATH ending in .mcap), or into a directory where each run gets a
    /// new file named by its start time (any other PATH).
    #[arg(long, value_name = "PATH")]
    pub record: Option<PathBuf>,
    /// Start a new file every N minutes when recording into a directory (default 30).
    #[arg(long, value_name = "N", requires = "record", value_parser = crate::values::split_minutes)]
    pub split_minutes: Option<f64>,
    /// Replace an existing `--record FILE.mcap` (refused otherwise).
    #[arg(long, requires = "record")]
    pub overwrite: bool,
    /// The patient, as the clinic identifies them (kept in the recording; `ltgad report` prints
    /// it).
    #[arg(long, value_name = "ID", requires = "record", value_parser = crate::values::label)]
    pub patient: Option<String>,
    /// What the session was (e.g. "week 3, with rollator"), kept in the recording like
    /// `--patient`.
    #[arg(long, value_name = "TEXT", requires = "record", value_parser = crate::values::label)]
    pub session: Option<String>,
}

/// Minutes per file when `--split-minutes` is not given.
pub const DEFAULT_SPLIT_MINUTES: f64 = 30.0;

impl RecordArgs {
    /// Where `--record` points, if given.
    pub fn destination(&self) -> Option<Destination> {
        let path = self.record.clone()?;
        let is_file = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("mcap"));
        Some(if is_file {
            Destination::File(path)
        } else {
            Destination::Directory {
                dir: path,
                split: Duration::from_secs_f64(
                    (self.split_minutes.unwrap_or(DEFAULT_SPLIT_MINUTES) * 60.0).max(1.0),
                ),
            }
        })
    }

    /// Refuses a `--record` file that exists (unless `--overwrite`) or is one of `inputs`.
    pub fn check(&self, inputs: &[&std::path::Path]) -> anyhow::Result<()> {
        match self.destination() {
            Some(Destination::File(path)) => {
                analysis::output::check(&path, inputs, self.overwrite, "--record")
            }
            _ => Ok(()),
        }
    }

    /// Starts the recorder `--record` asks for (none without it); an existing file is refused
    /// unless `--overwrite`. `--patient` and `--session` go into the run record.
    pub fn start(
        &self,
        mut run: RunInfo,
        options: RecorderOptions,
    ) -> anyhow::Result<Option<Recorder>> {
        self.check(&[])?;
        for (key, value) in [
            (record::metadata::PATIENT, &self.patient),
            (record::metadata::SESSION, &self.session),
        ] {
            if let Some(value) = value {
                run.config.insert(key.to_string(), value.clone());
            }
        }
        let Some(destination) = self.destination() else {
            return Ok(None);
        };
        let recorder =
            Recorder::start(destination, run, options).context("cannot start the recording")?;
        eprintln!("recording to {}", recorder.status().path.display());
        Ok(Some(recorder))
    }
}

/// `--foxglove [HOST:PORT]`.
#[derive(Debug, Clone, clap::Args)]
pub struct LiveArgs {
    /// Live view for Foxglove: a WebSocket server with the recording's channels, on
    /// 127.0.0.1:8765 unless an address is given (0.0.0.0:PORT for every interface).
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1, default_missing_value = live::DEFAULT_ADDR, value_parser = crate::values::listen_addr)]
    pub foxglove: Option<String>,
}

impl LiveArgs {
    /// Starts the live view `--foxglove` asks for (none without it).
    pub fn start(&self, mounting: Mounting) -> anyhow::Result<Option<live::LiveView>> {
        let Some(addr) = &self.foxglove else {
            return Ok(None);
        };
        let view = live::LiveView::start(addr, mounting)?;
        let host = addr
            .rsplit_once(':')
            .map_or(addr.as_str(), |(host, _)| host);
        eprintln!("live view for Foxglove on ws://{host}:{}", view.port());
        Ok(Some(view))
    }
}

/// The `ltgad` metadata record of a run of this binary with `mounting` and `config`.
pub fn run_info(mounting: Mounting, config: &[(&str, String)]) -> RunInfo {
    let mut run = RunInfo::new(env!("CARGO_PKG_VERSION"), mounting);
    for (key, value) in config {
        run.config.insert((*key).to_string(), value.clone());
    }
    run
}

/// The `models` metadata record: the model directory and its spec.
pub fn models_fields(models: &infer::Models, dir: &std::path::Path) -> BTreeMap<String, String> {
    BTreeMap::from([
        ("dir".to_string(), dir.display().to_string()),
        ("spec".to_string(), models.spec.document.to_string()),
    ])
}

/// What the status line says about the recording.
pub fn status_note(recorder: &Recorder) -> String {
    let status = recorder.status();
    match status.state {
        State::Stopped(reason) => format!("  RECORDING STOPPED ({reason})"),
        _ => format!("  rec {:.1} MB", status.bytes as f64 / 1e6),
    }
}

/// Finishes a recording and says how it went; false when it had stopped early.
pub fn finish(recorder: Recorder) -> bool {
    match recorder.finish() {
        Ok(status) => {
            eprintln!(
                "recorded {} messages in {} file(s), {:.2} MB{}; last file {}",
                status.messages,
                status.files,
                status.bytes as f64 / 1e6,
                if status.dropped > 0 {
                    format!(
                        " ({} messages dropped: the disk could not keep up)",
                        status.dropped
                    )
                } else {
                    String::new()
                },
                status.path.display()
            );
            true
        }
        Err(e) => {
            eprintln!("ltgad: warning: {e}; the file keeps what was written before");
            false
        }
    }
}
