//! [`Encoder`]: the JSON of every channel's messages, byte for byte as a recording holds them, for
//! the file writer and for anything else that publishes the same channels (the live view).

use crate::foxglove::{FrameTransform, LaserScanOut, LegScene};
use crate::parameters::GaitParameters;
use crate::prediction::{Diagnostics, GaitMessage, Prediction, TrackMessage};
use crate::truth::Truth;
use geom::{Mounting, ScanGeometry};
use serde::Serialize;

/// One scan's values as a recording holds them: from `first_step` every `cluster` steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanValues<'a> {
    /// Sensor time, ms (the message's stamp).
    pub sensor_time_ms: u64,
    /// Host receive time, ns since the UNIX epoch (the message's log time).
    pub host_time_ns: u64,
    /// Step of the first value.
    pub first_step: u32,
    /// Steps per value (0 counts as 1).
    pub cluster: u32,
    /// Ranges in mm; 0 where the sensor reported no distance.
    pub ranges_mm: &'a [u32],
    /// Intensities, one per range, or none.
    pub intensities: &'a [u32],
}

impl<'a> From<&'a scip::Scan> for ScanValues<'a> {
    fn from(scan: &'a scip::Scan) -> ScanValues<'a> {
        ScanValues {
            sensor_time_ms: scan.sensor_time_ms,
            host_time_ns: scan.host_time_ns,
            first_step: u32::from(scan.range.start),
            cluster: u32::from(scan.range.cluster),
            ranges_mm: &scan.ranges,
            intensities: &scan.intensities,
        }
    }
}

/// Serializes messages into one reused buffer; each call returns the bytes of one message.
#[derive(Debug, Default)]
pub struct Encoder {
    buffer: Vec<u8>,
}

impl Encoder {
    /// An encoder with an empty buffer.
    pub fn new() -> Encoder {
        Encoder {
            buffer: Vec::with_capacity(16 << 10),
        }
    }

    fn json(&mut self, message: &impl Serialize) -> &[u8] {
        self.buffer.clear();
        // Our messages are plain structs of numbers, strings and arrays: serializing them into
        // a Vec cannot fail.
        serde_json::to_writer(&mut self.buffer, message).expect("messages serialize");
        &self.buffer
    }

    /// `/scan`: the scan's values, stamped with its sensor time.
    pub fn scan(&mut self, geometry: &ScanGeometry, scan: &ScanValues) -> &[u8] {
        let message = LaserScanOut::new(geometry, scan);
        self.json(&message)
    }

    /// `/tf`: the mounting.
    pub fn transform(&mut self, mounting: &Mounting) -> &[u8] {
        self.json(&FrameTransform::of(mounting))
    }

    /// `/legs`: the scene of a prediction.
    pub fn scene(&mut self, p: &Prediction) -> &[u8] {
        self.json(&LegScene::of(p))
    }

    /// `/legs/track`: a prediction's timestamps, segment, legs and latency.
    pub fn track(&mut self, p: &Prediction) -> &[u8] {
        self.json(&TrackMessage::of(p))
    }

    /// `/gait`: a prediction's timestamps, segment and gait.
    pub fn gait(&mut self, p: &Prediction) -> &[u8] {
        self.json(&GaitMessage::of(p))
    }

    /// `/diagnostics`.
    pub fn diagnostics(&mut self, d: &Diagnostics) -> &[u8] {
        self.json(d)
    }

    /// `/gait/parameters`.
    pub fn gait_parameters(&mut self, g: &GaitParameters) -> &[u8] {
        self.json(g)
    }

    /// `/truth`.
    pub fn truth(&mut self, t: &Truth) -> &[u8] {
        self.json(t)
    }
}
