//! Serving the simulator on TCP, one client at a time like an Ethernet sensor.

use crate::error::SimError;
use crate::sensor::SimSensor;
use crate::serve::{serve_connection, Ended, Shutdown, SimThread, POLL_INTERVAL};
use std::io::ErrorKind;
use std::net::{Shutdown as SocketShutdown, SocketAddr, TcpListener};
use std::time::Duration;

/// How long a write to a client may block before its bytes are dropped.
const WRITE_TIMEOUT: Duration = Duration::from_secs(1);

/// How often the accept loop looks at the shutdown flag.
const ACCEPT_POLL: Duration = Duration::from_millis(5);

/// A bound TCP listener serving one client at a time; further clients wait in the backlog until
/// the current one leaves.
#[derive(Debug)]
pub struct TcpServer {
    listener: TcpListener,
    addr: SocketAddr,
}

impl TcpServer {
    /// Binds `addr` (`host:port`; port 0 picks a free one).
    pub fn bind(addr: &str) -> Result<TcpServer, SimError> {
        let bind_err = |reason| SimError::Bind {
            addr: addr.to_string(),
            reason,
        };
        let listener = TcpListener::bind(addr).map_err(bind_err)?;
        listener.set_nonblocking(true).map_err(bind_err)?;
        let addr = listener.local_addr().map_err(bind_err)?;
        Ok(TcpServer { listener, addr })
    }

    /// The address actually bound.
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// Accepts and serves clients until shutdown is requested. A client's I/O error ends only
    /// that client; the sensor state (timer, fault counters) carries over to the next.
    pub fn serve(&self, sensor: &mut SimSensor, shutdown: &Shutdown) -> Result<(), SimError> {
        let listener_err = |reason| SimError::Io {
            transport: format!("TCP listener {}", self.addr),
            reason,
        };
        loop {
            if shutdown.is_requested() {
                return Ok(());
            }
            let (stream, peer) = match self.listener.accept() {
                Ok(client) => client,
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::Interrupted) => {
                    std::thread::sleep(ACCEPT_POLL);
                    continue;
                }
                Err(e) => return Err(listener_err(e)),
            };
            log::info!("{}: client {peer} connected", self.addr);
            let setup = stream
                .set_nonblocking(false)
                .and_then(|()| stream.set_read_timeout(Some(POLL_INTERVAL)))
                .and_then(|()| stream.set_write_timeout(Some(WRITE_TIMEOUT)))
                .and_then(|()| stream.set_nodelay(true));
            let result = match setup {
                Ok(()) => serve_connection(sensor, &mut &stream, shutdown),
                Err(e) => Err(e),
            };
            sensor.connection_closed();
            match result {
                Ok(Ended::Shutdown) => return Ok(()),
                Ok(Ended::ClientLeft) => log::info!("{}: client {peer} left", self.addr),
                Ok(Ended::Dropped) => {
                    log::info!("{}: dropping client {peer} (fault injection)", self.addr);
                    let _ = stream.shutdown(SocketShutdown::Both);
                }
                Err(e) => log::warn!("{}: client {peer}: {e}", self.addr),
            }
        }
    }

    /// Serves on a background thread until [`SimThread::stop`].
    pub fn spawn(self, mut sensor: SimSensor) -> SimThread {
        SimThread::spawn(move |shutdown| {
            self.serve(&mut sensor, &shutdown)?;
            Ok(sensor)
        })
    }
}

/// Binds `addr` and serves clients until shutdown is requested.
pub fn serve_tcp(sensor: &mut SimSensor, addr: &str, shutdown: &Shutdown) -> Result<(), SimError> {
    TcpServer::bind(addr)?.serve(sensor, shutdown)
}
