//! The crate's one error type.

use thiserror::Error;

/// Why a walk could not be set up or stepped.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WalkerError {
    /// An option is outside the interval the simulator can honour.
    #[error("option `{name}` = {value}: expected {expected}")]
    InvalidOption {
        /// The option's path, e.g. `gait.stance_fraction`.
        name: &'static str,
        /// The rejected value, formatted.
        value: String,
        /// What would have been accepted.
        expected: String,
    },
    /// The buffer handed to [`crate::Walk::next_scan`] does not hold one value per beam.
    #[error("range buffer holds {got} values, expected {expected} (one per step AMIN..=AMAX)")]
    RangeBuffer {
        /// The model's beam count.
        expected: usize,
        /// The buffer's length.
        got: usize,
    },
    /// A scan was requested for a time that is not a finite number.
    #[error("scan time {requested_ms} ms is not a finite number")]
    InvalidTime {
        /// The requested time.
        requested_ms: f64,
    },
    /// A scan was requested for a time before the previous one.
    #[error("scan time {requested_ms} ms lies before the previous scan at {previous_ms} ms")]
    TimeReversed {
        /// The requested time.
        requested_ms: f64,
        /// The time of the previous scan.
        previous_ms: f64,
    },
    /// The simulation produced a frame an LTGAD recording cannot hold (a simulator bug).
    #[error("the simulated recording is invalid: {0}")]
    Recording(String),
}

/// Checks that `value` lies in `[lo, hi]` (and is finite).
/// A value as a message shows it: plain when it is of an ordinary size, in exponent form when
/// the plain form would run to hundreds of digits (`1e308`).
fn shown(value: f64) -> String {
    if value.is_finite() && value != 0.0 && !(1e-6..1e9).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

pub(crate) fn check_in(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), WalkerError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(WalkerError::InvalidOption {
            name,
            value: shown(value),
            expected: format!("a number in [{lo}, {hi}]"),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_values_are_shown_in_exponent_form() {
        let e = check_in("gait.cadence_spm", 1e308, 20.0, 200.0).unwrap_err();
        assert!(e.to_string().contains("= 1e308:"), "{e}");
        let e = check_in("gait.cadence_spm", 250.0, 20.0, 200.0).unwrap_err();
        assert!(e.to_string().contains("= 250:"), "{e}");
    }

    #[test]
    fn check_in_names_the_option_and_interval() {
        assert!(check_in("x", 0.5, 0.0, 1.0).is_ok());
        let err = check_in("gait.stance_fraction", 1.5, 0.5, 0.95).unwrap_err();
        assert_eq!(
            err.to_string(),
            "option `gait.stance_fraction` = 1.5: expected a number in [0.5, 0.95]"
        );
        assert!(check_in("x", f64::NAN, 0.0, 1.0).is_err());
    }
}
