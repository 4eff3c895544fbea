//! The gait graph's own clock: it runs at the frame period it was trained at, whatever the
//! sensor's scan period.
//!
//! The gait network learnt phases from sequences of leg centres 25 ms apart (the LTGAD
//! database's 40 Hz). Fed one step per scan of a URG-04LX (100 ms) it sees a walk four times
//! too fast and its phases fall to chance; fed a UBG-04LX-F01's 28 ms scans it sees the walk
//! 12 % fast. [`GaitClock`] turns the frames of any source into the graph's steps: one step per
//! model period, the centres linearly interpolated between the two frames around each step's
//! time. The number of steps due by a frame is rounded (`round((t − t₀) / P) + 1`), so a sensor
//! at the model's own period with a millisecond of jitter still gets exactly one step per scan,
//! and at the model's period the steps are the frames themselves (no interpolation).
//!
//! The live [`crate::Pipeline`] and the batch [`crate::Models::gait_logits`] both use it, so
//! a recording tracked in batch and the same scans run live get the same phases.

/// The gait graph's frame period when the model spec does not state one, ms: the rate of the
/// LTGAD database the shipped models were trained on.
pub const DEFAULT_GAIT_PERIOD_MS: f64 = 25.0;

/// The smallest and largest gait period a model spec may state, ms.
pub const GAIT_PERIOD_RANGE_MS: std::ops::RangeInclusive<f64> = 1.0..=1000.0;

/// Turns frames at any times into gait-graph steps at the graph's period (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GaitClock {
    period_ms: f64,
    /// Time of the first frame since the last reset, ms.
    anchor_ms: Option<f64>,
    /// Steps taken since the anchor.
    steps: u64,
    /// The previous frame's time and centres.
    last: Option<(f64, [f32; 4])>,
}

impl GaitClock {
    /// A clock for a graph trained at `period_ms` (must be in [`GAIT_PERIOD_RANGE_MS`]).
    pub fn new(period_ms: f64) -> GaitClock {
        debug_assert!(GAIT_PERIOD_RANGE_MS.contains(&period_ms));
        GaitClock {
            period_ms,
            anchor_ms: None,
            steps: 0,
            last: None,
        }
    }

    /// Forgets every frame: the next frame is a segment's first and gets one step.
    pub fn reset(&mut self) {
        self.anchor_ms = None;
        self.steps = 0;
        self.last = None;
    }

    /// The gait-graph inputs due by a frame taken at `time_ms` with leg centres `centres`
    /// (`x_r, y_r, x_l, y_l`), appended to `out` in order; none when the frame comes before the
    /// next step is due (a source faster than the graph). A frame earlier than the previous one
    /// (a sensor whose clock restarted) starts the clock again at that frame.
    pub fn advance(&mut self, time_ms: f64, centres: [f32; 4], out: &mut Vec<[f32; 4]>) {
        let (anchor, (t_prev, c_prev)) = match (self.anchor_ms, self.last) {
            (Some(a), Some(last)) if time_ms >= last.0 => (a, last),
            _ => {
                self.anchor_ms = Some(time_ms);
                self.steps = 1;
                self.last = Some((time_ms, centres));
                out.push(centres);
                return;
            }
        };
        let due = ((time_ms - anchor) / self.period_ms).round() as u64 + 1;
        let span = time_ms - t_prev;
        for k in self.steps..due {
            let at = anchor + k as f64 * self.period_ms;
            let w = if span > 0.0 {
                ((at - t_prev) / span).clamp(0.0, 1.0) as f32
            } else {
                1.0
            };
            out.push(if w >= 1.0 {
                centres
            } else {
                std::array::from_fn(|i| c_prev[i] + w * (centres[i] - c_prev[i]))
            });
        }
        self.steps = self.steps.max(due);
        self.last = Some((time_ms, centres));
    }
}

/// The graph's steps for a whole sequence of centres, frame `k` taken at `k · period_ms`
/// rounded to the millisecond (the resolution of a sensor's time stamps): the inputs of every
/// step in order, and for each frame the index of the last step due by its time (the step whose
/// output the frame gets; the first frame always takes step 0).
pub fn schedule(
    centres: &[[f32; 4]],
    period_ms: f64,
    graph_period_ms: f64,
) -> (Vec<[f32; 4]>, Vec<usize>) {
    let mut clock = GaitClock::new(graph_period_ms);
    let mut steps = Vec::with_capacity(centres.len());
    let mut last = Vec::with_capacity(centres.len());
    for (k, c) in centres.iter().enumerate() {
        clock.advance((k as f64 * period_ms).round(), *c, &mut steps);
        last.push(steps.len() - 1);
    }
    (steps, last)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steps(clock: &mut GaitClock, frames: &[(f64, f32)]) -> Vec<Vec<f32>> {
        frames
            .iter()
            .map(|&(t, x)| {
                let mut out = Vec::new();
                clock.advance(t, [x, 0.0, 0.0, 0.0], &mut out);
                out.iter().map(|c| c[0]).collect()
            })
            .collect()
    }

    #[test]
    fn at_the_models_period_every_frame_is_one_step_of_its_own_centres() {
        let mut clock = GaitClock::new(25.0);
        let frames: Vec<(f64, f32)> = (0..40).map(|k| (f64::from(k) * 25.0, k as f32)).collect();
        let got = steps(&mut clock, &frames);
        let want: Vec<Vec<f32>> = frames.iter().map(|&(_, x)| vec![x]).collect();
        assert_eq!(got, want);
    }

    #[test]
    fn a_millisecond_of_jitter_still_gives_one_step_per_scan_near_its_centres() {
        let mut clock = GaitClock::new(25.0);
        let frames = [
            (0.0, 1.0),
            (25.0, 2.0),
            (49.0, 3.0),
            (76.0, 4.0),
            (100.0, 5.0),
        ];
        let got = steps(&mut clock, &frames);
        assert!(got.iter().all(|s| s.len() == 1), "{got:?}");
        for (s, &(_, x)) in got.iter().zip(&frames) {
            assert!((s[0] - x).abs() < 0.05, "{got:?}");
        }
        assert!(
            got[3][0] < 4.0,
            "the step at 75 ms lies before the scan at 76 ms"
        );
    }

    #[test]
    fn a_100_ms_sensor_gets_four_interpolated_steps_per_scan() {
        let mut clock = GaitClock::new(25.0);
        let got = steps(&mut clock, &[(1000.0, 0.0), (1100.0, 4.0), (1200.0, 0.0)]);
        assert_eq!(got[0], vec![0.0]);
        assert_eq!(got[1], vec![1.0, 2.0, 3.0, 4.0]);
        assert_eq!(got[2], vec![3.0, 2.0, 1.0, 0.0]);
    }

    #[test]
    fn a_28_ms_sensor_gets_25_steps_per_28_scans() {
        let mut clock = GaitClock::new(25.0);
        let mut total = 0;
        for k in 0..=28 {
            let mut out = Vec::new();
            clock.advance(f64::from(k) * 28.0, [0.0; 4], &mut out);
            assert!(out.len() <= 2, "scan {k}: {} steps", out.len());
            total += out.len();
        }
        // 28 scans span 784 ms: the steps at 0, 25, ..., 775 ms.
        assert_eq!(total, 32);
        assert_eq!(clock.steps, 32);
    }

    #[test]
    fn a_schedule_maps_each_frame_to_its_last_step() {
        let centres: Vec<[f32; 4]> = (0..4).map(|k| [k as f32; 4]).collect();
        let (steps, last) = schedule(&centres, 100.0, 25.0);
        assert_eq!(steps.len(), 13);
        assert_eq!(last, vec![0, 4, 8, 12]);
        assert_eq!(steps[2][0], 0.5);
        let (steps, last) = schedule(&centres, 25.0, 25.0);
        assert_eq!((steps, last), (centres.clone(), vec![0, 1, 2, 3]));
    }

    #[test]
    fn a_faster_source_skips_steps_and_a_clock_that_restarts_begins_again() {
        let mut clock = GaitClock::new(25.0);
        let got = steps(
            &mut clock,
            &[(0.0, 0.0), (10.0, 1.0), (20.0, 2.0), (30.0, 3.0)],
        );
        assert_eq!(got, vec![vec![0.0], vec![], vec![2.0], vec![]]);
        let got = steps(&mut clock, &[(5.0, 9.0), (30.0, 8.0)]);
        assert_eq!(got, vec![vec![9.0], vec![8.0]]);
        clock.reset();
        assert_eq!(steps(&mut clock, &[(500.0, 7.0)]), vec![vec![7.0]]);
    }
}
