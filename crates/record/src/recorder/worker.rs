//! The writer thread of a [`Recorder`](super::Recorder): the files of a destination, and the
//! loop that encodes queued messages, flushes, reports diagnostics and splits files.

use super::{lock, Command, Destination, RecorderOptions, Shared, State};
use crate::entry::RecordedScan;
use crate::error::RecordError;
use crate::metadata::RunInfo;
use crate::naming::file_name_for;
use crate::prediction::{DiagnosticEvent, Diagnostics, Latency};
use crate::sink::McapSink;
use scip::{Info, Parameters, Version};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::Instant;

/// The files of a destination.
pub(crate) struct Files {
    destination: Destination,
}

impl Files {
    pub(crate) fn new(destination: Destination) -> Result<Files, RecordError> {
        let dir = match &destination {
            Destination::Directory { dir, .. } => Some(dir.as_path()),
            Destination::File(path) => path.parent().filter(|p| !p.as_os_str().is_empty()),
        };
        if let Some(dir) = dir {
            std::fs::create_dir_all(dir).map_err(|e| {
                let e = if e.kind() == std::io::ErrorKind::AlreadyExists {
                    std::io::Error::other("exists and is not a folder")
                } else {
                    e
                };
                RecordError::io(dir, e)
            })?;
        }
        Ok(Files { destination })
    }

    /// The split interval in ns, if the destination splits.
    fn split_ns(&self) -> Option<u64> {
        match &self.destination {
            Destination::File(_) => None,
            Destination::Directory { split, .. } => Some(split.as_nanos().max(1) as u64),
        }
    }

    /// The path of a file started at `unix_ns`: the file itself, or a fresh name in the directory.
    pub(crate) fn next_path(&self, unix_ns: u64) -> Result<PathBuf, RecordError> {
        match &self.destination {
            Destination::File(path) => Ok(path.clone()),
            Destination::Directory { dir, .. } => Ok(fresh_name(dir, &file_name_for(unix_ns))),
        }
    }
}

/// `dir/name`, or `dir/stem-N.mcap` for the smallest N that does not exist yet.
fn fresh_name(dir: &Path, name: &str) -> PathBuf {
    let first = dir.join(name);
    if !first.exists() {
        return first;
    }
    let stem = name.trim_end_matches(".mcap");
    (1..)
        .map(|n| dir.join(format!("{stem}-{n}.mcap")))
        .find(|p| !p.exists())
        .expect("some suffix is free")
}

/// The writer thread's state.
pub(crate) struct Worker {
    sink: Option<McapSink>,
    files: Files,
    run: RunInfo,
    options: RecorderOptions,
    shared: Arc<Shared>,
    pool: Sender<Vec<u32>>,
    sensor: Option<Box<(Parameters, Version, Option<Info>)>>,
    models: Option<BTreeMap<String, String>>,
    counters: Option<Arc<scip::Counters>>,
    latencies: Vec<u64>,
    last_report_ns: Option<u64>,
    last_scan_ms: u64,
    /// Bytes and messages of the files already finished.
    done_bytes: u64,
    done_messages: u64,
}

impl Worker {
    /// The state of a writer that starts on `sink`, the destination's first file.
    pub(crate) fn new(
        sink: McapSink,
        files: Files,
        run: RunInfo,
        options: RecorderOptions,
        shared: Arc<Shared>,
        pool: Sender<Vec<u32>>,
    ) -> Worker {
        Worker {
            sink: Some(sink),
            files,
            run,
            options,
            shared,
            pool,
            sensor: None,
            models: None,
            counters: None,
            latencies: Vec::with_capacity(64),
            last_report_ns: None,
            last_scan_ms: 0,
            done_bytes: 0,
            done_messages: 0,
        }
    }

    /// Handles commands until `Finish` (or the recorder is gone), then finishes the file.
    pub(crate) fn run(&mut self, rx: Receiver<Command>) {
        let interval = self.options.flush_interval;
        let mut next_flush = Instant::now() + interval;
        loop {
            let wait = next_flush.saturating_duration_since(Instant::now());
            match rx.recv_timeout(wait) {
                Ok(Command::Finish) | Err(RecvTimeoutError::Disconnected) => break,
                Ok(command) => {
                    if let Err(e) = self.handle(command) {
                        self.fail(e);
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
            }
            if Instant::now() >= next_flush {
                if let Some(Err(e)) = self.sink.as_mut().map(McapSink::flush) {
                    self.fail(e);
                }
                self.publish();
                next_flush = Instant::now() + interval;
            }
        }
        if let Some(sink) = self.sink.take() {
            let messages = sink.messages();
            match sink.finish() {
                Ok(bytes) => {
                    self.done_bytes += bytes;
                    self.done_messages += messages;
                    self.publish();
                    lock(&self.shared.status).state = State::Finished;
                }
                Err(e) => self.fail(e),
            }
        }
    }

    fn handle(&mut self, command: Command) -> Result<(), RecordError> {
        let Some(sink) = self.sink.as_mut() else {
            if let Command::Scan(scan) = command {
                self.recycle(scan);
            }
            return Ok(());
        };
        match command {
            Command::Sensor(what) => {
                sink.sensor(&what.0, &what.1, what.2.as_ref())?;
                self.sensor = Some(what);
            }
            Command::Models(fields) => {
                sink.models(fields.clone())?;
                self.models = Some(fields);
            }
            Command::Counters(counters) => self.counters = Some(counters),
            Command::Scan(scan) => {
                self.rotate_if_due(scan.host_time_ns)?;
                let sink = self.sink.as_mut().expect("rotation leaves a sink");
                let result = sink.scan(&scan.values());
                self.last_scan_ms = scan.sensor_time_ms;
                let host = scan.host_time_ns;
                self.recycle(scan);
                result?;
                self.report_if_due(host)?;
            }
            Command::Prediction(p) => {
                self.latencies.push(p.latency_us);
                sink.prediction(&p)?;
            }
            Command::GaitParameters(g) => sink.gait_parameters(&g)?,
            Command::Truth(t) => sink.truth(&t)?,
            Command::Event(event, detail, host) => self.report(event, detail, host)?,
            Command::Finish => {}
        }
        Ok(())
    }

    fn recycle(&self, scan: RecordedScan) {
        for buffer in [scan.ranges_mm, scan.intensities] {
            if buffer.capacity() > 0 {
                let _ = self.pool.send(buffer);
            }
        }
    }

    /// A periodic `/diagnostics` report when `diagnostics_interval` of log time has passed.
    fn report_if_due(&mut self, host_ns: u64) -> Result<(), RecordError> {
        let interval = self.options.diagnostics_interval.as_nanos() as u64;
        let last = *self.last_report_ns.get_or_insert(host_ns);
        if host_ns.saturating_sub(last) >= interval {
            self.report(DiagnosticEvent::Periodic, String::new(), host_ns)?;
        }
        Ok(())
    }

    fn report(
        &mut self,
        event: DiagnosticEvent,
        detail: String,
        host_ns: u64,
    ) -> Result<(), RecordError> {
        let latency_us = if event == DiagnosticEvent::Periodic {
            self.last_report_ns = Some(host_ns);
            let latency = Latency::of(&mut self.latencies);
            self.latencies.clear();
            latency
        } else {
            Latency::default()
        };
        let message = Diagnostics {
            timestamp_ms: self.last_scan_ms,
            host_time_ns: host_ns,
            event,
            detail,
            counters: self
                .counters
                .as_ref()
                .map(|c| c.snapshot())
                .unwrap_or_default(),
            latency_us,
            dropped_messages: self.shared.dropped.load(Ordering::Relaxed),
        };
        match self.sink.as_mut() {
            Some(sink) => sink.diagnostics(&message),
            None => Ok(()),
        }
    }

    /// Starts a new file when the current one spans the split interval (directories only); the
    /// new file gets the `ltgad`, `sensor` and `models` records again.
    fn rotate_if_due(&mut self, host_ns: u64) -> Result<(), RecordError> {
        let (Some(split), Some(sink)) = (self.files.split_ns(), self.sink.as_ref()) else {
            return Ok(());
        };
        let Some((first, _)) = sink.log_time_span() else {
            return Ok(());
        };
        if host_ns.saturating_sub(first) < split {
            return Ok(());
        }
        let old = self.sink.take().expect("checked above");
        let messages = old.messages();
        self.done_bytes += old.finish()?;
        self.done_messages += messages;
        let path = self.files.next_path(host_ns)?;
        let mut sink = McapSink::create(&path, &self.run, host_ns, &self.options.sink)?;
        if let Some(what) = &self.sensor {
            sink.sensor(&what.0, &what.1, what.2.as_ref())?;
        }
        if let Some(fields) = &self.models {
            sink.models(fields.clone())?;
        }
        self.sink = Some(sink);
        let mut status = lock(&self.shared.status);
        status.path = path;
        status.files += 1;
        Ok(())
    }

    /// Copies the counts into the shared status.
    fn publish(&self) {
        let (bytes, messages) = self
            .sink
            .as_ref()
            .map_or((0, 0), |s| (s.bytes(), s.messages()));
        let mut status = lock(&self.shared.status);
        status.bytes = self.done_bytes + bytes;
        status.messages = self.done_messages + messages;
    }

    /// Stops for good: drops the file (what was flushed stays readable) and says why.
    fn fail(&mut self, error: RecordError) {
        self.publish();
        // Dropping a failed writer writes nothing more.
        self.sink = None;
        self.shared.stopped.store(true, Ordering::Relaxed);
        lock(&self.shared.status).state = State::Stopped(error.to_string());
    }
}
