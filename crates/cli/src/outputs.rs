//! Where the pipeline's results go in `ltgad run` and `ltgad replay`, wired once: every frame is
//! analysed for gait, recorded, published on the live view and printed, in that order, and every
//! completed stride's parameters go to the recording and the live view.

use crate::live_gait::GaitChannel;
use crate::recording;
use crate::sim_truth::TruthFeed;
use record::{GaitParameters, Prediction, Recorder};
use std::io::Write;

/// Per-scan output on stdout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A status line per second.
    Text,
    /// One JSON object per scan.
    Jsonl,
}

/// What a frame gave: its recorded form and, when a stride completed, the stride's parameters.
pub struct Emitted {
    /// The frame as recorded.
    pub prediction: Prediction,
    /// The `/gait/parameters` message, if a stride has just completed.
    pub stride: Option<GaitParameters>,
}

/// The destinations of one run: the recording, the live view, the gait analysis and stdout.
pub struct Outputs {
    /// `--record`.
    pub recorder: Option<Recorder>,
    /// `--foxglove`.
    pub view: Option<live::LiveView>,
    /// The live gait analysis (and `--gait-out`).
    pub gait: GaitChannel,
    /// The built-in simulator's truth, matched to each scan (`run --simulate`).
    truth: Option<TruthFeed>,
    format: Format,
    buf: Vec<u8>,
}

impl Outputs {
    /// Outputs printing in `format`.
    pub fn new(
        recorder: Option<Recorder>,
        view: Option<live::LiveView>,
        gait: GaitChannel,
        format: Format,
    ) -> Outputs {
        Outputs {
            recorder,
            view,
            gait,
            truth: None,
            format,
            buf: Vec::with_capacity(1024),
        }
    }

    /// Also records and publishes the simulator's truth of every scan.
    pub fn with_truth(mut self, feed: TruthFeed) -> Outputs {
        self.truth = Some(feed);
        self
    }

    /// A truth read back from a recording: recorded again and published.
    pub fn recorded_truth(&mut self, truth: record::Truth) {
        if let Some(v) = self.view.as_mut() {
            v.truth(&truth);
        }
        if let Some(r) = &self.recorder {
            r.truth(truth);
        }
    }

    /// A sensor is connected: records its description, gives the live view its scan layout and
    /// (re)starts the gait analysis for its scan period.
    pub fn sensor(
        &mut self,
        parameters: &scip::Parameters,
        version: &scip::Version,
        info: Option<&scip::Info>,
    ) -> anyhow::Result<()> {
        self.gait.connected(parameters.scan_period_ms())?;
        if let Some(r) = &self.recorder {
            r.sensor(parameters, version, info);
        }
        if let Some(v) = self.view.as_mut() {
            v.sensor(parameters);
        }
        Ok(())
    }

    /// A scan as received: recorded and published (with the simulator's truth of it, if any).
    pub fn scan(&mut self, scan: &scip::Scan) {
        if let Some(r) = &self.recorder {
            r.scan(scan);
        }
        if let Some(v) = self.view.as_mut() {
            v.scan(scan);
        }
        if let Some(truth) = self.truth.as_mut().and_then(|f| f.take_for(scan)) {
            self.recorded_truth(truth);
        }
    }

    /// A scan read back from a recording: recorded again from its values, and converted to a
    /// driver scan only when the live view is on.
    pub fn recorded_scan(&mut self, scan: &record::RecordedScan) {
        if let Some(r) = &self.recorder {
            r.scan_values(&scan.values());
        }
        if let Some(v) = self.view.as_mut() {
            v.scan(&scan.to_scan());
        }
    }

    /// The pipeline's frame of the last scan, analysed for gait only when a user is in view
    /// (`present`, see [`crate::presence`]); recorded, published and printed either way.
    pub fn frame_seen(&mut self, frame: &infer::Frame, present: bool) -> anyhow::Result<Emitted> {
        let prediction = frame.prediction;
        let stride = if present {
            self.gait.frame(&prediction)?
        } else {
            self.gait.absent();
            None
        };
        if let Some(r) = &self.recorder {
            r.prediction(&prediction);
            if let Some(g) = &stride {
                r.gait_parameters(g);
            }
        }
        if let Some(v) = self.view.as_mut() {
            v.prediction(&prediction);
            if let Some(g) = &stride {
                v.gait_parameters(g);
            }
        }
        self.print(&prediction)?;
        Ok(Emitted { prediction, stride })
    }

    /// Prints `prediction` (jsonl only).
    fn print(&mut self, prediction: &Prediction) -> anyhow::Result<()> {
        if self.format != Format::Jsonl {
            return Ok(());
        }
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, prediction)?;
        self.buf.push(b'\n');
        let mut out = std::io::stdout().lock();
        match out.write_all(&self.buf).and_then(|()| out.flush()) {
            Ok(()) => Ok(()),
            // A closed pipe (`ltgad run | head`) ends the run quietly.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                Err(anyhow::anyhow!("stdout closed"))
            }
            Err(e) => Err(e.into()),
        }
    }

    /// Finishes the recording, if any, and says how it went.
    pub fn finish(self) {
        if let Some(r) = self.recorder {
            recording::finish(r);
        }
    }

    /// Finishes the recording, if any, and says how it went: an error when it stopped early (a
    /// full disk, say), so that the run exits 1.
    pub fn finish_checked(self) -> anyhow::Result<()> {
        match self.recorder.map(recording::finish) {
            Some(false) => {
                anyhow::bail!("the recording stopped before the end of the run (see above)")
            }
            _ => Ok(()),
        }
    }
}
