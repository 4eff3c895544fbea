//! Scan replies (sans-IO): `GS/GD/GE` and `MS/MD/ME` blocks decoded into a reusable [`Scan`].
//!
//! The layout comes from the block's own echo. Status, time-stamp and every data line must carry a
//! matching sum; data lines are stripped of their sums and concatenated before values are sliced,
//! since a value may straddle two lines. Decoding into an existing [`Scan`] reuses its buffers, so
//! the steady state allocates nothing.

use crate::codec::{decode, decode_all, decode_pairs};
use crate::framer::Block;
use crate::reply::{checked, echo_text, parse_status, ReplyError, Status};
use crate::request::{Command, Request, ScanEncoding, ScanRange};

/// One scan as sent by the sensor, plus the times the host attached to it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Scan {
    /// Value encoding of the command that produced it.
    pub encoding: ScanEncoding,
    /// Steps covered and cluster size.
    pub range: ScanRange,
    /// Scans still to come after this one (the echo's count field; 0 for single scans and for
    /// unlimited streams).
    pub remaining: u8,
    /// Sensor time stamp, 24-bit milliseconds as sent.
    pub timestamp: u32,
    /// Sensor time in milliseconds, unwrapped to 64 bits by the [`crate::Device`] (else equal to
    /// `timestamp`).
    pub sensor_time_ms: u64,
    /// Host receive time in nanoseconds since the UNIX epoch (system clock), taken when the read
    /// that completed the block returned; 0 if decoded outside a [`crate::Device`].
    pub host_time_ns: u64,
    /// Ranges in millimetres, one per value. Values below `DMIN` or above `DMAX` are error codes
    /// (no return); `ltgad-geom` owns that test and the step-to-angle mapping.
    pub ranges: Vec<u32>,
    /// Intensities (only for `GE`/`ME`), one per value; empty otherwise.
    pub intensities: Vec<u32>,
    joined: Vec<u8>,
}

impl Default for Scan {
    fn default() -> Scan {
        Scan {
            encoding: ScanEncoding::Range,
            range: ScanRange {
                start: 0,
                end: 0,
                cluster: 0,
            },
            remaining: 0,
            timestamp: 0,
            sensor_time_ms: 0,
            host_time_ns: 0,
            ranges: Vec::new(),
            intensities: Vec::new(),
            joined: Vec::new(),
        }
    }
}

/// What a scan-command reply block turned out to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScanReply {
    /// The acknowledgement of a stream request (`00`, no data).
    Ack,
    /// A scan, now held in the [`Scan`].
    Scan,
}

/// The command an echo line names, ignoring its tag (no allocation).
pub fn echo_command(echo: &[u8]) -> Option<Command> {
    let body = echo.split(|&b| b == b';').next().unwrap_or(echo);
    Request::parse(body).ok().map(|r| r.command)
}

impl Scan {
    /// An empty scan, to decode into.
    pub fn new() -> Scan {
        Scan::default()
    }

    /// Bearing of value `i` in sensor steps (the first step of its cluster).
    pub fn step(&self, i: usize) -> u32 {
        u32::from(self.range.start) + i as u32 * u32::from(self.range.cluster.max(1))
    }

    /// Decodes a scan-command reply block into `self`, reusing its buffers.
    ///
    /// `Ack` leaves the scan untouched. On error the scan's contents are unspecified.
    pub fn decode(&mut self, block: &Block<'_>) -> Result<ScanReply, ReplyError> {
        let echo = block.echo();
        let bad = |reason: String| ReplyError::BadData {
            echo: echo_text(echo),
            reason,
        };
        let (encoding, range, remaining, stream) = match echo_command(echo) {
            Some(Command::Single { encoding, range }) => (encoding, range, 0, false),
            Some(Command::Stream {
                encoding,
                range,
                count,
                ..
            }) => (encoding, range, count, true),
            _ => return Err(bad("echo is not a scan command".into())),
        };
        let status_line = block.line(1).ok_or_else(|| ReplyError::TooShort {
            echo: echo_text(echo),
            expected: 2,
            found: block.len(),
        })?;
        let status = parse_status(echo, status_line)?;
        if stream && status == Status::OK && block.len() == 2 {
            return Ok(ScanReply::Ack);
        }
        // Streams send data with `99`; single scans with `00` (a few firmwares use `99` there too).
        let data_ok = status == Status::SCAN || (!stream && status == Status::OK);
        if !data_ok {
            return Err(ReplyError::Status {
                echo: echo_text(echo),
                status,
            });
        }
        if block.len() < 4 {
            return Err(ReplyError::TooShort {
                echo: echo_text(echo),
                expected: 4,
                found: block.len(),
            });
        }
        let stamp = checked(echo, 2, block.line(2).unwrap_or_default())?;
        if stamp.len() != 4 {
            return Err(bad(format!(
                "time stamp of {} characters, expected 4",
                stamp.len()
            )));
        }
        self.timestamp = decode(stamp).map_err(|e| bad(format!("time stamp: {e}")))?;
        self.joined.clear();
        for (i, line) in block.lines().enumerate().skip(3) {
            self.joined.extend_from_slice(checked(echo, i, line)?);
        }
        let count = range.value_count();
        let per = encoding.chars_per_value();
        if range.end < range.start || self.joined.len() != count * per {
            return Err(bad(format!(
                "{} data characters, expected {} values x {per}",
                self.joined.len(),
                count
            )));
        }
        self.encoding = encoding;
        self.range = range;
        self.remaining = remaining;
        self.sensor_time_ms = u64::from(self.timestamp);
        let decoded = if encoding.has_intensity() {
            decode_pairs(
                &self.joined,
                encoding.width(),
                &mut self.ranges,
                &mut self.intensities,
            )
        } else {
            self.intensities.clear();
            decode_all(&self.joined, encoding.width(), &mut self.ranges)
        };
        decoded.map_err(|e| bad(format!("data: {e}")))?;
        Ok(ScanReply::Scan)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::framer::Framer;

    /// Frames `bytes` (one block) and decodes it.
    fn decode_bytes(bytes: &[u8]) -> Result<(ScanReply, Scan), ReplyError> {
        let mut framer = Framer::default();
        let mut out = None;
        framer.feed(bytes, |b| {
            let mut scan = Scan::new();
            out = Some(scan.decode(&b.unwrap()).map(|r| (r, scan)));
        });
        out.expect("one block")
    }

    #[test]
    fn gd_from_the_spec() {
        let (r, scan) = decode_bytes(
            b"GD0000001000;GD00000999\n00P\nG]\\VF\n06306J06_07407607106i06i06i075070n\n\n",
        )
        .unwrap();
        assert_eq!(r, ScanReply::Scan);
        assert_eq!(scan.timestamp, 6_216_486);
        assert_eq!(
            scan.ranges,
            [387, 410, 431, 452, 454, 449, 441, 441, 441, 453, 448]
        );
        assert!(scan.intensities.is_empty());
        assert_eq!((scan.step(0), scan.step(10), scan.remaining), (0, 10, 0));
    }

    #[test]
    fn me_ack_and_scan_from_the_spec() {
        let (r, _) = decode_bytes(b"ME0100011000003;ME00000222\n00P\n\n").unwrap();
        assert_eq!(r, ScanReply::Ack);
        let (r, scan) = decode_bytes(
            b"ME0100011000001;ME00000222\n99b\niSH[O\n0Id06k0J:06l0IY064?om000?om0000K10670Kd06G0M@06K0Mg06f0M^06X0Mh0G\n6Hn\n\n",
        )
        .unwrap();
        assert_eq!(r, ScanReply::Scan);
        assert_eq!(scan.remaining, 1);
        assert_eq!(
            scan.ranges,
            [1652, 1674, 1641, 65533, 65533, 1729, 1780, 1872, 1911, 1902, 1912]
        );
        assert_eq!(
            scan.intensities,
            [443, 444, 388, 0, 0, 391, 407, 411, 438, 424, 408]
        );
        assert_eq!((scan.step(0), scan.step(10)), (100, 110));
    }

    #[test]
    fn md_from_the_spec() {
        let (_, scan) = decode_bytes(
            b"MD0100011000001;MD00000222\n99b\nCl21B\n?om?om?om?om?om?om?om?om?om0JH0JJi\n\n",
        )
        .unwrap();
        let mut want = vec![65533; 9];
        want.extend([1688, 1690]);
        assert_eq!(scan.ranges, want);
    }

    #[test]
    fn corruption_is_rejected() {
        let good =
            b"MD0100011000001;MD00000222\n99b\nCl21B\n?om?om?om?om?om?om?om?om?om0JH0JJi\n\n";
        let flip = |at: usize| {
            let mut b = good.to_vec();
            b[at] ^= 0x01;
            decode_bytes(&b)
        };
        let data = good.len() - 10;
        assert!(matches!(
            flip(data),
            Err(ReplyError::Checksum { line: 3, .. })
        ));
        assert!(matches!(
            flip(33),
            Err(ReplyError::Checksum { line: 2, .. })
        ));
        assert!(matches!(
            flip(28),
            Err(ReplyError::Checksum { line: 1, .. })
        ));
        let short = b"MD0100011000001;MD00000222\n99b\nCl21B\n?om?om0JH0JJl\n\n";
        assert!(matches!(
            decode_bytes(short),
            Err(ReplyError::BadData { .. })
        ));
        let md_with_00 =
            b"MD0100011000001;MD00000222\n00P\nCl21B\n?om?om?om?om?om?om?om?om?om0JH0JJi\n\n";
        let err = decode_bytes(md_with_00).unwrap_err();
        assert!(
            matches!(
                err,
                ReplyError::Status {
                    status: Status::OK,
                    ..
                }
            ),
            "{err}"
        );
        let refused = b"GD0000001000\n10Q\n\n";
        let err = decode_bytes(refused).unwrap_err();
        assert_eq!(
            err,
            ReplyError::Status {
                echo: "GD0000001000".into(),
                status: Status(*b"10")
            }
        );
    }
}
