//! Gait parameters a physiotherapist reads: from a walk's gait phases (one per frame, with
//! times) and tracked leg centres, the gait events (entries into each double support), steps,
//! strides, walking bouts, cadence, step and stride times, stance / swing / double-support
//! percentages, step length and width, walking speed, left/right symmetry and variability; and
//! the smoothers that make per-frame phases follow the chain LDS → LS/RW → RDS → RS/LW. Turns,
//! found from the stance feet's drift in the walker frame, are excluded and counted.
//!
//! Step length, step width and speed come from the shins the laser sees at about 40 cm height,
//! not from the feet: shins are closer together than feet in double support, so step length
//! (and the speed made from it) is underestimated. Read them as relative measures.
//!
//! - [`accuracy`]: the measured accuracy of the parameters on held-out patients (ACCURACY.md).
//! - [`config`]: thresholds (gaps, stops, plausible minima).
//! - [`phases`]: the input [`Sample`] and the phase runs.
//! - [`steps`]: gait events and steps.
//! - [`strides`]: strides and their phase percentages.
//! - [`turns`]: the walker's yaw rate from the stance feet, and the strides taken while turning.
//! - [`stats`]: mean / sd / CV and the symmetry index.
//! - [`analysis`]: the whole analysis and its summary.
//! - [`smooth`]: the online (fixed-lag) and offline (Viterbi) chain smoothers.
//! - [`live`]: parameters updated per stride while walking.
//!
//! ```
//! use gait::{analyse, Config, Sample};
//! use geom::GaitState;
//! // Two strides at 10 frames/s: LDS 2, LS/RW 4, RDS 2, RS/LW 4 frames each.
//! let cycle = [1, 1, 2, 2, 2, 2, 3, 3, 4, 4, 4, 4];
//! let codes: Vec<u8> = [4].iter().chain(cycle.iter().cycle().take(24)).chain(&[1]).copied().collect();
//! let samples: Vec<Sample> = codes
//!     .iter()
//!     .enumerate()
//!     .map(|(i, &c)| Sample::phase_only(i as f64 * 0.1, GaitState::from_code(c), 0))
//!     .collect();
//! let walk = analyse(&samples, &Config::default())?;
//! assert_eq!(walk.summary.strides, 2);
//! assert!((walk.summary.cadence_steps_per_min.unwrap() - 100.0).abs() < 1e-9);
//! assert!((walk.summary.double_support_pct.unwrap().mean - 100.0 / 3.0).abs() < 1e-9);
//! # Ok::<(), gait::GaitError>(())
//! ```
#![deny(missing_docs)]

pub mod accuracy;
pub mod analysis;
pub mod config;
mod error;
pub mod live;
pub mod phases;
pub mod smooth;
pub mod stats;
pub mod steps;
pub mod strides;
pub mod turns;

pub use analysis::{analyse, Analysis, Bout, BoutEnd, Summary, Symmetry};
pub use config::Config;
pub use error::GaitError;
pub use geom::gait::unweight;
pub use live::LiveGait;
pub use phases::{runs, Run, Sample};
pub use smooth::{smooth, viterbi, ChainConfig, ChainSmoother};
pub use stats::{symmetry_index, Stat};
pub use steps::{events, steps, Event, Exclusion, Foot, Step};
pub use strides::{strides, Stride};
pub use turns::{yaw_rate, Direction, Turn};
