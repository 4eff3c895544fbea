//! [`McapSink`]: the channels, metadata and messages of one recording file, written in the
//! calling thread. [`crate::Recorder`] runs one on its own thread.

use crate::channels::{Topic, MESSAGE_ENCODING, SCHEMA_ENCODING};
use crate::encode::{Encoder, ScanValues};
use crate::error::RecordError;
use crate::metadata::{sensor_fields, RunInfo, MODELS, RUN, SENSOR};
use crate::naming::rfc3339;
use crate::parameters::GaitParameters;
use crate::prediction::{Diagnostics, Prediction};
use crate::truth::Truth;
use geom::{Mounting, ScanGeometry};
use mcap::records::{MessageHeader, Metadata};
use scip::{Info, Parameters, Version};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// Options of a [`McapSink`], with documented defaults.
#[derive(Debug, Clone)]
pub struct SinkOptions {
    /// zstd level of the chunks (default 18). Scans written as JSON text compress far better with
    /// zstd's 3-byte matches, which the streaming encoder uses from level 18 on: 40 Hz of 682
    /// beams take about 35 % less than at the library's default level 3, for about 8 % of one
    /// core (see `cargo bench -p ltgad-record`).
    pub compression_level: u32,
    /// `fdatasync` the file at every [`McapSink::flush`] (default true), so a power loss keeps
    /// what was flushed, not only a killed process.
    pub sync: bool,
    /// Longest stretch of log time in one chunk (default 1 s): a message that would make the
    /// open chunk span more is preceded by a [`McapSink::flush`]. With the recorder's
    /// once-a-second flushes by the clock this bounds what a crash loses even when the writer
    /// runs behind (a busy machine, a slow disk), and every chunk a viewer seeks to is short.
    pub max_chunk_span: std::time::Duration,
}

impl Default for SinkOptions {
    fn default() -> SinkOptions {
        SinkOptions {
            compression_level: 18,
            sync: true,
            max_chunk_span: std::time::Duration::from_secs(1),
        }
    }
}

/// The file under the MCAP writer: buffered, counting its bytes, synced on flush.
struct Durable {
    inner: BufWriter<File>,
    position: u64,
    /// Bytes handed to the file by the last flush, shared with the [`McapSink`].
    flushed: Arc<AtomicU64>,
    sync: bool,
}

impl Write for Durable {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.position += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()?;
        if self.sync {
            self.inner.get_ref().sync_data()?;
        }
        self.flushed.store(self.position, Ordering::Relaxed);
        Ok(())
    }
}

impl Seek for Durable {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.position = self.inner.seek(pos)?;
        Ok(self.position)
    }

    fn stream_position(&mut self) -> io::Result<u64> {
        Ok(self.position)
    }
}

/// The MCAP writer of one file and what it has written.
struct Output {
    path: PathBuf,
    writer: mcap::Writer<Durable>,
    flushed: Arc<AtomicU64>,
    channels: BTreeMap<Topic, u16>,
    sequence: u32,
    last_log_time: u64,
    first_log_time: Option<u64>,
    /// Log time of the first message of the open chunk.
    chunk_log_time: Option<u64>,
    messages: u64,
}

impl Output {
    /// Writes one encoded message to `topic`. Log times never decrease: a host clock stepped back
    /// repeats the last log time. Publish times are the sensor's clock.
    fn put(
        &mut self,
        topic: Topic,
        host_time_ns: u64,
        sensor_time_ms: u64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        let log_time = host_time_ns.max(self.last_log_time);
        let header = MessageHeader {
            channel_id: self.channels[&topic],
            sequence: self.sequence,
            log_time,
            publish_time: sensor_time_ms.saturating_mul(1_000_000),
        };
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(|e| RecordError::write(&self.path, e))?;
        self.sequence = self.sequence.wrapping_add(1);
        self.last_log_time = log_time;
        self.first_log_time.get_or_insert(log_time);
        self.chunk_log_time.get_or_insert(log_time);
        self.messages += 1;
        Ok(())
    }
}

/// One recording file being written. Chunks are closed by [`McapSink::flush`] (or when they
/// reach 1 MiB); until then their messages are only in memory.
pub struct McapSink {
    out: Output,
    geometry: Option<ScanGeometry>,
    mounting: Mounting,
    transform_due: bool,
    max_chunk_span_ns: u64,
    encoder: Encoder,
}

impl McapSink {
    /// Creates (or replaces) the file at `path`, with the schemas, the channels and the `ltgad`
    /// record of `run`; `started_ns` (ns since the UNIX epoch) is its start.
    pub fn create(
        path: impl AsRef<Path>,
        run: &RunInfo,
        started_ns: u64,
        options: &SinkOptions,
    ) -> Result<McapSink, RecordError> {
        let path = path.as_ref().to_path_buf();
        let file = File::create(&path).map_err(|e| RecordError::io(&path, e))?;
        let flushed = Arc::new(AtomicU64::new(0));
        let durable = Durable {
            inner: BufWriter::with_capacity(1 << 16, file),
            position: 0,
            flushed: flushed.clone(),
            sync: options.sync,
        };
        // Chunks are built in memory and written whole: a crash leaves whole chunks behind.
        let write_options = mcap::WriteOptions::new()
            .profile("")
            .library(concat!("ltgad-record/", env!("CARGO_PKG_VERSION")))
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(options.compression_level)
            .compression_threads(0)
            .disable_seeking(true);
        let mut writer = mcap::Writer::with_options(durable, write_options)
            .map_err(|e| RecordError::write(&path, e))?;
        let mut channels = BTreeMap::new();
        for topic in Topic::ALL {
            let schema = writer
                .add_schema(
                    topic.schema_name(),
                    SCHEMA_ENCODING,
                    topic.schema().as_bytes(),
                )
                .map_err(|e| RecordError::write(&path, e))?;
            let id = writer
                .add_channel(schema, topic.name(), MESSAGE_ENCODING, &BTreeMap::new())
                .map_err(|e| RecordError::write(&path, e))?;
            channels.insert(topic, id);
        }
        let mut sink = McapSink {
            out: Output {
                path,
                writer,
                flushed,
                channels,
                sequence: 0,
                last_log_time: 0,
                first_log_time: None,
                chunk_log_time: None,
                messages: 0,
            },
            geometry: None,
            mounting: run.mounting,
            transform_due: true,
            max_chunk_span_ns: options.max_chunk_span.as_nanos().min(u128::from(u64::MAX)) as u64,
            encoder: Encoder::new(),
        };
        sink.metadata(RUN, run.fields(&rfc3339(started_ns)))?;
        Ok(sink)
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.out.path
    }

    /// Bytes in the file as of the last flush.
    pub fn bytes(&self) -> u64 {
        self.out.flushed.load(Ordering::Relaxed)
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.out.messages
    }

    /// Log time of the first and the last message, if any.
    pub fn log_time_span(&self) -> Option<(u64, u64)> {
        let o = &self.out;
        o.first_log_time.map(|first| (first, o.last_log_time))
    }

    /// Writes a metadata record.
    pub fn metadata(
        &mut self,
        name: &str,
        fields: BTreeMap<String, String>,
    ) -> Result<(), RecordError> {
        let record = Metadata {
            name: name.into(),
            metadata: fields,
        };
        self.out
            .writer
            .write_metadata(&record)
            .map_err(|e| RecordError::write(&self.out.path, e))
    }

    /// Writes the `sensor` record; the scans that follow are laid out with these parameters.
    pub fn sensor(
        &mut self,
        parameters: &Parameters,
        version: &Version,
        info: Option<&Info>,
    ) -> Result<(), RecordError> {
        self.geometry = Some(ScanGeometry::from(parameters));
        self.metadata(SENSOR, sensor_fields(parameters, version, info))
    }

    /// Writes the `models` record.
    pub fn models(&mut self, fields: BTreeMap<String, String>) -> Result<(), RecordError> {
        self.metadata(MODELS, fields)
    }

    /// Writes one scan to `/scan`, logged at its host time, stamped with its sensor time.
    pub fn scan(&mut self, scan: &ScanValues) -> Result<(), RecordError> {
        let geometry = self.geometry.ok_or_else(|| RecordError::Write {
            path: self.out.path.clone(),
            reason: "a scan before the sensor's parameters (call sensor() first)".into(),
        })?;
        self.start_chunk_if_due(scan.host_time_ns, scan.sensor_time_ms)?;
        let data = self.encoder.scan(&geometry, scan);
        self.out
            .put(Topic::Scan, scan.host_time_ns, scan.sensor_time_ms, data)
    }

    /// Writes one prediction: `/legs` (the scene), `/legs/track` and `/gait`, logged at the
    /// scan's host time.
    pub fn prediction(&mut self, p: &Prediction) -> Result<(), RecordError> {
        let (host, sensor) = (p.host_time_ns, p.timestamp_ms);
        self.start_chunk_if_due(host, sensor)?;
        self.out
            .put(Topic::Legs, host, sensor, self.encoder.scene(p))?;
        self.out
            .put(Topic::Track, host, sensor, self.encoder.track(p))?;
        self.out
            .put(Topic::Gait, host, sensor, self.encoder.gait(p))
    }

    /// Writes one `/gait/parameters` message, logged at its scan's host time.
    pub fn gait_parameters(&mut self, g: &GaitParameters) -> Result<(), RecordError> {
        let (host, sensor) = (g.host_time_ns, g.timestamp_ms);
        self.start_chunk_if_due(host, sensor)?;
        let data = self.encoder.gait_parameters(g);
        self.out.put(Topic::GaitParameters, host, sensor, data)
    }

    /// Writes one `/truth` message, logged at its scan's host time.
    pub fn truth(&mut self, t: &Truth) -> Result<(), RecordError> {
        let (host, sensor) = (t.host_time_ns, t.timestamp_ms);
        self.start_chunk_if_due(host, sensor)?;
        let data = self.encoder.truth(t);
        self.out.put(Topic::Truth, host, sensor, data)
    }

    /// Writes one `/diagnostics` message, logged at its host time.
    pub fn diagnostics(&mut self, d: &Diagnostics) -> Result<(), RecordError> {
        let (host, sensor) = (d.host_time_ns, d.timestamp_ms);
        self.start_chunk_if_due(host, sensor)?;
        let data = self.encoder.diagnostics(d);
        self.out.put(Topic::Diagnostics, host, sensor, data)
    }

    /// Closes the open chunk and hands the file everything written so far (synced with
    /// [`SinkOptions::sync`]). The next chunk starts with the `/tf` transform again, so every
    /// readable prefix and every chunk a viewer seeks to has it.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.out
            .writer
            .flush()
            .map_err(|e| RecordError::write(&self.out.path, e))?;
        self.transform_due = true;
        self.out.chunk_log_time = None;
        Ok(())
    }

    /// Writes the summary and the footer and closes the file; returns its size in bytes.
    pub fn finish(self) -> Result<u64, RecordError> {
        let Output {
            path, mut writer, ..
        } = self.out;
        writer.finish().map_err(|e| RecordError::write(&path, e))?;
        let mut durable = writer.into_inner();
        durable.flush().map_err(|e| RecordError::io(&path, e))?;
        Ok(durable.position)
    }

    /// Closes the open chunk if a message logged at `host_time_ns` would make it span more
    /// than [`SinkOptions::max_chunk_span`]; then the `/tf` transform, first in every chunk.
    fn start_chunk_if_due(
        &mut self,
        host_time_ns: u64,
        sensor_time_ms: u64,
    ) -> Result<(), RecordError> {
        let log_time = host_time_ns.max(self.out.last_log_time);
        if self
            .out
            .chunk_log_time
            .is_some_and(|first| log_time.saturating_sub(first) > self.max_chunk_span_ns)
        {
            self.flush()?;
        }
        if !self.transform_due {
            return Ok(());
        }
        self.transform_due = false;
        let data = self.encoder.transform(&self.mounting);
        self.out
            .put(Topic::Transform, host_time_ns, sensor_time_ms, data)
    }
}
