//! Serving the simulator on a pseudo-terminal, as a USB sensor appears (`/dev/ttyACM0`).

use crate::error::SimError;
use crate::sensor::SimSensor;
use crate::serve::{serve_connection, Ended, Shutdown, SimThread, POLL_INTERVAL};
use serialport::{SerialPort, TTYPort};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long a write may wait for the client to read before its bytes are dropped.
const WRITE_TIMEOUT: Duration = Duration::from_millis(200);

/// How long an unplug waits after the last write before closing the pair: closing a master
/// discards what the client has not read yet, and the blocks a sensor sent before it was
/// unplugged have reached the host.
const UNPLUG_LINGER: Duration = Duration::from_millis(100);

/// The master side of a pseudo-terminal: a short read timeout, a longer write timeout.
struct Master {
    reader: TTYPort,
    writer: TTYPort,
}

impl Read for Master {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.reader.read(buf)
    }
}

impl Write for Master {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        // tcdrain on a master would wait for the client to read; writes need no flushing.
        Ok(())
    }
}

/// One pseudo-terminal pair; the slave handle stays open so reads of the master do not fail
/// while no client has the device open.
struct Pair {
    master: Master,
    _slave: TTYPort,
    device: String,
}

fn open_pair() -> Result<Pair, SimError> {
    let (mut reader, slave) = TTYPort::pair()?;
    let device = slave.name().ok_or_else(|| SimError::Config {
        what: "the new pseudo-terminal has no device name".to_string(),
    })?;
    let mut writer = reader.try_clone_native()?;
    reader.set_timeout(POLL_INTERVAL)?;
    writer.set_timeout(WRITE_TIMEOUT)?;
    Ok(Pair {
        master: Master { reader, writer },
        _slave: slave,
        device,
    })
}

/// A pseudo-terminal with a symbolic link to its slave device; the link is removed on drop.
///
/// A drop fault "unplugs" the sensor: the pair is closed (the client sees an I/O error) and a
/// new one is linked at the same path, as a USB sensor that re-enumerates.
pub struct PtyServer {
    link: PathBuf,
    pair: Pair,
}

impl std::fmt::Debug for PtyServer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PtyServer")
            .field("link", &self.link)
            .field("device", &self.pair.device)
            .finish()
    }
}

impl PtyServer {
    /// Creates a pseudo-terminal and links `link` to its slave. An existing symbolic link at
    /// `link` is replaced; any other file there is an error.
    pub fn create(link: impl Into<PathBuf>) -> Result<PtyServer, SimError> {
        let link = link.into();
        let pair = open_pair()?;
        replace_link(&link, &pair.device)?;
        Ok(PtyServer { link, pair })
    }

    /// The slave device the link points to now (e.g. `/dev/pts/3`).
    pub fn device(&self) -> &str {
        &self.pair.device
    }

    /// The link path clients open.
    pub fn link(&self) -> &Path {
        &self.link
    }

    /// Serves until shutdown is requested.
    pub fn serve(&mut self, sensor: &mut SimSensor, shutdown: &Shutdown) -> Result<(), SimError> {
        loop {
            let result = serve_connection(sensor, &mut self.pair.master, shutdown);
            let ended = result.map_err(|reason| SimError::Io {
                transport: format!("pseudo-terminal {}", self.pair.device),
                reason,
            })?;
            match ended {
                Ended::Shutdown => return Ok(()),
                Ended::ClientLeft | Ended::Dropped => {
                    if ended == Ended::Dropped {
                        std::thread::sleep(UNPLUG_LINGER);
                    }
                    log::info!(
                        "{}: re-creating {} (unplugged)",
                        self.link.display(),
                        self.device()
                    );
                    sensor.connection_closed();
                    self.pair = open_pair()?;
                    replace_link(&self.link, &self.pair.device)?;
                    log::info!("{}: now {}", self.link.display(), self.device());
                }
            }
        }
    }

    /// Serves on a background thread until [`SimThread::stop`].
    pub fn spawn(mut self, mut sensor: SimSensor) -> SimThread {
        SimThread::spawn(move |shutdown| {
            self.serve(&mut sensor, &shutdown)?;
            Ok(sensor)
        })
    }
}

impl Drop for PtyServer {
    fn drop(&mut self) {
        let ours = std::fs::read_link(&self.link).is_ok_and(|t| t == Path::new(&self.pair.device));
        if ours {
            let _ = std::fs::remove_file(&self.link);
        }
    }
}

/// Points `link` at `target` atomically (a temporary link renamed over it).
fn replace_link(link: &Path, target: &str) -> Result<(), SimError> {
    let err = |reason| SimError::Link {
        link: link.to_path_buf(),
        target: target.to_string(),
        reason,
    };
    match std::fs::symlink_metadata(link) {
        Ok(meta) if !meta.file_type().is_symlink() => {
            return Err(err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                "a file that is not a symbolic link is in the way",
            )));
        }
        _ => {}
    }
    let mut tmp = link.as_os_str().to_owned();
    tmp.push(format!(".{}.tmp", std::process::id()));
    let tmp = PathBuf::from(tmp);
    let _ = std::fs::remove_file(&tmp);
    std::os::unix::fs::symlink(target, &tmp).map_err(err)?;
    std::fs::rename(&tmp, link).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })
}

/// Creates a pseudo-terminal linked at `link` and serves it until shutdown is requested; the
/// link is removed on return.
pub fn serve_pty(sensor: &mut SimSensor, link: &Path, shutdown: &Shutdown) -> Result<(), SimError> {
    PtyServer::create(link)?.serve(sensor, shutdown)
}
