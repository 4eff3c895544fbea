//! The input of an analysis ([`Sample`]) and its phase sequence cut into runs: maximal stretches
//! of frames in one phase, inside one continuous stretch of the walk.

use crate::{Config, GaitError};
use geom::GaitState;

/// One frame of a walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s (any origin; strictly increasing within a segment).
    pub time_s: f64,
    /// The gait phase, `None` where unknown (unlabelled, not tracked).
    pub state: Option<GaitState>,
    /// Leg centres `x_r, y_r, x_l, y_l` (m, walker frame); NaN where not trusted.
    pub legs: [f64; 4],
    /// Recording segment: a change is a discontinuity, like a time gap.
    pub segment: u64,
}

impl Sample {
    /// A sample with no leg positions.
    pub fn phase_only(time_s: f64, state: Option<GaitState>, segment: u64) -> Sample {
        Sample {
            time_s,
            state,
            legs: [f64::NAN; 4],
            segment,
        }
    }
}

/// Frames `first..=last` in one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Run {
    /// The phase.
    pub state: GaitState,
    /// First frame (index into the samples).
    pub first: usize,
    /// Last frame.
    pub last: usize,
    /// Time of the first frame, s: the phase's entry.
    pub start_s: f64,
    /// The next run's entry, or the last frame's time when the stretch ends here.
    pub end_s: f64,
    /// Index of the continuous stretch the run belongs to.
    pub stretch: usize,
    /// The run starts a stretch: its entry was not seen.
    pub open_start: bool,
    /// The run ends a stretch: its exit was not seen.
    pub open_end: bool,
}

impl Run {
    /// A run of the one frame `frame` (at `time_s`) in `stretch`, its exit not yet seen;
    /// `open_start` when the frame starts the stretch.
    fn entered(
        state: GaitState,
        frame: usize,
        time_s: f64,
        stretch: usize,
        open_start: bool,
    ) -> Run {
        Run {
            state,
            first: frame,
            last: frame,
            start_s: time_s,
            end_s: time_s,
            stretch,
            open_start,
            open_end: false,
        }
    }

    /// Duration from entry to the next entry, s.
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
}

/// Checks the times (finite, strictly increasing within a segment) of `samples`.
pub fn check_times(samples: &[Sample]) -> Result<(), GaitError> {
    for (index, s) in samples.iter().enumerate() {
        if !s.time_s.is_finite() {
            return Err(GaitError::BadTime {
                index,
                time_s: s.time_s,
            });
        }
        if index > 0 {
            let p = &samples[index - 1];
            if p.segment == s.segment && s.time_s <= p.time_s {
                return Err(GaitError::TimeNotIncreasing {
                    index,
                    time_s: s.time_s,
                    previous_s: p.time_s,
                });
            }
        }
    }
    Ok(())
}

/// Whether sample `i` continues sample `i − 1`: same segment, both phases known, no time gap.
fn continues(samples: &[Sample], i: usize, config: &Config) -> bool {
    let (p, s) = (&samples[i - 1], &samples[i]);
    p.segment == s.segment
        && p.state.is_some()
        && s.state.is_some()
        && s.time_s - p.time_s <= config.max_gap_s
}

/// The runs of `samples` in order. Frames with an unknown phase belong to no run and break the
/// stretch, as do segment changes and gaps longer than `config.max_gap_s`.
pub fn runs(samples: &[Sample], config: &Config) -> Result<Vec<Run>, GaitError> {
    check_times(samples)?;
    config.validate()?;
    let mut out: Vec<Run> = Vec::new();
    let mut stretch = 0;
    for (i, s) in samples.iter().enumerate() {
        let Some(state) = s.state else { continue };
        let joined = i > 0 && continues(samples, i, config);
        match out.last_mut() {
            Some(last) if joined && last.state == state => {
                last.last = i;
                last.end_s = s.time_s;
            }
            Some(last) if joined => {
                last.end_s = s.time_s;
                out.push(Run::entered(state, i, s.time_s, stretch, false));
            }
            _ => {
                if let Some(last) = out.last_mut() {
                    last.open_end = true;
                    stretch += 1;
                }
                out.push(Run::entered(state, i, s.time_s, stretch, true));
            }
        }
    }
    if let Some(last) = out.last_mut() {
        last.open_end = true;
    }
    Ok(out)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Samples 0.1 s apart with the given codes (0 = unknown), one segment.
    pub(crate) fn samples(codes: &[u8]) -> Vec<Sample> {
        codes
            .iter()
            .enumerate()
            .map(|(i, &c)| Sample::phase_only(i as f64 * 0.1, GaitState::from_code(c), 0))
            .collect()
    }

    #[test]
    fn runs_join_equal_phases_and_break_at_unknown_frames_and_segments() {
        let mut s = samples(&[1, 1, 2, 2, 2, 0, 3, 4, 4]);
        s[8].segment = 1;
        let r = runs(&s, &Config::default()).unwrap();
        let got: Vec<_> = r
            .iter()
            .map(|r| {
                (
                    r.state.code(),
                    r.first,
                    r.last,
                    r.stretch,
                    r.open_start,
                    r.open_end,
                )
            })
            .collect();
        assert_eq!(
            got,
            vec![
                (1, 0, 1, 0, true, false),
                (2, 2, 4, 0, false, true),
                (3, 6, 6, 1, true, false),
                (4, 7, 7, 1, false, true),
                (4, 8, 8, 2, true, true),
            ]
        );
        // Closed runs last until the next entry: LDS 0.0 → 0.2 s.
        assert!((r[0].duration_s() - 0.2).abs() < 1e-12);
        assert!((r[2].end_s - 0.7).abs() < 1e-12);
    }

    #[test]
    fn a_time_gap_breaks_the_stretch() {
        let mut s = samples(&[1, 1, 2]);
        s[2].time_s = 0.6;
        let r = runs(&s, &Config::default()).unwrap();
        assert_eq!(r.len(), 2);
        assert!(r[0].open_end && r[1].open_start);
    }

    #[test]
    fn bad_times_are_errors_naming_the_sample() {
        let mut s = samples(&[1, 1, 2]);
        s[2].time_s = 0.1;
        let e = runs(&s, &Config::default()).unwrap_err();
        assert_eq!(
            e,
            GaitError::TimeNotIncreasing {
                index: 2,
                time_s: 0.1,
                previous_s: 0.1
            }
        );
        s[2].time_s = f64::NAN;
        assert!(matches!(
            runs(&s, &Config::default()),
            Err(GaitError::BadTime { index: 2, .. })
        ));
    }
}
