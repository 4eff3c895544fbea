//! Time: host clock, 24-bit sensor time-stamp unwrapping and host/sensor offset estimation.
//!
//! Host times in this crate are nanoseconds since the UNIX epoch from the system clock
//! ([`unix_now_ns`]), so they can be written to logs and recordings as they are.

use std::time::{SystemTime, UNIX_EPOCH};

/// Sensor time stamps count milliseconds modulo 2^24 (about 4 h 40 min).
pub const SENSOR_TIME_MODULUS: u64 = 1 << 24;

/// The host clock: nanoseconds since the UNIX epoch (0 if the clock is before 1970).
pub fn unix_now_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

/// Turns 24-bit sensor time stamps into a 64-bit millisecond count.
///
/// Each stamp moves the count by the shortest signed step (mod 2^24) from the previous one, so a
/// wrap adds 2^24 and a slightly older stamp steps back. Reset it when the sensor's timer is reset
/// (`RS`, reboot, reconnect).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Unwrapper {
    last: Option<u32>,
    total: u64,
}

impl Unwrapper {
    /// A fresh unwrapper; the first stamp is taken as is.
    pub fn new() -> Unwrapper {
        Unwrapper::default()
    }

    /// Forgets the history; the next stamp is taken as is.
    pub fn reset(&mut self) {
        *self = Unwrapper::default();
    }

    /// The unwrapped time of `stamp` (its low 24 bits are used).
    pub fn unwrap(&mut self, stamp: u32) -> u64 {
        let stamp = stamp & (SENSOR_TIME_MODULUS as u32 - 1);
        match self.last {
            None => self.total = u64::from(stamp),
            Some(last) => {
                let delta = u64::from(stamp.wrapping_sub(last)) % SENSOR_TIME_MODULUS;
                if delta < SENSOR_TIME_MODULUS / 2 {
                    self.total += delta;
                } else {
                    self.total = self.total.saturating_sub(SENSOR_TIME_MODULUS - delta);
                }
            }
        }
        self.last = Some(stamp);
        self.total
    }
}

/// One `TM1` exchange: host send and receive times around a sensor time reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeSample {
    /// Host time just before the request was written (ns since the UNIX epoch).
    pub host_send_ns: u64,
    /// Host time when the reply was read (ns since the UNIX epoch).
    pub host_recv_ns: u64,
    /// Sensor time in the reply, unwrapped (ms).
    pub sensor_ms: u64,
}

impl TimeSample {
    /// `sensor − host midpoint` in nanoseconds.
    pub fn offset_ns(&self) -> i64 {
        let mid = (u128::from(self.host_send_ns) + u128::from(self.host_recv_ns)) / 2;
        (i128::from(self.sensor_ms) * 1_000_000 - mid as i128) as i64
    }
}

/// The result of a time synchronisation: how sensor time maps to host time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimeSync {
    /// Median of `sensor_ms − host midpoint` over the samples, in nanoseconds.
    pub offset_ns: i64,
    /// Median round trip of the `TM1` exchanges, in nanoseconds.
    pub round_trip_ns: u64,
    /// Largest minus smallest offset over the samples, in nanoseconds.
    pub spread_ns: u64,
    /// Samples used.
    pub samples: usize,
}

impl TimeSync {
    /// Estimates the offset from samples (median). `None` without samples.
    pub fn from_samples(samples: &[TimeSample]) -> Option<TimeSync> {
        if samples.is_empty() {
            return None;
        }
        let mut offsets: Vec<i64> = samples.iter().map(TimeSample::offset_ns).collect();
        offsets.sort_unstable();
        let mut trips: Vec<u64> = samples
            .iter()
            .map(|s| s.host_recv_ns.saturating_sub(s.host_send_ns))
            .collect();
        trips.sort_unstable();
        Some(TimeSync {
            offset_ns: median(&offsets),
            round_trip_ns: trips[trips.len() / 2],
            spread_ns: offsets[offsets.len() - 1].abs_diff(offsets[0]),
            samples: samples.len(),
        })
    }

    /// The host time (ns since the UNIX epoch) at which the sensor's clock read `sensor_ms`.
    pub fn host_time_ns(&self, sensor_ms: u64) -> u64 {
        let host = i128::from(sensor_ms) * 1_000_000 - i128::from(self.offset_ns);
        host.clamp(0, i128::from(u64::MAX)) as u64
    }
}

fn median(sorted: &[i64]) -> i64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        ((i128::from(sorted[n / 2 - 1]) + i128::from(sorted[n / 2])) / 2) as i64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwraps_across_the_24_bit_wrap() {
        let mut u = Unwrapper::new();
        assert_eq!(u.unwrap(16_777_200), 16_777_200);
        assert_eq!(u.unwrap(16_777_215), 16_777_215);
        assert_eq!(u.unwrap(9), 16_777_216 + 9);
        assert_eq!(u.unwrap(5), 16_777_216 + 5);
        assert_eq!(u.unwrap(16_777_210), 16_777_210);
        assert_eq!(u.unwrap(100), 16_777_216 + 100);
        u.reset();
        assert_eq!(u.unwrap(42), 42);
    }

    #[test]
    fn offset_is_the_median_against_the_midpoint() {
        let base = 1_700_000_000_000_000_000u64;
        let sample = |send_ms: u64, recv_ms: u64, sensor_ms: u64| TimeSample {
            host_send_ns: base + send_ms * 1_000_000,
            host_recv_ns: base + recv_ms * 1_000_000,
            sensor_ms,
        };
        // Sensor clock = host - base + 1000 ms; the third sample has a slow reply.
        let samples = [
            sample(0, 2, 1001),
            sample(10, 12, 1011),
            sample(20, 80, 1021),
        ];
        let sync = TimeSync::from_samples(&samples).unwrap();
        assert_eq!(sync.offset_ns, 1_000_000_000 - base as i64);
        assert_eq!(sync.round_trip_ns, 2_000_000);
        assert_eq!(sync.spread_ns, 29_000_000);
        assert_eq!(sync.host_time_ns(1011), base + 11_000_000);
        assert_eq!(TimeSync::from_samples(&[]), None);
    }
}
