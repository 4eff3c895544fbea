//! The sensor over any `Read + Write` transport: commands, single scans, streams, time sync.
//!
//! The connect handshake lives in [`crate::connect`]. Every reply is matched to its request by
//! the echo; scan blocks still in flight are discarded (and counted) where they are not wanted.

use crate::error::Error;
use crate::framer::Block;
use crate::link::{Incoming, Link};
use crate::reply::{parse_status, parse_time, Info, ReplyError, Status, Version};
use crate::request::{Command, Request, ScanEncoding, ScanRange};
use crate::scan::{echo_command, Scan, ScanReply};
use crate::stats::{Counter, Counters};
use crate::time::{unix_now_ns, TimeSample, TimeSync, Unwrapper};
use crate::Parameters;
use std::io::{Read, Write};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A command reply kept past the next read: status and all lines (echo first).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reply {
    /// The status.
    pub status: Status,
    /// All lines of the block, echo first, without line ends.
    pub lines: Vec<Vec<u8>>,
}

impl Reply {
    /// The lines as slices, for the `parse` functions of [`crate::reply`].
    pub fn line_slices(&self) -> Vec<&[u8]> {
        self.lines.iter().map(Vec::as_slice).collect()
    }
}

/// A continuous scan request: `MS`/`MD`/`ME` parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StreamSpec {
    /// Value encoding (chooses MS, MD or ME).
    pub encoding: ScanEncoding,
    /// Steps covered.
    pub range: ScanRange,
    /// Scans skipped between two sent ones.
    pub skip: u8,
    /// Scans requested, 0 = unlimited.
    pub count: u8,
}

impl StreamSpec {
    /// An unlimited stream of every scan over the model's whole measurable range.
    pub fn full(params: &Parameters, encoding: ScanEncoding) -> StreamSpec {
        let range = ScanRange {
            start: params.amin as u16,
            end: params.amax as u16,
            cluster: 1,
        };
        StreamSpec {
            encoding,
            range,
            skip: 0,
            count: 0,
        }
    }

    fn command(&self, count: u8) -> Command {
        Command::Stream {
            encoding: self.encoding,
            range: self.range,
            skip: self.skip,
            count,
        }
    }
}

/// A SCIP 2.0 sensor on transport `T`. Build one with [`Device::connect`].
#[derive(Debug)]
pub struct Device<T> {
    pub(crate) link: Link<T>,
    pub(crate) counters: Arc<Counters>,
    pub(crate) timeout: Duration,
    pub(crate) parameters: Parameters,
    pub(crate) version: Version,
    pub(crate) info: Option<Info>,
    pub(crate) unwrapper: Unwrapper,
    pub(crate) sync: Option<TimeSync>,
    pub(crate) laser_on: bool,
    pub(crate) stream: Option<StreamSpec>,
    scan: Scan,
}

impl<T: Read + Write> Device<T> {
    pub(crate) fn unconnected(
        io: T,
        counters: Arc<Counters>,
        timeout: Duration,
        endpoint: String,
    ) -> Device<T> {
        Device {
            link: Link::new(io, endpoint),
            counters,
            timeout,
            parameters: crate::Model::Urg04lx.parameters(),
            version: Version::default(),
            info: None,
            unwrapper: Unwrapper::new(),
            sync: None,
            laser_on: false,
            stream: None,
            scan: Scan::new(),
        }
    }

    /// The parameters read by `PP` during the handshake.
    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The version read by `VV` during the handshake.
    pub fn version(&self) -> &Version {
        &self.version
    }

    /// The state read by `II` during the handshake (`None` if the sensor refused `II`).
    pub fn info(&self) -> Option<&Info> {
        self.info.as_ref()
    }

    /// The scan returned by the last successful [`Device::next_scan`] or [`Device::single_scan`].
    pub fn last_scan(&self) -> &Scan {
        &self.scan
    }

    /// The counters this device updates.
    pub fn counters(&self) -> &Arc<Counters> {
        &self.counters
    }

    /// The last time synchronisation, if any.
    pub fn time_sync(&self) -> Option<TimeSync> {
        self.sync
    }

    /// Gives the transport back.
    pub fn into_inner(self) -> T {
        self.link.io
    }

    /// Sends `request` and returns the reply block with the same echo, discarding other blocks.
    ///
    /// The status line's sum is verified; the status itself is returned for the caller to judge.
    pub fn command(&mut self, request: &Request) -> Result<Reply, Error> {
        let lines = self.exchange(request)?;
        let status = parse_status(&lines[0], lines.get(1).map_or(&[][..], Vec::as_slice))
            .inspect_err(|e| count_reply_error(&self.counters, e))?;
        Ok(Reply { status, lines })
    }

    /// Sends `request` and returns the lines of the block with the same echo, unchecked.
    pub(crate) fn exchange(&mut self, request: &Request) -> Result<Vec<Vec<u8>>, Error> {
        self.link.send(request)?;
        // One deadline for the whole exchange, so a stream that keeps sending cannot hold it open.
        let deadline = Instant::now() + self.timeout;
        loop {
            let incoming = self.link.block(deadline, self.timeout, &self.counters)?;
            if incoming.answers_sent() {
                return Ok(incoming.block.to_lines());
            }
            discard(&self.counters, &incoming.block);
        }
    }

    /// Like [`Device::command`] but fails unless the status is one of `accept`.
    pub fn command_expect(&mut self, request: &Request, accept: &[Status]) -> Result<Reply, Error> {
        let reply = self.command(request)?;
        if accept.contains(&reply.status) {
            return Ok(reply);
        }
        self.counters.add(Counter::BadReplies);
        let request = String::from_utf8_lossy(&reply.lines[0]).into_owned();
        Err(Error::Status {
            request,
            status: reply.status,
        })
    }

    /// `BM`: laser on (`02` = already on is fine).
    pub fn laser_on(&mut self) -> Result<(), Error> {
        self.command_expect(
            &Request::new(Command::LaserOn),
            &[Status::OK, Status(*b"02")],
        )?;
        self.laser_on = true;
        Ok(())
    }

    /// `QT`: laser off and stop streaming, discarding scan blocks still in flight.
    pub fn quit(&mut self) -> Result<(), Error> {
        self.command_expect(&Request::new(Command::Quit), &[Status::OK])?;
        self.laser_on = false;
        self.stream = None;
        Ok(())
    }

    /// `RS`: reset (laser off, sensor timer to 0); the time-stamp unwrapper restarts.
    pub fn reset(&mut self) -> Result<(), Error> {
        self.command_expect(&Request::new(Command::Reset), &[Status::OK])?;
        self.laser_on = false;
        self.stream = None;
        self.unwrapper.reset();
        self.sync = None;
        Ok(())
    }

    /// One scan (`GS`/`GD`/`GE`), turning the laser on first (and stopping a stream) if needed.
    ///
    /// A scan with a bad sum is dropped, counted and reported as [`Error::Reply`].
    pub fn single_scan(
        &mut self,
        encoding: ScanEncoding,
        range: ScanRange,
    ) -> Result<&Scan, Error> {
        if self.stream.is_some() {
            self.quit()?;
        }
        if !self.laser_on {
            self.laser_on()?;
        }
        self.link
            .send(&Request::new(Command::Single { encoding, range }))?;
        let deadline = Instant::now() + self.timeout;
        loop {
            let incoming = self.link.block(deadline, self.timeout, &self.counters)?;
            if !incoming.answers_sent() {
                discard(&self.counters, &incoming.block);
                continue;
            }
            decode(
                &mut self.scan,
                &mut self.unwrapper,
                &self.counters,
                &incoming,
            )?;
            return Ok(&self.scan);
        }
    }

    /// Starts a continuous stream (`MS`/`MD`/`ME`) and waits for its acknowledgement.
    pub fn start_stream(&mut self, spec: StreamSpec) -> Result<(), Error> {
        if self.stream.is_some() {
            self.quit()?;
        }
        self.command_expect(&Request::new(spec.command(spec.count)), &[Status::OK])?;
        self.laser_on = true;
        self.stream = Some(spec);
        Ok(())
    }

    /// The stream being received, if any.
    pub fn stream(&self) -> Option<StreamSpec> {
        self.stream
    }

    /// The next scan of the running stream.
    ///
    /// Blocks of other commands are discarded. A scan with a bad sum or shape is dropped, counted
    /// and reported as [`Error::Reply`] (the stream goes on; call again). After the last scan of
    /// a finite stream ([`Scan::remaining`] = 0) the stream is over and the laser is off.
    pub fn next_scan(&mut self) -> Result<&Scan, Error> {
        let spec = self.stream.ok_or(Error::NotStreaming)?;
        let deadline = Instant::now() + self.timeout;
        loop {
            let incoming = self.link.block(deadline, self.timeout, &self.counters)?;
            let matches = match echo_command(incoming.block.echo()) {
                Some(cmd @ Command::Stream { count, .. }) => {
                    cmd == spec.command(count) && (spec.count == 0 || count < spec.count)
                }
                _ => false,
            };
            if !matches {
                discard(&self.counters, &incoming.block);
                continue;
            }
            match decode(
                &mut self.scan,
                &mut self.unwrapper,
                &self.counters,
                &incoming,
            )? {
                ScanReply::Ack => {
                    discard(&self.counters, &incoming.block);
                    continue;
                }
                ScanReply::Scan => {}
            }
            if spec.count != 0 && self.scan.remaining == 0 {
                self.stream = None;
                self.laser_on = false;
            }
            return Ok(&self.scan);
        }
    }

    /// Synchronises clocks: `QT`, `TM0`, `samples` × `TM1` timed on the host, `TM2`.
    ///
    /// The offset is the median of `sensor_ms − host midpoint`; it is kept for
    /// [`Device::time_sync`] and returned. Stops a running stream first.
    pub fn sync_time(&mut self, samples: usize) -> Result<TimeSync, Error> {
        self.quit()?;
        self.command_expect(&Request::new(Command::TimeEnter), &[Status::OK])?;
        let mut taken = Vec::with_capacity(samples);
        let result = (|| {
            for _ in 0..samples {
                taken.push(self.time_sample()?);
            }
            Ok::<(), Error>(())
        })();
        let leave = self.command_expect(&Request::new(Command::TimeLeave), &[Status::OK]);
        result?;
        leave?;
        let sync = TimeSync::from_samples(&taken)
            .ok_or_else(|| Error::Handshake("time sync needs at least one sample".into()))?;
        self.sync = Some(sync);
        Ok(sync)
    }

    fn time_sample(&mut self) -> Result<TimeSample, Error> {
        let host_send_ns = unix_now_ns();
        let reply = self.command_expect(&Request::new(Command::TimeRead), &[Status::OK])?;
        let host_recv_ns = self.link.last_read_ns;
        let stamp = parse_time(&reply.line_slices())
            .inspect_err(|e| count_reply_error(&self.counters, e))?;
        let sensor_ms = self.unwrapper.unwrap(stamp);
        Ok(TimeSample {
            host_send_ns,
            host_recv_ns,
            sensor_ms,
        })
    }
}

/// Decodes a scan block into `scan`, stamping host and unwrapped sensor time; counts failures.
fn decode(
    scan: &mut Scan,
    unwrapper: &mut Unwrapper,
    counters: &Counters,
    incoming: &Incoming<'_>,
) -> Result<ScanReply, Error> {
    let reply = scan
        .decode(&incoming.block)
        .inspect_err(|e| count_reply_error(counters, e))?;
    if reply == ScanReply::Scan {
        scan.sensor_time_ms = unwrapper.unwrap(scan.timestamp);
        scan.host_time_ns = incoming.host_ns;
        counters.add(Counter::Scans);
    }
    Ok(reply)
}

fn discard(counters: &Counters, block: &Block<'_>) {
    log::debug!(
        "discarding block {:?}",
        String::from_utf8_lossy(block.echo())
    );
    counters.add(Counter::DiscardedBlocks);
}

/// Counts a dropped reply: checksum failures apart from other faults.
pub(crate) fn count_reply_error(counters: &Counters, e: &ReplyError) {
    match e {
        ReplyError::Checksum { .. } => counters.add(Counter::ChecksumErrors),
        _ => counters.add(Counter::BadReplies),
    }
}
