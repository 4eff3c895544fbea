//! What a recording means, in one place for the command line and the Python binding alike:
//!
//! - [`period`]: the time between frames of every source (an LTGAD recording's period.txt, an
//!   MCAP recording's sensor, a period given by the user, 25 ms only when none says and then
//!   said);
//! - [`track`]: tracking recordings in batch (read, tracking segments, every segment from zero
//!   state, the live pipeline's post-processing);
//! - [`decode`]: the phase decoder (the most probable phase, the live chain smoother or the
//!   offline Viterbi path, with the training's class weights undone);
//! - [`walk`], [`mcap`]: analysed walks from LTGAD and MCAP recordings (a recording cut short is
//!   read up to the cut, a sensor clock restart starts a new segment timed from the host clock);
//! - [`about`]: the patient, the session and whether a walk is simulated;
//! - [`compare`]: the parameters from predicted phases against those from the annotations;
//! - [`report`]: the report's numbers, as `ltgad report --json` prints them;
//! - [`import`], [`export`]: LTGAD ↔ MCAP conversion, written so that nothing is lost
//!   ([`output`]).
//!
//! ```
//! use analysis::period::{FramePeriod, PeriodSource};
//! let mut rec = dataset::Recording::new("walk");
//! assert_eq!(FramePeriod::of_recording(&rec).source, PeriodSource::Assumed);
//! rec.set_period_ms(Some(28.0)).unwrap();
//! assert_eq!(FramePeriod::of_recording(&rec).ms, 28.0);
//! ```
#![deny(missing_docs)]

pub mod about;
pub mod compare;
pub mod decode;
pub mod export;
pub mod import;
pub mod mcap;
pub mod output;
pub mod period;
pub mod report;
pub mod track;
pub mod walk;

pub use decode::{Decoder, Phases};
pub use period::FramePeriod;
pub use report::{analyse, Document, Inputs};
pub use walk::{Settings, Walk};
