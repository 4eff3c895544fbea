#![doc = include_str!("../README.md")]
//!
//! ## Overview
//!
//! MCAP recordings of a walk: the scans, the tracked legs, the gait phase and the pipeline's health,
//! written so that a crash loses at most the last second and read back without trusting the file.
//!
//! Channels (schema encoding `jsonschema`, message encoding `json`; see [`channels`]):
//!
//! | topic | schema | what |
//! |---|---|---|
//! | `/scan` | `foxglove.LaserScan` | every scan, frame `laser`, ranges in metres (0 = no return) |
//! | `/tf` | `foxglove.FrameTransform` | `walker` → `laser`: the mounting, once a second |
//! | `/legs` | `foxglove.SceneUpdate` | per leg a sphere, a velocity arrow and a label, frame `walker` |
//! | `/legs/track` | `ltgad.LegTrack` | positions, velocities, confidences, occlusion, segment, latency |
//! | `/gait` | `ltgad.Gait` | phase, code and the four probabilities |
//! | `/diagnostics` | `ltgad.Diagnostics` | driver counters, link events, latency percentiles |
//! | `/gait/parameters` | `ltgad.GaitParameters` | cadence, step/stride times, phase percentages, step length/width, speed, symmetry, variability and turns of the last minute of walking, after every stride |
//! | `/truth` | `ltgad.Truth` | only from the built-in simulator: the shins' true centres and the true phase of every scan |
//!
//! Metadata records: `ltgad` (version, command line, mounting, configuration), `sensor` (`PP`,
//! `VV` and `II` fields) and `models` (the model spec). Log times are host receive times, never
//! decreasing; publish times and message stamps come from the sensor clock.
//!
//! - [`Recorder`] writes on its own thread: the per-scan calls only queue, and a failing disk turns
//!   into [`State::Stopped`] while the caller goes on. Chunks are zstd-compressed and closed (and
//!   synced) at least once a second, so after `SIGKILL` or power loss a standard reader gets
//!   everything up to the last flush. [`Destination::Directory`] starts a new file every
//!   `split` interval.
//! - [`McapSink`] is the writer underneath, for callers that want no thread (import tools).
//! - [`Encoder`] gives the JSON of each channel's messages, for publishing them elsewhere (the
//!   live view) exactly as recorded.
//! - [`Reader`] streams a file back as typed [`Entry`] values; a truncated or corrupt file gives
//!   what is readable and then one [`RecordError`] naming what is wrong and where.
#![deny(missing_docs)]

pub mod channels;
pub mod encode;
mod entry;
mod error;
pub mod foxglove;
pub mod locate;
pub mod metadata;
mod naming;
pub mod parameters;
pub mod prediction;
mod reader;
mod recorder;
mod sink;
pub mod truth;

pub use channels::Topic;
pub use encode::{Encoder, ScanValues};
pub use entry::{Entry, RecordedScan};
pub use error::RecordError;
pub use metadata::RunInfo;
pub use naming::file_name_for;
pub use parameters::GaitParameters;
pub use prediction::{DiagnosticEvent, Diagnostics, Gait, Latency, Leg, Legs, Prediction};
pub use reader::Reader;
pub use recorder::{Destination, Recorder, RecorderOptions, State, Status};
pub use sink::{McapSink, SinkOptions};
pub use truth::Truth;
