//! One recording in memory.

use crate::error::ErrorKind;
use crate::segments::check_range;
use geom::{is_no_point, GaitState};

/// An inclusive range of frame indices (one line of `valid.txt` or `gait_valid.txt`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Segment {
    /// First frame, 0-based.
    pub start: usize,
    /// Last frame, inclusive.
    pub end: usize,
}

// A segment is never empty (`start <= end`, both inclusive), so it has no `is_empty`.
#[allow(clippy::len_without_is_empty)]
impl Segment {
    /// Frames in the segment (at least 1).
    pub fn len(&self) -> usize {
        self.end + 1 - self.start
    }

    /// Whether `frame` lies in the segment.
    pub fn contains(&self, frame: usize) -> bool {
        (self.start..=self.end).contains(&frame)
    }
}

/// A recording: per-frame laser points (walker frame, metres), labels and segments.
/// All points are stored back to back; frame `i` owns `points[frame_starts[i]..frame_starts[i + 1]]`,
/// with no padding, so memory stays near the size of the data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recording {
    /// Folder name or a caller-chosen label.
    pub name: String,
    /// All points of all frames, `[x, y]` metres.
    pub points: Vec<[f32; 2]>,
    /// `frames + 1` offsets into `points`.
    pub frame_starts: Vec<usize>,
    /// Per frame `x_right, y_right, x_left, y_left` metres; all zero where unlabelled.
    pub centers: Vec<[f32; 4]>,
    /// Per-frame gait code 0-4 (0 unlabelled); `None` when the recording has no gait_states.csv.
    pub gait: Option<Vec<u8>>,
    /// Tracking segments (valid.txt): each is a discontinuity for recurrent state.
    pub segments: Vec<Segment>,
    /// Segments whose gait labels are usable (gait_valid.txt).
    pub gait_segments: Vec<Segment>,
}

impl Recording {
    /// An empty recording (no frames) called `name`; add frames with [`Recording::push_frame`].
    pub fn new(name: impl Into<String>) -> Recording {
        Recording {
            name: name.into(),
            frame_starts: vec![0],
            ..Recording::default()
        }
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.frame_starts.len().saturating_sub(1)
    }

    /// The points of frame `i`. Panics if `i >= self.frames()`.
    pub fn frame_points(&self, i: usize) -> &[[f32; 2]] {
        &self.points[self.frame_starts[i]..self.frame_starts[i + 1]]
    }

    /// Whether frame `i` has at least one laser point. Panics if `i >= self.frames()`.
    pub fn has_points(&self, i: usize) -> bool {
        self.frame_starts[i + 1] > self.frame_starts[i]
    }

    /// The largest number of points in one frame (the padded width of laserpoints.csv).
    pub fn max_points(&self) -> usize {
        self.frame_starts
            .windows(2)
            .map(|w| w[1].saturating_sub(w[0]))
            .max()
            .unwrap_or(0)
    }

    /// The gait state of frame `i`; `None` if unlabelled or the recording has no gait codes.
    /// Panics if `i` is past the end of [`Recording::gait`].
    pub fn gait_state(&self, i: usize) -> Option<GaitState> {
        self.gait.as_ref().and_then(|g| GaitState::from_code(g[i]))
    }

    /// Per frame, the gait code if the frame lies inside a gait segment (gait_valid.txt), else 0:
    /// the labels an evaluation may use.
    pub fn usable_gait_codes(&self) -> Vec<u8> {
        let mut codes = vec![0u8; self.frames()];
        if let Some(gait) = &self.gait {
            for s in &self.gait_segments {
                codes[s.start..=s.end].copy_from_slice(&gait[s.start..=s.end]);
            }
        }
        codes
    }

    /// Appends a frame: its points (no-points, see [`geom::is_no_point`], are dropped, as padding is
    /// when reading) and its centres. Gait codes, if any, go into [`Recording::gait`] separately.
    pub fn push_frame(&mut self, points: impl IntoIterator<Item = [f32; 2]>, centers: [f32; 4]) {
        if self.frame_starts.is_empty() {
            self.frame_starts.push(self.points.len());
        }
        let real = points
            .into_iter()
            .filter(|&[x, y]| !is_no_point(f64::from(x), f64::from(y)));
        self.points.extend(real);
        self.frame_starts.push(self.points.len());
        self.centers.push(centers);
    }

    /// Checks that the recording can be written and read back unchanged: offsets that start at 0,
    /// never decrease and end at `points.len()`; finite points that are not no-points; one finite
    /// centre row (and gait code 0-4, if any) per frame; segments inside the recording, ascending and
    /// disjoint; no gait segments without gait codes. `Recording::default()` (no offsets at all)
    /// counts as zero frames.
    pub fn validate(&self) -> Result<(), ErrorKind> {
        let bad = |what: String| Err(ErrorKind::Inconsistent(what));
        let starts = &self.frame_starts;
        let empty = starts.is_empty() && self.points.is_empty();
        if !empty && (starts.first() != Some(&0) || starts.last() != Some(&self.points.len())) {
            return bad(format!(
                "frame_starts must run from 0 to points.len() = {}",
                self.points.len()
            ));
        }
        if let Some(i) = starts.windows(2).position(|w| w[1] < w[0]) {
            return bad(format!("frame_starts decrease at frame {i}"));
        }
        let frames = self.frames();
        for i in 0..frames {
            let point = self.frame_points(i).iter().find(|[x, y]| {
                let (x, y) = (f64::from(*x), f64::from(*y));
                !x.is_finite() || !y.is_finite() || is_no_point(x, y)
            });
            if let Some([x, y]) = point {
                return bad(format!("frame {i} has the point ({x}, {y}); points must be finite and not 0,0 (padding)"));
            }
        }
        if self.centers.len() != frames {
            return bad(format!(
                "{} centre rows for {frames} frames",
                self.centers.len()
            ));
        }
        if let Some(i) = self
            .centers
            .iter()
            .position(|c| c.iter().any(|v| !v.is_finite()))
        {
            return bad(format!(
                "frame {i} has a centre that is not finite ({:?})",
                self.centers[i]
            ));
        }
        match &self.gait {
            Some(gait) if gait.len() != frames => {
                return bad(format!("{} gait codes for {frames} frames", gait.len()))
            }
            Some(gait) => {
                if let Some(&code) = gait
                    .iter()
                    .find(|&&c| c != 0 && GaitState::from_code(c).is_none())
                {
                    return Err(ErrorKind::GaitCode {
                        code: i64::from(code),
                    });
                }
            }
            None if !self.gait_segments.is_empty() => {
                return bad("gait segments without gait codes".into())
            }
            None => {}
        }
        for list in [&self.segments, &self.gait_segments] {
            for (k, &s) in list.iter().enumerate() {
                check_range(s, frames, k.checked_sub(1).map(|p| (list[p], p + 1)))?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usable_gait_codes_keep_only_the_gait_segments() {
        let mut rec = Recording::new("r");
        for _ in 0..6 {
            rec.push_frame([], [0.0; 4]);
        }
        assert_eq!(rec.usable_gait_codes(), vec![0; 6], "no gait codes at all");
        rec.gait = Some(vec![1, 2, 3, 4, 1, 2]);
        rec.gait_segments = vec![Segment { start: 1, end: 2 }, Segment { start: 4, end: 4 }];
        assert_eq!(rec.usable_gait_codes(), vec![0, 2, 3, 0, 1, 0]);
    }
}
