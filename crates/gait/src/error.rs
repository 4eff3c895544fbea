//! The crate's one error type.

/// What is wrong with the input of an analysis or a smoother.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GaitError {
    /// A sample's time is NaN or infinite.
    #[error("sample {index}: time {time_s} s is not a finite number")]
    BadTime {
        /// Index of the sample.
        index: usize,
        /// Its time, s.
        time_s: f64,
    },
    /// Times must increase strictly within a segment.
    #[error(
        "sample {index}: time {time_s} s does not come after the previous sample's {previous_s} s"
    )]
    TimeNotIncreasing {
        /// Index of the sample.
        index: usize,
        /// Its time, s.
        time_s: f64,
        /// The previous sample's time, s.
        previous_s: f64,
    },
    /// A configuration value is out of its range.
    #[error("gait configuration: {field} = {value} is out of range ({expected})")]
    BadConfig {
        /// The field's name.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// Phase probabilities that are negative, NaN or all zero.
    #[error("frame {index}: phase probabilities {probabilities:?} are not a distribution")]
    BadProbabilities {
        /// Index of the frame.
        index: usize,
        /// The probabilities given.
        probabilities: [f32; 4],
    },
}
