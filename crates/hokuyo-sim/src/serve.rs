//! Running a [`SimSensor`] in real time over any byte stream.

use crate::error::SimError;
use crate::sensor::SimSensor;
use std::io::{self, ErrorKind, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

/// How long a transport's `read` may block: the latency of scan emission. Transports passed to
/// [`serve_connection`] must have a read timeout about this long.
pub const POLL_INTERVAL: Duration = Duration::from_millis(1);

/// A flag that asks a serving loop to return, shared between threads (e.g. a signal handler).
#[derive(Debug, Clone, Default)]
pub struct Shutdown(Arc<AtomicBool>);

impl Shutdown {
    /// A flag not yet raised.
    pub fn new() -> Shutdown {
        Shutdown::default()
    }

    /// Asks every loop watching this flag to return.
    pub fn request(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Whether [`Shutdown::request`] was called.
    pub fn is_requested(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// Why [`serve_connection`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The [`Shutdown`] flag was raised.
    Shutdown,
    /// The client closed the connection.
    ClientLeft,
    /// Fault injection asked for the connection to be dropped.
    Dropped,
}

/// Serves one connection in real time until the client leaves, a drop fault fires or shutdown
/// is requested.
///
/// `io` is any byte stream whose `read` returns within about [`POLL_INTERVAL`] when no data
/// comes (`TimedOut`/`WouldBlock`), and returns `Ok(0)` at end of stream. Output that cannot be
/// written because nobody reads (a write timing out) is discarded, like the bytes of a sensor
/// whose host does not read. The sensor's state outlives the connection.
pub fn serve_connection<T: Read + Write>(
    sensor: &mut SimSensor,
    io: &mut T,
    shutdown: &Shutdown,
) -> io::Result<Ended> {
    let mut input = [0u8; 512];
    let mut out = Vec::with_capacity(8192);
    sensor.connection_opened();
    loop {
        if shutdown.is_requested() {
            return Ok(Ended::Shutdown);
        }
        match io.read(&mut input) {
            Ok(0) => return Ok(Ended::ClientLeft),
            Ok(n) => sensor.receive(sensor.uptime(), &input[..n], &mut out),
            Err(e) if is_idle(&e) => {}
            Err(e) if is_gone(&e) => return Ok(Ended::ClientLeft),
            Err(e) => return Err(e),
        }
        sensor.poll(sensor.uptime(), &mut out);
        if !out.is_empty() {
            match io.write_all(&out).and_then(|()| io.flush()) {
                Ok(()) => {}
                Err(e) if is_idle(&e) => log::warn!("nobody reads: {} bytes dropped", out.len()),
                Err(e) if is_gone(&e) => return Ok(Ended::ClientLeft),
                Err(e) => return Err(e),
            }
            out.clear();
        }
        if sensor.take_disconnect() {
            return Ok(Ended::Dropped);
        }
    }
}

fn is_idle(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted
    )
}

fn is_gone(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        ErrorKind::BrokenPipe
            | ErrorKind::ConnectionReset
            | ErrorKind::ConnectionAborted
            | ErrorKind::UnexpectedEof
    )
}

/// A simulator serving on a background thread.
#[derive(Debug)]
pub struct SimThread {
    shutdown: Shutdown,
    thread: JoinHandle<Result<SimSensor, SimError>>,
}

impl SimThread {
    /// Runs `serve` on a new thread; it must return when the flag it is given is raised, and
    /// hand the sensor back.
    pub fn spawn<F>(serve: F) -> SimThread
    where
        F: FnOnce(Shutdown) -> Result<SimSensor, SimError> + Send + 'static,
    {
        let shutdown = Shutdown::new();
        let flag = shutdown.clone();
        SimThread {
            shutdown,
            thread: std::thread::spawn(move || serve(flag)),
        }
    }

    /// Whether the serving thread has already ended (e.g. with an error).
    pub fn is_finished(&self) -> bool {
        self.thread.is_finished()
    }

    /// Stops serving and returns the sensor (for its [`SimSensor::stats`]).
    pub fn stop(self) -> Result<SimSensor, SimError> {
        self.shutdown.request();
        match self.thread.join() {
            Ok(result) => result,
            Err(panic) => std::panic::resume_unwind(panic),
        }
    }
}
