//! Parameters from predicted phases against parameters from the recording's annotated phases,
//! over the same frames: the tracked frames that carry a usable gait label. Both analyses break
//! at the same unlabelled frames and segment changes, so they see the same stretches of walking.

use crate::decode::{Decoder, Phases};
use crate::walk::{samples, Settings, Tracked};
use anyhow::{Context, Result};
use dataset::Recording;
use gait::{Sample, Stride, Summary, Turn};
use geom::GaitState;
use serde::Serialize;
use std::collections::BTreeMap;

/// Predicted minus annotated.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Errors {
    /// Cadence, steps/min.
    pub cadence_steps_per_min: Option<f64>,
    /// Mean double support, percentage points.
    pub double_support_pct: Option<f64>,
    /// Mean stride time, s.
    pub stride_time_s: Option<f64>,
}

/// One decoder against the annotations.
#[derive(Debug, Clone, Serialize)]
pub struct Decoded {
    /// Labelled frames whose decoded phase is the label, %.
    pub phase_accuracy_pct: f64,
    /// The parameters from the decoded phases.
    pub summary: Summary,
    /// Their errors.
    pub error: Errors,
}

/// What the predicted phases are compared with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reference {
    /// The recording's hand-made annotations (LTGAD `gait_states.csv`).
    Annotations,
    /// The built-in simulator's exact truth (an MCAP recording's `/truth`).
    SimulatorTruth,
}

/// What a walk is compared with, frame by frame: the phase code (0: no label) and the leg
/// centres (`[0; 4]`: none) of each frame, indexed by [`Tracked::frame`].
#[derive(Debug, Clone, Copy)]
pub struct Labels<'a> {
    /// Where they come from.
    pub reference: Reference,
    /// Phase codes, 0 where unlabelled.
    pub codes: &'a [u8],
    /// Leg centres `[x_right, y_right, x_left, y_left]`.
    pub centres: &'a [[f32; 4]],
    /// The walk's name (for errors).
    pub name: &'a str,
}

/// A walk against its annotations.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// What the walk was compared with.
    pub reference: Reference,
    /// Frames compared (tracked and labelled).
    pub frames: usize,
    /// The parameters from the annotated phases (and annotated leg centres).
    pub annotated: Summary,
    /// The strides of the annotated phases, with their heading changes and exclusions.
    pub annotated_strides: Vec<Stride>,
    /// The turns of the annotated phases and centres.
    pub annotated_turns: Vec<Turn>,
    /// Per decoder: `raw`, `online` (the report's lag), `offline`, each also `+unweighted` (the
    /// training class weights undone); `online@N`: lag N frames with the report's weighting.
    pub decoders: BTreeMap<String, Decoded>,
}

/// Lags (frames) of the online smoother compared besides the report's own.
const SHORT_LAGS: [usize; 3] = [0, 2, 4];

/// Compares every decoder (each smoother, with and without the class weights undone) on `rec`'s
/// labelled frames. `probabilities` are per tracking segment; `base` is the report's decoder at
/// the recording's frame period.
pub fn compare(
    rec: &Recording,
    frames: &[Tracked],
    probabilities: &[Vec<[f32; 4]>],
    settings: &Settings,
    base: Decoder,
) -> Result<Comparison> {
    let codes = rec.usable_gait_codes();
    let labels = Labels {
        reference: Reference::Annotations,
        codes: &codes,
        centres: rec.centers(),
        name: rec.name(),
    };
    compare_with(labels, frames, probabilities, settings, base)
}

/// [`compare`] against any per-frame labels.
pub fn compare_with(
    given: Labels<'_>,
    frames: &[Tracked],
    probabilities: &[Vec<[f32; 4]>],
    settings: &Settings,
    base: Decoder,
) -> Result<Comparison> {
    let labels = given.codes;
    let annotated: Vec<Sample> = frames
        .iter()
        .map(|f| {
            let c = given.centres[f.frame].map(f64::from);
            let legs = if c == [0.0; 4] { [f64::NAN; 4] } else { c };
            Sample {
                legs,
                ..Sample::phase_only(f.time_s, GaitState::from_code(labels[f.frame]), f.segment)
            }
        })
        .collect();
    let analysis = gait::analyse(&annotated, &settings.config)
        .with_context(|| format!("analysing the labels of {}", given.name))?;
    let truth = analysis.summary;
    let mut decoders = BTreeMap::new();
    let mut weightings = vec![None];
    if settings.class_weights.is_some() {
        weightings.push(settings.class_weights);
    }
    for weights in weightings {
        for phases in Phases::ALL {
            let decoder = base.with(phases, weights);
            let result = decoded(labels, frames, probabilities, settings, decoder, &truth)
                .with_context(|| format!("analysing {}", given.name))?;
            decoders.insert(decoder.key(), result);
        }
    }
    // The online smoother at shorter lags, with the report's weighting: what live use costs.
    for lag in SHORT_LAGS.iter().filter(|&&l| l < base.lag_frames) {
        let decoder = Decoder {
            lag_frames: *lag,
            ..base.with(Phases::Online, base.class_weights)
        };
        let result = decoded(labels, frames, probabilities, settings, decoder, &truth)
            .with_context(|| format!("analysing {}", given.name))?;
        decoders.insert(format!("online@{lag}"), result);
    }
    Ok(Comparison {
        reference: given.reference,
        frames: frames.iter().filter(|f| labels[f.frame] > 0).count(),
        annotated: truth,
        annotated_strides: analysis.strides,
        annotated_turns: analysis.turns,
        decoders,
    })
}

/// One decoder's phases and parameters on the labelled frames.
fn decoded(
    labels: &[u8],
    frames: &[Tracked],
    probabilities: &[Vec<[f32; 4]>],
    settings: &Settings,
    decoder: Decoder,
    truth: &Summary,
) -> Result<Decoded> {
    let mut tracked = frames.to_vec();
    let mut decoded = Vec::with_capacity(frames.len());
    for p in probabilities {
        decoded.extend(decoder.decode(p)?);
    }
    for (f, phase) in tracked.iter_mut().zip(decoded) {
        f.phase = phase;
    }
    let mut predicted = samples(&tracked);
    let (mut correct, mut compared) = (0, 0);
    for (s, f) in predicted.iter_mut().zip(&tracked) {
        match GaitState::from_code(labels[f.frame]) {
            Some(l) => {
                correct += usize::from(l == f.phase);
                compared += 1;
            }
            None => s.state = None,
        }
    }
    let summary = gait::analyse(&predicted, &settings.config)?.summary;
    let diff = |a: Option<f64>, b: Option<f64>| a.zip(b).map(|(a, b)| a - b);
    let mean = |s: Option<gait::Stat>| s.map(|s| s.mean);
    let error = Errors {
        cadence_steps_per_min: diff(summary.cadence_steps_per_min, truth.cadence_steps_per_min),
        double_support_pct: diff(
            mean(summary.double_support_pct),
            mean(truth.double_support_pct),
        ),
        stride_time_s: diff(mean(summary.stride_time_s), mean(truth.stride_time_s)),
    };
    Ok(Decoded {
        phase_accuracy_pct: 100.0 * correct as f64 / compared.max(1) as f64,
        summary,
        error,
    })
}
