//! Scan timing and the encoding of scan data.

use crate::profile::{Profile, NO_RETURN_12BIT};
use scip::codec::encode_into;
use scip::{ScanEncoding, ScanRange};
use std::time::Duration;

/// Nanoseconds per minute: a scan lasts `NANOS_PER_MINUTE / SCAN` ns.
const NANOS_PER_MINUTE: u128 = 60_000_000_000;

/// Boot-relative time at which scan number `k` completes (scan 0 completes at boot).
pub fn scan_time(k: u64, scan_rpm: u32) -> Duration {
    let nanos = u128::from(k) * NANOS_PER_MINUTE / u128::from(scan_rpm.max(1));
    Duration::from_nanos(nanos.min(u128::from(u64::MAX)) as u64)
}

/// Number of the last scan completed at boot-relative time `now`.
pub fn last_scan(now: Duration, scan_rpm: u32) -> u64 {
    (now.as_nanos() * u128::from(scan_rpm.max(1)) / NANOS_PER_MINUTE).min(u128::from(u64::MAX))
        as u64
}

/// Replaces the raw ranges of a [`crate::RangeSource`] that a sensor could not report (steps below
/// `AMIN`, values outside `[DMIN, DMAX]`) with the model's no-return code.
pub fn sanitize(profile: &Profile, ranges: &mut [u32]) {
    let p = &profile.parameters;
    let geometry = geom::ScanGeometry::from(p);
    for (step, r) in ranges.iter_mut().enumerate() {
        if (step as u32) < p.amin || !geometry.is_valid_range(*r) {
            *r = profile.no_return;
        }
    }
}

/// Appends the encoded values of one scan (one value per cluster; ME/GE add the intensity after
/// each range) to `out`. `ranges` and `intensities` are indexed by step and already sanitized.
///
/// A cluster reports its smallest valid range (and the intensity of that step), or the first
/// step's error code when none is valid. 2-character encodings cannot carry values above 4095:
/// those become [`NO_RETURN_12BIT`].
pub fn encode_scan(
    profile: &Profile,
    encoding: ScanEncoding,
    range: ScanRange,
    ranges: &[u32],
    intensities: &[u32],
    out: &mut Vec<u8>,
) {
    let p = &profile.parameters;
    let geometry = geom::ScanGeometry::from(p);
    let cluster = usize::from(range.cluster.max(1));
    let (start, end) = (usize::from(range.start), usize::from(range.end));
    let mut first = start;
    while first <= end {
        let last = (first + cluster - 1).min(end);
        let best = (first..=last)
            .filter(|&s| geometry.is_valid_range(ranges[s]))
            .min_by_key(|&s| ranges[s])
            .unwrap_or(first);
        let mut value = ranges[best];
        if encoding == ScanEncoding::Short && value > 0xFFF {
            value = NO_RETURN_12BIT;
        }
        encode_into(value, encoding.width(), out);
        if encoding.has_intensity() {
            encode_into(intensities[best], 3, out);
        }
        first = last + 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scip::Model;

    #[test]
    fn scan_times_follow_the_rotation() {
        assert_eq!(scan_time(1, 600), Duration::from_millis(100));
        assert_eq!(scan_time(3, 2400), Duration::from_millis(75));
        assert_eq!(last_scan(Duration::from_millis(99), 600), 0);
        assert_eq!(last_scan(Duration::from_millis(100), 600), 1);
        // UBG: 2143 rpm, 27.998 ms per scan.
        assert_eq!(scan_time(1000, 2143), Duration::from_nanos(27_998_133_457));
        for now_ms in [0u64, 1, 27, 28, 56, 1_000_000] {
            let now = Duration::from_millis(now_ms);
            let k = last_scan(now, 2143);
            assert!(
                scan_time(k, 2143) <= now && scan_time(k + 1, 2143) > now,
                "{now_ms}"
            );
        }
    }

    #[test]
    fn clusters_report_their_smallest_valid_range() {
        let profile = Profile::of(Model::Utm30lx);
        let mut ranges = vec![1000; 1081];
        ranges[10] = 3; // an error code below DMIN
        ranges[11] = 900;
        ranges[12] = 950;
        ranges[20] = 4; // a cluster of only error codes
        ranges[21] = 70_000; // above DMAX
        sanitize(&profile, &mut ranges);
        assert_eq!(ranges[10], 65533);
        assert_eq!(ranges[21], 65533);
        let intensities: Vec<u32> = (0..1081).collect();
        let mut out = Vec::new();
        let range = ScanRange {
            start: 10,
            end: 21,
            cluster: 10,
        };
        encode_scan(
            &profile,
            ScanEncoding::RangeIntensity,
            range,
            &ranges,
            &intensities,
            &mut out,
        );
        let mut values = Vec::new();
        scip::codec::decode_all(&out, 3, &mut values).unwrap();
        assert_eq!(values, [900, 11, 65533, 20]);
    }

    #[test]
    fn short_encoding_cannot_carry_long_ranges() {
        let profile = Profile::of(Model::Urg04lx);
        let mut ranges = vec![4095; 726];
        ranges[100] = 4096;
        let mut out = Vec::new();
        let range = ScanRange {
            start: 99,
            end: 100,
            cluster: 0,
        };
        encode_scan(&profile, ScanEncoding::Short, range, &ranges, &[], &mut out);
        assert_eq!(out, b"oo00");
    }
}
