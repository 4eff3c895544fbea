//! The connect handshake: bring a sensor in any state into SCIP 2.0 command mode.
//!
//! Sequence (after the official client): a bare LF, then `QT` until its echo arrives (scan blocks
//! of a stream left running are discarded). A 1-character status means SCIP 1.1 → `SCIP2.0`; `0E`
//! means the sensor was left in time-adjust mode → `TM2`; then `PP`, `VV` and `II`.

use crate::device::Device;
use crate::error::Error;
use crate::reply::{parse_status, Info, Status, Version};
use crate::request::{Command, Request};
use crate::stats::Counters;
use std::io::{Read, Write};
use std::sync::Arc;
use std::time::Duration;

/// Options of [`Device::connect_with`], with documented defaults.
#[derive(Debug, Clone)]
pub struct ConnectOptions {
    /// Longest wait for any reply or scan (default 1 s; a scan comes every 25-100 ms).
    pub reply_timeout: Duration,
    /// Counters to update (default: fresh ones); share them to keep counts across reconnects.
    pub counters: Arc<Counters>,
    /// Where the sensor is, named in [`Error::Io`]: a serial device path or `host:port`, e.g.
    /// [`crate::Endpoint::name`] (default [`crate::UNNAMED_ENDPOINT`]).
    pub endpoint: String,
}

impl Default for ConnectOptions {
    fn default() -> ConnectOptions {
        ConnectOptions {
            reply_timeout: Duration::from_secs(1),
            counters: Arc::default(),
            endpoint: crate::UNNAMED_ENDPOINT.to_string(),
        }
    }
}

/// What the `QT` probe found.
enum Probe {
    Ready,
    Scip11,
    TimeAdjust,
}

/// Rounds of `QT` probing before giving up (each fix is followed by another probe).
const PROBE_ROUNDS: usize = 4;

impl<T: Read + Write> Device<T> {
    /// Connects with default [`ConnectOptions`].
    pub fn connect(io: T) -> Result<Device<T>, Error> {
        Device::connect_with(io, &ConnectOptions::default())
    }

    /// Runs the handshake on `io` and returns a device in SCIP 2.0 mode with the laser off.
    pub fn connect_with(io: T, options: &ConnectOptions) -> Result<Device<T>, Error> {
        let mut device = Device::unconnected(
            io,
            Arc::clone(&options.counters),
            options.reply_timeout,
            options.endpoint.clone(),
        );
        device.handshake()?;
        Ok(device)
    }

    /// Brings the sensor into SCIP 2.0 command mode and reads `PP`, `VV` and `II` again.
    pub fn handshake(&mut self) -> Result<(), Error> {
        self.link.reset_input();
        self.link.send_raw(b"\n")?;
        let mut fixes = Vec::new();
        loop {
            match self.probe()? {
                Probe::Ready => break,
                Probe::Scip11 => {
                    log::info!("sensor speaks SCIP 1.1; switching to SCIP 2.0");
                    fixes.push("SCIP2.0");
                    self.exchange(&Request::new(Command::Scip20))?;
                }
                Probe::TimeAdjust => {
                    log::info!("sensor was left in time-adjust mode; leaving it");
                    fixes.push("TM2");
                    self.command(&Request::new(Command::TimeLeave))?;
                }
            }
            if fixes.len() >= PROBE_ROUNDS {
                return Err(Error::Handshake(format!(
                    "sensor still not in SCIP 2.0 command mode after {}",
                    fixes.join(", ")
                )));
            }
        }
        self.laser_on = false;
        self.stream = None;
        self.unwrapper.reset();
        self.sync = None;
        let pp = self.command_expect(&Request::new(Command::Parameters), &[Status::OK])?;
        self.parameters = crate::reply::parse_parameters(&pp.line_slices())?;
        let vv = self.command_expect(&Request::new(Command::Version), &[Status::OK])?;
        self.version = Version::parse(&vv.line_slices())?;
        self.info = match self.command(&Request::new(Command::Info)) {
            Ok(ii) if ii.status == Status::OK => Info::parse(&ii.line_slices())
                .inspect_err(|e| log::warn!("ignoring unreadable II reply: {e}"))
                .ok(),
            Ok(ii) => {
                log::info!("sensor refused II with status {}", ii.status);
                None
            }
            Err(e) if e.link_is_alive() => {
                log::warn!("ignoring II failure: {e}");
                None
            }
            Err(e) => return Err(e),
        };
        Ok(())
    }

    fn probe(&mut self) -> Result<Probe, Error> {
        let lines = self.exchange(&Request::new(Command::Quit))?;
        let status = lines.get(1).map_or(&[][..], Vec::as_slice);
        if status.len() == 1 {
            return Ok(Probe::Scip11);
        }
        let status = parse_status(&lines[0], status)?;
        match status {
            Status::OK => Ok(Probe::Ready),
            Status(s) if &s == b"0E" => Ok(Probe::TimeAdjust),
            status => Err(Error::Status {
                request: "QT".into(),
                status,
            }),
        }
    }
}
