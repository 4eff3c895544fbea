//! The analysis's thresholds, with documented defaults.

use crate::GaitError;
use serde::Serialize;

/// When frames are continuous, and which steps and strides are plausible.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Config {
    /// Consecutive samples further apart than this (s) break the walk: no step or stride spans
    /// the gap. Default 0.25 s (10 frames at 40 Hz).
    pub max_gap_s: f64,
    /// A step (one double-support entry to the next) longer than this (s) is a stop, not a step;
    /// walking bouts end there. Default 2 s.
    pub stop_s: f64,
    /// Shortest plausible step, s. Default 0.2 s (300 steps/min).
    pub min_step_s: f64,
    /// Shortest plausible stride, s. Default 0.5 s.
    pub min_stride_s: f64,
    /// A step or stride more than this many times longer (or shorter) than the walk's median
    /// is irregular: typically a missed or a spurious double support, which doubles or halves
    /// one cycle. Applied from five steps or strides on. Default 1.6.
    pub max_ratio: f64,
    /// A stride whose heading changes by more than this (degrees, either way) is a turn and is
    /// left out of the summaries with its steps (see [`crate::turns`]). Default 20°: the IMU
    /// turn detectors of the gait literature call a turn a rotation of the body of at least
    /// 45° with a yaw rate above about 15°/s, which over a 1.2-1.3 s stride is 18-20°; a 90°
    /// turn with a rollator takes two to four strides, so 20-45° each, while walking straight
    /// down a corridor corrects the heading by a few degrees per stride. 20° keeps those
    /// corrections, and the estimate's noise on tracked shins (a few degrees per stride), out.
    pub turn_deg: f64,
    /// Fewest stance-leg positions with finite coordinates a single support needs for a yaw rate
    /// (see [`crate::turns::yaw_rate`]); fewer, and the step and its stride have no heading.
    /// Default 5 (125 ms at 40 Hz, under a third of a single support; a 10 Hz sensor sees 4-5
    /// frames of a single support, so some of its steps have none). At least 3.
    pub turn_min_samples: usize,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            max_gap_s: 0.25,
            stop_s: 2.0,
            min_step_s: 0.2,
            min_stride_s: 0.5,
            max_ratio: 1.6,
            turn_deg: 20.0,
            turn_min_samples: 5,
        }
    }
}

impl Config {
    /// Checks every field is positive and finite, the minima are below the stop, the turn
    /// threshold is in `(0, 180]` degrees and a yaw rate needs at least 3 samples.
    pub fn validate(&self) -> Result<(), GaitError> {
        let fields = [
            ("max_gap_s", self.max_gap_s),
            ("stop_s", self.stop_s),
            ("min_step_s", self.min_step_s),
            ("min_stride_s", self.min_stride_s),
        ];
        // max_ratio is a ratio, checked below.
        positive_seconds(&fields)?;
        if !(self.max_ratio.is_finite() && self.max_ratio > 1.0) {
            return Err(GaitError::BadConfig {
                field: "max_ratio",
                value: self.max_ratio,
                expected: "a number above 1",
            });
        }
        if !(self.turn_deg.is_finite() && self.turn_deg > 0.0 && self.turn_deg <= 180.0) {
            return Err(GaitError::BadConfig {
                field: "turn_deg",
                value: self.turn_deg,
                expected: "a number of degrees in (0, 180]",
            });
        }
        if self.turn_min_samples < 3 {
            return Err(GaitError::BadConfig {
                field: "turn_min_samples",
                value: self.turn_min_samples as f64,
                expected: "at least 3 samples",
            });
        }
        if self.min_step_s >= self.stop_s {
            return Err(GaitError::BadConfig {
                field: "min_step_s",
                value: self.min_step_s,
                expected: "below stop_s",
            });
        }
        Ok(())
    }
}

/// Fails with [`GaitError::BadConfig`] on the first `(field, value)` that is not a positive,
/// finite number of seconds.
pub(crate) fn positive_seconds(fields: &[(&'static str, f64)]) -> Result<(), GaitError> {
    for &(field, value) in fields {
        if !(value.is_finite() && value > 0.0) {
            return Err(GaitError::BadConfig {
                field,
                value,
                expected: "a positive number of seconds",
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        Config::default().validate().unwrap();
        let e = Config {
            stop_s: f64::NAN,
            ..Config::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("stop_s"), "{e}");
        let e = Config {
            min_step_s: 3.0,
            ..Config::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("below stop_s"), "{e}");
        for turn_deg in [0.0, -5.0, 190.0, f64::INFINITY] {
            let e = Config {
                turn_deg,
                ..Config::default()
            }
            .validate()
            .unwrap_err();
            assert!(e.to_string().contains("turn_deg"), "{e}");
        }
        let e = Config {
            turn_min_samples: 2,
            ..Config::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("turn_min_samples"), "{e}");
    }
}
