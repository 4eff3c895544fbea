//! The crate's one error type: where (file, line, field) and what was expected.

use std::fmt;
use std::path::{Path, PathBuf};

/// A recording could not be read or written. Always names the file; names the 1-based line when the
/// problem is on one line, and [`ErrorKind`] says what was found and what was expected.
///
/// Displays as `path line N: message`, e.g.
/// `p11_2.a/laserpoints.csv line 812: 1401 values, expected an even count (x,y pairs)`.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {kind}", path.display(), LineSuffix(*line))]
pub struct DatasetError {
    /// The file (or folder) concerned.
    pub path: PathBuf,
    /// 1-based line number, when the problem is on one line.
    pub line: Option<usize>,
    /// What went wrong.
    pub kind: ErrorKind,
}

impl DatasetError {
    /// An error at `path`, optionally on `line` (1-based).
    pub fn new(path: &Path, line: Option<usize>, kind: ErrorKind) -> DatasetError {
        DatasetError {
            path: path.to_path_buf(),
            line,
            kind,
        }
    }

    /// An error on `line` (1-based) of `path`.
    pub fn at(path: &Path, line: usize, kind: ErrorKind) -> DatasetError {
        DatasetError::new(path, Some(line), kind)
    }
}

/// Displays ` line N` when there is a line.
struct LineSuffix(Option<usize>);

impl fmt::Display for LineSuffix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(line) => write!(f, " line {line}"),
            None => Ok(()),
        }
    }
}

/// What went wrong. Field numbers are 1-based positions in the comma-separated line.
#[derive(Debug, thiserror::Error)]
pub enum ErrorKind {
    /// Reading or writing failed (including a line that is not UTF-8).
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The folder does not exist or is not a folder.
    #[error("not a recording folder (expected a folder holding laserpoints.csv, centers.csv and valid.txt)")]
    NotAFolder,
    /// A file the recording needs is missing.
    #[error("file not found ({why})")]
    Missing {
        /// Why the file is needed.
        why: &'static str,
    },
    /// A field that should be a number is not one.
    #[error("field {field} is {text:?}, expected {expected}")]
    NotANumber {
        /// 1-based field position.
        field: usize,
        /// The field as written (at most 32 characters).
        text: String,
        /// What the field should hold.
        expected: &'static str,
    },
    /// A NaN or infinite value where a finite number is required.
    #[error("field {field} is {value}, expected a finite number ({hint})")]
    NotFinite {
        /// 1-based field position.
        field: usize,
        /// The value read.
        value: f32,
        /// What to write instead.
        hint: &'static str,
    },
    /// A laser point with one NaN coordinate and one number.
    #[error("fields {field} and {} are {x},{y}: a point needs two numbers, a no-point is NaN,NaN or 0,0", field + 1)]
    HalfPoint {
        /// 1-based position of the x field.
        field: usize,
        /// x as read.
        x: f32,
        /// y as read.
        y: f32,
    },
    /// A laserpoints.csv row with an odd number of values.
    #[error("{count} values, expected an even count (x,y pairs)")]
    OddValueCount {
        /// Values on the line.
        count: usize,
    },
    /// A row with the wrong number of values.
    #[error("{count} values, expected {expected} ({layout})")]
    ValueCount {
        /// Values on the line.
        count: usize,
        /// Values required.
        expected: usize,
        /// The row layout.
        layout: &'static str,
    },
    /// A gait code other than 0-4.
    #[error("gait code {code}, expected 0 (unlabelled) or 1-4 (1 LDS, 2 LS/RW, 3 RDS, 4 RS/LW)")]
    GaitCode {
        /// The code read.
        code: i64,
    },
    /// An empty line followed by more data (only trailing empty lines are allowed).
    #[error("empty line inside the file, expected one row per frame (only trailing empty lines are allowed)")]
    EmptyLine,
    /// A file has more rows than laserpoints.csv.
    #[error("more rows than the {expected} of {reference} (every file has one row per frame)")]
    TooManyRows {
        /// Rows of the reference file.
        expected: usize,
        /// The file that defines the frame count.
        reference: &'static str,
    },
    /// A file has fewer rows than laserpoints.csv.
    #[error("{rows} rows, but {reference} has {expected} (every file has one row per frame)")]
    TooFewRows {
        /// Rows of this file.
        rows: usize,
        /// Rows of the reference file.
        expected: usize,
        /// The file that defines the frame count.
        reference: &'static str,
    },
    /// A range line that is not two frame indices.
    #[error("{count} fields, expected two frame indices `start end` or `start,end`")]
    RangeFields {
        /// Fields on the line.
        count: usize,
    },
    /// A range whose start is after its end.
    #[error("range {start}-{end} starts after it ends, expected start <= end (both inclusive)")]
    RangeReversed {
        /// First frame.
        start: usize,
        /// Last frame.
        end: usize,
    },
    /// A range that reaches past the last frame.
    #[error("range {start}-{end} ends after the last frame, expected end < {frames} (the recording has {frames} frames)")]
    RangePastEnd {
        /// First frame.
        start: usize,
        /// Last frame.
        end: usize,
        /// Frames in the recording.
        frames: usize,
    },
    /// A range that overlaps or precedes the previous one.
    #[error(
        "range {start}-{end} overlaps or precedes range {prev_start}-{prev_end} on line {prev_line}, \
         expected ascending ranges that do not overlap"
    )]
    RangeOverlap {
        /// First frame.
        start: usize,
        /// Last frame.
        end: usize,
        /// The previous range's first frame.
        prev_start: usize,
        /// The previous range's last frame.
        prev_end: usize,
        /// The previous range's line.
        prev_line: usize,
    },
    /// An in-memory [`Recording`](crate::Recording) whose fields break its rules (the message names the field).
    #[error("invalid recording: {0}")]
    Inconsistent(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_file_line_and_expectation() {
        let e = DatasetError::at(
            Path::new("r/laserpoints.csv"),
            812,
            ErrorKind::OddValueCount { count: 1401 },
        );
        assert_eq!(
            e.to_string(),
            "r/laserpoints.csv line 812: 1401 values, expected an even count (x,y pairs)"
        );
        let e = DatasetError::new(
            Path::new("r/centers.csv"),
            None,
            ErrorKind::TooFewRows {
                rows: 3,
                expected: 4,
                reference: "laserpoints.csv",
            },
        );
        assert_eq!(
            e.to_string(),
            "r/centers.csv: 3 rows, but laserpoints.csv has 4 (every file has one row per frame)"
        );
        let e = DatasetError::at(
            Path::new("v.txt"),
            2,
            ErrorKind::RangePastEnd {
                start: 0,
                end: 9,
                frames: 0,
            },
        );
        assert_eq!(
            e.to_string(),
            "v.txt line 2: range 0-9 ends after the last frame, expected end < 0 (the recording has 0 frames)"
        );
    }
}
