//! The crate's error type for everything that does I/O.

use crate::reply::{ReplyError, Status};
use crate::request::RequestError;
use std::time::Duration;
use thiserror::Error;

/// What went wrong talking to a sensor.
#[derive(Debug, Error)]
pub enum Error {
    /// The transport failed (serial `EIO` after an unplug, TCP reset, …).
    #[error("transport error: {0}")]
    Io(#[from] std::io::Error),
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

impl Error {
    /// Whether the link is still usable: a bad or refused reply is, a dead or silent link is not.
    pub fn link_is_alive(&self) -> bool {
        matches!(
            self,
            Error::Reply(_) | Error::Status { .. } | Error::Request(_) | Error::NotStreaming
        )
    }
}
