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
}

impl Default for Config {
    fn default() -> Self {
        Config {
            max_gap_s: 0.25,
            stop_s: 2.0,
            min_step_s: 0.2,
            min_stride_s: 0.5,
            max_ratio: 1.6,
        }
    }
}

impl Config {
    /// Checks every field is positive and finite, and the minima are below the stop.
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
    }
}
