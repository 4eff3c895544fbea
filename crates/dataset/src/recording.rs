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
/// All points are stored back to back; frame `i` owns `points()[frame_starts()[i]..frame_starts()[i + 1]]`,
/// with no padding, so memory stays near the size of the data.
///
/// Every way to build or change one keeps it consistent (see [`Recording::from_parts`] for the
/// rules), so whatever holds a `Recording` can write it and read it back unchanged.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recording {
    /// The fields, consistent.
    parts: RecordingParts,
}

/// The fields of a [`Recording`], unchecked: build one with [`Recording::from_parts`], take one
/// apart with [`Recording::into_parts`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordingParts {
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
    /// Time between frames, ms (period.txt); `None` when the recording does not say.
    pub period_ms: Option<f64>,
}

impl Recording {
    /// An empty recording (no frames) called `name`; add frames with [`Recording::push_frame`].
    pub fn new(name: impl Into<String>) -> Recording {
        Recording {
            parts: RecordingParts {
                name: name.into(),
                frame_starts: vec![0],
                ..RecordingParts::default()
            },
        }
    }

    /// A recording from its fields, checked: offsets that start at 0, never decrease and end at
    /// `points.len()`; finite points that are not no-points; one finite centre row (and gait code
    /// 0-4, if any) per frame; segments inside the recording, ascending and disjoint; no gait
    /// segments without gait codes. No offsets at all (and no points) count as zero frames.
    /// The error names the field and the frame or range at fault.
    pub fn from_parts(parts: RecordingParts) -> Result<Recording, ErrorKind> {
        let recording = Recording { parts };
        recording.validate()?;
        Ok(recording)
    }

    /// The fields, to change and check again with [`Recording::from_parts`].
    pub fn into_parts(self) -> RecordingParts {
        self.parts
    }

    /// Folder name or a caller-chosen label.
    pub fn name(&self) -> &str {
        &self.parts.name
    }

    /// Renames the recording (any label is valid).
    pub fn set_name(&mut self, name: impl Into<String>) {
        self.parts.name = name.into();
    }

    /// All points of all frames back to back, `[x, y]` metres.
    pub fn points(&self) -> &[[f32; 2]] {
        &self.parts.points
    }

    /// `frames + 1` offsets into [`Recording::points`] (empty for `Recording::default()`).
    pub fn frame_starts(&self) -> &[usize] {
        &self.parts.frame_starts
    }

    /// Per frame `x_right, y_right, x_left, y_left` metres; all zero where unlabelled.
    pub fn centers(&self) -> &[[f32; 4]] {
        &self.parts.centers
    }

    /// Per-frame gait code 0-4 (0 unlabelled); `None` when the recording has no gait codes.
    pub fn gait(&self) -> Option<&[u8]> {
        self.parts.gait.as_deref()
    }

    /// Tracking segments (valid.txt): each is a discontinuity for recurrent state.
    pub fn segments(&self) -> &[Segment] {
        &self.parts.segments
    }

    /// Segments whose gait labels are usable (gait_valid.txt).
    pub fn gait_segments(&self) -> &[Segment] {
        &self.parts.gait_segments
    }

    /// Replaces the tracking segments; refused (and nothing changed) unless they lie inside the
    /// recording, ascending and disjoint.
    pub fn set_segments(&mut self, segments: Vec<Segment>) -> Result<(), ErrorKind> {
        check_list("segments", &segments, self.frames())?;
        self.parts.segments = segments;
        Ok(())
    }

    /// Sets the gait codes (one per frame, 0-4) and the segments where they are usable; refused
    /// (and nothing changed) otherwise.
    pub fn set_gait(&mut self, codes: Vec<u8>, segments: Vec<Segment>) -> Result<(), ErrorKind> {
        check_gait(&codes, self.frames())?;
        check_list("gait_segments", &segments, self.frames())?;
        self.parts.gait = Some(codes);
        self.parts.gait_segments = segments;
        Ok(())
    }

    /// Replaces the centres of frame `frame`; refused (and nothing changed) when the frame does not
    /// exist or a value is not finite.
    pub fn set_frame_centers(&mut self, frame: usize, centers: [f32; 4]) -> Result<(), ErrorKind> {
        check_centers(frame, &centers)?;
        let frames = self.frames();
        let row = self.parts.centers.get_mut(frame).ok_or_else(|| {
            ErrorKind::Inconsistent(format!("centers: no frame {frame} in {frames} frames"))
        })?;
        *row = centers;
        Ok(())
    }

    /// Time between frames, ms, when the recording says (period.txt); `None` otherwise.
    pub fn period_ms(&self) -> Option<f64> {
        self.parts.period_ms
    }

    /// Sets (or, with `None`, removes) the time between frames; refused (and nothing changed)
    /// unless it is a number of milliseconds in [`crate::files::PERIOD_RANGE_MS`].
    pub fn set_period_ms(&mut self, period_ms: Option<f64>) -> Result<(), ErrorKind> {
        check_period(period_ms)?;
        self.parts.period_ms = period_ms;
        Ok(())
    }

    /// Removes the gait codes and gait segments.
    pub fn clear_gait(&mut self) {
        self.parts.gait = None;
        self.parts.gait_segments.clear();
    }

    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.parts.frame_starts.len().saturating_sub(1)
    }

    /// The points of frame `i`. Panics if `i >= self.frames()`.
    pub fn frame_points(&self, i: usize) -> &[[f32; 2]] {
        &self.parts.points[self.parts.frame_starts[i]..self.parts.frame_starts[i + 1]]
    }

    /// Whether frame `i` has at least one laser point. Panics if `i >= self.frames()`.
    pub fn has_points(&self, i: usize) -> bool {
        self.parts.frame_starts[i + 1] > self.parts.frame_starts[i]
    }

    /// The largest number of points in one frame (the padded width of laserpoints.csv).
    pub fn max_points(&self) -> usize {
        self.parts
            .frame_starts
            .windows(2)
            .map(|w| w[1].saturating_sub(w[0]))
            .max()
            .unwrap_or(0)
    }

    /// The gait state of frame `i`; `None` if unlabelled or the recording has no gait codes.
    /// Panics if `i` is past the end of [`Recording::gait`].
    pub fn gait_state(&self, i: usize) -> Option<GaitState> {
        self.parts
            .gait
            .as_ref()
            .and_then(|g| GaitState::from_code(g[i]))
    }

    /// Per frame, the gait code if the frame lies inside a gait segment (gait_valid.txt), else 0:
    /// the labels an evaluation may use.
    pub fn usable_gait_codes(&self) -> Vec<u8> {
        let mut codes = vec![0u8; self.frames()];
        if let Some(gait) = &self.parts.gait {
            for s in &self.parts.gait_segments {
                codes[s.start..=s.end].copy_from_slice(&gait[s.start..=s.end]);
            }
        }
        codes
    }

    /// Appends a frame: its points (no-points, see [`geom::is_no_point`], are dropped, as padding is
    /// when reading) and its centres. With gait codes, the new frame gets code 0 (unlabelled).
    /// Refused (and nothing changed) when a point or a centre is infinite or a centre is NaN.
    pub fn push_frame(
        &mut self,
        points: impl IntoIterator<Item = [f32; 2]>,
        centers: [f32; 4],
    ) -> Result<(), ErrorKind> {
        let frame = self.frames();
        check_centers(frame, &centers)?;
        if self.parts.frame_starts.is_empty() {
            self.parts.frame_starts.push(self.parts.points.len());
        }
        let before = self.parts.points.len();
        let real = points
            .into_iter()
            .filter(|&[x, y]| !is_no_point(f64::from(x), f64::from(y)));
        self.parts.points.extend(real);
        if let Some([x, y]) = self.parts.points[before..]
            .iter()
            .find(|p| !p[0].is_finite() || !p[1].is_finite())
        {
            let err = point_error(frame, *x, *y);
            self.parts.points.truncate(before);
            return Err(err);
        }
        self.parts.frame_starts.push(self.parts.points.len());
        self.parts.centers.push(centers);
        if let Some(gait) = &mut self.parts.gait {
            gait.push(0);
        }
        Ok(())
    }

    /// Checks the rules of [`Recording::from_parts`]. A `Recording` always passes: this is for
    /// callers that want to assert it.
    pub fn validate(&self) -> Result<(), ErrorKind> {
        let bad = |what: String| Err(ErrorKind::Inconsistent(what));
        let starts = &self.parts.frame_starts;
        let empty = starts.is_empty() && self.parts.points.is_empty();
        if !empty && (starts.first() != Some(&0) || starts.last() != Some(&self.parts.points.len()))
        {
            return bad(format!(
                "frame_starts must run from 0 to points.len() = {}",
                self.parts.points.len()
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
                return Err(point_error(i, *x, *y));
            }
        }
        if self.parts.centers.len() != frames {
            return bad(format!(
                "centers: {} centre rows for {frames} frames",
                self.parts.centers.len()
            ));
        }
        for (i, c) in self.parts.centers.iter().enumerate() {
            check_centers(i, c)?;
        }
        check_period(self.parts.period_ms)?;
        match &self.parts.gait {
            Some(gait) => check_gait(gait, frames)?,
            None if !self.parts.gait_segments.is_empty() => {
                return bad("gait_segments without gait codes".into())
            }
            None => {}
        }
        check_list("segments", &self.parts.segments, frames)?;
        check_list("gait_segments", &self.parts.gait_segments, frames)
    }
}

/// A point that a recording cannot hold.
/// A frame period must lie in [`crate::files::PERIOD_RANGE_MS`].
fn check_period(period_ms: Option<f64>) -> Result<(), ErrorKind> {
    match period_ms {
        Some(ms) if !crate::files::is_plausible_period(ms) => Err(ErrorKind::Inconsistent(
            format!("period_ms: {ms:e}, expected milliseconds from 1 to 10000"),
        )),
        _ => Ok(()),
    }
}

fn point_error(frame: usize, x: f32, y: f32) -> ErrorKind {
    ErrorKind::Inconsistent(format!(
        "points: frame {frame} has the point ({x}, {y}); points must be finite and not 0,0 (padding)"
    ))
}

/// Finite centres of frame `frame`.
fn check_centers(frame: usize, centers: &[f32; 4]) -> Result<(), ErrorKind> {
    if centers.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    Err(ErrorKind::Inconsistent(format!(
        "centers: frame {frame} has a centre that is not finite ({centers:?})"
    )))
}

/// One gait code (0-4) per frame.
fn check_gait(codes: &[u8], frames: usize) -> Result<(), ErrorKind> {
    if codes.len() != frames {
        return Err(ErrorKind::Inconsistent(format!(
            "gait: {} gait codes for {frames} frames",
            codes.len()
        )));
    }
    match codes
        .iter()
        .position(|&c| c != 0 && GaitState::from_code(c).is_none())
    {
        Some(i) => Err(ErrorKind::Inconsistent(format!(
            "gait: frame {i}: {}",
            ErrorKind::GaitCode {
                code: i64::from(codes[i])
            }
        ))),
        None => Ok(()),
    }
}

/// Segments inside `frames` frames, ascending and disjoint; `field` names the list in the error.
fn check_list(field: &str, list: &[Segment], frames: usize) -> Result<(), ErrorKind> {
    for (k, &s) in list.iter().enumerate() {
        check_range(s, frames, k.checked_sub(1).map(|p| (list[p], p + 1)))
            .map_err(|e| ErrorKind::Inconsistent(format!("{field}: segment {}: {e}", k + 1)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usable_gait_codes_keep_only_the_gait_segments() {
        let mut rec = Recording::new("r");
        for _ in 0..6 {
            rec.push_frame([], [0.0; 4]).unwrap();
        }
        assert_eq!(rec.usable_gait_codes(), vec![0; 6], "no gait codes at all");
        let segments = vec![Segment { start: 1, end: 2 }, Segment { start: 4, end: 4 }];
        rec.set_gait(vec![1, 2, 3, 4, 1, 2], segments).unwrap();
        assert_eq!(rec.usable_gait_codes(), vec![0, 2, 3, 0, 1, 0]);
    }
}
