//! Strides: from one LDS entry (left foot lands) to the next, made of a right step and a left
//! step, with their phase percentages. Within a stride the left foot is in stance during LDS,
//! LS/RW and RDS and swings in RS/LW; the right foot swings in LS/RW and stands otherwise. A
//! stride whose heading changes by more than [`Config::turn_deg`] is a turn (see
//! [`crate::turns`]).

use crate::phases::Run;
use crate::steps::{Event, Exclusion, Foot, Step};
use crate::Config;
use geom::GaitState;
use serde::Serialize;
use std::ops::Range;

/// One stride and its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stride {
    /// Left-foot landing that starts it, s.
    pub start_s: f64,
    /// The next left-foot landing, s.
    pub end_s: f64,
    /// `end_s − start_s`.
    pub stride_time_s: f64,
    /// Two steps per stride time, steps/min.
    pub cadence_steps_per_min: f64,
    /// Time in each phase (LDS, LS/RW, RDS, RS/LW), s.
    pub phase_s: [f64; 4],
    /// Both double supports, % of the stride.
    pub double_support_pct: f64,
    /// Left stance (LDS + LS/RW + RDS), %.
    pub stance_left_pct: f64,
    /// Right stance (RDS + RS/LW + LDS), %.
    pub stance_right_pct: f64,
    /// Left swing (RS/LW), %.
    pub swing_left_pct: f64,
    /// Right swing (LS/RW), %.
    pub swing_right_pct: f64,
    /// The right step (LDS entry → RDS entry), s.
    pub step_time_right_s: Option<f64>,
    /// The left step (RDS entry → next LDS entry), s.
    pub step_time_left_s: Option<f64>,
    /// Right step length, m (shins; see [`Step::step_length_m`]).
    pub step_length_right_m: Option<f64>,
    /// Left step length, m.
    pub step_length_left_m: Option<f64>,
    /// Mean step width of the two steps, m.
    pub step_width_m: Option<f64>,
    /// Stride length (both step lengths) over stride time, m/s.
    pub speed_m_per_s: Option<f64>,
    /// The walker's heading change over the stride, degrees, positive to the left: the yaw rate
    /// of each step integrated over it ([`Step::heading_change_deg`]), summed; `None` unless
    /// both steps have one (see [`crate::turns`]).
    pub heading_change_deg: Option<f64>,
    /// `heading_change_deg / stride_time_s`: the walker's mean yaw rate, degrees/s.
    pub yaw_rate_deg_s: Option<f64>,
    /// Why it is left out of the summaries, if it is.
    pub exclusion: Option<Exclusion>,
    /// Index of its walking bout (included strides only).
    pub bout: Option<usize>,
}

/// The strides between consecutive LDS entries of one stretch. `events` and `steps` are those
/// of [`crate::steps::events`] and [`crate::steps::steps`] over the same runs.
pub fn strides(runs: &[Run], events: &[Event], steps: &[Step], config: &Config) -> Vec<Stride> {
    groups(events, steps)
        .into_iter()
        .map(|g| stride(runs, &steps[g], config))
        .collect()
}

/// The steps of each stride, as index ranges into `steps`: those starting at the events from
/// one LDS entry up to the next one of the same stretch.
pub(crate) fn groups(events: &[Event], steps: &[Step]) -> Vec<Range<usize>> {
    let lds: Vec<usize> = (0..events.len())
        .filter(|&k| events[k].foot == Foot::Left)
        .collect();
    lds.windows(2)
        .filter(|w| events[w[0]].stretch == events[w[1]].stretch)
        .map(|w| {
            // Every pair of consecutive events of a stretch is a step, and steps are in event
            // order, so the stride's steps are contiguous (and there is at least one).
            let inside = |s: &Step| (w[0]..w[1]).contains(&s.start_event);
            let first = steps.iter().position(inside).expect("a step per stride");
            let n = steps[first..].iter().take_while(|s| inside(s)).count();
            first..first + n
        })
        .collect()
}

/// One stride over `steps` (a right step and a left step when the phases are in order).
pub(crate) fn stride(runs: &[Run], steps: &[Step], config: &Config) -> Stride {
    let (first, last) = (&steps[0], &steps[steps.len() - 1]);
    let start_s = first.start_s;
    let end_s = last.end_s;
    let t = end_s - start_s;
    let mut phase_s = [0.0; 4];
    let mut chain = Vec::new();
    for r in &runs[first.start_run..last.end_run] {
        phase_s[r.state.index()] += r.duration_s();
        chain.push(r.state);
    }
    let in_order = steps.len() == 2 && chain == GaitState::ALL;
    let heading_change_deg = if in_order {
        steps[0]
            .heading_change_deg
            .zip(steps[1].heading_change_deg)
            .map(|(a, b)| a + b)
    } else {
        None
    };
    let exclusion = if let Some(e) = steps.iter().find_map(|s| s.exclusion) {
        Some(e)
    } else if !in_order {
        Some(Exclusion::OutOfOrder)
    } else if t < config.min_stride_s {
        Some(Exclusion::TooShort)
    } else if heading_change_deg.is_some_and(|h| h.abs() > config.turn_deg) {
        Some(Exclusion::Turn)
    } else {
        None
    };
    let pct = |s: f64| 100.0 * s / t;
    let [lds, ls_rw, rds, rs_lw] = phase_s;
    let (right, left) = if in_order {
        (Some(&steps[0]), Some(&steps[1]))
    } else {
        (None, None)
    };
    let length_r = right.and_then(|s| s.step_length_m);
    let length_l = left.and_then(|s| s.step_length_m);
    let width = match (
        right.and_then(|s| s.step_width_m),
        left.and_then(|s| s.step_width_m),
    ) {
        (Some(a), Some(b)) => Some((a + b) / 2.0),
        (a, b) => a.or(b),
    };
    Stride {
        start_s,
        end_s,
        stride_time_s: t,
        cadence_steps_per_min: 120.0 / t,
        phase_s,
        double_support_pct: pct(lds + rds),
        stance_left_pct: pct(lds + ls_rw + rds),
        stance_right_pct: pct(rds + rs_lw + lds),
        swing_left_pct: pct(rs_lw),
        swing_right_pct: pct(ls_rw),
        step_time_right_s: right.map(|s| s.step_time_s),
        step_time_left_s: left.map(|s| s.step_time_s),
        step_length_right_m: length_r,
        step_length_left_m: length_l,
        step_width_m: width,
        speed_m_per_s: length_r.zip(length_l).map(|(a, b)| (a + b) / t),
        heading_change_deg,
        yaw_rate_deg_s: heading_change_deg.map(|h| h / t),
        exclusion,
        bout: None,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::phases::runs;
    use crate::phases::tests::samples;
    use crate::steps::{events, steps};

    /// Two strides at 0.1 s per frame: 0.1 → 1.3 s (LDS 0.2, LS/RW 0.4, RDS 0.2, RS/LW 0.4) and
    /// 1.3 → 2.2 s (0.2, 0.3, 0.1, 0.3).
    pub(crate) const TWO_STRIDES: [u8; 23] = [
        4, 1, 1, 2, 2, 2, 2, 3, 3, 4, 4, 4, 4, 1, 1, 2, 2, 2, 3, 4, 4, 4, 1,
    ];

    fn strides_of(codes: &[u8]) -> Vec<Stride> {
        let s = samples(codes);
        let c = Config::default();
        let r = runs(&s, &c).unwrap();
        let e = events(&r);
        strides(&r, &e, &steps(&r, &e, &s, &c), &c)
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn stride_times_and_percentages_by_hand() {
        let st = strides_of(&TWO_STRIDES);
        assert_eq!(st.len(), 2);
        let (a, b) = (&st[0], &st[1]);
        assert!(close(a.start_s, 0.1) && close(a.end_s, 1.3), "{a:?}");
        assert!(close(a.stride_time_s, 1.2) && close(a.cadence_steps_per_min, 100.0));
        for (got, want) in a.phase_s.iter().zip([0.2, 0.4, 0.2, 0.4]) {
            assert!(close(*got, want), "{:?}", a.phase_s);
        }
        assert!(close(a.double_support_pct, 100.0 / 3.0));
        assert!(close(a.stance_left_pct, 200.0 / 3.0));
        assert!(close(a.swing_right_pct, 100.0 / 3.0));
        assert!(close(a.step_time_right_s.unwrap(), 0.6));
        assert!(close(a.step_time_left_s.unwrap(), 0.6));
        assert_eq!(a.exclusion, None);
        // Second stride: DS 0.3 of 0.9 s; left stance LDS + LS/RW + RDS = 0.6; right stance
        // RDS + RS/LW + LDS = 0.6; right step 0.5 s, left step 0.4 s.
        assert!(close(b.stride_time_s, 0.9));
        assert!(close(b.double_support_pct, 100.0 / 3.0));
        assert!(close(b.stance_left_pct, 0.6 / 0.9 * 100.0));
        assert!(close(b.swing_left_pct, 0.3 / 0.9 * 100.0));
        assert!(close(b.step_time_right_s.unwrap(), 0.5));
        assert!(close(b.step_time_left_s.unwrap(), 0.4));
        assert_eq!(b.step_length_left_m, None, "no leg positions given");
    }

    #[test]
    fn a_flicker_makes_an_out_of_order_stride() {
        // LDS → LS/RW → RS/LW → LS/RW → RDS → RS/LW → LDS.
        let st = strides_of(&[4, 1, 2, 4, 2, 2, 3, 4, 4, 1, 2]);
        assert_eq!(st.len(), 1);
        assert_eq!(st[0].exclusion, Some(Exclusion::OutOfOrder));
        assert_eq!(st[0].step_time_right_s, None);
    }

    #[test]
    fn strides_never_span_an_unknown_frame() {
        let mut codes = TWO_STRIDES.to_vec();
        codes[16] = 0;
        let st = strides_of(&codes);
        assert_eq!(st.len(), 1, "only the first stride survives");
        assert!(close(st[0].stride_time_s, 1.2));
    }
}
