//! Transports: a serial port (USB CDC-ACM or RS-232) or a TCP connection, both plain
//! `Read + Write` with timeouts, and [`Endpoint`], the text form users give on a command line.

use std::fmt;
use std::io::{self, Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::str::FromStr;
use std::time::Duration;

/// The TCP port Ethernet sensors listen on.
pub const DEFAULT_TCP_PORT: u16 = 10940;

/// Bit rate used when none is given (irrelevant on USB; RS-232 URG-04LX boots at 19200).
pub const DEFAULT_BAUD: u32 = 115_200;

/// Where a sensor is: `tcp://HOST[:PORT]` or `HOST:PORT`, else a serial device path with an
/// optional `@BAUD` (`/dev/ttyACM0`, `/dev/ttyUSB0@19200`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Endpoint {
    /// A serial device.
    Serial {
        /// Device path.
        path: String,
        /// Bit rate.
        baud: u32,
    },
    /// A TCP server.
    Tcp {
        /// Host name or address.
        host: String,
        /// Port.
        port: u16,
    },
}

impl FromStr for Endpoint {
    type Err = io::Error;

    fn from_str(s: &str) -> io::Result<Endpoint> {
        let invalid = |what: String| io::Error::new(io::ErrorKind::InvalidInput, what);
        if let Some(rest) = s.strip_prefix("tcp://").or_else(|| {
            (!s.starts_with('/') && !s.starts_with('.') && s.contains(':')).then_some(s)
        }) {
            let (host, port) = match rest.rsplit_once(':') {
                Some((h, p)) if !h.ends_with(':') => (
                    h,
                    p.parse().map_err(|_| {
                        invalid(format!("{s:?}: port {p:?} is not a number 0-65535"))
                    })?,
                ),
                _ => (rest, DEFAULT_TCP_PORT),
            };
            if host.is_empty() {
                return Err(invalid(format!("{s:?}: no host name")));
            }
            return Ok(Endpoint::Tcp {
                host: host.to_string(),
                port,
            });
        }
        let (path, baud) = match s.rsplit_once('@') {
            Some((p, b)) => (
                p,
                b.parse()
                    .map_err(|_| invalid(format!("{s:?}: bad baud {b:?}")))?,
            ),
            None => (s, DEFAULT_BAUD),
        };
        if path.is_empty() {
            return Err(invalid("empty sensor address".into()));
        }
        Ok(Endpoint::Serial {
            path: path.to_string(),
            baud,
        })
    }
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Endpoint::Serial { path, baud } => write!(f, "{path}@{baud}"),
            Endpoint::Tcp { host, port } => write!(f, "tcp://{host}:{port}"),
        }
    }
}

impl Endpoint {
    /// The name [`crate::Error::Io`] gives it: the serial device path, or `host:port`.
    pub fn name(&self) -> String {
        match self {
            Endpoint::Serial { path, .. } => path.clone(),
            Endpoint::Tcp { host, port } => format!("{host}:{port}"),
        }
    }

    /// Opens the transport; reads and writes give up after `timeout` (the device retries reads
    /// until its own reply timeout).
    pub fn open(&self, timeout: Duration) -> io::Result<Transport> {
        match self {
            #[cfg(feature = "serial")]
            Endpoint::Serial { path, baud } => {
                open_serial(path, *baud, timeout).map(Transport::Serial)
            }
            #[cfg(not(feature = "serial"))]
            Endpoint::Serial { path, .. } => Err(io::Error::new(
                io::ErrorKind::Unsupported,
                format!(
                    "{path}: this build of ltgad-scip has no serial support (feature `serial`)"
                ),
            )),
            Endpoint::Tcp { host, port } => connect_tcp(host, *port, timeout).map(Transport::Tcp),
        }
    }
}

/// Opens a serial port (8N1) and drops whatever was buffered before.
#[cfg(feature = "serial")]
pub fn open_serial(
    path: &str,
    baud: u32,
    timeout: Duration,
) -> io::Result<Box<dyn serialport::SerialPort>> {
    let port = serialport::new(path, baud)
        .timeout(timeout)
        .open()
        .map_err(|e| io::Error::new(io::Error::from(e.clone()).kind(), format!("{path}: {e}")))?;
    port.clear(serialport::ClearBuffer::Input)
        .map_err(io::Error::from)?;
    Ok(port)
}

/// Connects to a TCP sensor with a connect timeout, read/write timeouts and no Nagle delay.
pub fn connect_tcp(host: &str, port: u16, timeout: Duration) -> io::Result<TcpStream> {
    let mut last = io::Error::new(io::ErrorKind::NotFound, format!("{host}: no address"));
    for addr in (host, port).to_socket_addrs()? {
        match TcpStream::connect_timeout(&addr, timeout) {
            Ok(stream) => {
                stream.set_read_timeout(Some(timeout))?;
                stream.set_write_timeout(Some(timeout))?;
                stream.set_nodelay(true)?;
                return Ok(stream);
            }
            Err(e) => last = io::Error::new(e.kind(), format!("{addr}: {e}")),
        }
    }
    Err(last)
}

/// An open transport of either kind.
pub enum Transport {
    /// A serial port.
    #[cfg(feature = "serial")]
    Serial(Box<dyn serialport::SerialPort>),
    /// A TCP connection.
    Tcp(TcpStream),
}

impl fmt::Debug for Transport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            #[cfg(feature = "serial")]
            Transport::Serial(p) => write!(f, "Serial({:?})", p.name()),
            Transport::Tcp(s) => write!(f, "Tcp({:?})", s.peer_addr().ok()),
        }
    }
}

impl Read for Transport {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        match self {
            #[cfg(feature = "serial")]
            Transport::Serial(p) => p.read(buf),
            Transport::Tcp(s) => s.read(buf),
        }
    }
}

impl Write for Transport {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            #[cfg(feature = "serial")]
            Transport::Serial(p) => p.write(buf),
            Transport::Tcp(s) => s.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            #[cfg(feature = "serial")]
            Transport::Serial(p) => p.flush(),
            Transport::Tcp(s) => s.flush(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_parse_and_print() {
        let tcp = |host: &str, port| Endpoint::Tcp {
            host: host.into(),
            port,
        };
        let serial = |path: &str, baud| Endpoint::Serial {
            path: path.into(),
            baud,
        };
        assert_eq!(
            "tcp://192.168.0.10".parse::<Endpoint>().unwrap(),
            tcp("192.168.0.10", 10940)
        );
        assert_eq!(
            "192.168.0.10:10941".parse::<Endpoint>().unwrap(),
            tcp("192.168.0.10", 10941)
        );
        assert_eq!(
            "tcp://localhost:7".parse::<Endpoint>().unwrap(),
            tcp("localhost", 7)
        );
        assert_eq!(
            "/dev/ttyACM0".parse::<Endpoint>().unwrap(),
            serial("/dev/ttyACM0", 115_200)
        );
        assert_eq!(
            "/dev/ttyUSB0@19200".parse::<Endpoint>().unwrap(),
            serial("/dev/ttyUSB0", 19_200)
        );
        assert!("tcp://host:99999".parse::<Endpoint>().is_err());
        assert!("/dev/ttyUSB0@fast".parse::<Endpoint>().is_err());
        assert_eq!(tcp("h", 1).to_string(), "tcp://h:1");
        assert_eq!(serial("/dev/x", 9600).to_string(), "/dev/x@9600");
        assert_eq!(tcp("h", 1).name(), "h:1");
        assert_eq!(serial("/dev/x", 9600).name(), "/dev/x");
    }

    #[test]
    fn opening_missing_things_names_them() {
        let err = open_serial(
            "/dev/ltgad-no-such-port",
            115_200,
            Duration::from_millis(10),
        )
        .unwrap_err();
        assert!(err.to_string().contains("/dev/ltgad-no-such-port"), "{err}");
        let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        let port = listener.local_addr().unwrap().port();
        drop(listener);
        let err = connect_tcp("127.0.0.1", port, Duration::from_millis(200)).unwrap_err();
        assert!(
            err.to_string().contains(&format!("127.0.0.1:{port}")),
            "{err}"
        );
    }
}
