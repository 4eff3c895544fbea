//! The walker frame and how a Hokuyo scan lands in it.
//!
//! Walker frame: the laser at the origin (before mounting offset), `y` from the laser towards the
//! user, `x` lateral and positive towards the user's left, so the right leg has `x < 0`.
//! A Hokuyo step angle is `θ = (step − AFRT)·2π/ARES`, counter-clockwise seen from above; for a sensor
//! mounted upright and facing the user a range `d` lands at `x = −d·sin θ`, `y = d·cos θ`.

use std::f64::consts::TAU;

/// Whether a stored point means "no point": NaN in either coordinate, or exactly `(0, 0)`
/// (the zero padding of LTGAD recordings).
pub fn is_no_point(x: f64, y: f64) -> bool {
    x.is_nan() || y.is_nan() || (x == 0.0 && y == 0.0)
}

/// The angular layout and valid range interval of a sensor: plain values, as a sensor's `PP`
/// parameters give them (`ltgad-hokuyo` converts its `Parameters` into this).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanGeometry {
    /// Steps per revolution (`ARES`).
    pub ares: u32,
    /// The step pointing straight ahead (`AFRT`).
    pub afrt: u32,
    /// First measurable step (`AMIN`).
    pub amin: u32,
    /// Last measurable step (`AMAX`).
    pub amax: u32,
    /// Smallest valid range in mm (`DMIN`); smaller values are error codes.
    pub dmin_mm: u32,
    /// Largest valid range in mm (`DMAX`); larger values are no-returns.
    pub dmax_mm: u32,
}

impl ScanGeometry {
    /// The step angle `θ = (step − AFRT)·2π/ARES` in radians (fractional steps allowed).
    pub fn step_angle(&self, step: f64) -> f64 {
        (step - f64::from(self.afrt)) * TAU / f64::from(self.ares)
    }

    /// Whether a reported range is a distance (inside `[DMIN, DMAX]`) rather than an error code.
    pub fn is_valid_range(&self, range_mm: u32) -> bool {
        (self.dmin_mm..=self.dmax_mm).contains(&range_mm)
    }

    /// Appends the points of one scan to `out` in the walker frame, metres. Value `i` of a scan that
    /// starts at `first_step` with cluster `cluster` (0 means 1) covers steps
    /// `first_step + i·cluster ..` and is placed at the middle of its cluster. Invalid ranges are dropped.
    pub fn points_into(
        &self,
        mounting: &Mounting,
        first_step: u32,
        cluster: u32,
        ranges_mm: &[u32],
        out: &mut Vec<[f64; 2]>,
    ) {
        let cluster = cluster.max(1);
        let half = f64::from(cluster - 1) / 2.0;
        for (i, &range) in ranges_mm.iter().enumerate() {
            if !self.is_valid_range(range) {
                continue;
            }
            let step = f64::from(first_step) + (i as f64) * f64::from(cluster) + half;
            out.push(mounting.to_walker(self.step_angle(step), f64::from(range) / 1000.0));
        }
    }
}

impl ScanGeometry {
    /// The inverse of [`ScanGeometry::points_into`] for cluster 1: the ranges (mm) of the beams
    /// `first_step..first_step + out.len()` that would have produced `points` (walker frame, m).
    /// Each point goes to the beam nearest its bearing; where several share a beam the nearest
    /// point wins, as a laser sees it. Beams without a point, and points off the beams or outside
    /// `[DMIN, DMAX]`, are 0 (no return). Returns how many points were not kept.
    pub fn ranges_from_points(
        &self,
        mounting: &Mounting,
        first_step: u32,
        points: impl IntoIterator<Item = [f64; 2]>,
        out: &mut [u32],
    ) -> usize {
        out.fill(0);
        let mut lost = 0;
        let steps_per_radian = f64::from(self.ares) / TAU;
        for p in points {
            let (theta, d) = mounting.from_walker(p);
            let step =
                (theta * steps_per_radian + f64::from(self.afrt)).round() - f64::from(first_step);
            let mm = (d * 1000.0).round();
            let slot = (step >= 0.0 && step < out.len() as f64).then_some(step as usize);
            match slot {
                Some(i) if self.is_valid_range(mm as u32) && mm <= f64::from(u32::MAX) => {
                    if out[i] != 0 {
                        lost += 1;
                    }
                    if out[i] == 0 || (mm as u32) < out[i] {
                        out[i] = mm as u32;
                    }
                }
                _ => lost += 1,
            }
        }
        lost
    }
}

/// How the laser is mounted on the walker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mounting {
    /// Mounted upside down: the scan turns clockwise seen from above, flipping the sign of `x`.
    pub upside_down: bool,
    /// Angle (radians, counter-clockwise seen from above) from the walker's `+y` axis to the
    /// direction of step `AFRT`.
    pub yaw: f64,
    /// Position of the laser in the walker frame, metres.
    pub offset: [f64; 2],
}

impl Default for Mounting {
    /// Upright, facing the user, at the origin.
    fn default() -> Self {
        Mounting {
            upside_down: false,
            yaw: 0.0,
            offset: [0.0, 0.0],
        }
    }
}

impl Mounting {
    /// The walker-frame bearing (counter-clockwise from `+y`) of a beam at step angle `theta`.
    pub fn bearing(&self, theta: f64) -> f64 {
        let sign = if self.upside_down { -1.0 } else { 1.0 };
        sign * theta + self.yaw
    }

    /// The beam at step angle `theta`: its origin and unit direction in the walker frame.
    pub fn beam(&self, theta: f64) -> ([f64; 2], [f64; 2]) {
        let phi = self.bearing(theta);
        (self.offset, [-phi.sin(), phi.cos()])
    }

    /// The walker-frame point at range `d` metres along the beam at step angle `theta`.
    pub fn to_walker(&self, theta: f64, d: f64) -> [f64; 2] {
        let (o, dir) = self.beam(theta);
        [o[0] + d * dir[0], o[1] + d * dir[1]]
    }

    /// The step angle and range (m) of the beam through walker-frame point `p`: the inverse of
    /// [`Mounting::to_walker`], with the angle in `(−π, π]`.
    pub fn from_walker(&self, p: [f64; 2]) -> (f64, f64) {
        let (dx, dy) = (p[0] - self.offset[0], p[1] - self.offset[1]);
        let phi = (-dx).atan2(dy);
        let sign = if self.upside_down { -1.0 } else { 1.0 };
        let theta = sign * (phi - self.yaw);
        // Back into (−π, π].
        let theta = theta - TAU * ((theta + std::f64::consts::PI) / TAU).ceil() + TAU;
        (theta, dx.hypot(dy))
    }

    /// The laser's frame in the walker frame (with `z` up), for 3D tools: the translation and the
    /// rotation quaternion `[x, y, z, w]`. The laser frame has `x` along step `AFRT` and step
    /// angles turning counter-clockwise about its `z` axis (the usual laser-scan convention), so
    /// the point at step angle `θ` and range `d` is `(d·cos θ, d·sin θ, 0)` there and lands on
    /// [`Mounting::to_walker`]. Upright it is a turn of `yaw + 90°` about `z`; upside down, a half
    /// turn about the laser's `x` axis comes first.
    pub fn laser_frame(&self) -> ([f64; 3], [f64; 4]) {
        let half = (self.yaw + std::f64::consts::FRAC_PI_2) / 2.0;
        let (s, c) = half.sin_cos();
        // q = qz(yaw + 90°) · qx(180°) upside down, qz(yaw + 90°) upright.
        let rotation = if self.upside_down {
            [c, s, 0.0, 0.0]
        } else {
            [0.0, 0.0, s, c]
        };
        ([self.offset[0], self.offset[1], 0.0], rotation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The URG-04LX / UBG-04LX-F01 layout.
    const URG: ScanGeometry = ScanGeometry {
        ares: 1024,
        afrt: 384,
        amin: 44,
        amax: 725,
        dmin_mm: 20,
        dmax_mm: 5600,
    };

    #[test]
    fn straight_ahead_and_left_of_the_laser() {
        let g = URG;
        let m = Mounting::default();
        let ahead = m.to_walker(g.step_angle(384.0), 0.5);
        assert!(ahead[0].abs() < 1e-12 && (ahead[1] - 0.5).abs() < 1e-12);
        // A quarter turn counter-clockwise (the laser's left, the user's right) is x < 0.
        let p = m.to_walker(g.step_angle(384.0 + 256.0), 1.0);
        assert!((p[0] + 1.0).abs() < 1e-12 && p[1].abs() < 1e-12);
        let flipped = Mounting {
            upside_down: true,
            ..m
        };
        let q = flipped.to_walker(g.step_angle(384.0 + 256.0), 1.0);
        assert!((q[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn invalid_ranges_dropped_and_clusters_centred() {
        let g = URG;
        let mut out = Vec::new();
        g.points_into(
            &Mounting::default(),
            383,
            3,
            &[1000, 19, 5601, 1000],
            &mut out,
        );
        assert_eq!(out.len(), 2);
        // Value 0 covers steps 383..=385: centred on 384, straight ahead.
        assert!(out[0][0].abs() < 1e-12 && (out[0][1] - 1.0).abs() < 1e-12);
        assert!(out[1][0] < 0.0, "value 3 lies counter-clockwise of ahead");
        let offset = Mounting {
            offset: [0.1, -0.2],
            ..Mounting::default()
        };
        let p = offset.to_walker(0.0, 1.0);
        assert!((p[0] - 0.1).abs() < 1e-12 && (p[1] - 0.8).abs() < 1e-12);
    }

    #[test]
    fn laser_frame_carries_scan_points_onto_the_walker_frame() {
        let rotate = |q: [f64; 4], v: [f64; 3]| {
            let [x, y, z, w] = q;
            let (u, s) = ([x, y, z], w);
            let cross = |a: [f64; 3], b: [f64; 3]| {
                [
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ]
            };
            let t = cross(u, v).map(|c| 2.0 * c);
            let ut = cross(u, t);
            [0, 1, 2].map(|i| v[i] + s * t[i] + ut[i])
        };
        for upside_down in [false, true] {
            for yaw in [0.0, 0.4, -2.0] {
                let m = Mounting {
                    upside_down,
                    yaw,
                    offset: [0.05, -0.1],
                };
                let (t, q) = m.laser_frame();
                let norm: f64 = q.iter().map(|v| v * v).sum();
                assert!((norm - 1.0).abs() < 1e-12);
                for theta in [-2.0, -0.3, 0.0, 1.1, 2.09] {
                    let d = 0.8;
                    let p = rotate(q, [d * f64::cos(theta), d * f64::sin(theta), 0.0]);
                    let want = m.to_walker(theta, d);
                    assert!((p[0] + t[0] - want[0]).abs() < 1e-12, "{m:?} {theta}");
                    assert!((p[1] + t[1] - want[1]).abs() < 1e-12, "{m:?} {theta}");
                    assert!(p[2].abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn points_back_to_ranges() {
        let g = URG;
        for m in [
            Mounting::default(),
            Mounting {
                upside_down: true,
                yaw: 0.3,
                offset: [0.02, -0.1],
            },
        ] {
            let ranges: Vec<u32> = (0..682).map(|i| 300 + (i * 7) % 5000).collect();
            let mut points = Vec::new();
            g.points_into(&m, 44, 1, &ranges, &mut points);
            let (theta, d) = m.from_walker(points[10]);
            assert!((theta - g.step_angle(54.0)).abs() < 1e-9 && (d - 0.37).abs() < 1e-9);
            let mut back = vec![0; 682];
            assert_eq!(
                g.ranges_from_points(&m, 44, points.iter().copied(), &mut back),
                0
            );
            assert_eq!(back, ranges);
            // A nearer point on a beam wins; a point behind the laser is lost.
            let near = m.to_walker(g.step_angle(100.0), 0.25);
            let behind = m.to_walker(std::f64::consts::PI, 1.0);
            let lost = g.ranges_from_points(
                &m,
                44,
                points.iter().copied().chain([near, behind]),
                &mut back,
            );
            assert_eq!((lost, back[56]), (2, 250));
        }
    }

    #[test]
    fn padding_is_no_point() {
        assert!(is_no_point(0.0, 0.0));
        assert!(is_no_point(f64::NAN, 0.3));
        assert!(!is_no_point(0.0, 0.3));
    }
}
