//! The simulated sensor: a sans-IO state machine from request bytes to reply bytes.

use crate::config::{Faults, LineEnd, SimConfig};
use crate::error::SimError;
use crate::profile::{Profile, StatusState};
use crate::reply::BlockWriter;
use crate::scan::{encode_scan, last_scan, sanitize, scan_time};
use crate::source::{RangeSource, StaticRoom};
use crate::timer::SensorTimer;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use scip::codec::encode;
use scip::{Command, Request, RequestError, ScanEncoding, ScanRange};
use std::time::{Duration, Instant};

/// Longest request line kept; the rest of a longer line is dropped (the line is answered with
/// the error its kept part earns, always a failure since no valid request is this long).
const MAX_LINE: usize = 256;

/// Bit rates `SS` accepts.
const BIT_RATES: [u32; 7] = [19_200, 38_400, 57_600, 115_200, 250_000, 500_000, 750_000];

/// Bit rate after boot and `RS`.
const DEFAULT_BAUD: u32 = 19_200;

/// Which protocol the sensor is speaking.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// SCIP 1.1 after boot: every request but `SCIP2.0` gets the 1-character status `E`.
    Scip11,
    /// SCIP 2.0, the normal mode.
    Scip20,
    /// Time-adjust mode (`TM0`): only `TM` requests are accepted.
    TimeAdjust,
}

/// Counters of what the simulator did, for tests and logs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SimStats {
    /// Request lines answered (empty lines are not counted).
    pub requests: u64,
    /// Replies with an error status.
    pub error_replies: u64,
    /// Scan blocks sent by `MD`/`MS`/`ME`.
    pub scans_sent: u64,
    /// Scan blocks sent with a corrupted line sum.
    pub corrupted_scans: u64,
    /// Connections dropped by fault injection.
    pub drops: u64,
    /// Stalls started by fault injection.
    pub stalls: u64,
    /// Input bytes discarded during stalls.
    pub discarded_bytes: u64,
    /// Request lines left unanswered by [`Faults::ignored_while_streaming`].
    pub ignored_requests: u64,
    /// Connections served by a transport ([`crate::serve_connection`]).
    pub connections: u64,
}

/// An active `MD`/`MS`/`ME` request.
#[derive(Debug, Clone)]
struct Stream {
    encoding: ScanEncoding,
    range: ScanRange,
    skip: u8,
    /// Scans still to send; `None` for an unlimited (`00`) request.
    remaining: Option<u8>,
    /// The request as received; each scan's echo is it with the remaining count.
    request: scip::Request,
    /// Number of the next scan to consider.
    next_scan: u64,
    /// Scans still to skip before the next one is sent.
    skip_left: u8,
}

/// A simulated Hokuyo sensor.
///
/// Sans-IO: [`SimSensor::receive`] takes request bytes and appends replies, [`SimSensor::poll`]
/// appends the scans that became due; both take `now`, the time since boot, so tests can drive
/// the sensor with any clock. [`crate::serve_connection`], [`crate::TcpServer`] and
/// [`crate::PtyServer`] run it over real transports in real time.
pub struct SimSensor {
    profile: Profile,
    serial: String,
    faults: Faults,
    timer: SensorTimer,
    source: Box<dyn RangeSource>,
    mode: Mode,
    boot_mode: Mode,
    timer_start_ms: u32,
    line_end: LineEnd,
    requests: Option<Vec<String>>,
    laser_on: bool,
    motor_level: u8,
    high_sensitivity: bool,
    baud: u32,
    stream: Option<Stream>,
    line: Vec<u8>,
    after_cr: bool,
    rng: StdRng,
    stall_until: Option<Duration>,
    stall_done: bool,
    next_drop_at: Option<u64>,
    disconnect: bool,
    stats: SimStats,
    raw: Vec<u32>,
    intensities: Vec<u32>,
    chars: Vec<u8>,
    boot: Instant,
}

impl std::fmt::Debug for SimSensor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimSensor")
            .field("model", &self.profile.model)
            .field("mode", &self.mode)
            .field("laser_on", &self.laser_on)
            .field("streaming", &self.stream.is_some())
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl SimSensor {
    /// A sensor in the default [`StaticRoom`].
    pub fn new(config: SimConfig) -> Result<SimSensor, SimError> {
        SimSensor::with_source(config, Box::new(StaticRoom::default()))
    }

    /// A sensor whose ranges come from `source`.
    pub fn with_source(
        config: SimConfig,
        source: Box<dyn RangeSource>,
    ) -> Result<SimSensor, SimError> {
        config.validate()?;
        let profile = Profile::of(config.model);
        let steps = profile.parameters.amax as usize + 1;
        let mode = match (config.boot_scip11, config.boot_time_adjust) {
            (true, _) => Mode::Scip11,
            (_, true) => Mode::TimeAdjust,
            _ => Mode::Scip20,
        };
        Ok(SimSensor {
            serial: config.serial.unwrap_or_else(|| profile.serial.to_string()),
            profile,
            timer: SensorTimer::new(config.timer_start_ms),
            source,
            mode,
            boot_mode: mode,
            timer_start_ms: config.timer_start_ms,
            line_end: config.line_end,
            requests: config.log_requests.then(Vec::new),
            laser_on: false,
            motor_level: 0,
            high_sensitivity: false,
            baud: DEFAULT_BAUD,
            stream: None,
            line: Vec::with_capacity(64),
            after_cr: false,
            rng: StdRng::seed_from_u64(config.faults.seed),
            stall_until: None,
            stall_done: false,
            next_drop_at: config.faults.drop_after_scans,
            faults: config.faults,
            disconnect: false,
            stats: SimStats::default(),
            raw: vec![0; steps],
            intensities: vec![0; steps],
            chars: Vec::with_capacity(6 * steps),
            boot: Instant::now(),
        })
    }

    /// The model's identity and parameters.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// The protocol mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Whether the laser is on.
    pub fn laser_on(&self) -> bool {
        self.laser_on
    }

    /// Whether an `MD`/`MS`/`ME` request is being served.
    pub fn is_streaming(&self) -> bool {
        self.stream.is_some()
    }

    /// What the sensor did so far.
    pub fn stats(&self) -> SimStats {
        self.stats
    }

    /// The sensor timer at boot-relative time `now`.
    pub fn timer_ms(&self, now: Duration) -> u32 {
        self.timer.read(now)
    }

    /// Wall-clock time since the sensor was created: the `now` real-time transports pass.
    pub fn uptime(&self) -> Duration {
        self.boot.elapsed()
    }

    /// Every request line received so far (line ends stripped, empty lines included), in order,
    /// when [`SimConfig::log_requests`] is set; otherwise empty.
    pub fn requests(&self) -> &[String] {
        self.requests.as_deref().unwrap_or(&[])
    }

    /// Whether fault injection asked for the connection to be closed (reading clears the flag).
    pub fn take_disconnect(&mut self) -> bool {
        std::mem::take(&mut self.disconnect)
    }

    /// Tells the sensor its client went away: streaming stops and the laser goes off, as on an
    /// Ethernet sensor whose connection closes. The timer keeps running. A stall ends here if
    /// [`Faults::stall_ends_with_connection`] says so.
    pub fn connection_closed(&mut self) {
        self.stream = None;
        self.laser_on = false;
        self.line.clear();
        self.after_cr = false;
        if self.faults.stall_ends_with_connection {
            self.stall_until = None;
        }
    }

    /// Counts a client connection (called by [`crate::serve_connection`]).
    pub(crate) fn connection_opened(&mut self) {
        self.stats.connections += 1;
    }

    /// Boots again as configured: boot mode, timer from its start value at `now`, laser off.
    fn reboot(&mut self, now: Duration) {
        self.connection_closed();
        self.mode = self.boot_mode;
        self.timer.restart(now, self.timer_start_ms);
        self.motor_level = 0;
        self.high_sensitivity = false;
        self.baud = DEFAULT_BAUD;
    }

    /// Whether the sensor is stalled (fault injection) at `now`.
    pub fn is_stalled(&self, now: Duration) -> bool {
        self.stall_until.is_some_and(|until| now < until)
    }

    /// Feeds request bytes received at `now`; replies are appended to `out`. Lines end with LF,
    /// CR or CRLF; empty lines are ignored.
    pub fn receive(&mut self, now: Duration, input: &[u8], out: &mut Vec<u8>) {
        if self.is_stalled(now) {
            self.stats.discarded_bytes += input.len() as u64;
            return;
        }
        for &byte in input {
            let after_cr = std::mem::take(&mut self.after_cr);
            match byte {
                b'\n' if after_cr => {}
                b'\n' | b'\r' => {
                    self.after_cr = byte == b'\r';
                    let line = std::mem::take(&mut self.line);
                    self.handle_line(now, &line, out);
                    self.line = line;
                    self.line.clear();
                }
                _ if self.line.len() < MAX_LINE => self.line.push(byte),
                _ => {}
            }
        }
    }

    /// Appends every scan block due by `now` to `out`.
    pub fn poll(&mut self, now: Duration, out: &mut Vec<u8>) {
        if let Some(until) = self.stall_until {
            if now < until {
                return;
            }
            self.stall_until = None;
            // Scans that fell into the stall are lost, as on a sensor that hung.
            let next = last_scan(now, self.profile.parameters.scan_rpm) + 1;
            if let Some(stream) = &mut self.stream {
                stream.next_scan = next;
            }
        }
        while self.scan_due(now) {
            self.send_next_scan(out);
            if self.fault_after_scan(now) {
                return;
            }
        }
    }

    /// Boot-relative time at which [`SimSensor::poll`] has something to do next, if anything.
    pub fn next_deadline(&self) -> Option<Duration> {
        if let Some(until) = self.stall_until {
            return Some(until);
        }
        let rpm = self.profile.parameters.scan_rpm;
        self.stream.as_ref().map(|s| scan_time(s.next_scan, rpm))
    }

    fn scan_due(&self, now: Duration) -> bool {
        let rpm = self.profile.parameters.scan_rpm;
        self.stream
            .as_ref()
            .is_some_and(|s| scan_time(s.next_scan, rpm) <= now)
    }

    /// Triggers drops and stalls once enough scans were sent; true if one fired.
    fn fault_after_scan(&mut self, now: Duration) -> bool {
        let sent = self.stats.scans_sent;
        if self.next_drop_at == Some(sent) {
            self.next_drop_at = match (self.faults.drop_repeatedly, self.faults.drop_after_scans) {
                (true, Some(n)) => Some(sent + n),
                _ => None,
            };
            self.stats.drops += 1;
            if self.faults.reboot_on_drop {
                self.reboot(now);
            } else {
                self.connection_closed();
            }
            self.disconnect = true;
            return true;
        }
        if !self.stall_done && self.faults.stall_after_scans == Some(sent) {
            self.stall_done = true;
            self.stats.stalls += 1;
            self.stall_until = Some(now + self.faults.stall_for);
            return true;
        }
        false
    }
}

mod commands;

#[cfg(test)]
mod tests;
