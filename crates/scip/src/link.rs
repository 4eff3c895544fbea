//! A framed link: any `Read + Write` transport plus a [`Framer`], reading whole reply blocks.

use crate::error::Error;
use crate::framer::{Block, Framer};
use crate::request::Request;
use crate::stats::{Counter, Counters};
use crate::time::unix_now_ns;
use std::io::{ErrorKind, Read, Write};
use std::time::{Duration, Instant};

/// Bytes read from the transport per `read` call.
const READ_CHUNK: usize = 4096;

/// A block as read, with the request line last sent (without LF) and the host receive time.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Incoming<'a> {
    pub(crate) block: Block<'a>,
    pub(crate) sent: &'a [u8],
    pub(crate) host_ns: u64,
}

impl Incoming<'_> {
    /// Whether the block answers the last request sent.
    pub(crate) fn answers_sent(&self) -> bool {
        self.block.echo() == self.sent
    }
}

/// A transport with its framer, read buffer and write buffer (all reused).
#[derive(Debug)]
pub(crate) struct Link<T> {
    pub(crate) io: T,
    /// Where the sensor is, for [`Error::Io`].
    endpoint: String,
    framer: Framer,
    rbuf: Box<[u8]>,
    rpos: usize,
    rlen: usize,
    wbuf: Vec<u8>,
    /// Host time when the last `read` returned data.
    pub(crate) last_read_ns: u64,
}

impl<T: Read + Write> Link<T> {
    pub(crate) fn new(io: T, endpoint: String) -> Link<T> {
        Link {
            io,
            endpoint,
            framer: Framer::default(),
            rbuf: vec![0; READ_CHUNK].into_boxed_slice(),
            rpos: 0,
            rlen: 0,
            wbuf: Vec::with_capacity(64),
            last_read_ns: 0,
        }
    }

    /// Writes `request` (LF included).
    pub(crate) fn send(&mut self, request: &Request) -> Result<(), Error> {
        self.wbuf.clear();
        request.encode_into(&mut self.wbuf)?;
        self.send_raw_buf()
    }

    /// Writes raw bytes (e.g. a bare LF).
    pub(crate) fn send_raw(&mut self, bytes: &[u8]) -> Result<(), Error> {
        self.wbuf.clear();
        self.wbuf.extend_from_slice(bytes);
        self.send_raw_buf()
    }

    fn send_raw_buf(&mut self) -> Result<(), Error> {
        match self.io.write_all(&self.wbuf).and_then(|()| self.io.flush()) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == ErrorKind::WriteZero => Err(Error::Disconnected),
            Err(e) if e.kind() == ErrorKind::TimedOut || e.kind() == ErrorKind::WouldBlock => {
                Err(Error::Timeout {
                    waiting_for: "a write".into(),
                    timeout: Duration::ZERO,
                })
            }
            Err(source) => Err(self.io_error(source)),
        }
    }

    /// A transport failure on this link.
    fn io_error(&self, source: std::io::Error) -> Error {
        Error::Io {
            endpoint: self.endpoint.clone(),
            source,
        }
    }

    /// The last request line sent, without its LF.
    pub(crate) fn sent(&self) -> &[u8] {
        self.wbuf.strip_suffix(b"\n").unwrap_or(&self.wbuf)
    }

    /// Reads until a block is complete or `deadline` passes (`timeout` is the configured reply
    /// timeout, for the error); framer drops are counted.
    pub(crate) fn block(
        &mut self,
        deadline: Instant,
        timeout: Duration,
        counters: &Counters,
    ) -> Result<Incoming<'_>, Error> {
        loop {
            let n = self.framer.push(&self.rbuf[self.rpos..self.rlen]);
            self.rpos += n;
            if let Some(e) = self.framer.take_error() {
                log::warn!("dropped input: {e}");
                counters.add(Counter::FrameErrors);
                continue;
            }
            if self.framer.has_block() {
                break;
            }
            if self.rpos < self.rlen {
                continue;
            }
            if Instant::now() >= deadline {
                counters.add(Counter::Timeouts);
                let waiting_for = String::from_utf8_lossy(self.sent()).into_owned();
                return Err(Error::Timeout {
                    waiting_for,
                    timeout,
                });
            }
            match self.io.read(&mut self.rbuf) {
                Ok(0) => return Err(Error::Disconnected),
                Ok(n) => {
                    self.last_read_ns = unix_now_ns();
                    self.rpos = 0;
                    self.rlen = n;
                }
                Err(e)
                    if matches!(
                        e.kind(),
                        ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
                    ) => {}
                Err(source) => {
                    return Err(Error::Io {
                        endpoint: self.endpoint.clone(),
                        source,
                    })
                }
            }
        }
        let Link {
            framer,
            wbuf,
            last_read_ns,
            ..
        } = self;
        let sent = wbuf.strip_suffix(b"\n").unwrap_or(wbuf);
        match framer.next_block() {
            Some(Ok(block)) => Ok(Incoming {
                block,
                sent,
                host_ns: *last_read_ns,
            }),
            _ => unreachable!("has_block() was true and errors were taken"),
        }
    }

    /// Forgets buffered input (after a protocol switch or before a handshake).
    pub(crate) fn reset_input(&mut self) {
        self.framer.reset();
        self.rpos = 0;
        self.rlen = 0;
    }
}
