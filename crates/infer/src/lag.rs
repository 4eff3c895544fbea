//! The fixed-lag output: each scan's frame is final once the scans after it that it depends on
//! have come.
//!
//! Two rules make a frame depend on later scans:
//! - **Smoothed legs.** A leg's position is a robust mean of its filtered positions over the
//!   frames within [`PipelineConfig::smoothing_ms`](crate::PipelineConfig) of the frame's time, on
//!   both sides, where the laser supports it ([`smoothed`]; an occluded leg keeps the filter's
//!   estimate). The window is set in time, not in scans, so that a sensor with
//!   100 ms scans is smoothed over the same span as one with 25 ms scans. Velocities, confidences
//!   and occluded flags stay the frame's own.
//! - **A delayed gait graph.** A graph exported with `gait.delay_steps` = d gives the phase of
//!   step t at its step t + d; a frame's phase is the output d steps after the last step due by
//!   its time ([`crate::gait_clock`]).
//!
//! A frame is final when a frame at least the window's half-width later has come and the gait
//! graph has run the frame's step plus the delay. At a segment's end (a reset) the remaining
//! frames are finished: their windows shrink to stay centred on the frames there are
//! ([`half_width`], as they do at the segment's start), and the gait graph runs d more steps on
//! the segment's last input (the held tail of [`crate::Models::gait_logits`]).
//! Batch tracking ([`crate::frames_of`]) applies the same window through [`smoothed`], so a
//! recording tracked in batch and the same scans run live give the same frames.
//!
//! With no smoothing and no delay every frame is final at its own scan.

use crate::frame::{gait_of, Frame};
use geom::Leg;
use std::collections::VecDeque;

/// The half-width of the legs' smoothing window by default, ms (100 ms: four 25 ms scans on each
/// side).
pub const DEFAULT_SMOOTHING_MS: f64 = 100.0;

/// The largest half-width a pipeline accepts, ms.
pub const MAX_SMOOTHING_MS: f64 = 1000.0;

/// Distance from a window's median beyond which a position is left out of its mean, m: a shin's
/// radius (a position farther off is on the other leg or on something else).
pub const OUTLIER_M: f64 = 0.05;

/// Slack on window edges, ms: time stamps are whole milliseconds, so a frame exactly on the edge
/// is inside it.
const EDGE_MS: f64 = 1e-6;

/// The half-width of the window of a frame at `centre_ms` in a segment whose frames run from
/// `first_ms` to `last_ms`: `half_ms`, shrunk near the segment's ends to the frames there are on
/// both sides, so that the window stays centred (a leg moving steadily is not pulled back at the
/// end of a segment) and a segment's first and last frames keep their own positions.
pub fn half_width(half_ms: f64, centre_ms: f64, first_ms: f64, last_ms: f64) -> f64 {
    half_ms
        .min(centre_ms - first_ms)
        .min(last_ms - centre_ms)
        .max(0.0)
}

/// One leg's smoothed position at `centre_ms`: the mean of its positions over the frames of
/// `samples` (time in ms, both legs' positions in m with their occluded flags; in time order)
/// within `half_ms` of it, leaving out those more than [`OUTLIER_M`] from the window's median
/// (per coordinate; the mean of the middle two for an even count). In each frame the leg is
/// whichever of the two is nearer to `own`, the frame's own position, so that a frame whose legs
/// the tracker swapped lends the right one; frames where that leg is occluded or not finite are
/// left out. The mean averages the detector's jitter away and the median's gate keeps its
/// misplacements out: a plain mean would smear each over the frames beside it, where the turn
/// analysis's outlier test no longer sees it. An occluded leg, a leg with no such sample and any
/// leg with `half_ms` = 0 keep `own`: the filter's estimate through an occlusion drifts.
/// `scratch` is working space (reused, so that a call allocates nothing once it has grown).
pub fn smoothed<'a>(
    samples: impl IntoIterator<Item = (f64, &'a [Sample; 2])>,
    centre_ms: f64,
    half_ms: f64,
    own: Sample,
    scratch: &mut Vec<[f64; 2]>,
) -> [f64; 2] {
    if half_ms <= 0.0 || own.1 {
        return own.0;
    }
    let distance = |p: &[f64; 2]| (p[0] - own.0[0]).hypot(p[1] - own.0[1]);
    scratch.clear();
    for (t, legs) in samples {
        if (t - centre_ms).abs() > half_ms + EDGE_MS {
            continue;
        }
        let [a, b] = legs;
        let (p, occluded) = if distance(&b.0) < distance(&a.0) {
            b
        } else {
            a
        };
        if !occluded && p[0].is_finite() && p[1].is_finite() {
            scratch.push(*p);
        }
    }
    if scratch.is_empty() {
        return own.0;
    }
    // the window's median, per coordinate
    let median: [f64; 2] = std::array::from_fn(|axis| {
        scratch.sort_unstable_by(|a, b| a[axis].total_cmp(&b[axis]));
        let n = scratch.len();
        (scratch[(n - 1) / 2][axis] + scratch[n / 2][axis]) / 2.0
    });
    // the mean of the positions near it: the detector's jitter averaged, its misplacements out
    let (mut sum, mut n) = ([0.0f64; 2], 0u32);
    for p in scratch.iter() {
        if (p[0] - median[0]).hypot(p[1] - median[1]) <= OUTLIER_M {
            sum[0] += p[0];
            sum[1] += p[1];
            n += 1;
        }
    }
    if n == 0 {
        return median;
    }
    [sum[0] / f64::from(n), sum[1] / f64::from(n)]
}

/// A leg's position and occluded flag, as [`smoothed`] takes them.
pub type Sample = ([f64; 2], bool);

/// The sample of `leg`.
pub fn sample(leg: &Leg) -> Sample {
    ([leg.x, leg.y], leg.occluded)
}

/// Sets `leg`'s position to `position`, keeping everything else.
fn place(leg: &mut Leg, position: [f64; 2]) {
    leg.x = position[0];
    leg.y = position[1];
}

/// A frame waiting for the scans after it.
#[derive(Debug, Clone)]
struct Pending {
    frame: Frame,
    time_ms: f64,
    /// The last gait step due by the frame (counted from the segment's start).
    step: u64,
    /// The tracker's grid of the frame's scan.
    grid: Vec<f32>,
}

/// The queue of frames not yet final, and the frames and steps their windows need.
#[derive(Debug)]
pub struct FixedLag {
    half_ms: f64,
    delay: u64,
    pending: VecDeque<Pending>,
    /// Recent frames' times and filtered positions with their occluded flags (right, left),
    /// pending ones included.
    history: VecDeque<(f64, [Sample; 2])>,
    /// The time of the segment's first frame.
    first_ms: Option<f64>,
    /// Logits of the gait steps from `first_step` on.
    logits: VecDeque<[f32; 4]>,
    first_step: u64,
    /// Gait steps run in this segment, and the last one's input.
    steps: u64,
    last_input: Option<[f32; 4]>,
    ready: Vec<Frame>,
    ready_grids: Vec<Vec<f32>>,
    spare: Vec<Vec<f32>>,
    scratch: Vec<[f64; 2]>,
}

impl FixedLag {
    /// A stage with a window of ±`half_ms` and a gait graph delayed by `delay` steps.
    pub fn new(half_ms: f64, delay: usize) -> FixedLag {
        let frames = 64;
        FixedLag {
            half_ms,
            delay: delay as u64,
            pending: VecDeque::with_capacity(frames),
            history: VecDeque::with_capacity(2 * frames),
            first_ms: None,
            logits: VecDeque::with_capacity(frames + delay),
            first_step: 0,
            steps: 0,
            last_input: None,
            ready: Vec::with_capacity(frames),
            ready_grids: Vec::with_capacity(frames),
            spare: Vec::with_capacity(2 * frames),
            scratch: Vec::with_capacity(2 * frames),
        }
    }

    /// The gait graph's delay, steps.
    pub fn delay(&self) -> usize {
        self.delay as usize
    }

    /// The frames made final by the last call, oldest first.
    pub fn ready(&self) -> &[Frame] {
        &self.ready
    }

    /// The tracker grids of [`FixedLag::ready`]'s frames, in the same order.
    pub fn ready_grids(&self) -> impl ExactSizeIterator<Item = &[f32]> {
        self.ready_grids.iter().map(Vec::as_slice)
    }

    /// The time of the newest frame of the segment, if any.
    pub fn newest_ms(&self) -> Option<f64> {
        self.history.back().map(|h| h.0)
    }

    /// Starts a call: the frames made final by the previous one are handed back.
    pub fn begin(&mut self) {
        self.ready.clear();
        self.spare.append(&mut self.ready_grids);
    }

    /// Records one gait step's input and logits.
    pub fn gait_step(&mut self, input: [f32; 4], logits: &[f32]) {
        self.logits
            .push_back([logits[0], logits[1], logits[2], logits[3]]);
        self.steps += 1;
        self.last_input = Some(input);
    }

    /// The input the held tail repeats (the segment's last gait input), with the number of
    /// tail steps still to run, when the segment has pending frames.
    pub fn tail(&self) -> Option<([f32; 4], usize)> {
        let need = self.pending.back()?.step + self.delay + 1;
        Some((self.last_input?, need.saturating_sub(self.steps) as usize))
    }

    /// Adds the frame of the newest scan (its legs as filtered, `time_ms` its time) after the
    /// gait steps due by it ([`FixedLag::gait_step`]), and makes final what can be.
    pub fn push(&mut self, frame: Frame, time_ms: f64, grid: &[f32]) {
        let mut copy = self.spare.pop().unwrap_or_default();
        copy.clear();
        copy.extend_from_slice(grid);
        self.first_ms.get_or_insert(time_ms);
        let legs = &frame.prediction.legs;
        self.history
            .push_back((time_ms, [sample(&legs.right), sample(&legs.left)]));
        self.pending.push_back(Pending {
            frame,
            time_ms,
            step: self.steps.saturating_sub(1),
            grid: copy,
        });
        while let Some(front) = self.pending.front() {
            let window_done = front.time_ms + self.half_ms <= time_ms + EDGE_MS;
            if !window_done || self.steps <= front.step + self.delay {
                break;
            }
            self.finish_front();
        }
        self.prune();
    }

    /// Ends the segment: every pending frame is made final (the held tail's steps must have been
    /// recorded first, see [`FixedLag::tail`]), and the stage is emptied for the next segment.
    pub fn end_segment(&mut self) {
        while !self.pending.is_empty() {
            self.finish_front();
        }
        self.history.clear();
        self.first_ms = None;
        self.logits.clear();
        self.first_step = 0;
        self.steps = 0;
        self.last_input = None;
    }

    /// Moves the oldest pending frame to `ready` with its smoothed legs and its phase.
    fn finish_front(&mut self) {
        let Some(mut p) = self.pending.pop_front() else {
            return;
        };
        let (first, last) = (
            self.first_ms.unwrap_or(p.time_ms),
            self.newest_ms().unwrap_or(p.time_ms),
        );
        let half = half_width(self.half_ms, p.time_ms, first, last);
        let legs = &mut p.frame.prediction.legs;
        for out in [&mut legs.right, &mut legs.left] {
            let samples = self.history.iter().map(|(t, ps)| (*t, ps));
            let position = smoothed(samples, p.time_ms, half, sample(out), &mut self.scratch);
            place(out, position);
        }
        let index = (p.step + self.delay).saturating_sub(self.first_step) as usize;
        let logits = self
            .logits
            .get(index)
            .or(self.logits.back())
            .copied()
            .unwrap_or([0.0; 4]);
        p.frame.gait_logits = logits;
        p.frame.prediction.gait = gait_of(&logits);
        self.ready.push(p.frame);
        self.ready_grids.push(p.grid);
    }

    /// Drops the frames and steps no pending or future frame needs.
    fn prune(&mut self) {
        let Some(newest) = self.newest_ms() else {
            return;
        };
        let from = self.pending.front().map_or(newest, |p| p.time_ms) - self.half_ms - EDGE_MS;
        while self.history.front().is_some_and(|h| h.0 < from) {
            self.history.pop_front();
        }
        // the next frame's step is at least the current last step
        let keep_from = self
            .pending
            .front()
            .map_or(self.steps.saturating_sub(1), |p| p.step)
            + self.delay;
        while self.first_step < keep_from && !self.logits.is_empty() {
            self.logits.pop_front();
            self.first_step += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64) -> Sample {
        ([x, 0.5], false)
    }

    fn smooth(samples: &[(f64, [Sample; 2])], own: Sample) -> [f64; 2] {
        let mut scratch = Vec::new();
        smoothed(
            samples.iter().map(|(t, s)| (*t, s)),
            50.0,
            50.0,
            own,
            &mut scratch,
        )
    }

    #[test]
    fn the_window_averages_jitter_keeps_out_misplacements_and_follows_swaps() {
        // the right leg near x = -0.1 with 1 cm of jitter, the left at +0.1
        let mut frames: Vec<(f64, [Sample; 2])> = (0..5)
            .map(|k| {
                let j = if k % 2 == 0 { 0.01 } else { -0.01 };
                (k as f64 * 25.0, [at(-0.1 + j), at(0.1)])
            })
            .collect();
        let own = frames[2].1[0];
        let mean = smooth(&frames, own);
        assert!((mean[0] - (-0.1 + 0.002)).abs() < 1e-12, "{mean:?}");
        // a frame 20 cm off is left out; a frame whose legs are swapped lends the right one
        frames[1].1[0] = at(0.1);
        frames[3].1 = [at(0.1), at(-0.11)];
        let got = smooth(&frames, own);
        assert!(
            (got[0] - (-0.09 * 3.0 - 0.11) / 4.0).abs() < 1e-12,
            "{got:?}"
        );
        // an occluded frame is left out, an occluded leg keeps its own position
        frames[4].1[0].1 = true;
        let got = smooth(&frames, own);
        assert!(
            (got[0] - (-0.09 * 2.0 - 0.11) / 3.0).abs() < 1e-12,
            "{got:?}"
        );
        assert_eq!(smooth(&frames, ([0.3, 0.7], true)), [0.3, 0.7]);
        assert_eq!(half_width(100.0, 30.0, 0.0, 500.0), 30.0);
        assert_eq!(half_width(100.0, 450.0, 0.0, 500.0), 50.0);
    }
}
