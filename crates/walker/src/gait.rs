//! Leg trajectories and gait states.
//!
//! Which way is forward: the walker rolls ahead of the user and the laser on it faces the user, so
//! `y` points from the laser backwards along the user's path. Walking means following the walker:
//! a foot in stance stands on the floor while the walker rolls on, so in the walker frame it drifts
//! away from the laser (`y` grows) at the walker's speed; a swinging foot is carried forward past
//! the other, towards the laser (`y` shrinks). The real LTGAD annotations agree: during LS/RW the
//! right centre's `y` decreases and the left's increases, during RS/LW the opposite.
//!
//! The phase `φ` of the right leg (cycles, `φ = 0` in the middle of left double support: the right
//! leg about to lift off behind, the left just landed in front) defines the state: each double support lasts `stance − 0.5` of the
//! cycle, centred on `φ = 0` (LDS) and `φ = forward` (RDS), the rest of each half-cycle is single
//! support. With the default 60 % stance that is 10 % LDS, 40 % LS/RW, 10 % RDS, 40 % RS/LW.
//!
//! The legs move as feet do ([`leg_profiles`]): a leg in stance (from its heel strike to its
//! toe-off, `stance` of the cycle) drifts back at a constant speed; a leg in swing is carried
//! forward along a half cosine. In double support both legs stand and drift back together; so
//! the longer the stance share, the longer both legs move alike, and the points show it.
//!
//! An asymmetric gait stretches one half-cycle: the right leg's forward half lasts `(1 + a)/2`.

use crate::options::GaitOptions;
use crate::wander::Wander;
use geom::GaitState;
use rand::Rng;
use std::f64::consts::{PI, TAU};

/// The gait state at right-leg phase `phase` (cycles; any real number, taken modulo 1).
///
/// `stance_fraction` in `(0.5, 1)` is each leg's stance share; `asymmetry` stretches the right
/// leg's forward half-cycle to `(1 + asymmetry)/2`.
pub fn gait_state(phase: f64, stance_fraction: f64, asymmetry: f64) -> GaitState {
    let half_ds = (stance_fraction - 0.5) / 2.0;
    let forward = (1.0 + asymmetry) / 2.0;
    let p = phase.rem_euclid(1.0);
    if p < half_ds || p >= 1.0 - half_ds {
        // Right leg about to lift off behind, left leg just landed in front.
        GaitState::Lds
    } else if p < forward - half_ds {
        GaitState::LsRw
    } else if p < forward + half_ds {
        // Right leg just landed in front, left about to lift off.
        GaitState::Rds
    } else {
        GaitState::RsLw
    }
}

/// Each leg's (right, left) position along its stride at `phase`, in `[−1, 1]`: +1 furthest back
/// (largest `y`, at toe-off), −1 furthest forward (at heel strike).
///
/// A leg in stance moves linearly from −1 to +1 (a foot planted on the floor, seen from a walker
/// rolling on at a constant speed); a leg in swing returns from +1 to −1 along a half cosine. The
/// right leg swings during LS/RW, the left during RS/LW ([`gait_state`] with the same
/// `stance_fraction` and `asymmetry`), so double support lasts what the stance share says.
///
/// With `support_swing_speed` `r > 0` ([`crate::GaitOptions::support_swing_speed`]) each swing
/// is longer than its labelled single support by the part of the half cosine slower than `r`
/// times its peak, half of it on each side: the labels change where the swing reaches `r` of its
/// peak speed.
pub fn leg_profiles(
    phase: f64,
    stance_fraction: f64,
    asymmetry: f64,
    support_swing_speed: f64,
) -> [f64; 2] {
    let half_ds = (stance_fraction - 0.5) / 2.0;
    let forward = (1.0 + asymmetry) / 2.0;
    let p = phase.rem_euclid(1.0);
    // (toe-off, heel strike) of each leg's labelled swing, cycles.
    let (right, left) = (
        (half_ds, forward - half_ds),
        (forward + half_ds, 1.0 - half_ds),
    );
    // A half-cosine swing of length K is slower than r x its peak for asin(r)/pi x K at each end.
    let end = support_swing_speed.asin() / PI;
    let widen = |(lift, land): (f64, f64)| {
        let extra = end * (land - lift) / (1.0 - 2.0 * end);
        profile(p, lift - extra, land + extra)
    };
    [widen(right), widen(left)]
}

/// One leg's profile at `p` for a swing from `lift` (toe-off) to `land` (heel strike), cycles,
/// `0 < land − lift < 1`; the swing may start before 0 or end after 1. Stance covers the rest
/// of the cycle.
fn profile(p: f64, lift: f64, land: f64) -> f64 {
    let swing = land - lift;
    let into = (p - lift).rem_euclid(1.0);
    if into < swing {
        (PI * into / swing).cos()
    } else {
        -1.0 + 2.0 * (into - swing) / (1.0 - swing)
    }
}

/// One simulated subject's fixed gait traits, drawn once per walk.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Subject {
    pub stance: f64,
    pub support_swing_speed: f64,
    pub asymmetry: f64,
    pub excursion_asymmetry: f64,
    pub cadence_spm: f64,
    pub amplitude: f64,
    pub separation: f64,
    pub stagger: f64,
    pub distance: f64,
    pub offset: f64,
    pub sway_amplitude: f64,
    pub sway_period_s: f64,
}

/// The gait's state over time: phase and the slow wander of cadence, step length, leg separation
/// and the user's distance.
#[derive(Debug, Clone)]
pub(crate) struct Gait {
    pub subject: Subject,
    /// Right-leg phase, cycles (unbounded; taken modulo 1 where needed).
    phase: f64,
    cadence: Wander,
    amplitude: Wander,
    separation: Wander,
    distance: Wander,
    sway_phase: f64,
}

/// Relative spread of the leg separation's wander.
const SEPARATION_VARIATION: f64 = 0.05;
/// Spread of the user's distance wander, metres (the user lags behind and catches up).
const DISTANCE_WANDER_M: f64 = 0.04;

/// Where the legs are in one frame, body frame rotated into the walker frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Placement {
    /// Gait centre after keeping the legs inside the allowed region.
    pub centre: [f64; 2],
    /// True shin centres, right then left, walker frame.
    pub legs: [[f64; 2]; 2],
}

impl Gait {
    pub fn new(o: &GaitOptions, rng: &mut impl Rng) -> Gait {
        let subject = Subject {
            stance: o.stance_fraction,
            support_swing_speed: o.support_swing_speed,
            asymmetry: o.asymmetry.draw(rng),
            excursion_asymmetry: o.excursion_asymmetry.draw(rng),
            cadence_spm: o.cadence_spm.draw(rng),
            amplitude: o.step_amplitude.draw(rng),
            separation: o.leg_separation.draw(rng),
            stagger: o.stagger.draw(rng),
            distance: o.user_distance.draw(rng),
            offset: o.user_offset.draw(rng),
            sway_amplitude: o.sway_amplitude.draw(rng),
            sway_period_s: o.sway_period_s.draw(rng),
        };
        Gait {
            subject,
            phase: rng.random::<f64>(),
            cadence: Wander::new(o.cadence_variation, 6.0, rng),
            amplitude: Wander::new(o.step_variation, 5.0, rng),
            separation: Wander::new(SEPARATION_VARIATION, 8.0, rng),
            distance: Wander::new(DISTANCE_WANDER_M, 4.0, rng),
            sway_phase: rng.random_range(0.0..TAU),
        }
    }

    /// Largest distance of a shin centre from the gait centre over the walk.
    pub fn max_extent(&self) -> f64 {
        let s = &self.subject;
        let amp = s.amplitude * self.amplitude.max_factor() * (1.0 + s.excursion_asymmetry.abs());
        let half_sep = s.separation * self.separation.max_factor() / 2.0;
        half_sep.hypot(amp + s.stagger.abs() / 2.0)
    }

    /// Advances by `dt` seconds.
    pub fn advance(&mut self, dt: f64, rng: &mut impl Rng) {
        self.cadence.advance(dt, rng);
        self.amplitude.advance(dt, rng);
        self.separation.advance(dt, rng);
        self.distance.advance(dt, rng);
        // Two steps per stride.
        self.phase += self.cadence_spm() / 120.0 * dt;
        // The thesis's slightly irregular phase increase of the lateral drift.
        let jitter = 1.0 + 0.5 * rng.random_range(-1.0..=1.0);
        self.sway_phase += TAU * dt / self.subject.sway_period_s * jitter;
    }

    /// Current cadence, steps per minute.
    pub fn cadence_spm(&self) -> f64 {
        self.subject.cadence_spm * self.cadence.factor()
    }

    /// Right-leg phase modulo 1.
    pub fn phase(&self) -> f64 {
        self.phase.rem_euclid(1.0)
    }

    /// The current gait state.
    pub fn state(&self) -> GaitState {
        gait_state(self.phase, self.subject.stance, self.subject.asymmetry)
    }

    /// How far each leg (right, left) is through its swing (LS/RW for the right, RS/LW for the
    /// left), in `[0, 1)`; `None` for a leg in stance.
    pub fn swing_progress(&self) -> [Option<f64>; 2] {
        let s = &self.subject;
        let half_ds = (s.stance - 0.5) / 2.0;
        let forward = (1.0 + s.asymmetry) / 2.0;
        let p = self.phase();
        let within = |a: f64, b: f64| (a..b).contains(&p).then(|| (p - a) / (b - a));
        [
            within(half_ds, forward - half_ds),
            within(forward + half_ds, 1.0 - half_ds),
        ]
    }

    /// Current lateral separation and summed excursion of both legs, metres.
    pub fn separation_and_excursion(&self) -> (f64, f64) {
        let s = &self.subject;
        (
            s.separation * self.separation.factor(),
            2.0 * s.amplitude * self.amplitude.factor(),
        )
    }

    /// Shin centres in the body frame: `u` lateral (towards the left), `v` backwards.
    fn body_legs(&self) -> [[f64; 2]; 2] {
        let s = &self.subject;
        let (sep, excursion) = self.separation_and_excursion();
        let [pr, pl] = leg_profiles(self.phase, s.stance, s.asymmetry, s.support_swing_speed);
        let right = excursion / 2.0 * (1.0 + s.excursion_asymmetry);
        let left = excursion / 2.0 * (1.0 - s.excursion_asymmetry);
        [
            [-sep / 2.0, s.stagger / 2.0 + right * pr],
            [sep / 2.0, -s.stagger / 2.0 + left * pl],
        ]
    }

    /// Places the legs for walking direction `heading` (radians, counter-clockwise from the
    /// walker's axis), shifting the gait centre just enough to keep both shin centres inside
    /// `region` (`[x_min, x_max, y_min, y_max]`).
    pub fn place(&self, heading: f64, region: [f64; 4]) -> Placement {
        let s = &self.subject;
        let (sin, cos) = heading.sin_cos();
        let rel = self
            .body_legs()
            .map(|[u, v]| [u * cos - v * sin, u * sin + v * cos]);
        let want = [
            s.offset + s.sway_amplitude * self.sway_phase.sin(),
            s.distance + self.distance.offset(),
        ];
        let mut centre = [0.0; 2];
        for axis in 0..2 {
            let lo = region[2 * axis] - rel[0][axis].min(rel[1][axis]);
            let hi = region[2 * axis + 1] - rel[0][axis].max(rel[1][axis]);
            centre[axis] = want[axis].min(hi).max(lo);
        }
        let legs = rel.map(|r| [centre[0] + r[0], centre[1] + r[1]]);
        Placement { centre, legs }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    #[test]
    fn states_follow_the_thesis_split_in_cycle_order() {
        let n = 100_000;
        let mut counts = [0usize; 4];
        let mut order = Vec::new();
        for i in 0..n {
            let s = gait_state(i as f64 / n as f64, 0.6, 0.0);
            counts[s.index()] += 1;
            if order.last() != Some(&s) {
                order.push(s);
            }
        }
        let shares = counts.map(|c| c as f64 / n as f64);
        for (got, want) in shares.iter().zip([0.1, 0.4, 0.1, 0.4]) {
            assert!((got - want).abs() < 1e-3, "{shares:?}");
        }
        use GaitState::*;
        assert_eq!(order, vec![Lds, LsRw, Rds, RsLw, Lds]);
    }

    #[test]
    fn swinging_legs_move_towards_the_laser_and_standing_legs_drift_back_together() {
        for (stance, a) in [(0.6, 0.0), (0.7, 0.1), (0.75, -0.1), (0.55, 0.0)] {
            let n = 10_000;
            let mut stance_speeds = Vec::new();
            for i in 0..n {
                let (p0, p1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
                let (a0, a1) = (
                    leg_profiles(p0, stance, a, 0.0),
                    leg_profiles(p1, stance, a, 0.0),
                );
                let dy = [a1[0] - a0[0], a1[1] - a0[1]];
                let state = gait_state(p0, stance, a);
                if gait_state(p1, stance, a) != state {
                    continue; // a lift-off or a landing between the two samples
                }
                // The right leg swings in LS/RW, the left in RS/LW; the other leg stands.
                let swinging = [state == GaitState::LsRw, state == GaitState::RsLw];
                for leg in 0..2 {
                    if swinging[leg] {
                        assert!(dy[leg] < 0.0, "stance {stance} phase {p0} leg {leg}");
                    } else {
                        assert!(dy[leg] > 0.0, "stance {stance} phase {p0} leg {leg}");
                        stance_speeds.push(dy[leg] * n as f64);
                    }
                }
            }
            // Standing feet move at one speed: 2 (the profile's range) over the stance time.
            let lo = stance_speeds.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = stance_speeds.iter().cloned().fold(0.0, f64::max);
            if a == 0.0 {
                assert!(hi / lo < 1.0 + 1e-6, "stance speeds {lo} to {hi}");
            }
            // Toe-off furthest back, heel strike furthest forward, for both legs.
            let (hd, fw) = ((stance - 0.5) / 2.0, (1.0 + a) / 2.0);
            assert!((leg_profiles(hd, stance, a, 0.0)[0] - 1.0).abs() < 1e-12);
            assert!((leg_profiles(fw - hd, stance, a, 0.0)[0] + 1.0).abs() < 1e-12);
            assert!((leg_profiles(fw + hd, stance, a, 0.0)[1] - 1.0).abs() < 1e-12);
            assert!((leg_profiles(1.0 - hd, stance, a, 0.0)[1] + 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn double_support_from_the_true_motion_matches_the_stance_share() {
        // Both legs drifting back = both feet on the floor.
        for stance in [0.575, 0.6, 0.65, 0.7, 0.725] {
            let n = 100_000;
            let mut both = 0;
            for i in 0..n {
                let (p0, p1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
                let (a0, a1) = (
                    leg_profiles(p0, stance, 0.0, 0.0),
                    leg_profiles(p1, stance, 0.0, 0.0),
                );
                if a1[0] > a0[0] && a1[1] > a0[1] {
                    both += 1;
                }
            }
            let ds = both as f64 / n as f64;
            assert!(
                (ds - (2.0 * stance - 1.0)).abs() < 1e-3,
                "stance {stance}: {ds}"
            );
        }
    }

    #[test]
    fn a_support_swing_speed_puts_the_slow_ends_of_each_swing_in_the_labelled_double_support() {
        let r = 1.0 / 3.0;
        let n = 100_000;
        for (stance, a) in [
            (0.575, 0.0),
            (0.6, 0.05),
            (0.65, 0.0),
            (0.7, -0.05),
            (0.725, 0.0),
        ] {
            let speeds: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let (p0, p1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
                    let (a0, a1) = (
                        leg_profiles(p0, stance, a, r),
                        leg_profiles(p1, stance, a, r),
                    );
                    [a1[0] - a0[0], a1[1] - a0[1]]
                })
                .collect();
            let peak = [0, 1].map(|leg| speeds.iter().map(|s| -s[leg]).fold(0.0, f64::max));
            let mut agree = 0;
            let mut slow = 0;
            for (i, s) in speeds.iter().enumerate() {
                // Support: no leg moving forward faster than r of its swing's peak speed.
                let support = (0..2).all(|leg| -s[leg] < r * peak[leg]);
                let state = gait_state(i as f64 / n as f64, stance, a);
                agree += usize::from(support == matches!(state, GaitState::Lds | GaitState::Rds));
                slow += usize::from(support && (s[0] < 0.0 || s[1] < 0.0));
            }
            // The labels are the ones of r = 0, and the motion agrees with them frame by frame.
            assert!(agree as f64 / n as f64 > 0.9995, "stance {stance}: {agree}");
            // Some of each double support holds a swing's slow end (a leg moving forward).
            let ds = 2.0 * stance - 1.0;
            assert!(slow as f64 / n as f64 > 0.2 * ds, "stance {stance}: {slow}");
            // The points differ from those of r = 0: the swing is longer and slower.
            let plain = leg_profiles(0.5 * (stance - 0.5) / 2.0, stance, a, 0.0);
            let wide = leg_profiles(0.5 * (stance - 0.5) / 2.0, stance, a, r);
            let moved = (plain[0] - wide[0]).abs().max((plain[1] - wide[1]).abs());
            assert!(moved > 0.05, "{plain:?} {wide:?}");
        }
    }

    #[test]
    fn asymmetry_moves_time_between_the_swings() {
        let n = 100_000;
        let mut counts = [0usize; 4];
        for i in 0..n {
            counts[gait_state(i as f64 / n as f64, 0.65, 0.1).index()] += 1;
        }
        let shares = counts.map(|c| c as f64 / n as f64);
        for (got, want) in shares.iter().zip([0.15, 0.4, 0.15, 0.3]) {
            assert!((got - want).abs() < 1e-3, "{shares:?}");
        }
    }

    #[test]
    fn swing_progress_runs_through_each_legs_swing_phase() {
        let mut rng = StdRng::seed_from_u64(4);
        let mut gait = Gait::new(&GaitOptions::default(), &mut rng);
        let mut last = [None::<f64>; 2];
        for _ in 0..2000 {
            gait.advance(0.01, &mut rng);
            let swing = gait.swing_progress();
            let state = gait.state();
            assert_eq!(swing[0].is_some(), state == GaitState::LsRw, "{state:?}");
            assert_eq!(swing[1].is_some(), state == GaitState::RsLw, "{state:?}");
            for (s, l) in swing.iter().zip(&last) {
                if let (Some(s), Some(l)) = (s, l) {
                    assert!((0.0..1.0).contains(s) && s > l, "{s} after {l}");
                }
            }
            last = swing;
        }
    }

    #[test]
    fn placement_keeps_legs_in_the_region_and_right_leg_right() {
        let mut rng = StdRng::seed_from_u64(3);
        let mut gait = Gait::new(&GaitOptions::default(), &mut rng);
        let region = [-0.3, 0.3, 0.35, 0.6];
        let mut mean_x = [0.0; 2];
        for _ in 0..5000 {
            gait.advance(0.028, &mut rng);
            let p = gait.place(0.3, region);
            for (leg, m) in p.legs.iter().zip(mean_x.iter_mut()) {
                assert!(leg[0] >= region[0] - 1e-12 && leg[0] <= region[1] + 1e-12);
                assert!(leg[1] >= region[2] - 1e-12 && leg[1] <= region[3] + 1e-12);
                *m += leg[0];
            }
        }
        assert!(mean_x[0] < 0.0 && mean_x[1] > 0.0, "{mean_x:?}");
    }
}
