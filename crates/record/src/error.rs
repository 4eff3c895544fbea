//! The one error type of the crate.

use crate::locate::Damage;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Where the damage is, for the message: the damaged record when found, else where the reader
/// stopped.
fn place(damage: Option<&Damage>, offset: u64, size: u64) -> String {
    match damage {
        Some(d) => format!("the damage: {} (of {size} bytes)", d.what),
        None => format!("the reader stopped at byte {offset} of {size}"),
    }
}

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
        "{}: {what} ({}; {messages} messages read before it)",
        path.display(),
        place(damage.as_ref(), *offset, *size)
    )]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What the reader found wrong.
        what: String,
        /// Bytes of the file consumed by the reader when it failed (the end of the record it
        /// was reading, not where the damage is).
        offset: u64,
        /// The file's size.
        size: u64,
        /// Messages read successfully before the failure.
        messages: u64,
        /// The first damaged record, found by walking the file's records.
        damage: Option<Damage>,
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
    let mut text = plain(&err.to_string());
    let mut source = std::error::Error::source(err);
    while let Some(cause) = source {
        let cause_text = plain(&cause.to_string());
        if !text.contains(&cause_text) {
            text.push_str(": ");
            text.push_str(&cause_text);
        }
        source = cause.source();
    }
    text
}

/// The first line of a parser's message without terminal colours: the binary parser's errors
/// carry a multi-line backtrace with ANSI escapes and build paths, which a user cannot use.
fn plain(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.lines().next().unwrap_or("").chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            // CSI: ESC [ parameters final-byte.
            if chars.next() == Some('[') {
                for c in chars.by_ref() {
                    if ('@'..='~').contains(&c) {
                        break;
                    }
                }
            }
        } else {
            out.push(c);
        }
    }
    out.trim().trim_end_matches(':').trim().to_string()
}

#[cfg(test)]
mod plain_tests {
    #[test]
    fn a_backtrace_with_colours_becomes_one_plain_line() {
        let text = "\u{1b}[1mbad magic\u{1b}[0m at 0x0:\n \u{1b}[2m0:\u{1b}[0m /build/src/x.rs:12";
        assert_eq!(super::plain(text), "bad magic at 0x0");
        assert_eq!(super::plain("fine"), "fine");
    }
}
