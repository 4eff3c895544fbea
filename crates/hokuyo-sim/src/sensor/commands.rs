//! Answering request lines, and sending the scans of a stream.

use super::*;
use crate::config::LineEnd;

/// The motor level a `CR` parameter asks for: `00`-`10` as given, `99` (reset) is `00`; other
/// values are invalid.
fn motor_level(parameter: u8) -> Option<u8> {
    match parameter {
        0..=10 => Some(parameter),
        99 => Some(0),
        _ => None,
    }
}

/// Writes a status-only reply block.
fn status_block(out: &mut Vec<u8>, echo: &[u8], status: [u8; 2], end: LineEnd) {
    BlockWriter::begin(out, echo, end).status(status).end();
}

impl SimSensor {
    /// Answers one complete request line (its end stripped).
    pub(super) fn handle_line(&mut self, now: Duration, line: &[u8], out: &mut Vec<u8>) {
        if let Some(log) = &mut self.requests {
            log.push(String::from_utf8_lossy(line).into_owned());
        }
        let parsed = Request::parse(line);
        if parsed == Err(RequestError::Empty) {
            return;
        }
        let ignored = &self.faults.ignored_while_streaming;
        if self.stream.is_some() && ignored.iter().any(|i| i.as_bytes() == line) {
            self.stats.ignored_requests += 1;
            return;
        }
        self.stats.requests += 1;
        if self.mode == Mode::Scip11 {
            let ok = matches!(&parsed, Ok(r) if r.command == Command::Scip20);
            if ok {
                self.mode = Mode::Scip20;
            } else {
                self.stats.error_replies += 1;
            }
            BlockWriter::begin(out, line, self.line_end)
                .status11(if ok { b'0' } else { b'E' })
                .end();
            return;
        }
        let status = match parsed {
            Err(err) => {
                log::debug!("request {:?}: {err}", String::from_utf8_lossy(line));
                err.status().unwrap_or(*b"0E")
            }
            Ok(request) => match self.answer(now, &request, line, out) {
                None => return,
                Some(status) => status,
            },
        };
        if status != *b"00" {
            self.stats.error_replies += 1;
        }
        status_block(out, line, status, self.line_end);
    }

    /// Carries out a parsed request. Replies with data are written here (returning `None`);
    /// status-only replies are returned for the caller to write.
    fn answer(
        &mut self,
        now: Duration,
        request: &Request,
        line: &[u8],
        out: &mut Vec<u8>,
    ) -> Option<[u8; 2]> {
        use Command::*;
        let time_command = matches!(request.command, TimeEnter | TimeRead | TimeLeave);
        if self.mode == Mode::TimeAdjust && !time_command {
            return Some(*b"0E");
        }
        let profile = &self.profile;
        Some(match request.command {
            Version => {
                let fields = profile.version_fields(&self.serial);
                return self.fields_block(out, line, fields);
            }
            Parameters => return self.fields_block(out, line, profile.parameter_fields()),
            Info => {
                let state = StatusState {
                    laser_on: self.laser_on,
                    motor_level: self.motor_level,
                    high_sensitivity: self.high_sensitivity,
                    baud: self.baud,
                    timer_ms: self.timer.read(now),
                };
                return self.fields_block(out, line, profile.status_fields(&state));
            }
            LaserOn if self.laser_on => *b"02",
            LaserOn => {
                self.laser_on = true;
                *b"00"
            }
            Quit => {
                if self.stream.is_some() {
                    for _ in 0..self.faults.blocks_in_flight_at_quit {
                        self.send_next_scan(out);
                    }
                }
                self.stream = None;
                self.laser_on = false;
                *b"00"
            }
            Reset => {
                self.stream = None;
                self.laser_on = false;
                self.motor_level = 0;
                self.high_sensitivity = false;
                self.baud = DEFAULT_BAUD;
                self.timer.reset(now);
                *b"00"
            }
            TimeEnter if self.stream.is_some() => *b"10",
            TimeEnter if self.mode == Mode::TimeAdjust => *b"02",
            TimeEnter => {
                self.laser_on = false;
                self.mode = Mode::TimeAdjust;
                *b"00"
            }
            TimeRead if self.mode != Mode::TimeAdjust => *b"04",
            TimeRead => {
                let mut block = BlockWriter::begin(out, line, self.line_end).status(*b"00");
                block.line(&encode(self.timer.read(now), 4));
                block.end();
                return None;
            }
            TimeLeave if self.mode != Mode::TimeAdjust => *b"03",
            TimeLeave => {
                self.mode = Mode::Scip20;
                *b"00"
            }
            BitRate(_) if profile.ethernet => *b"0F",
            BitRate(rate) if !BIT_RATES.contains(&rate) => *b"02",
            BitRate(rate) if rate == self.baud => *b"03",
            BitRate(rate) => {
                self.baud = rate;
                *b"00"
            }
            MotorSpeed(_) if !profile.motor_speed => *b"04",
            MotorSpeed(level) => match motor_level(level) {
                None => *b"01",
                Some(level) if level == self.motor_level => *b"03",
                Some(level) => {
                    self.motor_level = level;
                    *b"00"
                }
            },
            HighSensitivity(_) if !profile.high_sensitivity => *b"03",
            HighSensitivity(on) if on == self.high_sensitivity => *b"02",
            HighSensitivity(on) => {
                self.high_sensitivity = on;
                *b"00"
            }
            Single { encoding, range } => {
                if let Some(status) = self.check_scan(encoding, range) {
                    return Some(status);
                }
                if !self.laser_on {
                    return Some(*b"10");
                }
                let k = last_scan(now, self.profile.parameters.scan_rpm);
                let block = BlockWriter::begin(out, line, self.line_end).status(*b"00");
                self.scan_block(k, encoding, range, block).end();
                return None;
            }
            Stream {
                encoding,
                range,
                skip,
                count,
            } => {
                if let Some(status) = self.check_scan(encoding, range) {
                    return Some(status);
                }
                self.laser_on = true;
                self.stream = Some(super::Stream {
                    encoding,
                    range,
                    skip,
                    remaining: (count > 0).then_some(count),
                    request: request.clone(),
                    next_scan: last_scan(now, self.profile.parameters.scan_rpm) + 1,
                    skip_left: 0,
                });
                *b"00"
            }
            Scip20 => *b"0E",
        })
    }

    /// The status a scan request's range or encoding earns, if it cannot be served.
    fn check_scan(&self, encoding: ScanEncoding, range: ScanRange) -> Option<[u8; 2]> {
        if encoding.has_intensity() && !self.profile.intensity {
            Some(*b"0E")
        } else if u32::from(range.end) > self.profile.parameters.amax {
            Some(*b"04")
        } else if range.end < range.start {
            Some(*b"05")
        } else {
            None
        }
    }

    fn fields_block(
        &self,
        out: &mut Vec<u8>,
        line: &[u8],
        fields: Vec<(&'static str, String)>,
    ) -> Option<[u8; 2]> {
        let mut block = BlockWriter::begin(out, line, self.line_end).status(*b"00");
        for (key, value) in &fields {
            block.field(key, value);
        }
        block.end();
        None
    }

    /// Writes the time-stamp and data lines of scan `k` into `block`.
    fn scan_block<'a>(
        &mut self,
        k: u64,
        encoding: ScanEncoding,
        range: ScanRange,
        mut block: BlockWriter<'a>,
    ) -> BlockWriter<'a> {
        let params = &self.profile.parameters;
        let t = scan_time(k, params.scan_rpm);
        let t_ms = t.as_millis() as u64;
        self.source.ranges(t_ms, params, &mut self.raw);
        if encoding.has_intensity() {
            self.source
                .intensities(t_ms, params, &self.raw, &mut self.intensities);
        }
        sanitize(&self.profile, &mut self.raw);
        self.chars.clear();
        encode_scan(
            &self.profile,
            encoding,
            range,
            &self.raw,
            &self.intensities,
            &mut self.chars,
        );
        block.line(&encode(self.timer.read(t), 4));
        block.data(&self.chars);
        block
    }

    /// Sends the next scan of the stream, or skips it; ends a finite stream after its last scan.
    pub(super) fn send_next_scan(&mut self, out: &mut Vec<u8>) {
        let Some(stream) = &mut self.stream else {
            return;
        };
        let k = stream.next_scan;
        stream.next_scan += 1;
        if stream.skip_left > 0 {
            stream.skip_left -= 1;
            return;
        }
        stream.skip_left = stream.skip;
        let remaining = stream.remaining.map(|r| r - 1);
        stream.remaining = remaining;
        // The scan's echo is the request with the count field replaced by the scans still to
        // come, written by the driver's own request encoder.
        let mut request = stream.request.clone();
        if let Command::Stream { count, .. } = &mut request.command {
            *count = remaining.unwrap_or(0);
        }
        let mut echo = Vec::with_capacity(32);
        request
            .encode_into(&mut echo)
            .expect("a parsed stream request with a smaller count encodes");
        echo.pop(); // the line end
        let (encoding, range) = (stream.encoding, stream.range);
        if remaining == Some(0) {
            self.stream = None;
            self.laser_on = false;
        }
        let block = BlockWriter::begin(out, &echo, self.line_end).status(*b"99");
        let mut block = self.scan_block(k, encoding, range, block);
        let n = self.stats.scans_sent;
        // Lines after the status: the time stamp, then the data.
        let mut targets = Vec::new();
        if self.faults.corrupt_time_stamp_of.contains(&n) {
            targets.push(0);
        }
        if self.faults.corrupt_data_of.contains(&n) {
            targets.push(1);
        }
        let rate = self.faults.checksum_error_rate;
        if rate > 0.0 && self.rng.random_bool(rate) {
            targets.push(self.rng.random_range(0..block.line_sums().len()));
        }
        targets.sort_unstable();
        targets.dedup();
        for &line in &targets {
            if let Some(&at) = block.line_sums().get(line) {
                block.corrupt_sum(at);
            }
        }
        if !targets.is_empty() {
            self.stats.corrupted_scans += 1;
        }
        block.end();
        self.stats.scans_sent += 1;
    }
}
