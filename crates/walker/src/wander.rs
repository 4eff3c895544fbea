//! Slow random variation within a walk: a bounded Ornstein-Uhlenbeck process.

use rand::Rng;
use rand_distr::StandardNormal;

/// The process never strays beyond this many standard deviations, so every quantity it drives
/// has a hard bound (which keeps the legs inside the box by construction).
pub(crate) const LIMIT: f64 = 2.5;

/// A unit-variance Ornstein-Uhlenbeck process `z` with time constant `tau_s`, scaled by `spread`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Wander {
    spread: f64,
    tau_s: f64,
    z: f64,
}

impl Wander {
    /// Starts from a draw of the stationary distribution.
    pub fn new(spread: f64, tau_s: f64, rng: &mut impl Rng) -> Wander {
        let z: f64 = rng.sample(StandardNormal);
        Wander {
            spread,
            tau_s,
            z: z.clamp(-LIMIT, LIMIT),
        }
    }

    /// Advances by `dt` seconds (exact discretisation, any `dt ≥ 0`).
    pub fn advance(&mut self, dt: f64, rng: &mut impl Rng) {
        let keep = (-dt / self.tau_s).exp();
        let kick: f64 = rng.sample(StandardNormal);
        self.z = (keep * self.z + (1.0 - keep * keep).sqrt() * kick).clamp(-LIMIT, LIMIT);
    }

    /// `1 + spread·z`: a multiplier around 1.
    pub fn factor(&self) -> f64 {
        1.0 + self.spread * self.z
    }

    /// `spread·z`: an offset around 0.
    pub fn offset(&self) -> f64 {
        self.spread * self.z
    }

    /// The largest [`Wander::factor`] can ever be.
    pub fn max_factor(&self) -> f64 {
        1.0 + self.spread * LIMIT
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    #[test]
    fn stationary_spread_and_bounds() {
        let mut rng = StdRng::seed_from_u64(1);
        let mut w = Wander::new(0.1, 2.0, &mut rng);
        let (mut sum, mut sum2, n) = (0.0, 0.0, 200_000);
        for _ in 0..n {
            w.advance(0.1, &mut rng);
            let f = w.factor();
            assert!(f <= w.max_factor() && f >= 1.0 - 0.1 * LIMIT);
            sum += w.offset();
            sum2 += w.offset() * w.offset();
        }
        let mean = sum / n as f64;
        let sd = (sum2 / n as f64 - mean * mean).sqrt();
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((sd - 0.1).abs() < 0.01, "sd {sd}");
    }
}
