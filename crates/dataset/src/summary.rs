//! Counts that describe a recording (or a set of them): frames, segments, labels, class shares.

use crate::Recording;
use geom::GaitState;
use std::ops::AddAssign;

/// What a recording holds. Totals over several recordings add up field by field (`+=`).
///
/// Definitions (they reproduce the counts published with the real LTGAD recordings):
/// - *tracking frames*: frames inside the `valid.txt` segments;
/// - *gait-labelled frames*: frames inside the `gait_valid.txt` segments whose gait code is
///   nonzero (codes outside those segments are not usable and not counted);
/// - *with points*: gait-labelled frames that have at least one laser point;
/// - class counts are over the gait-labelled frames.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Summary {
    /// Recordings summed (1 for one recording).
    pub recordings: usize,
    /// Frames (rows of each file).
    pub frames: usize,
    /// Frames with at least one laser point.
    pub frames_with_points: usize,
    /// Tracking segments (lines of `valid.txt`).
    pub segments: usize,
    /// Frames inside tracking segments.
    pub tracking_frames: usize,
    /// Gait segments (lines of `gait_valid.txt`).
    pub gait_segments: usize,
    /// Frames inside gait segments with a nonzero gait code.
    pub gait_labelled_frames: usize,
    /// Gait-labelled frames with at least one laser point.
    pub gait_labelled_with_points: usize,
    /// Gait-labelled frames per class, indexed by [`GaitState::index`].
    pub class_counts: [usize; 4],
}

impl Summary {
    /// Counts one recording.
    pub fn of(recording: &Recording) -> Summary {
        let frames = recording.frames();
        let mut s = Summary {
            recordings: 1,
            frames,
            frames_with_points: (0..frames).filter(|&i| recording.has_points(i)).count(),
            segments: recording.segments().len(),
            tracking_frames: recording.segments().iter().map(|s| s.len()).sum(),
            gait_segments: recording.gait_segments().len(),
            ..Summary::default()
        };
        for i in recording
            .gait_segments()
            .iter()
            .flat_map(|s| s.start..=s.end)
        {
            if let Some(state) = recording.gait_state(i) {
                s.gait_labelled_frames += 1;
                s.gait_labelled_with_points += usize::from(recording.has_points(i));
                s.class_counts[state.index()] += 1;
            }
        }
        s
    }

    /// The sum over several summaries.
    pub fn total<'a>(summaries: impl IntoIterator<Item = &'a Summary>) -> Summary {
        let mut total = Summary::default();
        for s in summaries {
            total += *s;
        }
        total
    }

    /// Each gait state with its count and its share of the gait-labelled frames (0-1; `None` when
    /// there are no gait-labelled frames), in code order.
    pub fn classes(&self) -> [(GaitState, usize, Option<f64>); 4] {
        GaitState::ALL.map(|state| {
            let count = self.class_counts[state.index()];
            let share = (self.gait_labelled_frames > 0)
                .then(|| count as f64 / self.gait_labelled_frames as f64);
            (state, count, share)
        })
    }
}

impl AddAssign for Summary {
    fn add_assign(&mut self, o: Summary) {
        self.recordings += o.recordings;
        self.frames += o.frames;
        self.frames_with_points += o.frames_with_points;
        self.segments += o.segments;
        self.tracking_frames += o.tracking_frames;
        self.gait_segments += o.gait_segments;
        self.gait_labelled_frames += o.gait_labelled_frames;
        self.gait_labelled_with_points += o.gait_labelled_with_points;
        for (a, b) in self.class_counts.iter_mut().zip(o.class_counts) {
            *a += b;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Segment;

    /// Six frames; points in frames 1 and 2; codes 0,1,2,3,4,2; gait segments 1-2 and 4-5.
    fn recording() -> Recording {
        let mut r = Recording::new("t");
        for i in 0..6 {
            let points = if i == 1 || i == 2 {
                vec![[0.1, 0.5]; i]
            } else {
                vec![]
            };
            r.push_frame(points, [-0.1, 0.5, 0.1, 0.5]).unwrap();
        }
        let gait_segments = vec![Segment { start: 0, end: 2 }, Segment { start: 4, end: 5 }];
        r.set_gait(vec![0, 1, 2, 3, 4, 2], gait_segments).unwrap();
        r.set_segments(vec![Segment { start: 0, end: 3 }]).unwrap();
        r
    }

    #[test]
    fn counts_follow_the_definitions() {
        let s = Summary::of(&recording());
        assert_eq!(s.frames, 6);
        assert_eq!(s.frames_with_points, 2);
        assert_eq!((s.segments, s.tracking_frames, s.gait_segments), (1, 4, 2));
        // Frame 0 is in a gait segment but unlabelled; frame 3 is labelled outside the segments.
        assert_eq!(s.gait_labelled_frames, 4);
        assert_eq!(s.gait_labelled_with_points, 2);
        assert_eq!(s.class_counts, [1, 2, 0, 1]);
        let shares = s.classes().map(|(_, _, share)| share.unwrap());
        assert_eq!(shares, [0.25, 0.5, 0.0, 0.25]);
        assert_eq!(s.classes()[1].0, GaitState::LsRw);
    }

    #[test]
    fn totals_add_and_no_gait_has_no_shares() {
        let mut r = recording();
        r.clear_gait();
        let without = Summary::of(&r);
        assert_eq!(without.gait_labelled_frames, 0);
        assert!(without
            .classes()
            .iter()
            .all(|(_, n, share)| *n == 0 && share.is_none()));
        let with = Summary::of(&recording());
        let total = Summary::total([&with, &without, &with]);
        assert_eq!(total.recordings, 3);
        assert_eq!(total.frames, 18);
        assert_eq!(total.tracking_frames, 12);
        assert_eq!(total.gait_labelled_frames, 8);
        assert_eq!(total.class_counts, [2, 4, 0, 2]);
    }
}
