//! From LTGAD recordings to analysed walks: every tracking segment tracked in batch from zero
//! state, its phases decoded (raw, online or offline chain smoother), the gait analysed; the data
//! quality counted; and, where the recording has gait labels, the same parameters from the
//! annotated phases over the same frames.

use crate::about::About;
use crate::compare::{compare, Comparison};
use crate::decode::Decoder;
use crate::period::FramePeriod;
use crate::track::{name_of, track_recordings, Tracking};
use anyhow::{Context, Result};
use gait::{Analysis, Config, Sample};
use geom::GaitState;
use serde::Serialize;
use std::path::PathBuf;

/// One tracked frame.
#[derive(Debug, Clone, Copy)]
pub struct Tracked {
    /// Frame index in the recording.
    pub frame: usize,
    /// Time, s, from the start of the recording (continuous across tracking segments).
    pub time_s: f64,
    /// Tracking segment (index into valid.txt, or a run between discontinuities).
    pub segment: u64,
    /// Filtered leg centres `x_r, y_r, x_l, y_l`, m.
    pub legs: [f64; 4],
    /// Occluded flags (right, left).
    pub occluded: [bool; 2],
    /// Phase probabilities.
    pub probabilities: [f32; 4],
    /// The most probable phase (after undoing the class weights, when the decoder does).
    pub top: GaitState,
    /// The decoded phase.
    pub phase: GaitState,
}

/// A phase probability below this marks a low-confidence frame.
pub const LOW_CONFIDENCE: f32 = 0.5;

/// How much of the recording the numbers rest on.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Quality {
    /// Frames in the recording.
    pub frames: usize,
    /// Frames tracked (inside valid.txt segments).
    pub tracked_frames: usize,
    /// Discontinuities between tracked segments.
    pub gaps: usize,
    /// Time not tracked, s.
    pub untracked_s: f64,
    /// Tracked frames with a leg occluded (no laser point on it, or a low tracker confidence), %.
    pub occluded_pct: f64,
    /// Tracked frames whose most probable phase has a probability below 0.5, %.
    pub low_confidence_pct: f64,
    /// Tracked frames whose decoded phase differs from the most probable one, %.
    pub smoothed_pct: f64,
}

/// One analysed walk.
#[derive(Debug, Clone)]
pub struct Walk {
    /// Recording name (folder or file name).
    pub name: String,
    /// Where it was read from.
    pub source: PathBuf,
    /// The patient, the session, whether it is simulated.
    pub about: About,
    /// Duration of the recording, s.
    pub duration_s: f64,
    /// The time between its frames, and where that came from.
    pub period: FramePeriod,
    /// The phase decoder its phases came from (the class weights undone are those of the models
    /// that made its probabilities).
    pub decoder: Decoder,
    /// What a reader must know about how it was read (an assumed period, a recording cut short,
    /// a sensor clock that restarted), in plain words.
    pub notes: Vec<String>,
    /// Tracked frames.
    pub frames: Vec<Tracked>,
    /// The gait analysis.
    pub analysis: Analysis,
    /// Data quality.
    pub quality: Quality,
    /// Against the recording's gait labels, if it has any.
    pub vs_annotations: Option<Comparison>,
}

/// What analysing recordings needs.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Model directory (for LTGAD recordings; MCAP recordings carry their predictions).
    pub models: PathBuf,
    /// ONNX Runtime options.
    pub runtime: infer::RuntimeOptions,
    /// Tracking threads.
    pub threads: usize,
    /// A frame period for LTGAD recordings that overrides theirs (`None`: each its own).
    pub period: Option<FramePeriod>,
    /// The phase decoder (its chain's period is set per recording).
    pub decoder: Decoder,
    /// The models' training class weights.
    pub class_weights: Option<[f32; 4]>,
    /// Undo the class weights of the models that made the probabilities.
    pub unweight: bool,
    /// The analysis thresholds.
    pub config: Config,
}

impl Settings {
    /// The decoder for frames `period` apart.
    pub fn decoder_at(&self, period: FramePeriod) -> Decoder {
        let mut d = self.decoder;
        d.chain.period_s = period.seconds();
        d
    }
}

/// Reads the LTGAD recordings under `dirs` (recording folders or folders of recordings), tracks
/// and analyses them.
pub fn ltgad_walks(dirs: &[PathBuf], settings: &Settings) -> Result<Vec<Walk>> {
    let mut recordings = Vec::new();
    for dir in dirs {
        for path in dataset::find_recordings(dir)? {
            let rec = dataset::read_recording(&path)?;
            let period = FramePeriod::for_recording(&rec, settings.period);
            recordings.push((path, rec, period));
        }
    }
    let tracking = Tracking {
        models: &settings.models,
        runtime: &settings.runtime,
        threads: settings.threads,
        raster: geom::Raster::default(),
        pipeline: infer::PipelineConfig::default(),
    };
    let inputs: Vec<_> = recordings.iter().map(|(_, r, p)| (r, *p)).collect();
    let tracked = track_recordings(&inputs, &tracking)
        .with_context(|| format!("tracking with the models of {}", settings.models.display()))?;
    let mut out = Vec::new();
    for ((path, rec, period), segments) in recordings.iter().zip(tracked) {
        let decoder = settings.decoder_at(*period);
        let mut frames = Vec::new();
        let mut probabilities = Vec::new();
        for s in &segments {
            let p: Vec<[f32; 4]> = s
                .frames
                .iter()
                .map(|f| f.prediction.gait.probabilities)
                .collect();
            let phases = decoder.decode(&p)?;
            let top = decoder.most_probable(&p);
            let per_frame = (s.range.start..=s.range.end).zip(&s.frames);
            for ((i, f), (phase, top)) in per_frame.zip(phases.into_iter().zip(top)) {
                let f = &f.prediction;
                let (r, l) = (&f.legs.right, &f.legs.left);
                frames.push(Tracked {
                    frame: i,
                    time_s: i as f64 * period.seconds(),
                    segment: s.index,
                    legs: [r.x, r.y, l.x, l.y],
                    occluded: [r.occluded, l.occluded],
                    probabilities: f.gait.probabilities,
                    top,
                    phase,
                });
            }
            probabilities.push(p);
        }
        let analysis = gait::analyse(&samples(&frames), &settings.config)
            .with_context(|| format!("analysing {}", path.display()))?;
        let quality = quality_of(
            &frames,
            rec.frames(),
            rec.segments().len().saturating_sub(1),
            (rec.frames() - frames.len()) as f64 * period.seconds(),
        );
        let vs_annotations = match rec.gait() {
            Some(_) => Some(compare(rec, &frames, &probabilities, settings, decoder)?),
            None => None,
        };
        out.push(Walk {
            name: name_of(path),
            source: path.clone(),
            about: About::default(),
            duration_s: rec.frames() as f64 * period.seconds(),
            period: *period,
            decoder,
            notes: period.note().into_iter().collect(),
            frames,
            analysis,
            quality,
            vs_annotations,
        });
    }
    Ok(out)
}

/// The analysis input of tracked frames: legs only where not occluded.
pub fn samples(frames: &[Tracked]) -> Vec<Sample> {
    frames
        .iter()
        .map(|f| {
            let mut legs = f.legs;
            if f.occluded[0] {
                legs[..2].fill(f64::NAN);
            }
            if f.occluded[1] {
                legs[2..].fill(f64::NAN);
            }
            Sample {
                time_s: f.time_s,
                state: Some(f.phase),
                legs,
                segment: f.segment,
            }
        })
        .collect()
}

/// The data quality of `frames` out of `total` frames, with `gaps` restarts and `untracked_s`
/// seconds not tracked.
pub fn quality_of(frames: &[Tracked], total: usize, gaps: usize, untracked_s: f64) -> Quality {
    let n = frames.len().max(1) as f64;
    let pct = |count: usize| 100.0 * count as f64 / n;
    Quality {
        frames: total,
        tracked_frames: frames.len(),
        gaps,
        untracked_s,
        occluded_pct: pct(frames.iter().filter(|f| f.occluded.contains(&true)).count()),
        low_confidence_pct: pct(frames
            .iter()
            .filter(|f| f.probabilities.iter().all(|&p| p < LOW_CONFIDENCE))
            .count()),
        smoothed_pct: pct(frames.iter().filter(|f| f.top != f.phase).count()),
    }
}
