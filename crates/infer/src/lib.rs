#![doc = include_str!("../README.md")]
//!
//! ## Overview
//!
//! The per-scan inference pipeline of ltgad, on ONNX Runtime.
//!
//! One type, [`Pipeline`], owns the whole path of a scan: ranges → walker-frame points (`geom`)
//! → occupancy raster (`geom`) → tracker graph (CNN + LSTM) → decoded leg centres (`geom` label
//! grid) → a constant-velocity Kalman filter per leg (position, velocity, occluded flag) → gait
//! graph → gait phase with probabilities. The live command, the evaluation, the benchmark and the
//! Python binding all call it.
//!
//! - [`runtime`]: finds and loads the ONNX Runtime library (never leaving it to chance).
//! - [`spec`]: `model-spec.json`, checked against what this runtime does.
//! - [`models`]: the model directory, its two graphs, and running them frame by frame or in batches.
//! - [`graph`]: one ONNX graph with preallocated inputs and outputs (no allocation per frame).
//! - [`state`]: recurrent state the caller owns, copies and resets.
//! - [`kalman`]: the per-leg constant-velocity filter.
//! - [`gait_clock`]: the gait graph's steps at the period it was trained at, from frames at any
//!   sensor's period.
//! - [`frame`]: the output of one scan ([`Frame`]: a [`geom::Prediction`] and what the pipeline saw)
//!   and the steps after the tracker graph.
//! - [`lag`]: the fixed-lag output (legs smoothed over a window in time, a delayed gait graph).
//! - [`pipeline`]: the per-scan pipeline.
//! - [`offline`]: whole segments at once, on several threads.
#![deny(missing_docs)]

mod error;
pub mod frame;
pub mod gait_clock;
pub mod graph;
pub mod kalman;
pub mod lag;
pub mod models;
pub mod offline;
pub mod pipeline;
pub mod runtime;
pub mod spec;
pub mod state;

pub use error::Error;
pub use frame::{Frame, OcclusionConfig};
pub use gait_clock::{GaitClock, DEFAULT_GAIT_PERIOD_MS};
pub use kalman::{FilterConfig, LegFilter};
pub use lag::DEFAULT_SMOOTHING_MS;
pub use offline::{frames_of, track_segments, SegmentFrames, SegmentTrack};
pub use pipeline::{Pipeline, PipelineConfig, ScanInput, StageTimes, STAGES};

pub use models::{resolve_models_dir, Models};

pub use runtime::{RuntimeOptions, RUNTIME_INSTALL_HINT};
pub use spec::ModelSpec;
pub use state::{RecurrentState, State};
