//! Ray casting against the scene's cross-sections: circles, ellipses, irregular star-shaped
//! outlines (trousers) and straight walls.

/// Where a ray meets a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Hit {
    /// Distance along the (unit) ray, metres.
    pub t: f64,
    /// Cosine of the angle between the ray and the surface normal (1 head-on, 0 grazing).
    pub cos_incidence: f64,
}

/// Radial harmonics `k = 2..=5` of an irregular outline (no `k = 1`: that would move the centre).
pub(crate) const HARMONICS: usize = 4;

/// A closed cross-section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Shape {
    /// A circle.
    Circle { c: [f64; 2], r: f64 },
    /// An ellipse with semi-axis `a` along `(cos, sin)` and `b` across it.
    Ellipse {
        c: [f64; 2],
        cos: f64,
        sin: f64,
        a: f64,
        b: f64,
    },
    /// The ellipse's polar radius times `1 + Σ h[k][0]·cos kα + h[k][1]·sin kα`.
    Polar {
        c: [f64; 2],
        cos: f64,
        sin: f64,
        a: f64,
        b: f64,
        h: [[f64; 2]; HARMONICS],
    },
}

/// Steps of the coarse march along a grazing ray's chord through an irregular outline's outer
/// ellipse: about 1 cm each, well below the 7 cm wavelength of the 5th harmonic on a 6 cm shin.
const MARCH_STEPS: usize = 16;
/// Steps of the march between the outer and the inner ellipse (a few centimetres at most).
const MARCH_STEPS_BRACKETED: usize = 4;
/// Bisection steps after the march: 1 cm / 2^12 is about 3 µm.
const BISECTIONS: usize = 12;

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl Shape {
    /// Centre and the radius of a circle that contains the shape.
    pub fn bound(&self) -> ([f64; 2], f64) {
        match *self {
            Shape::Circle { c, r } => (c, r),
            Shape::Ellipse { c, a, b, .. } => (c, a.max(b)),
            Shape::Polar { c, a, b, h, .. } => {
                let sum: f64 = h.iter().map(|k| k[0].abs() + k[1].abs()).sum();
                (c, a.max(b) * (1.0 + sum))
            }
        }
    }

    /// The first intersection of the ray from `o` along unit `d`, if any lies ahead of `o`.
    pub fn intersect(&self, o: [f64; 2], d: [f64; 2]) -> Option<Hit> {
        match *self {
            Shape::Circle { c, r } => {
                let oc = [c[0] - o[0], c[1] - o[1]];
                let tc = dot(oc, d);
                let h2 = dot(oc, oc) - tc * tc;
                let half = (r * r - h2).sqrt();
                let t = tc - half;
                // NaN (a miss) fails this test too.
                (t > 0.0).then(|| Hit {
                    t,
                    cos_incidence: (half / r).clamp(0.0, 1.0),
                })
            }
            Shape::Ellipse { c, cos, sin, a, b } => {
                // Into the ellipse's frame, scaled to the unit circle.
                let (p, q) = local(o, d, c, cos, sin);
                let t = ellipse_chord(p, q, a, b)?.0;
                (t > 0.0).then(|| {
                    // Normal of x²/a² + y²/b² = 1 at the hit, rotated back.
                    let hit = [p[0] + t * q[0], p[1] + t * q[1]];
                    let n = [hit[0] / (a * a), hit[1] / (b * b)];
                    let n = rotate(n, cos, sin);
                    Hit {
                        t,
                        cos_incidence: (-dot(n, d) / dot(n, n).sqrt()).clamp(0.0, 1.0),
                    }
                })
            }
            Shape::Polar {
                c,
                cos,
                sin,
                a,
                b,
                h,
            } => polar_hit(o, d, c, cos, sin, a, b, &h),
        }
    }
}

/// `v` rotated by the angle with `(cos, sin)`.
fn rotate(v: [f64; 2], cos: f64, sin: f64) -> [f64; 2] {
    [v[0] * cos - v[1] * sin, v[0] * sin + v[1] * cos]
}

/// Ray origin and direction in the frame of a shape centred at `c` rotated by `(cos, sin)`.
fn local(o: [f64; 2], d: [f64; 2], c: [f64; 2], cos: f64, sin: f64) -> ([f64; 2], [f64; 2]) {
    let rel = [o[0] - c[0], o[1] - c[1]];
    (rotate(rel, cos, -sin), rotate(d, cos, -sin))
}

/// Where the ray `p + t·q` (local frame) enters and leaves the axis-aligned ellipse with
/// semi-axes `a`, `b`; `None` if it misses.
fn ellipse_chord(p: [f64; 2], q: [f64; 2], a: f64, b: f64) -> Option<(f64, f64)> {
    let (p, q) = ([p[0] / a, p[1] / b], [q[0] / a, q[1] / b]);
    let (qa, qb, qc) = (dot(q, q), dot(p, q), dot(p, p) - 1.0);
    let disc = qb * qb - qa * qc;
    (disc > 0.0).then(|| {
        let root = disc.sqrt();
        ((-qb - root) / qa, (-qb + root) / qa)
    })
}

/// The outline's polar radius and its derivative with respect to the angle, at the angle whose
/// cosine and sine are `(ca, sa)`.
fn polar_radius(ca: f64, sa: f64, a: f64, b: f64, h: &[[f64; 2]; HARMONICS]) -> (f64, f64) {
    let q = b * b * ca * ca + a * a * sa * sa;
    let re = a * b / q.sqrt();
    let re_d = -a * b * (a * a - b * b) * sa * ca / (q * q.sqrt());
    // cos kα, sin kα by the angle-addition recurrence, starting at k = 2.
    let (mut ck, mut sk) = (ca * ca - sa * sa, 2.0 * sa * ca);
    let (mut g, mut g_d) = (1.0, 0.0);
    for (i, [hc, hs]) in h.iter().enumerate() {
        let k = (i + 2) as f64;
        g += hc * ck + hs * sk;
        g_d += k * (hs * ck - hc * sk);
        (ck, sk) = (ck * ca - sk * sa, sk * ca + ck * sa);
    }
    (re * g, re_d * g + re * g_d)
}

#[allow(clippy::too_many_arguments)]
fn polar_hit(
    o: [f64; 2],
    d: [f64; 2],
    c: [f64; 2],
    cos: f64,
    sin: f64,
    a: f64,
    b: f64,
    h: &[[f64; 2]; HARMONICS],
) -> Option<Hit> {
    let (p, q) = local(o, d, c, cos, sin);
    // Signed distance-like function: positive outside the outline.
    let f = |t: f64| {
        let x = [p[0] + t * q[0], p[1] + t * q[1]];
        let r = dot(x, x).sqrt();
        r - polar_radius(x[0] / r, x[1] / r, a, b, h).0
    };
    // The outline lies between the ellipse scaled by 1 − S and by 1 + S (S: the harmonics' summed
    // magnitude), so the first hit lies between entering the outer and entering the inner one.
    let spread: f64 = h.iter().map(|k| k[0].abs() + k[1].abs()).sum();
    let (outer_in, outer_out) = ellipse_chord(p, q, a * (1.0 + spread), b * (1.0 + spread))?;
    let (mut lo, end, steps) = match ellipse_chord(p, q, a * (1.0 - spread), b * (1.0 - spread)) {
        Some((inner_in, _)) => (outer_in, inner_in, MARCH_STEPS_BRACKETED),
        None => (outer_in, outer_out, MARCH_STEPS),
    };
    let step = (end - lo) / steps as f64;
    let mut hi = None;
    for i in 1..=steps {
        // The last sample sits on the inner ellipse, inside the outline by construction (an
        // evaluation there could round either way when the outline is the ellipse itself).
        let last = i == steps && end < outer_out;
        let t = if i == steps { end } else { lo + step };
        if last || f(t) <= 0.0 {
            hi = Some(t);
            break;
        }
        lo = t;
    }
    // No sample inside: a miss (or a sliver thinner than one step, which only grazing rays cut).
    let mut hi = hi?;
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t = 0.5 * (lo + hi);
    if t <= 0.0 {
        return None;
    }
    // Gradient of |x| − ρ(α): radial unit minus ρ'(α)/|x| times the tangential unit.
    let x = [p[0] + t * q[0], p[1] + t * q[1]];
    let r = dot(x, x).sqrt();
    let (ca, sa) = (x[0] / r, x[1] / r);
    let (_, rho_d) = polar_radius(ca, sa, a, b, h);
    let n = [ca + rho_d / r * sa, sa - rho_d / r * ca];
    Some(Hit {
        t,
        cos_incidence: (-dot(n, q) / dot(n, n).sqrt()).clamp(0.0, 1.0),
    })
}

/// An infinite straight wall through `p` with unit normal `n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Wall {
    pub p: [f64; 2],
    pub n: [f64; 2],
}

impl Wall {
    /// Where the ray from `o` along unit `d` meets the wall, if ahead.
    pub fn intersect(&self, o: [f64; 2], d: [f64; 2]) -> Option<Hit> {
        let along = dot(self.n, d);
        let t = dot(self.n, [self.p[0] - o[0], self.p[1] - o[1]]) / along;
        (t > 0.0 && t.is_finite()).then(|| Hit {
            t,
            cos_incidence: along.abs().min(1.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const O: [f64; 2] = [0.0, 0.0];

    /// An ellipse about `c` with semi-axis `a` along the direction (`cos`, `sin`) and `b` across.
    fn ellipse(c: [f64; 2], (cos, sin): (f64, f64), a: f64, b: f64) -> Shape {
        Shape::Ellipse { c, cos, sin, a, b }
    }

    #[test]
    fn circle_hits_front_surface_with_incidence() {
        let s = Shape::Circle {
            c: [0.0, 1.0],
            r: 0.1,
        };
        let hit = s.intersect(O, [0.0, 1.0]).unwrap();
        assert!((hit.t - 0.9).abs() < 1e-12 && (hit.cos_incidence - 1.0).abs() < 1e-12);
        // A ray passing 0.08 from the centre: sin(incidence) = 0.8.
        let d = [0.08f64.atan2(1.0).sin(), 0.08f64.atan2(1.0).cos()];
        let h = s.intersect(O, d).unwrap();
        let along_perp = (1.0f64 + 0.0064).sqrt();
        let dist = 0.08 / along_perp; // the ray's distance from the centre
        assert!((h.cos_incidence - (1.0 - (dist / 0.1).powi(2)).sqrt()).abs() < 1e-9);
        assert!(s.intersect(O, [0.2, 0.98f64.sqrt()]).is_none());
        assert!(s.intersect(O, [0.0, -1.0]).is_none());
    }

    #[test]
    fn ellipse_and_polar_agree_with_the_circle_when_round() {
        let c = [0.1, 0.7];
        let circle = Shape::Circle { c, r: 0.06 };
        let ellipse = ellipse(c, (0.6, 0.8), 0.06, 0.06);
        let polar = Shape::Polar {
            c,
            cos: 0.6,
            sin: 0.8,
            a: 0.06,
            b: 0.06,
            h: [[0.0; 2]; 4],
        };
        for i in -50..=50 {
            let phi = 0.1f64.atan2(0.7) + f64::from(i) * 0.0018;
            let d = [phi.sin(), phi.cos()];
            let want = circle.intersect(O, d);
            for s in [ellipse, polar] {
                match (want, s.intersect(O, d)) {
                    (None, None) => {}
                    (Some(w), Some(g)) => {
                        assert!((w.t - g.t).abs() < 1e-6, "{i}");
                        assert!((w.cos_incidence - g.cos_incidence).abs() < 1e-3, "{i}");
                    }
                    (w, g) => assert!(
                        w.map(|h| h.cos_incidence < 0.05).unwrap_or(true),
                        "{i} {w:?} {g:?}"
                    ),
                }
            }
        }
    }

    #[test]
    fn ellipse_axes_and_irregular_outline() {
        // Semi-axis a = 0.08 along x, b = 0.05 along y: the beam along y meets y = 1 − 0.05.
        let e = ellipse([0.0, 1.0], (1.0, 0.0), 0.08, 0.05);
        assert!((e.intersect(O, [0.0, 1.0]).unwrap().t - 0.95).abs() < 1e-12);
        let turned = ellipse([0.0, 1.0], (0.0, 1.0), 0.08, 0.05);
        assert!((turned.intersect(O, [0.0, 1.0]).unwrap().t - 0.92).abs() < 1e-12);
        // A k = 2 harmonic of +10 %: radius 0.055 at α = 0, π and 0.045 at ±π/2.
        let mut h = [[0.0; 2]; 4];
        h[0][0] = 0.1;
        let p = Shape::Polar {
            c: [0.0, 1.0],
            cos: 1.0,
            sin: 0.0,
            a: 0.05,
            b: 0.05,
            h,
        };
        assert!((p.intersect(O, [0.0, 1.0]).unwrap().t - 0.955).abs() < 1e-6);
        assert!((p.intersect([-1.0, 1.0], [1.0, 0.0]).unwrap().t - 0.945).abs() < 1e-6);
        assert!((p.bound().1 - 0.055).abs() < 1e-12);
    }

    #[test]
    fn irregular_outline_first_hit_and_normal() {
        let h = [
            [0.04, -0.02],
            [0.01, 0.02],
            [-0.015, 0.005],
            [0.008, -0.004],
        ];
        let (c, cos, sin, a, b) = ([0.05, 0.6], 0.8, 0.6, 0.05, 0.058);
        let s = Shape::Polar {
            c,
            cos,
            sin,
            a,
            b,
            h,
        };
        let inside = |x: [f64; 2]| {
            let l = rotate([x[0] - c[0], x[1] - c[1]], cos, -sin);
            let r = dot(l, l).sqrt();
            r - polar_radius(l[0] / r, l[1] / r, a, b, &h).0
        };
        let mut hits = 0;
        for i in -60..=60 {
            let phi = 0.05f64.atan2(0.6) + f64::from(i) * 0.0015;
            let d = [phi.sin(), phi.cos()];
            let Some(hit) = s.intersect(O, d) else {
                continue;
            };
            hits += 1;
            let p = [hit.t * d[0], hit.t * d[1]];
            assert!(inside(p).abs() < 1e-6, "{i}: on the outline");
            for k in 1..200 {
                let q = [p[0] * f64::from(k) / 200.0, p[1] * f64::from(k) / 200.0];
                assert!(inside(q) > 0.0, "{i}: an earlier point is inside");
            }
            // Numerical normal from the implicit function's gradient.
            let e = 1e-6;
            let g = [
                inside([p[0] + e, p[1]]) - inside([p[0] - e, p[1]]),
                inside([p[0], p[1] + e]) - inside([p[0], p[1] - e]),
            ];
            let want = -dot(g, d) / dot(g, g).sqrt();
            assert!(
                (hit.cos_incidence - want.clamp(0.0, 1.0)).abs() < 1e-4,
                "{i}"
            );
        }
        assert!(hits > 50, "{hits}");
    }

    #[test]
    fn wall_distance_and_incidence() {
        let w = Wall {
            p: [1.0, 0.0],
            n: [-1.0, 0.0],
        };
        let h = w.intersect(O, [0.6, 0.8]).unwrap();
        assert!((h.t - 1.0 / 0.6).abs() < 1e-12 && (h.cos_incidence - 0.6).abs() < 1e-12);
        assert!(w.intersect(O, [-0.6, 0.8]).is_none());
        assert!(w.intersect(O, [0.0, 1.0]).is_none());
    }
}
