//! [`TurnOptions`]: when the simulated walker turns, and by how much.

use crate::error::{check_in, WalkerError};

/// The walker turning now and then: periodic turns at a constant yaw rate about the walker
/// frame's origin (the laser, with the default mounting). While it turns, a foot in stance
/// stays on the floor, so in the walker frame it moves with `−ω ẑ × r` (at `(x, y)`: `ẋ = ω·y`,
/// `ẏ = −ω·x`) on top of the straight walk's motion; a swinging foot is carried back to where
/// the straight walk puts it by the end of its swing. A foot that would leave the box is held
/// at its edge. The shins' cross-sections keep their orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct TurnOptions {
    /// When the first turn starts, seconds after the walk's first scan. Default 5.
    pub first_s: f64,
    /// Seconds from one turn's start to the next. Default 15.
    pub every_s: f64,
    /// Heading change of each turn, degrees, positive to the left (counter-clockwise seen from
    /// above). Default 90.
    pub angle_deg: f64,
    /// How long each turn lasts, seconds (the yaw rate is `angle_deg / duration_s`
    /// throughout). Default 4 (a rollator user's 90° turn takes 3-5 s).
    pub duration_s: f64,
    /// Turn left and right by turns (a zig-zag), starting with the sign of `angle_deg`; else
    /// always the same way. Default true.
    pub alternate: bool,
}

impl Default for TurnOptions {
    fn default() -> Self {
        TurnOptions {
            first_s: 5.0,
            every_s: 15.0,
            angle_deg: 90.0,
            duration_s: 4.0,
            alternate: true,
        }
    }
}

/// The fastest turn the simulator makes, degrees per second: faster, and the stance feet would
/// drift out of the box within one stance.
pub const MAX_YAW_RATE_DEG_S: f64 = 60.0;

impl TurnOptions {
    /// Turn `k`'s (from 0) start, s.
    pub fn start_s(&self, k: u64) -> f64 {
        self.first_s + k as f64 * self.every_s
    }

    /// Turn `k`'s heading change, radians (positive to the left).
    fn angle(&self, k: u64) -> f64 {
        let sign = if self.alternate && k % 2 == 1 {
            -1.0
        } else {
            1.0
        };
        sign * self.angle_deg.to_radians()
    }

    /// The walker's yaw rate `t` seconds after the walk's first scan, rad/s (positive to the
    /// left).
    pub fn yaw_rate(&self, t: f64) -> f64 {
        match self.turn_at(t) {
            Some((k, _)) => self.angle(k) / self.duration_s,
            None => 0.0,
        }
    }

    /// The walker's heading `t` seconds after the walk's first scan, radians from its initial
    /// heading (positive to the left): the yaw rate integrated exactly.
    pub fn heading(&self, t: f64) -> f64 {
        if t <= self.first_s {
            return 0.0;
        }
        // Turns started so far: 0..=last.
        let last = ((t - self.first_s) / self.every_s).floor() as u64;
        let done: f64 = (0..last).map(|k| self.angle(k)).sum();
        let into = ((t - self.start_s(last)) / self.duration_s).min(1.0);
        done + self.angle(last) * into
    }

    /// The turn under way at `t`: its index and how far through it is, in `[0, 1)`.
    fn turn_at(&self, t: f64) -> Option<(u64, f64)> {
        if t < self.first_s {
            return None;
        }
        let k = ((t - self.first_s) / self.every_s).floor() as u64;
        let into = (t - self.start_s(k)) / self.duration_s;
        (into < 1.0).then_some((k, into))
    }

    /// Checks the schedule: times finite and positive, turns that do not overlap, at most
    /// [`MAX_YAW_RATE_DEG_S`].
    pub fn validate(&self) -> Result<(), WalkerError> {
        check_in("turns.first_s", self.first_s, 0.0, 1e6)?;
        check_in("turns.duration_s", self.duration_s, 0.2, 600.0)?;
        check_in("turns.every_s", self.every_s, self.duration_s, 1e6)?;
        check_in("turns.angle_deg", self.angle_deg, -720.0, 720.0)?;
        let rate = self.angle_deg.abs() / self.duration_s;
        if rate > MAX_YAW_RATE_DEG_S {
            return Err(WalkerError::InvalidOption {
                name: "turns.angle_deg",
                value: self.angle_deg.to_string(),
                expected: format!(
                    "at most {MAX_YAW_RATE_DEG_S}°/s over turns.duration_s = {} s",
                    self.duration_s
                ),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_turn_schedule_integrates_its_yaw_rate() {
        let t = TurnOptions {
            first_s: 2.0,
            every_s: 10.0,
            angle_deg: 90.0,
            duration_s: 4.0,
            alternate: true,
        };
        let w = 90f64.to_radians() / 4.0;
        assert_eq!(t.yaw_rate(1.9), 0.0);
        assert_eq!(t.yaw_rate(2.0), w);
        assert_eq!(t.yaw_rate(5.9), w);
        assert_eq!(t.yaw_rate(6.1), 0.0);
        assert_eq!(t.yaw_rate(13.0), -w, "the second turn goes right");
        assert_eq!(t.yaw_rate(23.0), w);
        assert_eq!(t.heading(2.0), 0.0);
        assert!((t.heading(4.0) - 2.0 * w).abs() < 1e-12);
        assert!((t.heading(9.0) - 4.0 * w).abs() < 1e-12);
        assert!((t.heading(13.0) - 3.0 * w).abs() < 1e-12);
        assert!(t.heading(20.0).abs() < 1e-12, "back to the start");
        // A numerical integral of the rate agrees everywhere.
        let (mut sum, dt) = (0.0, 1e-3);
        for i in 0..30_000 {
            sum += t.yaw_rate((i as f64 + 0.5) * dt) * dt;
            if i % 997 == 0 {
                let at = (i + 1) as f64 * dt;
                assert!((sum - t.heading(at)).abs() < 2.0 * w * dt, "{at}");
            }
        }
        let same = TurnOptions {
            alternate: false,
            ..t
        };
        assert!((same.heading(30.0) - 3.0 * 4.0 * w).abs() < 1e-12);
    }
}
