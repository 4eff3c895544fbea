//! The walking direction: the legs rotate about the gait centre by an angle that approaches a
//! random target smoothly and picks a new one every few seconds (thesis §3.3).
//!
//! Occlusion mode keeps the angle where the legs line up with the laser once per step: with
//! lateral separation `L` and the legs' relative position along the stride `Δv` (which swings
//! through `±E`, `E` the summed excursion), the lateral offset between the shins seen from the
//! laser is `L·cos δ − Δv·sin δ`. It passes through zero during each step when `tan δ ≥ L/E`;
//! the target is `atan(L/(q·E))` with `q` just below 1, so the crossing happens near the end of a
//! step, where the legs are slow and one stays hidden behind the other for several frames.

use crate::options::HeadingOptions;
use rand::Rng;

/// The largest heading occlusion mode will use, radians (75°).
const MAX_OCCLUSION_HEADING: f64 = 75.0 * std::f64::consts::PI / 180.0;

/// Heading state.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Heading {
    options: HeadingOptions,
    angle: f64,
    target: f64,
    until_s: f64,
    /// Occlusion mode: the side and the fraction `q` of the excursion at which legs line up.
    sign: f64,
    q: f64,
}

impl Heading {
    /// Starts on a first target. `separation` and `excursion` are the gait's current lateral
    /// separation and summed excursion (metres), used by occlusion mode.
    pub fn new(
        options: &HeadingOptions,
        separation: f64,
        excursion: f64,
        rng: &mut impl Rng,
    ) -> Heading {
        let mut h = Heading {
            options: options.clone(),
            angle: 0.0,
            target: 0.0,
            until_s: 0.0,
            sign: if rng.random_bool(0.5) { 1.0 } else { -1.0 },
            q: 0.9,
        };
        h.retarget(separation, excursion, rng);
        h.angle = h.target;
        h
    }

    /// The current angle, radians, counter-clockwise seen from above.
    pub fn angle(&self) -> f64 {
        self.angle
    }

    fn occlusion_target(&self, separation: f64, excursion: f64) -> f64 {
        let angle = separation.atan2(self.q * excursion.max(1e-6));
        self.sign * angle.min(MAX_OCCLUSION_HEADING)
    }

    fn retarget(&mut self, separation: f64, excursion: f64, rng: &mut impl Rng) {
        self.until_s = self.options.retarget_s.draw(rng);
        if self.options.occlusions {
            // Stay on one side most of the time: crossing zero spends frames without occlusions.
            if rng.random_bool(0.25) {
                self.sign = -self.sign;
            }
            self.q = rng.random_range(0.8..=0.97);
            self.target = self.occlusion_target(separation, excursion);
        } else {
            let max = self.options.max_target_deg.to_radians();
            self.target = if max > 0.0 {
                rng.random_range(-max..=max)
            } else {
                0.0
            };
        }
    }

    /// Advances by `dt` seconds.
    pub fn advance(&mut self, dt: f64, separation: f64, excursion: f64, rng: &mut impl Rng) {
        self.until_s -= dt;
        if self.until_s <= 0.0 {
            self.retarget(separation, excursion, rng);
        } else if self.options.occlusions {
            // Follow the gait's slow changes so the legs keep lining up.
            self.target = self.occlusion_target(separation, excursion);
        }
        let approach = if self.options.approach_s > 0.0 {
            1.0 - (-dt / self.options.approach_s).exp()
        } else {
            1.0
        };
        self.angle += (self.target - self.angle) * approach;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    #[test]
    fn targets_stay_in_range_and_the_angle_moves_smoothly() {
        let mut rng = StdRng::seed_from_u64(9);
        let options = HeadingOptions::default();
        let mut h = Heading::new(&options, 0.2, 0.2, &mut rng);
        let max = 45f64.to_radians();
        let (mut prev, mut targets) = (h.angle(), std::collections::BTreeSet::new());
        for _ in 0..20_000 {
            h.advance(0.025, 0.2, 0.2, &mut rng);
            assert!(h.angle().abs() <= max + 1e-12);
            // At most 3 % of the remaining gap per 25 ms frame with a 0.8 s time constant.
            assert!((h.angle() - prev).abs() <= 0.031 * 2.0 * max);
            prev = h.angle();
            targets.insert((h.target * 1e9) as i64);
        }
        // 500 s with a new target every 1.25-5 s.
        assert!((100..=400).contains(&targets.len()), "{}", targets.len());
    }

    #[test]
    fn occlusion_mode_lines_the_legs_up() {
        let mut rng = StdRng::seed_from_u64(2);
        let options = HeadingOptions {
            occlusions: true,
            ..HeadingOptions::default()
        };
        let mut h = Heading::new(&options, 0.2, 0.2, &mut rng);
        for _ in 0..2000 {
            h.advance(0.025, 0.2, 0.2, &mut rng);
            let t = h.target.abs().tan();
            // tan δ = L/(qE) with q in [0.8, 0.97] and L = E.
            assert!((1.0 / 0.97 - 1e-9..=1.0 / 0.8 + 1e-9).contains(&t), "{t}");
        }
    }
}
