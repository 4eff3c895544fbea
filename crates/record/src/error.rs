//! The one error type of the crate.

use std::path::{Path, PathBuf};
use thiserror::Error;

/// What went wrong writing or reading a recording. Every variant names the file.
#[derive(Debug, Error)]
pub enum RecordError {
    /// The file could not be created, written, synced or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The MCAP writer refused an operation.
    #[error("{}: writing MCAP: {reason}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What the writer said.
        reason: String,
    },
    /// The file is not a readable MCAP from this point on.
    #[error(
        "{}: {what} (at or after byte {offset} of {size}; {messages} messages read before it)",
        path.display()
    )]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What the reader found wrong.
        what: String,
        /// Bytes of the file consumed by the reader when it failed.
        offset: u64,
        /// The file's size.
        size: u64,
        /// Messages read successfully before the failure.
        messages: u64,
    },
    /// The file stops early: it was not finished (a crash, a full disk, a copy in progress).
    /// Everything before was read.
    #[error(
        "{}: the file ends inside a record: truncated, not finished ({size} bytes; the {messages} messages before it were read)",
        path.display()
    )]
    Truncated {
        /// The file.
        path: PathBuf,
        /// The file's size.
        size: u64,
        /// Messages read before the end.
        messages: u64,
    },
    /// A message of a known channel does not have the layout of its schema.
    #[error("{}: message {index} on {topic} (log time {log_time} ns): {reason}", path.display())]
    BadMessage {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: &'static str,
        /// 0-based index of the message in the file.
        index: u64,
        /// Its log time.
        log_time: u64,
        /// What is wrong.
        reason: String,
    },
    /// A metadata record this crate writes is missing a field or has a bad value.
    #[error("{}: metadata {name:?}: {reason}", path.display())]
    BadMetadata {
        /// The file.
        path: PathBuf,
        /// The record's name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// The recorder stopped earlier (the reason it gave then) and writes nothing more.
    #[error("recording stopped: {0}")]
    Stopped(String),
}

impl RecordError {
    /// An I/O error on `path`.
    pub(crate) fn io(path: &Path, source: std::io::Error) -> RecordError {
        RecordError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A writer error on `path`; I/O errors keep the operating system's message.
    pub(crate) fn write(path: &Path, err: mcap::McapError) -> RecordError {
        match err {
            mcap::McapError::Io(source) => RecordError::io(path, source),
            other => RecordError::Write {
                path: path.to_path_buf(),
                reason: describe(&other),
            },
        }
    }
}

/// An MCAP error with its causes (the crate's messages alone omit them).
pub(crate) fn describe(err: &mcap::McapError) -> String {
    let mut text = err.to_string();
    let mut source = std::error::Error::source(err);
    while let Some(cause) = source {
        text.push_str(": ");
        text.push_str(&cause.to_string());
        source = cause.source();
    }
    text
}
