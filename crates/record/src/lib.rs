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
//!
//! ```
//! use record::{Destination, Entry, Reader, Recorder, RecorderOptions, RunInfo};
//! let dir = std::env::temp_dir().join(format!("ltgad-record-doc-{}", std::process::id()));
//! let path = dir.join("walk.mcap");
//! let recorder = Recorder::start(
//!     Destination::File(path.clone()),
//!     RunInfo::new("0.1.0", geom::Mounting::default()),
//!     RecorderOptions::default(),
//! )?;
//! let params = scip::Model::Ubg04lxF01.parameters();
//! recorder.sensor(&params, &scip::Version::default(), None);
//! let mut scan = scip::Scan::new();
//! scan.range = scip::ScanRange { start: 44, end: 725, cluster: 1 };
//! scan.ranges = vec![1500; 682];
//! scan.sensor_time_ms = 1000;
//! scan.host_time_ns = 1_700_000_000_000_000_000;
//! recorder.scan(&scan);
//! recorder.finish()?;
//!
//! let scans: Vec<_> = Reader::open(&path)?
//!     .filter_map(|entry| match entry {
//!         Ok(Entry::Scan(scan)) => Some(scan),
//!         _ => None,
//!     })
//!     .collect();
//! assert_eq!(scans[0].ranges_mm, vec![1500; 682]);
//! # std::fs::remove_dir_all(&dir).unwrap();
//! # Ok::<(), record::RecordError>(())
//! ```
#![deny(missing_docs)]

pub mod channels;
pub mod encode;
mod error;
pub mod foxglove;
pub mod metadata;
mod naming;
pub mod parameters;
pub mod prediction;
mod reader;
mod recorder;
mod sink;

pub use channels::Topic;
pub use encode::Encoder;
pub use error::RecordError;
pub use metadata::RunInfo;
pub use naming::file_name_for;
pub use parameters::GaitParameters;
pub use prediction::{DiagnosticEvent, Diagnostics, Gait, Latency, Leg, Legs, Prediction};
pub use reader::{Entry, Reader, RecordedScan};
pub use recorder::{Destination, Recorder, RecorderOptions, State, Status};
pub use sink::{McapSink, SinkOptions};
