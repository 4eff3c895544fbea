//! A scripted sensor for the device tests: a small SCIP 2.0 responder with switchable faults,
//! run on a thread over the far end of a real pseudo-terminal or TCP connection.
#![allow(dead_code)]

use scip::codec::{checksum, encode_into};
use scip::{Command, Model, Parameters, Request};
use std::io::{ErrorKind, Read, Write};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::Duration;

/// Behaviour switches of a [`Script`]ed sensor.
#[derive(Debug, Clone)]
pub struct Script {
    /// Parameters reported by `PP`.
    pub params: Parameters,
    /// Answer with 1-character SCIP 1.1 statuses until `SCIP2.0` arrives.
    pub scip11: bool,
    /// Start in time-adjust mode (answer `QT` with `0E` until `TM2`).
    pub time_adjust: bool,
    /// Time stamp of the first scan and increment per scan (ms, taken mod 2^24).
    pub first_stamp: u32,
    /// Milliseconds between scans.
    pub stamp_step: u32,
    /// Scan indices (0-based, over the connection) whose first data line gets a wrong sum.
    pub corrupt_data: Vec<usize>,
    /// Scan indices whose time-stamp line gets a wrong sum.
    pub corrupt_stamp: Vec<usize>,
    /// Scan blocks still sent after `QT` arrives during a stream, before its echo.
    pub in_flight_on_quit: usize,
    /// After this many scans: close the connection (`Some`) …
    pub hang_up_after: Option<usize>,
    /// … or go silent while keeping it open.
    pub stall_after: Option<usize>,
    /// Sensor clock in ms for `TM1`: host time since the script started plus this.
    pub tm_offset_ms: u64,
    /// Line end used in replies.
    pub line_end: &'static [u8],
    /// Request lines not answered while a stream runs (the stream goes on).
    pub ignore_while_streaming: Vec<&'static str>,
}

impl Default for Script {
    fn default() -> Script {
        Script {
            params: Model::Ubg04lxF01.parameters(),
            scip11: false,
            time_adjust: false,
            first_stamp: 1000,
            stamp_step: 28,
            corrupt_data: Vec::new(),
            corrupt_stamp: Vec::new(),
            in_flight_on_quit: 0,
            hang_up_after: None,
            stall_after: None,
            tm_offset_ms: 0,
            line_end: b"\n",
            ignore_while_streaming: Vec::new(),
        }
    }
}

/// The range the scripted sensor reports for value `i` of scan `n`.
pub fn range_of(n: usize, i: usize) -> u32 {
    (300 + 7 * i as u32 + 13 * n as u32) % 4000 + 20
}

/// Intensity of value `i` of scan `n`.
pub fn intensity_of(n: usize, i: usize) -> u32 {
    (1000 + 3 * i as u32 + n as u32) % 5000
}

/// Appends a line (payload + sum when `sum`) and the line end.
fn line(out: &mut Vec<u8>, payload: &[u8], sum: bool, end: &[u8]) {
    out.extend_from_slice(payload);
    if sum {
        out.push(checksum(payload));
    }
    out.extend_from_slice(end);
}

/// A scan block as a sensor sends it.
pub fn scan_block(
    echo: &[u8],
    status: &[u8; 2],
    stamp: u32,
    n: usize,
    cmd: &Command,
    end: &[u8],
) -> Vec<u8> {
    let (encoding, range) = match *cmd {
        Command::Single { encoding, range }
        | Command::Stream {
            encoding, range, ..
        } => (encoding, range),
        _ => unreachable!("not a scan command"),
    };
    let mut data = Vec::new();
    for i in 0..range.value_count() {
        encode_into(range_of(n, i), encoding.width(), &mut data);
        if encoding.has_intensity() {
            encode_into(intensity_of(n, i), encoding.width(), &mut data);
        }
    }
    let mut out = Vec::new();
    line(&mut out, echo, false, end);
    line(&mut out, status, true, end);
    let mut ts = Vec::new();
    encode_into(stamp & 0xFF_FFFF, 4, &mut ts);
    line(&mut out, &ts, true, end);
    for chunk in data.chunks(64) {
        line(&mut out, chunk, true, end);
    }
    out.extend_from_slice(end);
    out
}

/// State shared with the test: every request line received.
#[derive(Debug, Default)]
pub struct Log {
    /// Request lines in arrival order, without line ends.
    pub requests: Vec<String>,
    /// Connections served.
    pub connections: usize,
}

/// Runs the script on `io` until the peer hangs up or the script does; logs into `log`.
/// `io` must have a short read timeout (a few ms) so streams can be paced.
pub fn serve<T: Read + Write>(mut io: T, script: &Script, log: &Mutex<Log>) {
    let mut s = Sensor {
        script: script.clone(),
        buf: Vec::new(),
        stream: None,
        scans: 0,
        start: std::time::Instant::now(),
    };
    log.lock().unwrap().connections += 1;
    let mut chunk = [0u8; 256];
    loop {
        let stalled = s.script.stall_after.is_some_and(|l| s.scans >= l);
        match io.read(&mut chunk) {
            Ok(0) => return,
            Ok(_) if stalled => continue,
            Ok(n) => s.buf.extend_from_slice(&chunk[..n]),
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
                ) => {}
            Err(_) => return,
        }
        while let Some(pos) = s.buf.iter().position(|&b| b == b'\n') {
            let raw: Vec<u8> = s.buf.drain(..=pos).collect();
            let req = raw.strip_suffix(b"\n").unwrap_or(&raw).to_vec();
            log.lock()
                .unwrap()
                .requests
                .push(String::from_utf8_lossy(&req).into_owned());
            let reply = s.answer(&req);
            if write_patiently(&mut io, &reply).is_err() {
                return;
            }
        }
        if s.script.hang_up_after.is_some_and(|l| s.scans >= l) {
            return;
        }
        if stalled {
            continue;
        }
        if let Some(block) = s.stream_block() {
            if write_patiently(&mut io, &block).is_err() {
                return;
            }
            thread::sleep(Duration::from_millis(2));
        }
    }
}

/// Writes all of `bytes`, waiting out the short timeouts the reads need (a slow reader is not a
/// lost one); fails on a real error or after 5 s without progress.
fn write_patiently<T: Write>(io: &mut T, mut bytes: &[u8]) -> std::io::Result<()> {
    let mut idle = std::time::Instant::now();
    while !bytes.is_empty() {
        match io.write(bytes) {
            Ok(0) => return Err(ErrorKind::WriteZero.into()),
            Ok(n) => {
                bytes = &bytes[n..];
                idle = std::time::Instant::now();
            }
            Err(e)
                if matches!(
                    e.kind(),
                    ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
                ) =>
            {
                if idle.elapsed() > Duration::from_secs(5) {
                    return Err(e);
                }
            }
            Err(e) => return Err(e),
        }
    }
    io.flush()
}

/// The request being streamed and the scans still to send (`None` = unlimited).
struct Stream {
    request: Request,
    left: Option<u8>,
}

struct Sensor {
    script: Script,
    buf: Vec<u8>,
    stream: Option<Stream>,
    scans: usize,
    start: std::time::Instant,
}

impl Sensor {
    fn status(&self, echo: &[u8], status: &[u8; 2]) -> Vec<u8> {
        let end = self.script.line_end;
        let mut out = Vec::new();
        line(&mut out, echo, false, end);
        line(&mut out, status, true, end);
        out.extend_from_slice(end);
        out
    }

    fn answer(&mut self, req: &[u8]) -> Vec<u8> {
        let end = self.script.line_end;
        if self.stream.is_some()
            && self
                .script
                .ignore_while_streaming
                .iter()
                .any(|i| i.as_bytes() == req)
        {
            return Vec::new();
        }
        if self.script.scip11 {
            if req == b"SCIP2.0" {
                self.script.scip11 = false;
                return [req, b"\n0\n\n"].concat();
            }
            return [req, b"\nE\n\n"].concat();
        }
        let request = match Request::parse(req) {
            Ok(r) => r,
            Err(e) => return e.status().map_or_else(Vec::new, |s| self.status(req, &s)),
        };
        if self.script.time_adjust
            && !matches!(
                request.command,
                Command::TimeRead | Command::TimeLeave | Command::TimeEnter
            )
        {
            return self.status(req, b"0E");
        }
        match request.command {
            Command::Quit => {
                let mut out = Vec::new();
                if self.stream.is_some() {
                    for _ in 0..self.script.in_flight_on_quit {
                        out.extend(self.stream_block().unwrap_or_default());
                    }
                }
                self.stream = None;
                out.extend(self.status(req, b"00"));
                out
            }
            Command::Parameters => {
                let p = &self.script.params;
                let mut out = self.status(req, b"00");
                out.truncate(out.len() - end.len());
                let mut fields = p.fields();
                fields.push(("XTRA", "a;b:c".into()));
                for (k, v) in fields {
                    key_value(&mut out, k, &v, end);
                }
                out.extend_from_slice(end);
                out
            }
            Command::Version | Command::Info => {
                let mut out = self.status(req, b"00");
                out.truncate(out.len() - end.len());
                key_value(&mut out, "VEND", "Hokuyo Automatic Co.,Ltd.", end);
                key_value(&mut out, "PROT", "SCIP 2.0", end);
                out.extend_from_slice(end);
                out
            }
            Command::LaserOn | Command::Reset | Command::TimeEnter => {
                self.script.time_adjust = request.command == Command::TimeEnter;
                self.status(req, b"00")
            }
            Command::TimeLeave => {
                self.script.time_adjust = false;
                self.status(req, b"00")
            }
            Command::TimeRead => {
                let mut out = self.status(req, b"00");
                out.truncate(out.len() - end.len());
                let ms = self.start.elapsed().as_millis() as u64 + self.script.tm_offset_ms;
                let mut ts = Vec::new();
                encode_into((ms % (1 << 24)) as u32, 4, &mut ts);
                line(&mut out, &ts, true, end);
                out.extend_from_slice(end);
                out
            }
            Command::Single { .. } => {
                let stamp = self.stamp();
                let n = self.scans;
                self.scans += 1;
                scan_block(req, b"00", stamp, n, &request.command, end)
            }
            Command::Stream { count, .. } => {
                self.stream = Some(Stream {
                    request,
                    left: (count > 0).then_some(count),
                });
                self.status(req, b"00")
            }
            _ => self.status(req, b"0E"),
        }
    }

    fn stamp(&self) -> u32 {
        self.script
            .first_stamp
            .wrapping_add(self.scans as u32 * self.script.stamp_step)
            & 0xFF_FFFF
    }

    /// The next block of the running stream, with the faults the script asks for.
    fn stream_block(&mut self) -> Option<Vec<u8>> {
        let stream = self.stream.as_mut()?;
        let remaining = match &mut stream.left {
            Some(0) => return None,
            Some(left) => {
                *left -= 1;
                *left
            }
            None => 0,
        };
        let Command::Stream {
            encoding,
            range,
            skip,
            ..
        } = stream.request.command
        else {
            return None;
        };
        let cmd = Command::Stream {
            encoding,
            range,
            skip,
            count: remaining,
        };
        let echo = Request {
            command: cmd,
            tag: stream.request.tag.clone(),
        }
        .encode()
        .unwrap();
        let (n, stamp) = (self.scans, self.stamp());
        self.scans += 1;
        let mut block = scan_block(
            &echo[..echo.len() - 1],
            b"99",
            stamp,
            n,
            &cmd,
            self.script.line_end,
        );
        let end = self.script.line_end.len();
        // Lines: echo, status (4 bytes incl. end), time stamp, data.
        let stamp_sum = echo.len() - 1 + end + 3 + end + 4;
        if self.script.corrupt_stamp.contains(&n) {
            block[stamp_sum] ^= 1;
        }
        if self.script.corrupt_data.contains(&n) {
            block[stamp_sum + 1 + end + 10] ^= 1;
        }
        Some(block)
    }
}

fn key_value(out: &mut Vec<u8>, key: &str, value: &str, end: &[u8]) {
    let payload = format!("{key}:{value}");
    out.extend_from_slice(payload.as_bytes());
    out.push(b';');
    out.push(checksum(payload.as_bytes()));
    out.extend_from_slice(end);
}

/// A pseudo-terminal pair with the scripted sensor on the master side; returns the slave (the
/// "serial port" the driver opens) and the request log.
pub fn pty_sensor(script: Script) -> (serialport::TTYPort, Arc<Mutex<Log>>) {
    use serialport::SerialPort;
    let (mut master, mut slave) = serialport::TTYPort::pair().expect("pseudo-terminal pair");
    master.set_timeout(Duration::from_millis(5)).unwrap();
    slave.set_timeout(Duration::from_millis(50)).unwrap();
    let log = Arc::new(Mutex::new(Log::default()));
    let thread_log = Arc::clone(&log);
    thread::spawn(move || serve(master, &script, &thread_log));
    (slave, log)
}

/// A TCP listener serving one script per accepted connection, in order; returns its port.
pub fn tcp_sensor(scripts: Vec<Script>) -> (u16, Arc<Mutex<Log>>) {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let log = Arc::new(Mutex::new(Log::default()));
    let thread_log = Arc::clone(&log);
    thread::spawn(move || {
        for script in scripts {
            let Ok((stream, _)) = listener.accept() else {
                return;
            };
            stream
                .set_read_timeout(Some(Duration::from_millis(5)))
                .unwrap();
            serve(stream, &script, &thread_log);
        }
    });
    (port, log)
}
