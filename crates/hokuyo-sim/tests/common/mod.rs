//! Helpers shared by the integration tests: simulators on real loopback TCP and real
//! pseudo-terminals, and driver connections to them.

#![allow(dead_code)]

use hokuyo_sim::{PtyServer, SimConfig, SimSensor, SimThread, TcpServer};
use scip::transport::{connect_tcp, open_serial};
use std::net::{SocketAddr, TcpStream};
use std::path::PathBuf;
use std::time::Duration;

/// Read timeout of driver transports (the driver retries reads until its reply timeout).
pub const IO_TIMEOUT: Duration = Duration::from_millis(50);

/// A simulator serving TCP on an ephemeral loopback port.
pub fn tcp_sim(config: SimConfig) -> (SocketAddr, SimThread) {
    let server = TcpServer::bind("127.0.0.1:0").unwrap();
    let addr = server.local_addr();
    (addr, server.spawn(SimSensor::new(config).unwrap()))
}

/// A driver-side TCP connection to `addr`.
pub fn tcp(addr: SocketAddr) -> std::io::Result<TcpStream> {
    connect_tcp(&addr.ip().to_string(), addr.port(), IO_TIMEOUT)
}

/// A simulator serving a pseudo-terminal linked in a fresh temporary directory. Keep the
/// directory alive as long as the link is used.
pub fn pty_sim(config: SimConfig) -> (tempfile::TempDir, PathBuf, SimThread) {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("ttyACM-sim");
    let server = PtyServer::create(&link).unwrap();
    (dir, link, server.spawn(SimSensor::new(config).unwrap()))
}

/// A driver-side serial connection to the pseudo-terminal at `link`.
pub fn serial(link: &std::path::Path) -> std::io::Result<Box<dyn serialport::SerialPort>> {
    open_serial(link.to_str().unwrap(), 115_200, IO_TIMEOUT)
}
