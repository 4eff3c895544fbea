//! UTC times as text: the names of files in a recording directory and the `started_utc` field.

/// The civil UTC date and time `(year, month, day, hour, minute, second)` of a UNIX time.
fn civil(unix_s: u64) -> (i64, u32, u32, u32, u32, u32) {
    let days = (unix_s / 86_400) as i64;
    let secs = (unix_s % 86_400) as u32;
    // Days to a proleptic Gregorian date (H. Hinnant's `civil_from_days`).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day, secs / 3600, secs / 60 % 60, secs % 60)
}

/// The file a recording started at `unix_ns` gets in a directory:
/// `ltgad-YYYYMMDDTHHMMSSZ.mcap` (UTC), so names sort by start time.
pub fn file_name_for(unix_ns: u64) -> String {
    let (y, mo, d, h, mi, s) = civil(unix_ns / 1_000_000_000);
    format!("ltgad-{y:04}{mo:02}{d:02}T{h:02}{mi:02}{s:02}Z.mcap")
}

/// RFC 3339 UTC with milliseconds: `2026-12-16T14:05:12.345Z`.
pub(crate) fn rfc3339(unix_ns: u64) -> String {
    let (y, mo, d, h, mi, s) = civil(unix_ns / 1_000_000_000);
    let ms = unix_ns / 1_000_000 % 1000;
    format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{ms:03}Z")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_dates() {
        assert_eq!(file_name_for(0), "ltgad-19700101T000000Z.mcap");
        // 2024-02-29 23:59:59.5 UTC (a leap day).
        let ns = 1_709_251_199_500_000_000;
        assert_eq!(file_name_for(ns), "ltgad-20240229T235959Z.mcap");
        assert_eq!(rfc3339(ns), "2024-02-29T23:59:59.500Z");
        assert_eq!(
            rfc3339(1_798_761_600_000_000_000),
            "2027-01-01T00:00:00.000Z"
        );
    }
}
