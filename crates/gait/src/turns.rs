//! Turns: the walker's yaw rate from the stance feet, and the strides taken while turning.
//!
//! The walker frame has no heading, but the laser turns with the walker. A foot in stance stands
//! on the floor, so while the walker turns at yaw rate `ω` (rad/s, counter-clockwise seen from
//! above, so positive is a left turn) about a vertical axis through the laser, that foot moves
//! in the walker frame with velocity `−ω ẑ × r`: for a stance foot at `(x, y)` (`x` towards the
//! user's left, `y` from the laser towards the user) the lateral velocity is `ẋ = +ω·y` and the
//! forward one `ẏ = −ω·x` (plus the walker's own speed). Walking straight, a stance foot does
//! not move sideways: the walker does not slide. So for each step the least-squares slope of the
//! stance leg's `x` over time during its single support (LS/RW: the left leg; RS/LW: the right),
//! divided by that leg's mean `y`, is the walker's yaw rate (the legs followed by continuity, so
//! that a tracker's identity swap does not matter); a stride's heading change is the
//! yaw rate of its two steps integrated over them, `ω_right·T_right + ω_left·T_left`. Using both
//! stance legs cancels what sways the shins to the outside of each stance leg in turn (the
//! shins are tracked about 40 cm up, and lean a little in the frontal plane).
//!
//! Assumptions the numbers rest on: the yaw axis is near the laser (about the axis at `y = c`
//! the drift is `ω·(y − c)`: the rate is underestimated by `c/ȳ`), and the walker does not slide
//! sideways (one that does, such as an omnidirectional base, looks like it turns).
//!
//! A stride whose heading changes by more than [`Config::turn_deg`] is excluded as a
//! [`Exclusion::Turn`], with its two steps; consecutive turning strides the same way are one
//! [`Turn`] (see [`turns`]). A stride without a heading (phases out of order, too few finite stance samples) is
//! never a turn.

use crate::phases::{Run, Sample};
use crate::steps::{Event, Exclusion, Step};
use crate::strides::{groups, stride, Stride};
use crate::Config;
use fit::{inliers, least_squares, theil_sen};
pub use fit::{leg_tracks, MAX_LEG_SPEED_M_PER_S, MIN_SPLIT_M_PER_S, OUTLIER_M, TRACK_GATE_M};
use geom::GaitState;
use serde::Serialize;

mod fit;

/// The stance leg's mean `y` (m) below which no yaw rate is computed: near the yaw axis a foot
/// hardly drifts, and dividing by its distance would amplify the tracker's noise.
pub const MIN_LEVER_M: f64 = 0.1;

/// Which way the walker turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Counter-clockwise seen from above: positive heading change.
    Left,
    /// Clockwise: negative heading change.
    Right,
}

impl Direction {
    /// The direction of a heading change (degrees, positive to the left); `None` at zero.
    pub fn of(heading_change_deg: f64) -> Option<Direction> {
        if heading_change_deg > 0.0 {
            Some(Direction::Left)
        } else if heading_change_deg < 0.0 {
            Some(Direction::Right)
        } else {
            None
        }
    }
}

/// One turn: consecutive strides excluded as [`Exclusion::Turn`], turning the same way (see
/// [`turns`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Turn {
    /// Start of its first stride, s.
    pub start_s: f64,
    /// End of its last stride, s.
    pub end_s: f64,
    /// Number of its turning strides.
    pub strides: usize,
    /// Summed heading change of its turning strides, degrees (positive: to the left). The strides just
    /// before and after, below the threshold, are not counted, so a turn's whole angle is
    /// somewhat larger.
    pub heading_change_deg: f64,
    /// Which way.
    pub direction: Direction,
}

/// The index of the leg (0 right, 1 left) that stands alone in single support `state`; `None`
/// for the double supports.
pub fn stance_leg(state: GaitState) -> Option<usize> {
    match state {
        GaitState::LsRw => Some(1),
        GaitState::RsLw => Some(0),
        _ => None,
    }
}

/// The walker's yaw rate (rad/s, positive to the left) from the stance leg of single-support
/// `run`: the least-squares slope of its `x` over time divided by its mean `y`.
///
/// Made robust against what a tracker does now and then:
/// - it swaps the legs' identities (most often when a turn brings the feet to the same `x`),
///   so within the run the two legs are followed by continuity instead ([`leg_tracks`]), and
///   the stance leg is the one walking away from the laser: in single support the stance foot
///   moves backwards with the floor (`y` grows), the swinging foot forwards. When the two do
///   not clearly differ (less than [`MIN_SPLIT_M_PER_S`] apart, as when standing), the phase
///   says which leg stands;
/// - it strays for a few frames (onto the other leg, or the walker's frame), so positions
///   further than [`OUTLIER_M`] (or three robust standard deviations, if more) from a
///   Theil-Sen line through the stance leg's `x` are left out of the fit.
///
/// Frames whose `x` or `y` is not finite are skipped; `None` with fewer than
/// [`Config::turn_min_samples`] positions left, when they span no time, or when their mean `y`
/// is below [`MIN_LEVER_M`].
pub fn yaw_rate(run: &Run, samples: &[Sample], config: &Config) -> Option<f64> {
    let by_phase = stance_leg(run.state)?;
    let tracks = leg_tracks(&samples[run.first..=run.last]);
    let backwards = |k: usize| theil_sen(&tracks[k], |p| p.2);
    let stance = match (backwards(by_phase), backwards(1 - by_phase)) {
        (Some(a), Some(b)) if b - a > MIN_SPLIT_M_PER_S => 1 - by_phase,
        _ => by_phase,
    };
    let points = inliers(&tracks[stance]);
    if points.len() < config.turn_min_samples {
        return None;
    }
    let y_mean = points.iter().map(|p| p.2).sum::<f64>() / points.len() as f64;
    if y_mean < MIN_LEVER_M {
        return None;
    }
    least_squares(&points, |p| p.1).map(|s| s / y_mean)
}

/// Marks the steps of every stride that is a turn (and otherwise included) as
/// [`Exclusion::Turn`], so that the step-based summaries leave them out too. `steps` are those
/// of [`crate::steps::steps`] over `runs` and `events`.
pub fn mark_steps(runs: &[Run], events: &[Event], steps: &mut [Step], config: &Config) {
    for g in groups(events, steps) {
        if stride(runs, &steps[g.clone()], config).exclusion == Some(Exclusion::Turn) {
            for s in &mut steps[g] {
                s.exclusion = Some(Exclusion::Turn);
            }
        }
    }
}

/// The turns among `strides`: maximal runs of adjacent strides (each starting where the previous
/// ended) excluded as [`Exclusion::Turn`] and turning the same way. Strides left out for another
/// reason (phases out of order, too short, irregular: a turn unsettles the phases too) between
/// two turning strides do not split a turn; an included stride, a gap or a turn the other way
/// does.
pub fn turns(strides: &[Stride]) -> Vec<Turn> {
    let mut out: Vec<Turn> = Vec::new();
    // The open turn continues at this time.
    let mut open_until: Option<f64> = None;
    for s in strides {
        let contiguous = open_until == Some(s.start_s);
        let turning = s
            .heading_change_deg
            .filter(|_| s.exclusion == Some(Exclusion::Turn))
            .and_then(|h| Direction::of(h).map(|d| (h, d)));
        match (turning, out.last_mut()) {
            (Some((h, direction)), Some(t)) if contiguous && t.direction == direction => {
                t.end_s = s.end_s;
                t.strides += 1;
                t.heading_change_deg += h;
                open_until = Some(s.end_s);
            }
            (Some((h, direction)), _) => {
                out.push(Turn {
                    start_s: s.start_s,
                    end_s: s.end_s,
                    strides: 1,
                    heading_change_deg: h,
                    direction,
                });
                open_until = Some(s.end_s);
            }
            (None, _) if contiguous && s.exclusion.is_some() => open_until = Some(s.end_s),
            (None, _) => open_until = None,
        }
    }
    out
}

#[cfg(test)]
mod tests;
