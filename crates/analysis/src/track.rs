//! Tracking recordings in batch: the one definition of "read, split into tracking segments, track
//! every segment from zero state, post-process as the live pipeline does", used by the report,
//! the evaluation and the Python binding's `Tracker.track`.

use crate::period::FramePeriod;
use dataset::{Recording, Segment};
use geom::Raster;
use infer::{Frame, PipelineConfig, RuntimeOptions, SegmentTrack};
use std::path::Path;

/// How to track.
#[derive(Debug, Clone)]
pub struct Tracking<'a> {
    /// Model directory.
    pub models: &'a Path,
    /// ONNX Runtime options.
    pub runtime: &'a RuntimeOptions,
    /// Tracking threads (at least one is used).
    pub threads: usize,
    /// The models' raster (their input image and label grid).
    pub raster: Raster,
    /// The live pipeline's occlusion and filter settings.
    pub pipeline: PipelineConfig,
}

/// One tracking segment (a line of valid.txt), tracked.
#[derive(Debug, Clone)]
pub struct TrackedSegment {
    /// Its frames in the recording.
    pub range: Segment,
    /// Its index among the recording's segments (the `segment` of its frames).
    pub index: u64,
    /// What the graphs said, frame by frame.
    pub track: SegmentTrack,
    /// The frames as the live pipeline would have produced them, frame `k` at `k × period`.
    pub frames: Vec<Frame>,
}

/// Tracks every segment of every recording (each with its frame period) on `tracking.threads`
/// threads; per recording, its segments in order.
pub fn track_recordings(
    recordings: &[(&Recording, FramePeriod)],
    tracking: &Tracking,
) -> Result<Vec<Vec<TrackedSegment>>, infer::Error> {
    let raster = tracking.raster;
    let mut points: Vec<infer::SegmentFrames> = Vec::new();
    for (rec, period) in recordings {
        for s in rec.segments() {
            points.push(infer::SegmentFrames {
                frames: (s.start..=s.end).map(|i| rec.frame_points(i)).collect(),
                period_ms: period.ms,
            });
        }
    }
    let tracks = infer::track_segments(
        tracking.models,
        raster,
        tracking.runtime,
        &points,
        tracking.threads,
    )?;
    let mut tracks = tracks.into_iter().zip(&points);
    let mut out = Vec::with_capacity(recordings.len());
    for (rec, period) in recordings {
        let mut segments = Vec::with_capacity(rec.segments().len());
        for (k, s) in rec.segments().iter().enumerate() {
            let (track, pts) = tracks.next().expect("one track per segment");
            let frames = infer::frames_of(
                &track,
                &pts.frames,
                period.ms,
                k as u64,
                &raster,
                &tracking.pipeline,
            );
            segments.push(TrackedSegment {
                range: *s,
                index: k as u64,
                track,
                frames,
            });
        }
        out.push(segments);
    }
    Ok(out)
}

/// The folder name of a recording path (the path itself when it has none).
pub fn name_of(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
