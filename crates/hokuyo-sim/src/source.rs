//! Where the simulated ranges come from: the [`RangeSource`] trait and the static room.

use geom::{Mounting, ScanGeometry};
use scip::Parameters;

/// Fills the ranges (and optionally intensities) of one scan.
///
/// The sensor calls [`RangeSource::ranges`] once per scan with `out.len() == AMAX + 1`: write the
/// distance in millimetres seen by step `i` (angle `θ = (i − AFRT)·2π/ARES`, counter-clockwise, see
/// [`geom::ScanGeometry::step_angle`]) into `out[i]`, or 0 where the beam hits nothing. The sensor turns
/// values outside `[DMIN, DMAX]`, and steps below `AMIN`, into the model's no-return code. `t_ms`
/// counts milliseconds since the simulated sensor was created (never reset, never wrapped: the
/// sensor's own 24-bit timer is separate), so a moving scene can be driven by it.
///
/// An adapter for another simulator is a few lines; a closure works too:
///
/// ```
/// use hokuyo_sim::{RangeSource, SimConfig, SimSensor};
/// let wall_at_2m = |_t_ms: u64, _p: &scip::Parameters, out: &mut [u32]| out.fill(2000);
/// let sensor = SimSensor::with_source(SimConfig::default(), Box::new(wall_at_2m)).unwrap();
/// # let _ = sensor;
/// ```
pub trait RangeSource: Send {
    /// Writes the range of every step `0..=AMAX` of the scan completed at `t_ms` into `out`.
    fn ranges(&mut self, t_ms: u64, params: &Parameters, out: &mut [u32]);

    /// Writes the intensity of every step into `out` (same length as `ranges`), for `ME`/`GE`.
    /// The default makes near surfaces brighter: see [`intensity_for_range`].
    fn intensities(&mut self, t_ms: u64, params: &Parameters, ranges: &[u32], out: &mut [u32]) {
        let _ = (t_ms, params);
        for (o, &r) in out.iter_mut().zip(ranges) {
            *o = intensity_for_range(r);
        }
    }
}

impl<F> RangeSource for F
where
    F: FnMut(u64, &Parameters, &mut [u32]) + Send,
{
    fn ranges(&mut self, t_ms: u64, params: &Parameters, out: &mut [u32]) {
        self(t_ms, params, out)
    }
}

/// A plausible intensity for a matte surface at `range_mm`: 2,000,000 / range, clamped to
/// 100..=10,000 (1 m gives 2000), and 0 where there is no return.
pub fn intensity_for_range(range_mm: u32) -> u32 {
    2_000_000u32
        .checked_div(range_mm)
        .map_or(0, |i| i.clamp(100, 10_000))
}

/// A rectangular room with one round pillar, in the walker frame of [`geom`] (laser at the origin,
/// `y` forward, `x` to the left), seen by an upright laser facing `+y`. Deterministic and static.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticRoom {
    /// Wall lines: `x = min_x`, `x = max_x`, `y = min_y`, `y = max_y`, metres (origin inside).
    pub walls: [f64; 4],
    /// Pillar centre, metres.
    pub pillar: [f64; 2],
    /// Pillar radius, metres.
    pub pillar_radius: f64,
}

impl Default for StaticRoom {
    /// A 4.2 m × 3.8 m room: walls 1.8 m to the right, 2.4 m to the left, 0.6 m behind and 3.2 m
    /// ahead; a 0.3 m pillar at (0.9, 1.9). Every wall point is within 4.1 m, inside every model's
    /// `DMAX`.
    fn default() -> Self {
        StaticRoom {
            walls: [-1.8, 2.4, -0.6, 3.2],
            pillar: [0.9, 1.9],
            pillar_radius: 0.15,
        }
    }
}

impl StaticRoom {
    /// Distance in metres along the ray from `o` in unit direction `d` to the nearest surface.
    pub fn cast(&self, o: [f64; 2], d: [f64; 2]) -> Option<f64> {
        let [min_x, max_x, min_y, max_y] = self.walls;
        let mut best = f64::INFINITY;
        for (axis, bound) in [(0, min_x), (0, max_x), (1, min_y), (1, max_y)] {
            if d[axis].abs() > 1e-12 {
                let t = (bound - o[axis]) / d[axis];
                if t > 0.0 {
                    best = best.min(t);
                }
            }
        }
        // Ray-circle: |o + t d - c|^2 = r^2 with |d| = 1.
        let (px, py) = (o[0] - self.pillar[0], o[1] - self.pillar[1]);
        let b = px * d[0] + py * d[1];
        let disc = b * b - (px * px + py * py - self.pillar_radius * self.pillar_radius);
        if disc >= 0.0 {
            let t = -b - disc.sqrt();
            if t > 0.0 {
                best = best.min(t);
            }
        }
        best.is_finite().then_some(best)
    }
}

impl RangeSource for StaticRoom {
    fn ranges(&mut self, _t_ms: u64, params: &Parameters, out: &mut [u32]) {
        let geometry = ScanGeometry::from(params);
        let mounting = Mounting::default();
        for (step, o) in out.iter_mut().enumerate() {
            let (origin, dir) = mounting.beam(geometry.step_angle(step as f64));
            *o = self
                .cast(origin, dir)
                .map_or(0, |m| (m * 1000.0).round() as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scip::Model;

    #[test]
    fn room_walls_and_pillar_at_the_expected_distances() {
        let params = Model::Utm30lx.parameters();
        let mut out = vec![0; params.amax as usize + 1];
        StaticRoom::default().ranges(0, &params, &mut out);
        // Straight ahead (AFRT) the front wall is 3.2 m away; 90° counter-clockwise (+360 steps
        // of 0.25°) points to -x, the wall 1.8 m away; 90° clockwise to +x, 2.4 m.
        assert_eq!(out[540], 3200);
        assert_eq!(out[900], 1800);
        assert_eq!(out[180], 2400);
        // The pillar's centre is at bearing atan2(0.9, 1.9) clockwise of ahead, 2.102 m away.
        let theta = -(0.9f64).atan2(1.9);
        let step = (540.0 + theta / std::f64::consts::TAU * 1440.0).round() as usize;
        let hit = f64::from(out[step]) / 1000.0;
        let centre = (0.9f64.powi(2) + 1.9f64.powi(2)).sqrt();
        assert!(
            hit < centre - 0.14 && hit > centre - 0.151,
            "pillar hit at {hit} m"
        );
    }

    #[test]
    fn closures_are_sources_and_intensity_falls_with_range() {
        let mut src = |t: u64, _: &Parameters, out: &mut [u32]| out.fill(t as u32);
        let mut out = [0; 3];
        src.ranges(7, &Model::Urg04lx.parameters(), &mut out);
        assert_eq!(out, [7, 7, 7]);
        assert_eq!(intensity_for_range(1000), 2000);
        assert_eq!(intensity_for_range(0), 0);
        assert_eq!(intensity_for_range(100_000), 100);
        assert_eq!(intensity_for_range(50), 10_000);
    }
}
