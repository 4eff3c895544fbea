//! Gait events and steps: an event is an entry into a double support (LDS: the left foot has
//! just landed in front; RDS: the right foot), a step runs from one event to the next and is named
//! by the foot that lands at its end. Step length and width are measured during the landing
//! double support, the walker's yaw rate during the single support (see [`crate::turns`]).

use crate::phases::{Run, Sample};
use crate::turns::yaw_rate;
use crate::Config;
use geom::GaitState;
use serde::Serialize;

/// A foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Foot {
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

impl Foot {
    /// The foot whose contact a double support's entry marks: LDS → left, RDS → right.
    pub fn landing_in(state: GaitState) -> Option<Foot> {
        match state {
            GaitState::Lds => Some(Foot::Left),
            GaitState::Rds => Some(Foot::Right),
            _ => None,
        }
    }
}

/// Why a step or a stride is left out of the summaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Exclusion {
    /// Longer than [`Config::stop_s`]: the user stopped.
    Stop,
    /// Its phases do not follow the chain LDS → LS/RW → RDS → RS/LW.
    OutOfOrder,
    /// Shorter than the plausible minimum.
    TooShort,
    /// Far from the walk's median (see [`Config::max_ratio`]).
    Irregular,
    /// Taken while the walker turned: the stride's heading changes by more than
    /// [`Config::turn_deg`] (see [`crate::turns`]).
    Turn,
}

/// An entry into a double support.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Event {
    /// The foot that landed.
    pub foot: Foot,
    /// Time of the entry, s.
    pub time_s: f64,
    /// Frame of the entry.
    pub frame: usize,
    /// Index of the double-support run it enters.
    #[serde(skip)]
    pub run: usize,
    /// Index of the continuous stretch.
    #[serde(skip)]
    pub stretch: usize,
}

/// The gait events of `runs`: entries into LDS and RDS whose previous phase was seen.
pub fn events(runs: &[Run]) -> Vec<Event> {
    runs.iter()
        .enumerate()
        .filter(|(_, r)| !r.open_start)
        .filter_map(|(i, r)| {
            Foot::landing_in(r.state).map(|foot| Event {
                foot,
                time_s: r.start_s,
                frame: r.first,
                run: i,
                stretch: r.stretch,
            })
        })
        .collect()
}

/// One step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Step {
    /// The foot that lands at its end.
    pub foot: Foot,
    /// The event it starts with, s.
    pub start_s: f64,
    /// The event it ends with (the landing), s.
    pub end_s: f64,
    /// `end_s − start_s`.
    pub step_time_s: f64,
    /// Separation of the shins along the walking direction (−y) during the landing double
    /// support, the landing leg in front positive, m; `None` without trusted leg positions.
    pub step_length_m: Option<f64>,
    /// Lateral separation of the shins during the landing double support, m.
    pub step_width_m: Option<f64>,
    /// The walker's yaw rate during the step's single support, from the stance leg's lateral
    /// drift, degrees/s, positive to the left (see [`crate::turns::yaw_rate`]); `None` when the
    /// phases are out of order or too few stance-leg positions are finite.
    pub yaw_rate_deg_s: Option<f64>,
    /// `yaw_rate_deg_s · step_time_s`: the walker's heading change over the step, degrees.
    pub heading_change_deg: Option<f64>,
    /// Why it is left out of the summaries, if it is.
    pub exclusion: Option<Exclusion>,
    /// Index of its start event.
    #[serde(skip)]
    pub start_event: usize,
    /// Index of the run its start event enters.
    #[serde(skip)]
    pub start_run: usize,
    /// Index of the landing run.
    #[serde(skip)]
    pub end_run: usize,
}

/// Mean step length and width over the frames of `run` with all four leg coordinates finite.
fn separation(run: &Run, foot: Foot, samples: &[Sample]) -> (Option<f64>, Option<f64>) {
    let (mut length, mut width, mut n) = (0.0, 0.0, 0usize);
    for s in &samples[run.first..=run.last] {
        let [xr, yr, xl, yl] = s.legs;
        if s.legs.iter().all(|v| v.is_finite()) {
            length += match foot {
                Foot::Left => yr - yl,
                Foot::Right => yl - yr,
            };
            width += (xl - xr).abs();
            n += 1;
        }
    }
    if n == 0 {
        return (None, None);
    }
    (Some(length / n as f64), Some(width / n as f64))
}

/// The steps between consecutive events of one stretch, with their exclusions.
pub fn steps(runs: &[Run], events: &[Event], samples: &[Sample], config: &Config) -> Vec<Step> {
    events
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].stretch == w[1].stretch)
        .map(|(k, w)| {
            let (a, b) = (&w[0], &w[1]);
            let step_time_s = b.time_s - a.time_s;
            let chain: Vec<GaitState> = runs[a.run..b.run].iter().map(|r| r.state).collect();
            let start = runs[a.run].state;
            let expected = [start, next(start)];
            let exclusion = if step_time_s > config.stop_s {
                Some(Exclusion::Stop)
            } else if chain != expected || runs[b.run].state != next(next(start)) {
                Some(Exclusion::OutOfOrder)
            } else if step_time_s < config.min_step_s {
                Some(Exclusion::TooShort)
            } else {
                None
            };
            let (step_length_m, step_width_m) = separation(&runs[b.run], b.foot, samples);
            // In order, the step's one single support is the run after its start.
            let yaw_rate_deg_s = (chain == expected)
                .then(|| yaw_rate(&runs[a.run + 1], samples, config))
                .flatten()
                .map(f64::to_degrees);
            Step {
                foot: b.foot,
                start_s: a.time_s,
                end_s: b.time_s,
                step_time_s,
                step_length_m,
                step_width_m,
                yaw_rate_deg_s,
                heading_change_deg: yaw_rate_deg_s.map(|w| w * step_time_s),
                exclusion,
                start_event: k,
                start_run: a.run,
                end_run: b.run,
            }
        })
        .collect()
}

/// The phase after `s` in the chain LDS → LS/RW → RDS → RS/LW → LDS.
pub fn next(s: GaitState) -> GaitState {
    GaitState::ALL[(s.index() + 1) % 4]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::phases::runs;
    use crate::phases::tests::samples;

    #[test]
    fn steps_run_between_double_support_entries_and_are_checked() {
        // 0.1 s frames: LDS entry unseen (open), RDS at 0.3, LDS at 0.7, RDS at 1.0 via a
        // wrong single support, LDS at 1.3.
        let codes = [1, 2, 2, 3, 3, 4, 4, 1, 2, 4, 3, 4, 4, 1];
        let s = samples(&codes);
        let c = Config::default();
        let r = runs(&s, &c).unwrap();
        let e = events(&r);
        let times: Vec<f64> = e.iter().map(|e| (e.time_s * 10.0).round()).collect();
        assert_eq!(times, vec![3.0, 7.0, 10.0, 13.0]);
        assert_eq!(e[0].foot, Foot::Right);
        let st = steps(&r, &e, &s, &c);
        assert_eq!(st.len(), 3);
        assert_eq!(st[0].foot, Foot::Left);
        assert!((st[0].step_time_s - 0.4).abs() < 1e-9);
        assert_eq!(st[0].exclusion, None);
        assert_eq!(
            st[1].exclusion,
            Some(Exclusion::OutOfOrder),
            "LDS → RS/LW → RDS"
        );
        assert_eq!(st[2].exclusion, None);
    }

    #[test]
    fn long_steps_are_stops_and_short_ones_implausible() {
        let mut codes = vec![4, 1, 2];
        codes.extend(vec![2; 25]);
        codes.extend([3, 4, 1]);
        let s = samples(&codes);
        let c = Config {
            min_step_s: 0.25,
            ..Config::default()
        };
        let r = runs(&s, &c).unwrap();
        let st = steps(&r, &events(&r), &s, &c);
        assert_eq!(st[0].exclusion, Some(Exclusion::Stop), "2.7 s step");
        assert_eq!(st[1].exclusion, Some(Exclusion::TooShort), "0.2 s step");
    }

    #[test]
    fn step_length_and_width_come_from_the_landing_double_support() {
        let mut s = samples(&[4, 1, 1, 2]);
        // Left foot lands in front (smaller y): 0.20 m then 0.24 m ahead, 0.15 m apart.
        s[1].legs = [-0.075, 0.70, 0.075, 0.50];
        s[2].legs = [-0.075, 0.74, 0.075, 0.50];
        s[3].legs = [-0.075, 0.90, 0.075, 0.40];
        let c = Config::default();
        let r = runs(&s, &c).unwrap();
        let e = events(&r);
        let (len, width) = separation(&r[e[0].run], Foot::Left, &s);
        assert!((len.unwrap() - 0.22).abs() < 1e-12);
        assert!((width.unwrap() - 0.15).abs() < 1e-12);
        s[1].legs[0] = f64::NAN;
        let (len, _) = separation(&r[e[0].run], Foot::Left, &s);
        assert!(
            (len.unwrap() - 0.24).abs() < 1e-12,
            "untrusted frames skipped"
        );
    }
}
