//! A scan reader that survives unplugs, power loss and stalls.
//!
//! [`Supervisor::next_event`] yields scans from a running stream. When the link dies (end of
//! stream, I/O error, no scan within the reply timeout, or too many bad scans in a row) it drops
//! the transport, reports a [`Event::Discontinuity`], and reconnects through the caller's connect
//! closure with backoff (100 ms, doubling, capped at 2 s), runs the handshake again and restarts
//! the stream. Each failed attempt is reported as [`Event::Retrying`], so the caller can stop.

use crate::connect::ConnectOptions;
use crate::device::{Device, StreamSpec};
use crate::error::Error;
use crate::reply::Version;
use crate::request::ScanEncoding;
use crate::scan::Scan;
use crate::stats::{Counter, Counters, Stats};
use crate::Parameters;
use std::io::{self, Read, Write};
use std::sync::Arc;
use std::time::Duration;

/// Options of a [`Supervisor`], with documented defaults.
#[derive(Debug, Clone)]
pub struct SupervisorConfig {
    /// The stream to run; `None` (default) = every step of the model, ranges only (`MD`), no skip.
    /// Its count is always replaced by 0 (unlimited): a supervised stream does not end.
    pub stream: Option<StreamSpec>,
    /// Encoding of the default stream (default [`ScanEncoding::Range`]).
    pub encoding: ScanEncoding,
    /// Longest wait for a reply or the next scan before the link counts as stalled (default 1 s).
    pub reply_timeout: Duration,
    /// Wait before the first reconnect attempt (default 100 ms); doubles after each failure.
    pub initial_backoff: Duration,
    /// Longest wait between attempts (default 2 s).
    pub max_backoff: Duration,
    /// Bad scans in a row after which the link is restarted (default 10).
    pub max_bad_scans: u32,
    /// Where the sensor is, named in [`Error::Io`] (a serial device path or `host:port`, e.g.
    /// [`crate::Endpoint::name`]; default [`crate::UNNAMED_ENDPOINT`]).
    pub endpoint: String,
}

impl Default for SupervisorConfig {
    fn default() -> SupervisorConfig {
        SupervisorConfig {
            stream: None,
            encoding: ScanEncoding::Range,
            reply_timeout: Duration::from_secs(1),
            initial_backoff: Duration::from_millis(100),
            max_backoff: Duration::from_secs(2),
            max_bad_scans: 10,
            endpoint: crate::UNNAMED_ENDPOINT.to_string(),
        }
    }
}

/// What the stream did since the last call.
#[derive(Debug)]
pub enum Event<'a> {
    /// Handshake done and stream started (first connect or reconnect).
    Connected {
        /// The sensor's `PP` parameters.
        parameters: &'a Parameters,
        /// The sensor's `VV` version.
        version: &'a Version,
        /// Whether this follows a lost link.
        reconnected: bool,
    },
    /// The next scan.
    Scan(&'a Scan),
    /// Scans were lost: reset any state that assumes consecutive scans.
    Discontinuity(Discontinuity<'a>),
    /// A reconnect attempt failed; the next call waits `delay` and tries again.
    Retrying {
        /// Failed attempts since the link was lost.
        attempt: u32,
        /// Wait before the next attempt.
        delay: Duration,
        /// Why this attempt failed.
        error: &'a Error,
    },
}

/// A gap in the scan sequence.
#[derive(Debug)]
pub struct Discontinuity<'a> {
    /// What caused it.
    pub error: &'a Error,
    /// Whether the link was lost (a reconnect follows) or only one scan was dropped.
    pub link_lost: bool,
    /// Host time of the last scan delivered before the gap (ns since the UNIX epoch), if any.
    pub last_scan_ns: Option<u64>,
}

/// Keeps a stream running over reconnects. See the [module docs](self).
pub struct Supervisor<T, F> {
    connect: F,
    config: SupervisorConfig,
    counters: Arc<Counters>,
    device: Option<Device<T>>,
    /// Failed attempts since the link was lost (0 = next attempt is the first).
    attempt: u32,
    connected_once: bool,
    bad_scans: u32,
    last_error: Option<Error>,
    last_scan_ns: Option<u64>,
}

impl<T: Read + Write, F: FnMut() -> io::Result<T>> Supervisor<T, F> {
    /// A supervisor that opens transports with `connect`. Nothing is opened until
    /// [`Supervisor::next_event`].
    pub fn new(connect: F, config: SupervisorConfig) -> Supervisor<T, F> {
        Supervisor {
            connect,
            config,
            counters: Arc::default(),
            device: None,
            attempt: 0,
            connected_once: false,
            bad_scans: 0,
            last_error: None,
            last_scan_ns: None,
        }
    }

    /// The counters, shared: clone the `Arc` to read them from another thread.
    pub fn counters(&self) -> &Arc<Counters> {
        &self.counters
    }

    /// A snapshot of the counters.
    pub fn stats(&self) -> Stats {
        self.counters.snapshot()
    }

    /// The connected device, if any (e.g. for [`Device::parameters`]).
    pub fn device(&self) -> Option<&Device<T>> {
        self.device.as_ref()
    }

    /// Blocks until something happens: a scan, a gap, a (re)connect, or a failed attempt.
    pub fn next_event(&mut self) -> Event<'_> {
        let Some(device) = self.device.as_mut() else {
            return self.reconnect();
        };
        match device.next_scan().map(|s| s.host_time_ns) {
            Ok(host_ns) => {
                self.bad_scans = 0;
                self.last_scan_ns = Some(host_ns);
                let device = self
                    .device
                    .as_ref()
                    .expect("the device just delivered a scan");
                Event::Scan(device.last_scan())
            }
            Err(e) => {
                let link_lost = if e.link_is_alive() && !matches!(e, Error::NotStreaming) {
                    self.bad_scans += 1;
                    self.bad_scans > self.config.max_bad_scans
                } else {
                    true
                };
                if link_lost {
                    log::debug!("link lost: {e}");
                    self.device = None;
                    self.attempt = 0;
                    self.bad_scans = 0;
                    self.counters.add(Counter::Disconnects);
                }
                self.counters.add(Counter::Discontinuities);
                let error = self.last_error.insert(e);
                Event::Discontinuity(Discontinuity {
                    error,
                    link_lost,
                    last_scan_ns: self.last_scan_ns,
                })
            }
        }
    }

    /// Sends `QT` if connected and gives the device back (e.g. on shutdown).
    pub fn stop(mut self) -> Result<Option<Device<T>>, Error> {
        if let Some(device) = self.device.as_mut() {
            device.quit()?;
        }
        Ok(self.device.take())
    }

    /// Wait before the attempt that follows `failures` failed ones: 100, 200, 400 ms … ≤ 2 s.
    fn backoff(&self, failures: u32) -> Duration {
        let factor = 1u32 << failures.min(16);
        self.config
            .initial_backoff
            .saturating_mul(factor)
            .min(self.config.max_backoff)
    }

    fn reconnect(&mut self) -> Event<'_> {
        if self.connected_once || self.attempt > 0 {
            std::thread::sleep(self.backoff(self.attempt));
        }
        let options = ConnectOptions {
            reply_timeout: self.config.reply_timeout,
            counters: Arc::clone(&self.counters),
            endpoint: self.config.endpoint.clone(),
        };
        let result = (self.connect)()
            .map_err(|source| Error::Io {
                endpoint: options.endpoint.clone(),
                source,
            })
            .and_then(|io| {
                let mut device = Device::connect_with(io, &options)?;
                let spec = self
                    .config
                    .stream
                    .unwrap_or_else(|| StreamSpec::full(device.parameters(), self.config.encoding));
                device.start_stream(StreamSpec { count: 0, ..spec })?;
                Ok(device)
            });
        match result {
            Ok(device) => {
                let reconnected = self.connected_once;
                if reconnected {
                    self.counters.add(Counter::Reconnects);
                }
                self.connected_once = true;
                self.attempt = 0;
                let device = self.device.insert(device);
                Event::Connected {
                    parameters: device.parameters(),
                    version: device.version(),
                    reconnected,
                }
            }
            Err(e) => {
                self.attempt += 1;
                log::debug!("connect attempt {} failed: {e}", self.attempt);
                let delay = self.backoff(self.attempt);
                Event::Retrying {
                    attempt: self.attempt,
                    delay,
                    error: self.last_error.insert(e),
                }
            }
        }
    }
}
