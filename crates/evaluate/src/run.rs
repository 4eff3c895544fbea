//! Evaluating models on recordings: every tracking segment (valid.txt) is tracked from zero
//! state and the gait classified from the tracked centres (end to end); every gait segment
//! (gait_valid.txt) is also classified from the annotated centres. Tracking counts the frames
//! whose two annotated centres lie inside the box; gait counts the frames with a gait label
//! inside a gait segment.

use crate::metrics::{
    gait_summary, leg_errors, swapped, tracking_summary, GaitSummary, TrackingSummary,
};
use analysis::period::FramePeriod;
use analysis::track::{track_recordings, Tracking};
use dataset::read_recording;
use geom::{GaitState, Raster};
use infer::{Models, RuntimeOptions};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The metrics of one recording, or of all together.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingReport {
    /// Tracking accuracy of the tracker's decoded centres.
    pub tracking: TrackingSummary,
    /// Tracking accuracy of the legs the runtime outputs: filtered and averaged over
    /// ±[`infer::DEFAULT_SMOOTHING_MS`] (what `ltgad run` prints and records).
    pub legs: TrackingSummary,
    /// Gait from the tracked centres.
    pub gait: GaitSummary,
    /// Gait from the annotated centres.
    pub gait_from_annotations: GaitSummary,
}

/// The evaluation's JSON: all recordings together, and per recording when asked.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Over all recordings.
    #[serde(flatten)]
    pub all: RecordingReport,
    /// Per recording (folder name), when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub per_recording: Option<BTreeMap<String, RecordingReport>>,
}

/// The frames counted for one recording, before summarising.
#[derive(Default)]
struct Tally {
    errors: Vec<f64>,
    swaps: Vec<bool>,
    leg_errors: Vec<f64>,
    leg_swaps: Vec<bool>,
    gait_pred: Vec<usize>,
    gait_true: Vec<usize>,
    annotated_pred: Vec<usize>,
    annotated_true: Vec<usize>,
}

impl Tally {
    fn extend(&mut self, other: &Tally) {
        self.errors.extend(&other.errors);
        self.swaps.extend(&other.swaps);
        self.leg_errors.extend(&other.leg_errors);
        self.leg_swaps.extend(&other.leg_swaps);
        self.gait_pred.extend(&other.gait_pred);
        self.gait_true.extend(&other.gait_true);
        self.annotated_pred.extend(&other.annotated_pred);
        self.annotated_true.extend(&other.annotated_true);
    }

    fn report(&self) -> RecordingReport {
        RecordingReport {
            tracking: tracking_summary(&self.errors, &self.swaps),
            legs: tracking_summary(&self.leg_errors, &self.leg_swaps),
            gait: gait_summary(&self.gait_pred, &self.gait_true),
            gait_from_annotations: gait_summary(&self.annotated_pred, &self.annotated_true),
        }
    }
}

/// Evaluates the models of `models_dir` on the recordings named by `dirs` (recording folders or
/// folders of recordings), tracking on `threads` threads.
pub fn evaluate(
    dirs: &[PathBuf],
    models_dir: &Path,
    options: &RuntimeOptions,
    per_recording: bool,
    threads: usize,
) -> Result<Report, Box<dyn std::error::Error + Send + Sync>> {
    let mut recordings = Vec::new();
    for dir in dirs {
        for path in dataset::find_recordings(dir)? {
            let name = path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            let rec = read_recording(&path)?;
            if rec.segments().is_empty() {
                let valid = path.join(dataset::files::VALID);
                return Err(format!(
                    "{}: no tracking segment, so nothing to evaluate (expected `start end` lines)",
                    valid.display()
                )
                .into());
            }
            recordings.push((name, rec));
        }
    }
    let raster = Raster::default();
    let inputs: Vec<_> = recordings
        .iter()
        .map(|(_, rec)| (rec, FramePeriod::of_recording(rec)))
        .collect();
    let tracking = Tracking {
        models: models_dir,
        runtime: options,
        threads,
        raster,
        pipeline: infer::PipelineConfig::default(),
    };
    let tracked = track_recordings(&inputs, &tracking)?;
    let mut models = Models::load_for(models_dir, raster, options)?;
    let mut tallies: Vec<Tally> = recordings.iter().map(|_| Tally::default()).collect();
    let codes: Vec<Vec<u8>> = recordings
        .iter()
        .map(|(_, rec)| rec.usable_gait_codes())
        .collect();
    let owners = tracked
        .iter()
        .enumerate()
        .flat_map(|(r, segments)| segments.iter().map(move |s| (r, s)));
    for (r, segment) in owners {
        let (seg, track) = (&segment.range, &segment.track);
        let rec = &recordings[r].1;
        let tally = &mut tallies[r];
        for (k, frame) in (seg.start..=seg.end).enumerate() {
            let truth = &rec.centers()[frame];
            let inside = [(truth[0], truth[1]), (truth[2], truth[3])]
                .iter()
                .all(|&(x, y)| {
                    raster
                        .bbox
                        .contains_with_margin(f64::from(x), f64::from(y), 0.0)
                });
            if inside {
                tally.errors.extend(leg_errors(&track.decoded[k], truth));
                tally.swaps.push(swapped(&track.decoded[k], truth));
                let legs = &segment.frames[k].prediction.legs;
                let out = [legs.right.x, legs.right.y, legs.left.x, legs.left.y].map(|v| v as f32);
                tally.leg_errors.extend(leg_errors(&out, truth));
                tally.leg_swaps.push(swapped(&out, truth));
            }
            // Code 0 (unlabelled) has no state: only labelled frames count.
            if let Some(state) = GaitState::from_code(codes[r][frame]) {
                tally
                    .gait_pred
                    .push(GaitState::most_probable(&track.gait_logits[k]).index());
                tally.gait_true.push(state.index());
            }
        }
    }
    for (r, (_, rec)) in recordings.iter().enumerate() {
        let period = inputs[r].1;
        for s in rec.gait_segments() {
            let logits = models.gait_logits(&rec.centers()[s.start..=s.end], period.ms)?;
            for (k, frame) in (s.start..=s.end).enumerate() {
                if let Some(state) = GaitState::from_code(codes[r][frame]) {
                    tallies[r]
                        .annotated_pred
                        .push(GaitState::most_probable(&logits[k]).index());
                    tallies[r].annotated_true.push(state.index());
                }
            }
        }
    }
    let mut all = Tally::default();
    tallies.iter().for_each(|t| all.extend(t));
    let per_recording = per_recording.then(|| {
        recordings
            .iter()
            .zip(&tallies)
            .map(|((name, _), t)| (name.clone(), t.report()))
            .collect()
    });
    Ok(Report {
        all: all.report(),
        per_recording,
    })
}
