//! Offline tracking: whole segments at once. The tracker graph runs on [`CHUNK`] frames per
//! call (the CNN batched over them, the LSTM in order inside the graph, state carried between
//! calls); segments are independent (each starts from zero state), so several run in parallel,
//! one model instance and one thread each.

use crate::frame::{gait_of, Frame, PostProcess};
use crate::gait_clock::schedule;
use crate::lag::{half_width, sample, smoothed, Sample};
use crate::models::Models;
use crate::pipeline::PipelineConfig;
use crate::runtime::RuntimeOptions;
use crate::Error;
use geom::{LabelGrid, Raster};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Frames per tracker call in batch mode.
pub const CHUNK: usize = 256;

/// What the graphs say about one segment, frame by frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SegmentTrack {
    /// Decoded centres (`x_r, y_r, x_l, y_l`, m) of the tracker's grids.
    pub decoded: Vec<[f32; 4]>,
    /// Confidence of the cell each centre came from (right, left).
    pub confidence: Vec<[f32; 2]>,
    /// Gait logits from the decoded centres.
    pub gait_logits: Vec<[f32; 4]>,
}

/// Rasterises `frames` (points in m; NaN and `(0, 0)` are no points) into `out`, one image per
/// frame, as float32 0/1 — the tracker's input.
pub fn rasterize_frames(raster: &Raster, frames: &[&[[f32; 2]]], out: &mut Vec<f32>) {
    let px = raster.pixels();
    out.clear();
    out.resize(frames.len() * px, 0.0);
    for (i, points) in frames.iter().enumerate() {
        let image = &mut out[i * px..(i + 1) * px];
        for p in *points {
            if let Some((r, c)) = raster.cell(f64::from(p[0]), f64::from(p[1])) {
                image[r * raster.size + c] = 1.0;
            }
        }
    }
}

impl Models {
    /// Tracks one segment from zero state and classifies its gait from the decoded centres;
    /// frame `k` was taken at `k · period_ms` (the gait graph runs at its own period, see
    /// [`crate::gait_clock`]).
    pub fn track_frames(
        &mut self,
        frames: &[&[[f32; 2]]],
        period_ms: f64,
    ) -> Result<SegmentTrack, Error> {
        let grid = LabelGrid {
            bbox: self.raster.bbox,
            ..LabelGrid::default()
        };
        let mut state = self.tracker.zero_state();
        let mut images = Vec::new();
        let mut out = SegmentTrack::default();
        let mut frame = Frame::default();
        let post = PostProcess::new(grid, Default::default(), Default::default());
        for chunk in frames.chunks(CHUNK) {
            rasterize_frames(&self.raster, chunk, &mut images);
            let grids = self.tracker.run_frames(&images, &mut state)?;
            for g in grids.chunks_exact(self.tracker.frame_out()) {
                let confidence = post.decode(g, &mut frame);
                out.decoded.push(frame.decoded);
                out.confidence.push(confidence);
            }
        }
        out.gait_logits = self.gait_logits(&out.decoded, period_ms)?;
        Ok(out)
    }

    /// Gait logits of a sequence of centres (`x_r, y_r, x_l, y_l`), frame `k` taken at
    /// `k · period_ms` rounded to the millisecond (the resolution of a sensor's time stamps), from
    /// zero state: the graph runs at its own period on centres interpolated between the frames
    /// ([`crate::GaitClock`], [`schedule`]), and each frame gets the logits of the last step due by its time (what the
    /// live pipeline gives the same frames). A delayed graph (`gait.delay_steps` = d) is read in
    /// place: step `t`'s logits are its output at step `t + d`, the last centre held for `d` more
    /// steps so that the sequence's tail is read too.
    pub fn gait_logits(
        &mut self,
        centres: &[[f32; 4]],
        period_ms: f64,
    ) -> Result<Vec<[f32; 4]>, Error> {
        let (mut steps, last) = schedule(centres, period_ms, self.spec.gait_period_ms);
        let delay = self.spec.gait_delay_steps;
        if let Some(&held) = steps.last() {
            steps.extend(std::iter::repeat_n(held, delay));
        }
        let mut state = self.gait.zero_state();
        let mut logits: Vec<[f32; 4]> = Vec::with_capacity(steps.len());
        for chunk in steps.chunks(CHUNK) {
            let flat: Vec<f32> = chunk.iter().flatten().copied().collect();
            let out = self.gait.run_frames(&flat, &mut state)?;
            logits.extend(out.chunks_exact(4).map(|l| [l[0], l[1], l[2], l[3]]));
        }
        Ok(last.into_iter().map(|i| logits[i + delay]).collect())
    }
}

/// The per-scan frames of a segment tracked in batch: the filters, occlusion flags and smoothing
/// window ([`crate::lag`]) of the live pipeline run over the batch outputs, frame `k` at
/// `k · period_ms` rounded to the millisecond, all in `segment`. `frames` are the segment's
/// points (the ones `track` was computed from). `latency_us` is 0.
pub fn frames_of(
    track: &SegmentTrack,
    frames: &[&[[f32; 2]]],
    period_ms: f64,
    segment: u64,
    raster: &Raster,
    config: &PipelineConfig,
) -> Vec<Frame> {
    let grid = LabelGrid {
        bbox: raster.bbox,
        ..LabelGrid::default()
    };
    let mut post = PostProcess::new(grid, config.occlusion, config.filter);
    let mut out = Vec::with_capacity(frames.len());
    for (k, points) in frames.iter().enumerate() {
        // the sensor's time stamps are whole milliseconds: the live pipeline's times
        let time_ms = (k as f64 * period_ms).round();
        let mut frame = Frame {
            decoded: track.decoded[k],
            ..Frame::default()
        };
        let p = &mut frame.prediction;
        p.timestamp_ms = time_ms as u64;
        p.segment = segment;
        p.gait = gait_of(&track.gait_logits[k]);
        frame.gait_logits = track.gait_logits[k];
        let pts = points
            .iter()
            .filter(|p| !geom::is_no_point(f64::from(p[0]), f64::from(p[1])))
            .map(|p| [f64::from(p[0]), f64::from(p[1])]);
        post.filter(time_ms, pts, track.confidence[k], &mut frame);
        frame.points_in_box = points
            .iter()
            .filter(|p| raster.cell(f64::from(p[0]), f64::from(p[1])).is_some())
            .count();
        out.push(frame);
    }
    if config.smoothing_ms > 0.0 && !out.is_empty() {
        let filtered: Vec<(f64, [Sample; 2])> = out
            .iter()
            .map(|f| {
                let l = &f.prediction.legs;
                let t = f.prediction.timestamp_ms as f64;
                (t, [sample(&l.right), sample(&l.left)])
            })
            .collect();
        let (first, last) = (filtered[0].0, filtered[filtered.len() - 1].0);
        let mut scratch = Vec::new();
        for (frame, &(time_ms, own)) in out.iter_mut().zip(&filtered) {
            let half = half_width(config.smoothing_ms, time_ms, first, last);
            let from = filtered.partition_point(|s| s.0 < time_ms - half - 1.0);
            let legs = &mut frame.prediction.legs;
            for (leg, out) in [&mut legs.right, &mut legs.left].into_iter().enumerate() {
                let samples = filtered[from..].iter().map(|(t, ps)| (*t, ps));
                let samples = samples.take_while(|s| s.0 <= time_ms + half + 1.0);
                [out.x, out.y] = smoothed(samples, time_ms, half, own[leg], &mut scratch);
            }
        }
    }
    out
}

/// One segment to track in batch: its frames' points, frame `k` taken at `k · period_ms`.
#[derive(Debug, Clone)]
pub struct SegmentFrames<'a> {
    /// Each frame's points (m; NaN and `(0, 0)` are no points).
    pub frames: Vec<&'a [[f32; 2]]>,
    /// Time between two frames, ms.
    pub period_ms: f64,
}

/// Tracks every segment from zero state on `threads` threads, each with its own instance of
/// the models in `dir`. Results are in the order of `segments`.
pub fn track_segments(
    dir: &Path,
    raster: Raster,
    options: &RuntimeOptions,
    segments: &[SegmentFrames],
    threads: usize,
) -> Result<Vec<SegmentTrack>, Error> {
    let threads = threads.clamp(1, segments.len().max(1));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<SegmentTrack>>> = Mutex::new(vec![None; segments.len()]);
    let worker = || -> Result<(), Error> {
        let mut models = Models::load_for(dir, raster, options)?;
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(segment) = segments.get(i) else {
                return Ok(());
            };
            let track = models.track_frames(&segment.frames, segment.period_ms)?;
            results
                .lock()
                .expect("no worker panics while holding the lock")[i] = Some(track);
        }
    };
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads).map(|_| s.spawn(worker)).collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("tracking worker panicked"))
            .collect::<Result<Vec<()>, Error>>()
    })?;
    Ok(results
        .into_inner()
        .expect("no worker panics while holding the lock")
        .into_iter()
        .map(|r| r.expect("every segment tracked"))
        .collect())
}
