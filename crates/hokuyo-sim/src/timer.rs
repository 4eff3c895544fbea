//! The sensor's 24-bit millisecond clock.

use std::time::Duration;

/// Values of the sensor timer run over `0..TIMER_MODULUS` and wrap (every 16,777.216 s): the
/// driver's [`scip::time::SENSOR_TIME_MODULUS`], the one home of the rule.
pub const TIMER_MODULUS: u32 = scip::time::SENSOR_TIME_MODULUS as u32;

/// The 24-bit millisecond timer stamped on every scan and read by `TM1` and `II`.
///
/// Time is passed in as the duration since the simulated sensor booted, so the timer is pure and
/// testable with any clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SensorTimer {
    /// Timer value at `epoch`.
    base_ms: u32,
    /// Boot-relative time at which the timer showed `base_ms`.
    epoch: Duration,
}

impl SensorTimer {
    /// A timer that shows `start_ms` (taken modulo 2^24) at boot.
    pub fn new(start_ms: u32) -> Self {
        SensorTimer {
            base_ms: start_ms % TIMER_MODULUS,
            epoch: Duration::ZERO,
        }
    }

    /// The timer value at boot-relative time `now`.
    pub fn read(&self, now: Duration) -> u32 {
        let elapsed = now.saturating_sub(self.epoch).as_millis() as u64;
        ((u64::from(self.base_ms) + elapsed) % u64::from(TIMER_MODULUS)) as u32
    }

    /// Sets the timer to 0 at `now`, as `RS` does.
    pub fn reset(&mut self, now: Duration) {
        self.restart(now, 0);
    }

    /// Makes the timer show `start_ms` (taken modulo 2^24) at `now`, as a reboot does.
    pub fn restart(&mut self, now: Duration, start_ms: u32) {
        self.base_ms = start_ms % TIMER_MODULUS;
        self.epoch = now;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_milliseconds_and_wraps_at_24_bits() {
        let t = SensorTimer::new(TIMER_MODULUS - 10);
        assert_eq!(t.read(Duration::ZERO), TIMER_MODULUS - 10);
        assert_eq!(t.read(Duration::from_micros(9_999)), TIMER_MODULUS - 1);
        assert_eq!(t.read(Duration::from_millis(10)), 0);
        assert_eq!(t.read(Duration::from_millis(25)), 15);
        assert_eq!(SensorTimer::new(TIMER_MODULUS + 5).read(Duration::ZERO), 5);
    }

    #[test]
    fn reset_restarts_from_zero() {
        let mut t = SensorTimer::new(1000);
        t.reset(Duration::from_millis(500));
        assert_eq!(t.read(Duration::from_millis(500)), 0);
        assert_eq!(t.read(Duration::from_millis(742)), 242);
        t.restart(Duration::from_millis(800), TIMER_MODULUS + 7);
        assert_eq!(t.read(Duration::from_millis(810)), 17);
    }
}
