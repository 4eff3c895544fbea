//! Per-walk parameter intervals.

use crate::error::{check_in, WalkerError};
use rand::Rng;

/// A closed interval from which one value is drawn uniformly per walk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Span {
    /// Smallest value.
    pub lo: f64,
    /// Largest value.
    pub hi: f64,
}

impl Span {
    /// The interval `[lo, hi]`.
    pub const fn new(lo: f64, hi: f64) -> Span {
        Span { lo, hi }
    }

    /// A single value.
    pub const fn fixed(value: f64) -> Span {
        Span {
            lo: value,
            hi: value,
        }
    }

    /// One uniform draw.
    pub(crate) fn draw(&self, rng: &mut impl Rng) -> f64 {
        if self.hi > self.lo {
            rng.random_range(self.lo..=self.hi)
        } else {
            self.lo
        }
    }

    /// Checks `lo ≤ hi` and that both lie in `[min, max]`.
    pub(crate) fn check(&self, name: &'static str, min: f64, max: f64) -> Result<(), WalkerError> {
        check_in(name, self.lo, min, max)?;
        check_in(name, self.hi, self.lo, max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    #[test]
    fn draws_stay_inside_and_fixed_is_fixed() {
        let mut rng = StdRng::seed_from_u64(0);
        let s = Span::new(0.2, 0.3);
        let draws: Vec<f64> = (0..1000).map(|_| s.draw(&mut rng)).collect();
        assert!(draws.iter().all(|v| (0.2..=0.3).contains(v)));
        assert!(draws.iter().any(|&v| v < 0.21) && draws.iter().any(|&v| v > 0.29));
        assert_eq!(Span::fixed(0.7).draw(&mut rng), 0.7);
        assert!(Span::new(0.3, 0.2).check("s", 0.0, 1.0).is_err());
        assert!(Span::new(0.2, 1.2).check("s", 0.0, 1.0).is_err());
        assert!(s.check("s", 0.0, 1.0).is_ok());
    }
}
