//! The crate's error type for everything that does I/O.

use crate::reply::{ReplyError, Status};
use crate::request::RequestError;
use std::time::Duration;
use thiserror::Error;

/// What went wrong talking to a sensor.
#[derive(Debug, Error)]
pub enum Error {
    /// The transport failed (serial `EIO` after an unplug, TCP reset, …).
    #[error("transport error on {endpoint}: {source}")]
    Io {
        /// Where the sensor is: a serial device path or `host:port` (see
        /// [`crate::ConnectOptions::endpoint`]).
        endpoint: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The transport reported end of stream: the sensor closed the connection or vanished.
    #[error("the sensor closed the connection (end of stream)")]
    Disconnected,
    /// No complete reply within the reply timeout.
    #[error("no reply to {waiting_for} within {timeout:?}")]
    Timeout {
        /// The request (or scan) waited for.
        waiting_for: String,
        /// The timeout.
        timeout: Duration,
    },
    /// A request could not be encoded.
    #[error("bad request: {0}")]
    Request(#[from] RequestError),
    /// A reply was malformed or failed its checksum; it was dropped and counted.
    #[error("bad reply: {0}")]
    Reply(#[from] ReplyError),
    /// The sensor answered a request with an error status.
    #[error("{request} refused with status {status}")]
    Status {
        /// The request line without its end.
        request: String,
        /// The status.
        status: Status,
    },
    /// The connect handshake could not bring the sensor into SCIP 2.0 command mode.
    #[error("handshake failed: {0}")]
    Handshake(String),
    /// [`crate::Device::next_scan`] was called with no stream running (never started, stopped,
    /// or a finite stream delivered its last scan).
    #[error("no scan stream is running")]
    NotStreaming,
}

/// What [`Error::Io`] names when nobody told the driver where the sensor is.
pub const UNNAMED_ENDPOINT: &str = "the sensor";

impl Error {
    /// Whether the link is still usable: a bad or refused reply is, a dead or silent link is not.
    pub fn link_is_alive(&self) -> bool {
        matches!(
            self,
            Error::Reply(_) | Error::Status { .. } | Error::Request(_) | Error::NotStreaming
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ConnectOptions, Device};
    use std::io;

    /// A transport whose writes succeed and whose reads fail, or whose writes fail.
    #[derive(Debug)]
    struct Broken {
        writes_fail: bool,
    }

    impl io::Read for Broken {
        fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
            Err(io::Error::other("read refused"))
        }
    }

    impl io::Write for Broken {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.writes_fail {
                return Err(io::Error::other("write refused"));
            }
            Ok(buf.len())
        }

        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn transport_errors_name_the_endpoint() {
        for (writes_fail, what) in [(true, "write refused"), (false, "read refused")] {
            let options = ConnectOptions {
                endpoint: "/dev/ttyACM7".into(),
                ..ConnectOptions::default()
            };
            let err = Device::connect_with(Broken { writes_fail }, &options).unwrap_err();
            assert!(matches!(&err, Error::Io { endpoint, .. } if endpoint == "/dev/ttyACM7"));
            assert_eq!(
                err.to_string(),
                format!("transport error on /dev/ttyACM7: {what}")
            );
            assert!(!err.link_is_alive());
        }
        let err = Device::connect(Broken { writes_fail: true }).unwrap_err();
        assert_eq!(
            err.to_string(),
            "transport error on the sensor: write refused"
        );
    }
}
