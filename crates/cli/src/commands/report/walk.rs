//! From LTGAD recordings to analysed walks: every tracking segment tracked in batch from zero
//! state, its phases decoded (raw, online or offline chain smoother), the gait analysed; the data
//! quality counted; and, where the recording has gait labels, the same parameters from the
//! annotated phases over the same frames.

use super::compare::{compare, Comparison};
use anyhow::{Context, Result};
use gait::{Analysis, ChainConfig, Config, Sample};
use geom::{GaitState, Raster};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// How per-frame phases are made from the gait network's probabilities.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phases {
    /// The most probable phase of each frame.
    Raw,
    /// The fixed-lag chain smoother of the live pipeline.
    Online,
    /// The offline Viterbi path along the chain.
    Offline,
}

impl Phases {
    /// Every kind, for comparisons.
    pub const ALL: [Phases; 3] = [Phases::Raw, Phases::Online, Phases::Offline];
}

/// A smoother choice with its lag.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Decoder {
    /// Which smoother.
    pub phases: Phases,
    /// Lag of the online smoother, frames.
    pub lag_frames: usize,
    /// The training's class weights, undone before decoding (`None`: probabilities as the
    /// network gives them).
    pub class_weights: Option<[f32; 4]>,
    /// The chain's phase durations.
    #[serde(skip)]
    pub chain: ChainConfig,
}

impl Decoder {
    /// The phases of one segment's probabilities.
    pub fn decode(&self, probabilities: &[[f32; 4]]) -> Result<Vec<GaitState>> {
        let unweighted: Vec<[f32; 4]>;
        let probabilities = match &self.class_weights {
            Some(w) => {
                unweighted = probabilities
                    .iter()
                    .map(|p| gait::unweight(*p, w))
                    .collect();
                &unweighted
            }
            None => probabilities,
        };
        Ok(match self.phases {
            Phases::Raw => probabilities.iter().map(argmax).collect(),
            Phases::Online => gait::smooth(probabilities, &self.chain, self.lag_frames)?,
            Phases::Offline => gait::viterbi(probabilities, &self.chain)?,
        })
    }

    /// Its name among the compared decoders: `raw`, `online` or `offline`, with `+unweighted`
    /// when it undoes the class weights.
    pub fn key(&self) -> String {
        let base = match self.phases {
            Phases::Raw => "raw",
            Phases::Online => "online",
            Phases::Offline => "offline",
        };
        let suffix = if self.class_weights.is_some() {
            "+unweighted"
        } else {
            ""
        };
        format!("{base}{suffix}")
    }

    /// The same decoder with another smoother and class weights.
    pub fn with(self, phases: Phases, class_weights: Option<[f32; 4]>) -> Decoder {
        Decoder {
            phases,
            class_weights,
            ..self
        }
    }
}

/// The most probable phase (the first on ties).
pub fn argmax(p: &[f32; 4]) -> GaitState {
    GaitState::ALL[(1..4).fold(0, |b, i| if p[i] > p[b] { i } else { b })]
}

/// One tracked frame.
#[derive(Debug, Clone, Copy)]
pub struct Tracked {
    /// Frame index in the recording.
    pub frame: usize,
    /// Time, s (frame index × period).
    pub time_s: f64,
    /// Tracking segment (index into valid.txt).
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
    /// Recording name (folder name).
    pub name: String,
    /// Where it was read from.
    pub source: PathBuf,
    /// Duration of the recording, s.
    pub duration_s: f64,
    /// Tracked frames.
    pub frames: Vec<Tracked>,
    /// The gait analysis.
    pub analysis: Analysis,
    /// Data quality.
    pub quality: Quality,
    /// Against the recording's gait labels, if it has any.
    pub vs_annotations: Option<Comparison>,
}

/// What `report` needs to analyse recordings.
pub struct Settings<'a> {
    /// Model directory.
    pub models: &'a Path,
    /// ONNX Runtime options.
    pub runtime: infer::RuntimeOptions,
    /// Tracking threads.
    pub threads: usize,
    /// Time between frames, s.
    pub period_s: f64,
    /// The phase decoder.
    pub decoder: Decoder,
    /// The models' training class weights.
    pub class_weights: Option<[f32; 4]>,
    /// Undo the class weights of the models that made the probabilities.
    pub unweight: bool,
    /// The analysis thresholds.
    pub config: Config,
}

/// Reads the recordings under `dirs`, tracks and analyses them.
pub fn walks(dirs: &[PathBuf], settings: &Settings) -> Result<Vec<Walk>> {
    let mut recordings = Vec::new();
    for dir in dirs {
        for path in dataset::find_recordings(dir)? {
            let rec = dataset::read_recording(&path)?;
            recordings.push((path, rec));
        }
    }
    let raster = Raster::default();
    let mut segments: Vec<Vec<&[[f32; 2]]>> = Vec::new();
    for (_, rec) in &recordings {
        for s in rec.segments() {
            segments.push((s.start..=s.end).map(|i| rec.frame_points(i)).collect());
        }
    }
    let tracks = infer::track_segments(
        settings.models,
        raster,
        &settings.runtime,
        &segments,
        settings.threads,
    )
    .with_context(|| format!("tracking with the models of {}", settings.models.display()))?;
    let mut tracks = tracks.into_iter().zip(segments.iter());
    let mut out = Vec::new();
    for (path, rec) in &recordings {
        let mut frames = Vec::new();
        let mut probabilities = Vec::new();
        for (k, s) in rec.segments().iter().enumerate() {
            let (track, points) = tracks.next().expect("one track per segment");
            let per_frame = infer::frames_of(
                &track,
                points,
                settings.period_s * 1000.0,
                k as u64,
                &raster,
                &infer::PipelineConfig::default(),
            );
            let p: Vec<[f32; 4]> = per_frame
                .iter()
                .map(|f| f.prediction.gait.probabilities)
                .collect();
            let phases = settings.decoder.decode(&p)?;
            let d = settings.decoder;
            let top = d.with(Phases::Raw, d.class_weights).decode(&p)?;
            let decoded = phases.into_iter().zip(top);
            for ((i, f), (phase, top)) in (s.start..=s.end).zip(&per_frame).zip(decoded) {
                let f = &f.prediction;
                let (r, l) = (&f.legs.right, &f.legs.left);
                frames.push(Tracked {
                    frame: i,
                    time_s: i as f64 * settings.period_s,
                    segment: k as u64,
                    legs: [r.x, r.y, l.x, l.y],
                    occluded: [r.occluded, l.occluded],
                    probabilities: f.gait.probabilities,
                    top,
                    phase,
                });
            }
            probabilities.push(p);
        }
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let analysis = gait::analyse(&samples(&frames), &settings.config)
            .with_context(|| format!("analysing {}", path.display()))?;
        let quality = quality_of(
            &frames,
            rec.frames(),
            rec.segments().len().saturating_sub(1),
            (rec.frames() - frames.len()) as f64 * settings.period_s,
        );
        let vs_annotations = match rec.gait() {
            Some(_) => Some(compare(rec, &frames, &probabilities, settings)?),
            None => None,
        };
        out.push(Walk {
            name,
            source: path.clone(),
            duration_s: rec.frames() as f64 * settings.period_s,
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
