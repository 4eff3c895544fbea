//! The report's numbers: every walk analysed, as the document `ltgad report --json` prints and
//! `ltgad.analyse` returns, so both give the same values.

use crate::about::About;
use crate::compare::Comparison;
use crate::decode::Decoder;
use crate::mcap::mcap_walk;
use crate::period::FramePeriod;
use crate::walk::{ltgad_walks, Quality, Settings, Walk};
use anyhow::Result;
use gait::accuracy::ParameterAccuracy;
use gait::Config;
use serde::Serialize;
use std::path::PathBuf;

/// The walks to analyse.
#[derive(Debug, Clone, Default)]
pub struct Inputs {
    /// MCAP recordings of `ltgad run --record` (their recorded predictions are analysed).
    pub files: Vec<PathBuf>,
    /// LTGAD recording folders, or folders of recordings (each tracked in batch).
    pub dirs: Vec<PathBuf>,
    /// The patient of every walk, in place of what the recordings say.
    pub patient: Option<String>,
    /// The session of every walk, in place of what the recordings say.
    pub session: Option<String>,
}

/// Analyses every input walk: the MCAP recordings first, then the LTGAD recordings.
pub fn analyse(inputs: &Inputs, settings: &Settings) -> Result<Vec<Walk>> {
    let mut walks = Vec::new();
    for file in &inputs.files {
        walks.push(mcap_walk(file, settings)?);
    }
    if !inputs.dirs.is_empty() {
        walks.extend(ltgad_walks(&inputs.dirs, settings)?);
    }
    for w in &mut walks {
        w.about
            .told(inputs.patient.as_deref(), inputs.session.as_deref());
    }
    Ok(walks)
}

/// The report document.
#[derive(Debug, Clone, Serialize)]
pub struct Document {
    /// The program and version that made it.
    pub generator: String,
    /// The model directory (LTGAD recordings), or `(recorded predictions)`.
    pub models: String,
    /// The phase decoder.
    pub decoder: Decoder,
    /// The decoder's name in each walk's `vs_annotations.decoders`.
    pub decoder_key: String,
    /// The analysis thresholds.
    pub config: Config,
    /// How accurate the gait parameters are on patients the models never saw (measured with
    /// held-out patients; each parameter missing its target carries a caveat).
    pub accuracy: Vec<Accuracy>,
    /// The walks.
    pub walks: Vec<WalkNumbers>,
}

/// One parameter's measured accuracy and, where it misses its target, the caveat.
#[derive(Debug, Clone, Serialize)]
pub struct Accuracy {
    /// What was measured.
    #[serde(flatten)]
    pub measured: ParameterAccuracy,
    /// Within its target on enough held-out recordings (five of six).
    pub meets_target: bool,
    /// What a reader must know when it does not.
    pub caveat: Option<String>,
}

impl Accuracy {
    /// Every parameter's, from the gait crate's measurement.
    pub fn all() -> Vec<Accuracy> {
        gait::accuracy::measured()
            .into_iter()
            .map(|measured| Accuracy {
                meets_target: measured.meets_target(),
                caveat: measured.caveat(),
                measured,
            })
            .collect()
    }
}

/// One walk's numbers.
#[derive(Debug, Clone, Serialize)]
pub struct WalkNumbers {
    /// Recording name.
    pub name: String,
    /// Where it was read from.
    pub source: String,
    /// The patient, the session, whether it is simulated.
    pub recording: About,
    /// Duration, s.
    pub duration_s: f64,
    /// Time between frames, s.
    pub period_s: f64,
    /// The frame period and where it came from.
    pub period: FramePeriod,
    /// The name of the decoder its phases came from (its key in `vs_annotations.decoders`).
    pub decoder_key: String,
    /// What a reader must know about how the recording was read.
    pub notes: Vec<String>,
    /// The gait parameters.
    pub summary: gait::Summary,
    /// How much of the recording they rest on.
    pub data_quality: Quality,
    /// Walking bouts.
    pub bouts: Vec<gait::Bout>,
    /// Turns.
    pub turns: Vec<gait::Turn>,
    /// Strides.
    pub strides: Vec<gait::Stride>,
    /// Steps.
    pub steps: Vec<gait::Step>,
    /// Against the recording's gait annotations, if it has any.
    pub vs_annotations: Option<Comparison>,
}

impl Document {
    /// The document of `walks` analysed with `settings`, made by `generator`.
    pub fn new(generator: String, walks: &[Walk], settings: &Settings) -> Document {
        Document {
            generator,
            models: settings.models.display().to_string(),
            decoder: settings.decoder,
            decoder_key: settings.decoder.key(),
            config: settings.config,
            accuracy: Accuracy::all(),
            walks: walks
                .iter()
                .map(|w| WalkNumbers {
                    name: w.name.clone(),
                    source: w.source.display().to_string(),
                    recording: w.about.clone(),
                    duration_s: w.duration_s,
                    period_s: w.period.seconds(),
                    period: w.period,
                    decoder_key: w.decoder.key(),
                    notes: w.notes.clone(),
                    summary: w.analysis.summary,
                    data_quality: w.quality,
                    bouts: w.analysis.bouts.clone(),
                    turns: w.analysis.turns.clone(),
                    strides: w.analysis.strides.clone(),
                    steps: w.analysis.steps.clone(),
                    vs_annotations: w.vs_annotations.clone(),
                })
                .collect(),
        }
    }
}
