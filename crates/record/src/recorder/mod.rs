//! [`Recorder`]: a recording written on its own thread, so the per-scan loop only copies the
//! scan into a recycled buffer and queues it.
//!
//! Live use never blocks: a full queue (the disk cannot keep up) drops the message and counts it.
//! A failing write (disk full, file too large, medium gone) stops the recording for good: the
//! file keeps what was flushed, [`Recorder::status`] says [`State::Stopped`] with the reason, and
//! every later call is a no-op, so tracking goes on.

mod worker;

use crate::encode::ScanValues;
use crate::entry::RecordedScan;
use crate::error::RecordError;
use crate::metadata::RunInfo;
use crate::parameters::GaitParameters;
use crate::prediction::{DiagnosticEvent, Prediction};
use crate::sink::{McapSink, SinkOptions};
use crate::truth::Truth;
use scip::{Info, Parameters, Scan, Version};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;
use worker::{Files, Worker};

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// One file (replaced if it exists; its folder is created if needed).
    File(PathBuf),
    /// A directory (created if needed) with one file per run named by its start time
    /// ([`file_name_for`](crate::file_name_for)); a new file is started when the current one spans `split`.
    Directory {
        /// The directory.
        dir: PathBuf,
        /// Longest stretch of log time in one file.
        split: Duration,
    },
}

/// Options of a [`Recorder`], with documented defaults.
#[derive(Debug, Clone)]
pub struct RecorderOptions {
    /// Longest time a message waits in memory before its chunk is closed and written (default
    /// 1 s): what a crash can lose.
    pub flush_interval: Duration,
    /// Log time between two periodic `/diagnostics` reports (default 1 s).
    pub diagnostics_interval: Duration,
    /// Messages the queue holds (default 512, about 4 s of scans and predictions at 40 Hz).
    pub queue: usize,
    /// When the queue is full: wait (offline tools, default false) or drop and count (live).
    pub block_when_full: bool,
    /// The file writer's options.
    pub sink: SinkOptions,
}

impl Default for RecorderOptions {
    fn default() -> RecorderOptions {
        RecorderOptions {
            flush_interval: Duration::from_secs(1),
            diagnostics_interval: Duration::from_secs(1),
            queue: 512,
            block_when_full: false,
            sink: SinkOptions::default(),
        }
    }
}

/// Whether the recorder is still writing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum State {
    /// Writing.
    Recording,
    /// A write failed; nothing more is written. The reason names the file.
    Stopped(String),
    /// Finished cleanly (summary and footer written).
    Finished,
}

/// A snapshot of a recorder, for a status line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Status {
    /// Writing, stopped or finished.
    pub state: State,
    /// The current (or last) file.
    pub path: PathBuf,
    /// Files started so far (more than 1 when split).
    pub files: u64,
    /// Bytes in all files as of their last flush.
    pub bytes: u64,
    /// Messages written, all files.
    pub messages: u64,
    /// Messages dropped because the queue was full.
    pub dropped: u64,
}

pub(crate) enum Command {
    Sensor(Box<(Parameters, Version, Option<Info>)>),
    Models(BTreeMap<String, String>),
    Counters(Arc<scip::Counters>),
    Scan(RecordedScan),
    Prediction(Box<Prediction>),
    GaitParameters(Box<GaitParameters>),
    Truth(Box<Truth>),
    Event(DiagnosticEvent, String, u64),
    Finish,
}

pub(crate) struct Shared {
    pub(crate) stopped: AtomicBool,
    pub(crate) dropped: AtomicU64,
    pub(crate) status: Mutex<Status>,
}

/// A recording in progress. See the [module docs](self).
pub struct Recorder {
    tx: SyncSender<Command>,
    block: bool,
    shared: Arc<Shared>,
    pool: Receiver<Vec<u32>>,
    thread: Option<JoinHandle<()>>,
}

impl Recorder {
    /// Creates the first file (so a bad path fails here, clearly) and starts the writer thread.
    pub fn start(
        destination: Destination,
        run: RunInfo,
        options: RecorderOptions,
    ) -> Result<Recorder, RecordError> {
        let files = Files::new(destination)?;
        let now = scip::time::unix_now_ns();
        let path = files.next_path(now)?;
        let sink = McapSink::create(&path, &run, now, &options.sink)?;
        let shared = Arc::new(Shared {
            stopped: AtomicBool::new(false),
            dropped: AtomicU64::new(0),
            status: Mutex::new(Status {
                state: State::Recording,
                path,
                files: 1,
                bytes: 0,
                messages: 0,
                dropped: 0,
            }),
        });
        let (tx, rx) = mpsc::sync_channel(options.queue.max(1));
        let (pool_tx, pool) = mpsc::channel();
        let block = options.block_when_full;
        let mut writer = Worker::new(sink, files, run, options, shared.clone(), pool_tx);
        let thread = std::thread::Builder::new()
            .name("ltgad-record".into())
            .spawn(move || writer.run(rx))
            .map_err(|e| RecordError::Stopped(format!("cannot start the writer thread: {e}")))?;
        Ok(Recorder {
            tx,
            block,
            shared,
            pool,
            thread: Some(thread),
        })
    }

    /// The sensor's parameters, version and state (after every connect): the `sensor` record,
    /// and the layout of the scans that follow.
    pub fn sensor(&self, parameters: &Parameters, version: &Version, info: Option<&Info>) {
        let what = (parameters.clone(), version.clone(), info.cloned());
        self.send(Command::Sensor(Box::new(what)));
    }

    /// The `models` record (e.g. `spec` → the model spec JSON).
    pub fn models(&self, fields: BTreeMap<String, String>) {
        self.send(Command::Models(fields));
    }

    /// The driver's counters, reported in every `/diagnostics` message from now on.
    pub fn counters(&self, counters: Arc<scip::Counters>) {
        self.send(Command::Counters(counters));
    }

    /// Queues a scan for `/scan`.
    pub fn scan(&self, scan: &Scan) {
        self.scan_values(&scan.into());
    }

    /// Queues a scan given by its values (e.g. one read back from a recording).
    pub fn scan_values(&self, scan: &ScanValues) {
        if self.shared.stopped.load(Ordering::Relaxed) {
            return;
        }
        let copy = |values: &[u32]| {
            let mut buffer = if values.is_empty() {
                Vec::new()
            } else {
                self.pool.try_recv().unwrap_or_default()
            };
            buffer.clear();
            buffer.extend_from_slice(values);
            buffer
        };
        self.send(Command::Scan(RecordedScan {
            sensor_time_ms: scan.sensor_time_ms,
            host_time_ns: scan.host_time_ns,
            first_step: scan.first_step,
            cluster: scan.cluster,
            ranges_mm: copy(scan.ranges_mm),
            intensities: copy(scan.intensities),
        }));
    }

    /// Queues a prediction for `/legs`, `/legs/track` and `/gait`.
    pub fn prediction(&self, prediction: &Prediction) {
        self.send(Command::Prediction(Box::new(*prediction)));
    }

    /// Queues the gait parameters of a completed stride for `/gait/parameters`.
    pub fn gait_parameters(&self, parameters: &GaitParameters) {
        self.send(Command::GaitParameters(Box::new(*parameters)));
    }

    /// Queues the simulated walker's truth of a scan for `/truth`.
    pub fn truth(&self, truth: Truth) {
        self.send(Command::Truth(Box::new(truth)));
    }

    /// Queues a `/diagnostics` message about a link event, stamped now.
    pub fn event(&self, event: DiagnosticEvent, detail: impl Into<String>) {
        self.event_at(event, detail, scip::time::unix_now_ns());
    }

    /// Queues a `/diagnostics` message about a link event at host time `host_time_ns` (ns since
    /// the UNIX epoch), e.g. one of a recording being converted. Log times never decrease, so an
    /// event stamped later than the scans that follow it moves their log times up to it.
    pub fn event_at(&self, event: DiagnosticEvent, detail: impl Into<String>, host_time_ns: u64) {
        self.send(Command::Event(event, detail.into(), host_time_ns));
    }

    /// The recorder's state, file and counts.
    pub fn status(&self) -> Status {
        let mut status = lock(&self.shared.status).clone();
        status.dropped = self.shared.dropped.load(Ordering::Relaxed);
        status
    }

    /// Writes what is queued, the summary and the footer, and waits for the thread. Returns the
    /// final status, or the error that stopped the recording earlier.
    pub fn finish(mut self) -> Result<Status, RecordError> {
        self.stop();
        let status = self.status();
        match &status.state {
            State::Stopped(reason) => Err(RecordError::Stopped(reason.clone())),
            _ => Ok(status),
        }
    }

    fn stop(&mut self) {
        if let Some(thread) = self.thread.take() {
            let _ = self.tx.send(Command::Finish);
            if thread.join().is_err() {
                self.shared.stopped.store(true, Ordering::Relaxed);
                lock(&self.shared.status).state =
                    State::Stopped("the writer thread panicked".into());
            }
        }
    }

    fn send(&self, command: Command) {
        if self.shared.stopped.load(Ordering::Relaxed) {
            return;
        }
        let result = if self.block {
            self.tx.send(command).map_err(|_| ())
        } else {
            match self.tx.try_send(command) {
                Err(TrySendError::Full(_)) => {
                    self.shared.dropped.fetch_add(1, Ordering::Relaxed);
                    Ok(())
                }
                other => other.map_err(|_| ()),
            }
        };
        if result.is_err() {
            self.shared.stopped.store(true, Ordering::Relaxed);
        }
    }
}

impl Drop for Recorder {
    /// Finishes the file, as [`Recorder::finish`] does.
    fn drop(&mut self) {
        self.stop();
    }
}

pub(crate) fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}
