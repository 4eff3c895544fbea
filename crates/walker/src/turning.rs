//! The walker's turns applied to the legs: the straight walk's shin centres plus a drift that
//! follows the walker's rotation while a foot stands on the floor and fades during its swing.

use crate::options::TurnOptions;

/// Rotates `p` by `angle` radians, counter-clockwise seen from above.
fn rotate([x, y]: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * x - s * y, s * x + c * y]
}

/// `3s² − 2s³`: 0 at 0, 1 at 1, flat at both ends.
fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The turning state of one walk.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Turning {
    options: TurnOptions,
    /// Seconds since the walk's first scan.
    elapsed_s: f64,
    /// The walker's heading, radians from the start (positive to the left).
    heading: f64,
    /// Each leg's (right, left) offset from the straight walk's position, m.
    drift: [[f64; 2]; 2],
    /// The offset a swinging leg had at lift-off.
    lifted: [Option<[f64; 2]>; 2],
    /// The straight walk's positions at the previous scan.
    last: Option<[[f64; 2]; 2]>,
}

impl Turning {
    pub fn new(options: &TurnOptions) -> Turning {
        Turning {
            options: options.clone(),
            elapsed_s: 0.0,
            heading: 0.0,
            drift: [[0.0; 2]; 2],
            lifted: [None; 2],
            last: None,
        }
    }

    /// The walker's heading, radians from the start, positive to the left.
    pub fn heading(&self) -> f64 {
        self.heading
    }

    /// Advances by `dt` seconds to the straight walk's positions `legs` (right, left), each
    /// leg in stance (`None`) or that far through its swing, and returns where the legs are,
    /// kept inside `region` (`[x_min, x_max, y_min, y_max]`).
    ///
    /// A standing foot is a floor point seen from a frame that rotates by `Δθ`: it moves by the
    /// straight walk's step `Δp` and turns by `−Δθ` about the origin (the midpoint rule, so the
    /// drift's velocity is `−ω ẑ × r` to second order in the frame time).
    pub fn apply(
        &mut self,
        dt: f64,
        legs: [[f64; 2]; 2],
        swing: [Option<f64>; 2],
        region: [f64; 4],
    ) -> [[f64; 2]; 2] {
        self.elapsed_s += dt;
        let heading = self.options.heading(self.elapsed_s);
        let turn = heading - self.heading;
        self.heading = heading;
        let previous = self.last.replace(legs).unwrap_or(legs);
        let mut out = legs;
        for leg in 0..2 {
            let d = match swing[leg] {
                None => {
                    self.lifted[leg] = None;
                    let p = previous[leg];
                    let half = [(legs[leg][0] - p[0]) / 2.0, (legs[leg][1] - p[1]) / 2.0];
                    let mid = [
                        p[0] + self.drift[leg][0] + half[0],
                        p[1] + self.drift[leg][1] + half[1],
                    ];
                    let r = rotate(mid, -turn);
                    [r[0] + half[0] - legs[leg][0], r[1] + half[1] - legs[leg][1]]
                }
                Some(progress) => {
                    let start = *self.lifted[leg].get_or_insert(self.drift[leg]);
                    let keep = 1.0 - smoothstep(progress);
                    [start[0] * keep, start[1] * keep]
                }
            };
            out[leg] = [
                (legs[leg][0] + d[0]).clamp(region[0], region[1]),
                (legs[leg][1] + d[1]).clamp(region[2], region[3]),
            ];
            self.drift[leg] = [out[leg][0] - legs[leg][0], out[leg][1] - legs[leg][1]];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WIDE: [f64; 4] = [-10.0, 10.0, -10.0, 10.0];

    #[test]
    fn a_standing_foot_drifts_with_the_walkers_rotation() {
        let options = TurnOptions {
            first_s: 0.0,
            every_s: 100.0,
            angle_deg: 40.0,
            duration_s: 2.0,
            alternate: false,
        };
        let w = 20f64.to_radians();
        let mut t = Turning::new(&options);
        // The straight walk carries the foot backwards at 0.3 m/s.
        let straight = |i: usize| [[-0.1, 0.5 + 0.3 * 0.025 * i as f64], [0.1, 0.5]];
        let mut prev = t.apply(0.0, straight(0), [None; 2], WIDE);
        for i in 1..60 {
            let now = t.apply(0.025, straight(i), [None, Some(0.5)], WIDE);
            let r = prev[0];
            // Velocity: the straight walk's (0, 0.3) plus −ω ẑ × r at the midpoint.
            let mid = [(r[0] + now[0][0]) / 2.0, (r[1] + now[0][1]) / 2.0];
            let v = [(now[0][0] - r[0]) / 0.025, (now[0][1] - r[1]) / 0.025];
            assert!(
                (v[0] - w * mid[1]).abs() < 1e-4,
                "ẋ = ω·y: {v:?} at {mid:?}"
            );
            assert!(
                (v[1] - (0.3 - w * mid[0])).abs() < 1e-4,
                "ẏ = u − ω·x: {v:?}"
            );
            prev = now;
        }
        assert!((t.heading() - 59.0 * 0.025 * w).abs() < 1e-12);
    }

    #[test]
    fn a_swinging_foot_lands_where_the_straight_walk_puts_it() {
        let options = TurnOptions {
            first_s: 0.0,
            every_s: 1.0,
            angle_deg: 30.0,
            duration_s: 1.0,
            alternate: false,
        };
        let mut t = Turning::new(&options);
        let legs = [[-0.1, 0.6], [0.1, 0.6]];
        for _ in 0..20 {
            t.apply(0.025, legs, [None; 2], WIDE);
        }
        let drifted = t.drift[1];
        assert!(drifted[0] > 0.05, "{drifted:?}");
        // Swing the left leg over ten frames: the drift fades to nothing.
        for i in 0..=10 {
            let p = t.apply(0.025, legs, [None, Some(i as f64 / 10.0)], WIDE);
            if i == 10 {
                assert_eq!(p[1], legs[1]);
            }
        }
        // Held at the region's edge.
        let p = t.apply(1.0, legs, [None; 2], [-0.15, 0.15, 0.0, 1.0]);
        assert!(p[0][0] >= -0.15 && p[0][0] <= 0.15, "{p:?}");
    }
}
