//! The per-scan pipeline: scan → points → raster → tracker → decode → filters → gait.

use crate::frame::{gait_of, Frame, OcclusionConfig, PostProcess};
use crate::gait_clock::GaitClock;
use crate::kalman::FilterConfig;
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
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PipelineConfig {
    /// How the laser sits on the walker.
    pub mounting: Mounting,
    /// The per-leg Kalman filters.
    pub filter: FilterConfig,
    /// When a leg counts as occluded.
    pub occlusion: OcclusionConfig,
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

/// The live pipeline: owns both graphs, the recurrent state and the filters.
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
}

impl Pipeline {
    /// A pipeline at the start of segment 0 with zero state. Models whose gait graph is delayed
    /// (`gait.delay_steps` > 0) are refused: a scan's phase would come that many steps after the
    /// scan, and the live frame carries the phase of its own scan (batch tracking,
    /// [`Models::gait_logits`], reads such graphs in place).
    pub fn new(models: Models, config: PipelineConfig) -> Result<Pipeline, Error> {
        if models.spec.gait_delay_steps > 0 {
            return Err(Error::SpecMismatch {
                path: models.spec.path.clone(),
                field: "gait.delay_steps".into(),
                expected:
                    "0 for live use (the live pipeline gives each scan the phase of that scan; \
                           batch tracking reads delayed gait graphs)"
                        .into(),
                found: models.spec.gait_delay_steps.to_string(),
            });
        }
        let grid = LabelGrid {
            bbox: models.raster.bbox,
            ..LabelGrid::default()
        };
        let gait_clock = GaitClock::new(models.spec.gait_period_ms);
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
        })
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

    /// Starts a new segment: zero recurrent state, filters restarted, `segment` incremented.
    /// Call it at every discontinuity (reconnect, dropped scans, a new recording segment).
    pub fn reset(&mut self) {
        self.state.reset();
        self.post.reset();
        self.gait_clock.reset();
        self.segment += 1;
    }

    /// Stage times of the last scan.
    pub fn stage_times(&self) -> &StageTimes {
        &self.times
    }

    /// The tracker graph's grid (294 values) of the last scan.
    pub fn last_grid(&self) -> &[f32] {
        self.models.tracker.last_output()
    }

    /// The gait graph's logits of its last step (due by the last scan's time; see
    /// [`crate::gait_clock`]).
    pub fn last_logits(&self) -> &[f32] {
        self.models.gait.last_output()
    }

    /// The walker-frame points of the last scan.
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Runs one scan. The ranges must match the scan's step range and cluster, inside the
    /// sensor's `[AMIN, AMAX]`; otherwise nothing changes and an [`Error::BeamCount`] says why.
    pub fn push_scan(
        &mut self,
        geometry: &ScanGeometry,
        scan: &ScanInput,
    ) -> Result<&Frame, Error> {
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
        self.run(start, scan.sensor_time_ms, scan.host_time_ns)?;
        self.times.stages[0] = points_time;
        Ok(&self.frame)
    }

    /// Runs one frame of walker-frame points (m) taken at sensor time `time_ms`. NaN, infinite
    /// and `(0, 0)` points are no points.
    pub fn push_points(
        &mut self,
        points: &[[f64; 2]],
        time_ms: u64,
        host_time_ns: u64,
    ) -> Result<&Frame, Error> {
        let start = Instant::now();
        self.points.clear();
        self.points.extend(
            points
                .iter()
                .filter(|p| p[0].is_finite() && p[1].is_finite() && !geom::is_no_point(p[0], p[1])),
        );
        let points_time = start.elapsed();
        self.run(start, time_ms, host_time_ns)?;
        self.times.stages[0] = points_time;
        Ok(&self.frame)
    }

    /// Raster, tracker, decode, filter and gait on `self.points`.
    fn run(&mut self, start: Instant, time_ms: u64, host_time_ns: u64) -> Result<(), Error> {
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
            self.models.gait.step(&mut self.state.gait)?;
        }
        frame.prediction.gait = gait_of(self.models.gait.last_output());
        mark(5, &mut lap);
        let p = &mut frame.prediction;
        p.timestamp_ms = time_ms;
        p.host_time_ns = host_time_ns;
        p.segment = self.segment;
        frame.points_in_box = in_box;
        times[6] = start.elapsed();
        frame.prediction.latency_us = times[6].as_micros() as u64;
        self.times.stages = times;
        Ok(())
    }
}
