//! The per-scan pipeline: scan → points → raster → tracker → decode → filters → gait.

use crate::frame::{Frame, OcclusionConfig, PostProcess};
use crate::gait_clock::GaitClock;
use crate::kalman::FilterConfig;
use crate::lag::{FixedLag, DEFAULT_SMOOTHING_MS, MAX_SMOOTHING_MS};
use crate::models::Models;
use crate::state::State;
use crate::Error;
use geom::{LabelGrid, Mounting, ScanGeometry};
use std::time::{Duration, Instant};

/// Names of the timed stages, in order (the keys of `ltgad bench`).
pub const STAGES: [&str; 7] = [
    "points", "raster", "tracker", "decode", "filter", "gait", "total",
];

/// How the pipeline turns scans into legs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PipelineConfig {
    /// How the laser sits on the walker.
    pub mounting: Mounting,
    /// The per-leg Kalman filters.
    pub filter: FilterConfig,
    /// When a leg counts as occluded.
    pub occlusion: OcclusionConfig,
    /// Half-width of the window the legs' positions are averaged over, ms (0: no smoothing;
    /// see [`crate::lag`]).
    pub smoothing_ms: f64,
}

impl Default for PipelineConfig {
    fn default() -> Self {
        PipelineConfig {
            mounting: Mounting::default(),
            filter: FilterConfig::default(),
            occlusion: OcclusionConfig::default(),
            smoothing_ms: DEFAULT_SMOOTHING_MS,
        }
    }
}

/// One scan as the driver delivers it.
#[derive(Debug, Clone, Copy)]
pub struct ScanInput<'a> {
    /// Ranges in mm, one per cluster of steps; values outside `[DMIN, DMAX]` are no returns.
    pub ranges_mm: &'a [u32],
    /// First step of the scan.
    pub first_step: u32,
    /// Last step of the scan.
    pub last_step: u32,
    /// Steps per value (0 means 1).
    pub cluster: u32,
    /// Sensor time, ms.
    pub sensor_time_ms: u64,
    /// Host receive time, ns since the UNIX epoch (0 when unknown).
    pub host_time_ns: u64,
}

/// Time spent in each stage on the last scan (see [`STAGES`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Per stage, in the order of [`STAGES`].
    pub stages: [Duration; 7],
}

/// The live pipeline: owns both graphs, the recurrent state, the filters and the queue of frames
/// not yet final ([`crate::lag`]).
#[derive(Debug)]
pub struct Pipeline {
    models: Models,
    config: PipelineConfig,
    state: State,
    post: PostProcess,
    points: Vec<[f64; 2]>,
    frame: Frame,
    segment: u64,
    times: StageTimes,
    gait_clock: GaitClock,
    gait_steps: Vec<[f32; 4]>,
    lag: FixedLag,
}

impl Pipeline {
    /// A pipeline at the start of segment 0 with zero state. A smoothing window outside
    /// `[0, 1000]` ms is refused.
    pub fn new(models: Models, config: PipelineConfig) -> Result<Pipeline, Error> {
        if !(0.0..=MAX_SMOOTHING_MS).contains(&config.smoothing_ms) {
            return Err(Error::Input(format!(
                "smoothing window: expected 0 to {MAX_SMOOTHING_MS} ms each side, got {}",
                config.smoothing_ms
            )));
        }
        let grid = LabelGrid {
            bbox: models.raster.bbox,
            ..LabelGrid::default()
        };
        let gait_clock = GaitClock::new(models.spec.gait_period_ms);
        let lag = FixedLag::new(config.smoothing_ms, models.spec.gait_delay_steps);
        Ok(Pipeline {
            state: models.zero_state(),
            post: PostProcess::new(grid, config.occlusion, config.filter),
            models,
            config,
            points: Vec::with_capacity(4096),
            frame: Frame::default(),
            segment: 0,
            times: StageTimes::default(),
            gait_clock,
            gait_steps: Vec::with_capacity(64),
            lag,
        })
    }

    /// How long after its scan a frame becomes final at most, ms: the smoothing window's
    /// half-width or the gait graph's delay, whichever is longer (plus up to one scan, the scan
    /// that completes the window).
    pub fn lag_ms(&self) -> f64 {
        let gait = self.lag.delay() as f64 * self.models.spec.gait_period_ms;
        self.config.smoothing_ms.max(gait)
    }

    /// The models in use.
    pub fn models(&self) -> &Models {
        &self.models
    }

    /// The models, for batch calls (`Models::gait_logits`, `Models::track_frames`) that use their
    /// own zero state and leave the live state and the per-frame buffers alone.
    pub fn models_mut(&mut self) -> &mut Models {
        &mut self.models
    }

    /// The configuration in use.
    pub fn config(&self) -> &PipelineConfig {
        &self.config
    }

    /// The recurrent state after the last scan.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Replaces the recurrent state (e.g. one saved earlier with `state().clone()`).
    pub fn set_state(&mut self, state: State) -> Result<(), Error> {
        let fits = |a: &crate::RecurrentState, b: &crate::RecurrentState| {
            a.tensors.len() == b.tensors.len()
                && a.tensors
                    .iter()
                    .zip(&b.tensors)
                    .all(|(x, y)| x.len() == y.len())
        };
        if !fits(&state.tracker, &self.state.tracker) || !fits(&state.gait, &self.state.gait) {
            return Err(Error::Input("state does not fit these models".into()));
        }
        self.state = state;
        Ok(())
    }

    /// The segment the next scan belongs to.
    pub fn segment(&self) -> u64 {
        self.segment
    }

    /// Ends the segment and starts a new one: the segment's frames not yet returned are made
    /// final and returned (see [`crate::lag`]), then the recurrent state is zeroed, the filters
    /// restart and `segment` increments if the segment had a frame (so segments number the
    /// stretches of frames, and a second reset with no scan between changes nothing more). Call it
    /// at every discontinuity (reconnect, dropped scans, a new recording segment) and at the end
    /// of a run, so that no frame is lost.
    pub fn reset(&mut self) -> Result<&[Frame], Error> {
        self.lag.begin();
        self.end_segment()?;
        Ok(self.lag.ready())
    }

    /// Whether a frame has been pushed since the last reset.
    pub fn segment_started(&self) -> bool {
        self.lag.newest_ms().is_some()
    }

    /// Runs the held tail of a delayed gait graph, finishes the pending frames and zeroes
    /// everything for the next segment (the ready frames are kept).
    fn end_segment(&mut self) -> Result<(), Error> {
        let started = self.segment_started();
        if let Some((held, steps)) = self.lag.tail() {
            for _ in 0..steps {
                self.models.gait.input_mut().copy_from_slice(&held);
                let logits = self.models.gait.step(&mut self.state.gait)?;
                self.lag.gait_step(held, logits);
            }
        }
        self.lag.end_segment();
        self.state.reset();
        self.post.reset();
        self.gait_clock.reset();
        self.segment += u64::from(started);
        Ok(())
    }

    /// The tracker grids of the frames the last call returned, in the same order.
    pub fn ready_grids(&self) -> impl ExactSizeIterator<Item = &[f32]> {
        self.lag.ready_grids()
    }

    /// Stage times of the last scan.
    pub fn stage_times(&self) -> &StageTimes {
        &self.times
    }

    /// The tracker graph's grid (294 values) of the last scan (which may not be final yet).
    pub fn last_grid(&self) -> &[f32] {
        self.models.tracker.last_output()
    }

    /// The walker-frame points of the last scan.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Runs one scan and returns the frames that became final, oldest first: none while the
    /// scan's window is open, several when a segment ended ([`crate::lag`]); with no smoothing
    /// and no gait delay, exactly the scan's own. A scan earlier than the previous one (a sensor
    /// whose clock restarted) starts a new segment first. The ranges must match the scan's step
    /// range and cluster, inside the sensor's `[AMIN, AMAX]`; otherwise nothing changes and an
    /// [`Error::BeamCount`] says why.
    pub fn push_scan(
        &mut self,
        geometry: &ScanGeometry,
        scan: &ScanInput,
    ) -> Result<&[Frame], Error> {
        let start = Instant::now();
        let cluster = scan.cluster.max(1);
        let inside = scan.first_step >= geometry.amin
            && scan.last_step <= geometry.amax
            && scan.first_step <= scan.last_step;
        let expected = if inside {
            ((scan.last_step - scan.first_step) / cluster + 1) as usize
        } else {
            0
        };
        if !inside || scan.ranges_mm.len() != expected {
            return Err(Error::BeamCount {
                expected,
                found: scan.ranges_mm.len(),
                first_step: scan.first_step,
                last_step: scan.last_step,
                cluster,
            });
        }
        self.points.clear();
        geometry.points_into(
            &self.config.mounting,
            scan.first_step,
            cluster,
            scan.ranges_mm,
            &mut self.points,
        );
        let points_time = start.elapsed();
        self.run(start, points_time, scan.sensor_time_ms, scan.host_time_ns)?;
        Ok(self.lag.ready())
    }

    /// Runs one frame of walker-frame points (m) taken at sensor time `time_ms` and returns the
    /// frames that became final, as [`Pipeline::push_scan`]. NaN, infinite and `(0, 0)` points
    /// are no points.
    pub fn push_points(
        &mut self,
        points: &[[f64; 2]],
        time_ms: u64,
        host_time_ns: u64,
    ) -> Result<&[Frame], Error> {
        let start = Instant::now();
        self.points.clear();
        self.points.extend(
            points
                .iter()
                .filter(|p| p[0].is_finite() && p[1].is_finite() && !geom::is_no_point(p[0], p[1])),
        );
        let points_time = start.elapsed();
        self.run(start, points_time, time_ms, host_time_ns)?;
        Ok(self.lag.ready())
    }

    /// Raster, tracker, decode, filter, gait and the fixed-lag queue on `self.points`.
    fn run(
        &mut self,
        start: Instant,
        points_time: Duration,
        time_ms: u64,
        host_time_ns: u64,
    ) -> Result<(), Error> {
        self.lag.begin();
        if self.lag.newest_ms().is_some_and(|t| (time_ms as f64) < t) {
            self.end_segment()?;
        }
        let mut lap = Instant::now();
        let mut times = [Duration::ZERO; 7];
        let mut mark = |i: usize, lap: &mut Instant| {
            let now = Instant::now();
            times[i] = now - *lap;
            *lap = now;
        };
        let raster = self.models.raster;
        let input = self.models.tracker.input_mut();
        input.fill(0.0);
        let mut in_box = 0;
        for p in &self.points {
            if let Some((r, c)) = raster.cell(p[0], p[1]) {
                input[r * raster.size + c] = 1.0;
                in_box += 1;
            }
        }
        mark(1, &mut lap);
        let grid = self.models.tracker.step(&mut self.state.tracker)?;
        mark(2, &mut lap);
        let frame = &mut self.frame;
        let confidence = self.post.decode(grid, frame);
        mark(3, &mut lap);
        self.post.filter(
            time_ms as f64,
            self.points.iter().copied(),
            confidence,
            frame,
        );
        mark(4, &mut lap);
        // the gait graph at its own period: none, one or several steps for this scan
        self.gait_steps.clear();
        self.gait_clock
            .advance(time_ms as f64, frame.decoded, &mut self.gait_steps);
        for centres in &self.gait_steps {
            self.models.gait.input_mut().copy_from_slice(centres);
            let logits = self.models.gait.step(&mut self.state.gait)?;
            self.lag.gait_step(*centres, logits);
        }
        mark(5, &mut lap);
        let p = &mut frame.prediction;
        p.timestamp_ms = time_ms;
        p.host_time_ns = host_time_ns;
        p.segment = self.segment;
        frame.points_in_box = in_box;
        times[0] = points_time;
        times[6] = start.elapsed();
        frame.prediction.latency_us = times[6].as_micros() as u64;
        self.lag.push(
            self.frame,
            time_ms as f64,
            self.models.tracker.last_output(),
        );
        // the stage times' total includes the queue (the frame's own latency cannot: it is queued)
        times[6] = start.elapsed();
        self.times.stages = times;
        Ok(())
    }
}
