//! Shin cross-sections at the laser's height: round, elliptical, or wrapped in trousers.
//!
//! A bare shin is an ellipse, its longer axis front to back (area kept at `π r²`). Trousers add a
//! few centimetres of cloth and an irregular outline (radial harmonics 2-5) that flaps with the
//! step. The legs of one subject differ in radius by at most `radius_difference`.

use crate::options::BodyOptions;
use crate::shape::{Shape, HARMONICS};
use rand::Rng;
use std::f64::consts::TAU;

/// One leg's cross-section, fixed for a walk apart from the trousers' flapping.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegBody {
    /// Lateral semi-axis, metres.
    pub lateral: f64,
    /// Front-back semi-axis, metres.
    pub depth: f64,
    /// Trousers: mean harmonic coefficients, flapping amplitudes and phases; `None` bare.
    cloth: Option<Cloth>,
}

#[derive(Debug, Clone, PartialEq)]
struct Cloth {
    base: [[f64; 2]; HARMONICS],
    flap: [f64; HARMONICS],
    flap_phase: [f64; HARMONICS],
}

impl LegBody {
    /// Both legs of one subject, right then left.
    pub fn pair(o: &BodyOptions, rng: &mut impl Rng) -> [LegBody; 2] {
        let radius = o.radius.draw(rng);
        let diff = if o.radius_difference > 0.0 {
            rng.random_range(-o.radius_difference..=o.radius_difference)
        } else {
            0.0
        };
        let ellipticity = o.ellipticity.draw(rng);
        let trousers = rng.random_bool(o.trousers_probability);
        let widening = if trousers {
            o.trouser_widening.draw(rng)
        } else {
            0.0
        };
        [radius + diff / 2.0, radius - diff / 2.0].map(|r| {
            let cloth = trousers.then(|| Cloth::new(o.irregularity, rng));
            LegBody {
                lateral: r / ellipticity.sqrt() + widening,
                depth: r * ellipticity.sqrt() + widening,
                cloth,
            }
        })
    }

    /// The outline centred at `centre` for walking direction `heading` (radians) at the leg's
    /// own gait phase `phase` (cycles).
    pub fn shape(&self, centre: [f64; 2], heading: f64, phase: f64) -> Shape {
        let (sin, cos) = heading.sin_cos();
        let (a, b) = (self.lateral, self.depth);
        match &self.cloth {
            None if a == b => Shape::Circle { c: centre, r: a },
            None => Shape::Ellipse {
                c: centre,
                cos,
                sin,
                a,
                b,
            },
            Some(cloth) => {
                let mut h = cloth.base;
                for (k, hk) in h.iter_mut().enumerate() {
                    let wave = (TAU * phase + cloth.flap_phase[k]).sin() * cloth.flap[k];
                    hk[0] += wave;
                }
                Shape::Polar {
                    c: centre,
                    cos,
                    sin,
                    a,
                    b,
                    h,
                }
            }
        }
    }
}

impl Cloth {
    fn new(irregularity: f64, rng: &mut impl Rng) -> Cloth {
        let mut base = [[0.0; 2]; HARMONICS];
        let mut flap = [0.0; HARMONICS];
        let mut flap_phase = [0.0; HARMONICS];
        for k in 0..HARMONICS {
            // Higher harmonics are weaker: amplitude irregularity·2/(k + 2).
            let scale = irregularity * 2.0 / (k + 2) as f64;
            base[k] = [
                rng.random_range(-1.0..=1.0) * scale,
                rng.random_range(-1.0..=1.0) * scale,
            ];
            flap[k] = 0.5 * scale;
            flap_phase[k] = rng.random_range(0.0..TAU);
        }
        Cloth {
            base,
            flap,
            flap_phase,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::Span;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    #[test]
    fn circles_ellipses_and_trousers() {
        let mut rng = StdRng::seed_from_u64(5);
        let round = LegBody::pair(&BodyOptions::circles(0.05), &mut rng);
        assert!(
            matches!(round[0].shape([0.0, 1.0], 0.2, 0.0), Shape::Circle { r, .. } if r == 0.05)
        );
        let o = BodyOptions {
            ellipticity: Span::fixed(1.21),
            trousers_probability: 0.0,
            radius_difference: 0.0,
            radius: Span::fixed(0.05),
            ..BodyOptions::default()
        };
        let e = LegBody::pair(&o, &mut rng);
        assert!((e[0].lateral - 0.05 / 1.1).abs() < 1e-12 && (e[0].depth - 0.055).abs() < 1e-12);
        let o = BodyOptions {
            trousers_probability: 1.0,
            ..o
        };
        let t = LegBody::pair(&o, &mut rng);
        assert!(
            t[0].lateral > e[0].lateral + 0.004,
            "trousers widen the shin"
        );
        let (a, b) = (
            t[0].shape([0.0, 0.6], 0.0, 0.1),
            t[0].shape([0.0, 0.6], 0.0, 0.4),
        );
        assert!(matches!(a, Shape::Polar { .. }));
        assert_ne!(a, b, "the cloth flaps with the step");
        // Harmonics of at most 1.5·0.04·(2/k) each keep the outline within 16 % of the ellipse.
        for i in 0..20 {
            let s = t[1].shape([0.0, 0.6], 0.3, f64::from(i) / 20.0);
            assert!(s.bound().1 <= t[1].lateral.max(t[1].depth) * 1.16);
        }
    }

    #[test]
    fn legs_of_one_subject_differ_within_the_limit() {
        let mut rng = StdRng::seed_from_u64(8);
        for _ in 0..200 {
            let o = BodyOptions {
                trousers_probability: 0.0,
                ..BodyOptions::default()
            };
            let [r, l] = LegBody::pair(&o, &mut rng);
            let (ra, la) = ((r.lateral * r.depth).sqrt(), (l.lateral * l.depth).sqrt());
            assert!((ra - la).abs() <= 0.01 + 1e-12);
            assert!((0.035..=0.0605).contains(&ra), "{ra}");
        }
    }
}
