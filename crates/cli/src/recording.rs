//! What the commands that write recordings share: `--record PATH` and `--split-minutes`, the run's
//! metadata, and the one conversion from the pipeline's [`infer::Frame`] to the recorded
//! [`record::Prediction`] (the same JSON, field for field).

use anyhow::Context;
use geom::{GaitState, Mounting};
use record::{Destination, Gait, Leg, Legs, Prediction, Recorder, RecorderOptions, RunInfo, State};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

/// `--record PATH` and `--split-minutes N`.
#[derive(Debug, Clone, clap::Args)]
pub struct RecordArgs {
    /// Record to an MCAP file (a PATH ending in .mcap), or into a directory where each run gets a
    /// new file named by its start time (any other PATH).
    #[arg(long, value_name = "PATH")]
    pub record: Option<PathBuf>,
    /// Start a new file every N minutes when recording into a directory.
    #[arg(long, value_name = "N", default_value_t = 30.0, requires = "record")]
    pub split_minutes: f64,
}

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
                split: Duration::from_secs_f64((self.split_minutes * 60.0).max(1.0)),
            }
        })
    }

    /// Starts the recorder `--record` asks for (none without it).
    pub fn start(
        &self,
        run: RunInfo,
        options: RecorderOptions,
    ) -> anyhow::Result<Option<Recorder>> {
        let Some(destination) = self.destination() else {
            return Ok(None);
        };
        let recorder =
            Recorder::start(destination, run, options).context("cannot start the recording")?;
        eprintln!("recording to {}", recorder.status().path.display());
        Ok(Some(recorder))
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

/// The recorded form of a pipeline frame.
pub fn prediction_of(frame: &infer::Frame) -> Prediction {
    let leg = |l: &infer::Leg| Leg {
        x: l.x,
        y: l.y,
        vx: l.vx,
        vy: l.vy,
        confidence: l.confidence,
        occluded: l.occluded,
    };
    Prediction {
        timestamp_ms: frame.timestamp_ms,
        host_time_ns: frame.host_time_ns,
        segment: frame.segment,
        legs: Legs {
            right: leg(&frame.legs.right),
            left: leg(&frame.legs.left),
        },
        gait: Gait {
            phase: GaitState::from_code(frame.gait.code).unwrap_or(GaitState::Lds),
            probabilities: frame.gait.probabilities,
        },
        latency_us: frame.latency_us,
    }
}

/// What the status line says about the recording.
pub fn status_note(recorder: &Recorder) -> String {
    let status = recorder.status();
    match status.state {
        State::Stopped(reason) => format!("  RECORDING STOPPED ({reason})"),
        _ => format!("  rec {:.1} MB", status.bytes as f64 / 1e6),
    }
}

/// Finishes a recording and says how it went.
pub fn finish(recorder: Recorder) {
    match recorder.finish() {
        Ok(status) => eprintln!(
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
        ),
        Err(e) => eprintln!("ltgad: warning: {e}; the file keeps what was written before"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_and_its_prediction_are_the_same_json() {
        let mut frame = infer::Frame {
            timestamp_ms: 5_000_028,
            host_time_ns: 1_765_000_000_123_456_789,
            segment: 3,
            latency_us: 917,
            ..infer::Frame::default()
        };
        frame.legs.right = infer::Leg {
            x: -0.123_456_789_012_3,
            y: 0.654_321,
            vx: 0.1,
            vy: -1e-9,
            confidence: 0.987_654_3,
            occluded: false,
        };
        frame.gait = infer::frame::gait_of(&[0.1, 2.3, -0.4, 0.05]);
        let want = serde_json::to_string(&frame).unwrap();
        let got = serde_json::to_string(&prediction_of(&frame)).unwrap();
        assert_eq!(got, want);
        assert!(
            want.contains(r#""left":{"x":null"#),
            "the default left leg is NaN: {want}"
        );
    }
}
