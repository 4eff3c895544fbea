//! The accuracy of the models on LTGAD recordings, computed by the Rust runtime with the
//! definitions of `python -m ltgad_train evaluate` (same frames, same metrics, same JSON), so the
//! two can be checked against each other.
//!
//! - [`metrics`]: per-leg errors, identity swaps, tracking and gait summaries.
//! - [`run`]: tracking every segment of the recordings and summarising.
#![deny(missing_docs)]

pub mod metrics;
pub mod run;

pub use metrics::{gait_summary, tracking_summary, GaitSummary, TrackingSummary};
pub use run::{evaluate, RecordingReport, Report};
