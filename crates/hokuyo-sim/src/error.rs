//! The one error type of this crate.

use std::io;
use std::path::PathBuf;
use thiserror::Error;

/// Why the simulator could not be configured or could not serve.
#[derive(Debug, Error)]
pub enum SimError {
    /// A configuration value outside its domain.
    #[error("invalid simulator configuration: {what}")]
    Config {
        /// What is wrong and what was expected.
        what: String,
    },
    /// The TCP listener could not be created.
    #[error("cannot listen on {addr}: {reason}")]
    Bind {
        /// The address asked for.
        addr: String,
        /// The operating system's reason.
        reason: io::Error,
    },
    /// Reading or writing a transport failed in a way that ends serving.
    #[error("{transport}: {reason}")]
    Io {
        /// The transport, e.g. `TCP listener 127.0.0.1:10940` or `pseudo-terminal /dev/pts/3`.
        transport: String,
        /// The operating system's reason.
        reason: io::Error,
    },
    /// A pseudo-terminal pair could not be created or configured.
    #[error("cannot create a pseudo-terminal: {0}")]
    Pty(serialport::Error),
    /// The symbolic link to the pseudo-terminal could not be created.
    #[error("cannot link {} to {target}: {reason}", link.display())]
    Link {
        /// The link path asked for.
        link: PathBuf,
        /// The pseudo-terminal device it should point to.
        target: String,
        /// The operating system's reason.
        reason: io::Error,
    },
}

impl From<serialport::Error> for SimError {
    fn from(e: serialport::Error) -> Self {
        SimError::Pty(e)
    }
}
