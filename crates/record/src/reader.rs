//! [`Reader`]: a recording streamed back as typed [`Entry`] values, from files that may be
//! truncated (a crash), damaged or not ours.
//!
//! Reading is linear (no summary needed): every complete, intact chunk is read; chunk CRCs are
//! checked before any of a chunk's messages are given out. The first problem ends the stream with
//! one error that says what is wrong and where: [`RecordError::Truncated`] for a file that stops
//! early (what came before is all good), [`RecordError::Corrupt`] for damage,
//! [`RecordError::BadMessage`] for a message that does not fit its schema.

use crate::channels::Topic;
use crate::entry::{Entry, RecordedScan};
use crate::error::{describe, RecordError};
use crate::foxglove::LaserScan;
use crate::metadata::{parse_parameters, SENSOR};
use crate::prediction::{self, GaitMessage, Prediction, TrackMessage};
use geom::ScanGeometry;
use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use scip::Parameters;
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

/// Largest record (or decompressed chunk) read: bounds what a corrupt length field can make the
/// reader allocate. This crate writes chunks of about 1 MiB.
const RECORD_LENGTH_LIMIT: usize = 256 << 20;

/// A channel seen in the file.
struct ChannelInfo {
    topic: String,
    ours: Option<Topic>,
}

/// Streams the entries of one recording. See the [module docs](self).
pub struct Reader {
    path: PathBuf,
    source: BufReader<File>,
    size: u64,
    consumed: u64,
    linear: LinearReader,
    channels: HashMap<u16, ChannelInfo>,
    geometry: Option<ScanGeometry>,
    parameters: Option<Parameters>,
    track: Option<TrackMessage>,
    messages: u64,
    scratch: Vec<u8>,
    in_summary: bool,
    done: bool,
}

impl Reader {
    /// Opens a recording.
    pub fn open(path: impl AsRef<Path>) -> Result<Reader, RecordError> {
        let path = path.as_ref().to_path_buf();
        let file = File::open(&path).map_err(|e| RecordError::io(&path, e))?;
        let size = file
            .metadata()
            .map_err(|e| RecordError::io(&path, e))?
            .len();
        let options = LinearReaderOptions::default()
            .with_prevalidate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_record_length_limit(RECORD_LENGTH_LIMIT);
        Ok(Reader {
            path,
            source: BufReader::with_capacity(1 << 16, file),
            size,
            consumed: 0,
            linear: LinearReader::new_with_options(options),
            channels: HashMap::new(),
            geometry: None,
            parameters: None,
            track: None,
            messages: 0,
            scratch: Vec::new(),
            in_summary: false,
            done: false,
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file's size in bytes.
    pub fn size(&self) -> u64 {
        self.size
    }

    /// Messages read so far.
    pub fn messages(&self) -> u64 {
        self.messages
    }

    /// The sensor parameters of the last `sensor` record read, if any.
    pub fn parameters(&self) -> Option<&Parameters> {
        self.parameters.as_ref()
    }

    fn corrupt(&self, what: String) -> RecordError {
        RecordError::Corrupt {
            path: self.path.clone(),
            what,
            offset: self.consumed,
            size: self.size,
            messages: self.messages,
            damage: crate::locate::locate(&self.path),
        }
    }

    fn bad_message(&self, topic: Topic, log_time: u64, reason: String) -> RecordError {
        RecordError::BadMessage {
            path: self.path.clone(),
            topic: topic.name(),
            index: self.messages,
            log_time,
            reason,
        }
    }

    /// The next entry, or the error that ends the file.
    fn next_entry(&mut self) -> Result<Option<Entry>, RecordError> {
        loop {
            let event = match self.linear.next_event() {
                // The end of the recording must be the end of the file: more bytes are a second
                // recording appended, or garbage, that nothing would read.
                None if self.consumed < self.size => {
                    let (end, size) = (self.consumed, self.size);
                    return Err(self.corrupt(format!(
                        "{} bytes after the end of the recording at byte {end} of {size} (a second \
                         recording appended, or trailing garbage)",
                        size - end
                    )));
                }
                None => return Ok(None),
                Some(Err(mcap::McapError::UnexpectedEof)) => {
                    return Err(RecordError::Truncated {
                        path: self.path.clone(),
                        size: self.size,
                        messages: self.messages,
                    })
                }
                Some(Err(e)) => return Err(self.corrupt(describe(&e))),
                Some(Ok(event)) => event,
            };
            let (opcode, data) = match event {
                LinearReadEvent::ReadRequest(need) => {
                    let buffer = self.linear.insert(need);
                    let read = loop {
                        match self.source.read(buffer) {
                            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                            other => break other,
                        }
                    };
                    let read = read.map_err(|e| RecordError::io(&self.path, e))?;
                    self.linear.notify_read(read);
                    self.consumed += read as u64;
                    continue;
                }
                LinearReadEvent::Record { opcode, data } => (opcode, data),
            };
            let record = match mcap::parse_record(opcode, data) {
                Ok(record) => record,
                Err(e) => {
                    let what = format!("record of opcode {opcode:#04x}: {}", describe(&e));
                    return Err(self.corrupt(what));
                }
            };
            match record {
                _ if self.in_summary => {}
                Record::Channel(channel) => {
                    let ours = Topic::from_name(&channel.topic);
                    let info = ChannelInfo {
                        topic: channel.topic,
                        ours,
                    };
                    self.channels.insert(channel.id, info);
                }
                Record::Metadata(meta) => {
                    if meta.name == SENSOR {
                        let parameters = parse_parameters(&meta.metadata).map_err(|reason| {
                            RecordError::BadMetadata {
                                path: self.path.clone(),
                                name: meta.name.clone(),
                                reason,
                            }
                        })?;
                        self.geometry = Some(ScanGeometry::from(&parameters));
                        self.parameters = Some(parameters);
                    }
                    return Ok(Some(Entry::Metadata {
                        name: meta.name,
                        fields: meta.metadata,
                    }));
                }
                Record::Message { header, data } => {
                    // The data borrow the reader's buffer: copy them out (reusing one buffer).
                    let mut scratch = std::mem::take(&mut self.scratch);
                    scratch.clear();
                    scratch.extend_from_slice(&data);
                    let entry = self.message(header.channel_id, header.log_time, &scratch);
                    self.scratch = scratch;
                    let entry = entry?;
                    self.messages += 1;
                    if let Some(entry) = entry {
                        return Ok(Some(entry));
                    }
                }
                Record::DataEnd(_) => {
                    // The summary repeats what came before; it is read on (checking its CRC and
                    // the footer) but gives no entries.
                    self.in_summary = true;
                }
                _ => {}
            }
        }
    }

    /// The entry of one message; `None` for a track message waiting for its gait message.
    fn message(
        &mut self,
        channel: u16,
        log_time: u64,
        data: &[u8],
    ) -> Result<Option<Entry>, RecordError> {
        let Some(info) = self.channels.get(&channel) else {
            return Err(self.corrupt(format!(
                "a message on channel {channel}, which was never defined"
            )));
        };
        let Some(topic) = info.ours else {
            let topic = info.topic.clone();
            return Ok(Some(Entry::Other { topic, log_time }));
        };
        let parse = |reader: &Reader, what: serde_json::Error| {
            reader.bad_message(
                topic,
                log_time,
                format!("not a {}: {what}", topic.schema_name()),
            )
        };
        Ok(match topic {
            Topic::Scan => {
                let scan: LaserScan = serde_json::from_slice(data).map_err(|e| parse(self, e))?;
                Some(Entry::Scan(self.recorded_scan(scan, log_time)?))
            }
            Topic::Transform => Some(Entry::Transform(
                serde_json::from_slice(data).map_err(|e| parse(self, e))?,
            )),
            Topic::Diagnostics => Some(Entry::Diagnostics(
                serde_json::from_slice(data).map_err(|e| parse(self, e))?,
            )),
            Topic::GaitParameters => Some(Entry::GaitParameters(Box::new(
                serde_json::from_slice(data).map_err(|e| parse(self, e))?,
            ))),
            Topic::Truth => Some(Entry::Truth(Box::new(
                serde_json::from_slice(data).map_err(|e| parse(self, e))?,
            ))),
            Topic::Track => {
                self.track = Some(serde_json::from_slice(data).map_err(|e| parse(self, e))?);
                None
            }
            Topic::Gait => {
                let gait: GaitMessage = serde_json::from_slice(data).map_err(|e| parse(self, e))?;
                let track = self.track.take().ok_or_else(|| {
                    self.bad_message(
                        topic,
                        log_time,
                        "a gait message without its track message".into(),
                    )
                })?;
                let joined = prediction::join(track, &gait).ok_or_else(|| {
                    self.bad_message(
                        topic,
                        log_time,
                        "the gait message belongs to another scan than the track message before it"
                            .into(),
                    )
                })?;
                if let Some(reason) = implausible(&joined) {
                    return Err(self.bad_message(topic, log_time, reason));
                }
                Some(Entry::Prediction(joined))
            }
            Topic::Legs => Some(Entry::Other {
                topic: topic.name().into(),
                log_time,
            }),
        })
    }

    fn recorded_scan(&self, scan: LaserScan, log_time: u64) -> Result<RecordedScan, RecordError> {
        let geometry = self.geometry.ok_or_else(|| {
            self.bad_message(
                Topic::Scan,
                log_time,
                "a scan before any sensor record".into(),
            )
        })?;
        let (first_step, cluster) = scan.steps(&geometry).ok_or_else(|| {
            self.bad_message(
                Topic::Scan,
                log_time,
                format!(
                    "angles {}..{} rad over {} values do not fall on whole steps of the sensor (ARES {}, AFRT {})",
                    scan.start_angle, scan.end_angle, scan.ranges.len(), geometry.ares, geometry.afrt
                ),
            )
        })?;
        if let Some(bad) = scan.ranges.iter().find(|r| !r.is_finite() || **r < 0.0) {
            return Err(self.bad_message(
                Topic::Scan,
                log_time,
                format!("range {bad}, expected metres ≥ 0"),
            ));
        }
        Ok(RecordedScan {
            host_time_ns: log_time,
            sensor_time_ms: scan.timestamp.as_ns() / 1_000_000,
            first_step,
            cluster,
            ranges_mm: scan.ranges_mm(),
            intensities: scan
                .intensities
                .iter()
                .map(|&v| v.max(0.0).round() as u32)
                .collect(),
        })
    }
}

impl Iterator for Reader {
    type Item = Result<Entry, RecordError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        match self.next_entry() {
            Ok(Some(entry)) => Some(Ok(entry)),
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// Why a recorded prediction cannot be one the pipeline made, if it cannot: a leg outside the
/// sensor's reach (more than 100 m away) or a confidence or probability outside [0, 1].
fn implausible(p: &Prediction) -> Option<String> {
    for (name, leg) in [("right", &p.legs.right), ("left", &p.legs.left)] {
        let far = |v: f64| v.is_finite() && v.abs() > 100.0;
        if far(leg.x) || far(leg.y) || leg.x.is_infinite() || leg.y.is_infinite() {
            return Some(format!(
                "the {name} leg at ({}, {}) m is beyond any sensor's reach (100 m)",
                leg.x, leg.y
            ));
        }
        if !(0.0..=1.0).contains(&leg.confidence) {
            return Some(format!(
                "the {name} leg's confidence {} is not in [0, 1]",
                leg.confidence
            ));
        }
    }
    let probabilities = &p.gait.probabilities;
    let sum: f32 = probabilities.iter().sum();
    if probabilities.iter().any(|q| !(0.0..=1.0).contains(q)) || (sum - 1.0).abs() > 1e-3 {
        return Some(format!(
            "the phase probabilities {probabilities:?} are not a distribution"
        ));
    }
    None
}
