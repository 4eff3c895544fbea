//! The file names of a recording folder (see the LTGAD format description).

/// Laser points, one row per frame: `x1,y1,x2,y2,...` metres, zero-padded (`0,0` is no point).
pub const LASERPOINTS: &str = "laserpoints.csv";
/// Leg centres, one row per frame: `x_right,y_right,x_left,y_left` metres, `0,0,0,0` unlabelled.
pub const CENTERS: &str = "centers.csv";
/// Gait codes, one row per frame: 0 unlabelled, 1-4 (optional, with [`GAIT_VALID`]).
pub const GAIT_STATES: &str = "gait_states.csv";
/// Tracking segments, one inclusive `start end` range per line.
pub const VALID: &str = "valid.txt";
/// Ranges whose gait labels are usable, one inclusive `start end` range per line (optional, with
/// [`GAIT_STATES`]).
pub const GAIT_VALID: &str = "gait_valid.txt";
/// Frame period (optional): one line holding the time between frames in milliseconds, a positive
/// finite number (e.g. `28`, `25.0`). Written by `ltgad dataset generate` and `ltgad export`; the
/// original LTGAD recordings have none (they are 40 Hz, 25 ms, which readers then assume and say).
pub const PERIOD: &str = "period.txt";

/// The frame periods a recording may have, ms: from 1 ms (a 1 kHz sensor) to 10 s. Outside this a
/// number is a typo or damage (`1e308` ms would make every duration infinite).
pub const PERIOD_RANGE_MS: std::ops::RangeInclusive<f64> = 1.0..=10_000.0;

/// Whether `ms` is a frame period a recording may have ([`PERIOD_RANGE_MS`]; NaN is not).
pub fn is_plausible_period(ms: f64) -> bool {
    PERIOD_RANGE_MS.contains(&ms)
}
