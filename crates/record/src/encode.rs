//! [`Encoder`]: the JSON of every channel's messages, byte for byte as a recording holds them, for
//! the file writer and for anything else that publishes the same channels (the live view).

use crate::foxglove::{FrameTransform, LaserScanOut, LegScene};
use crate::parameters::GaitParameters;
use crate::prediction::{Diagnostics, GaitMessage, Prediction, TrackMessage};
use crate::truth::Truth;
use geom::{Mounting, ScanGeometry};
use serde::Serialize;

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

    /// `/scan`: values from `first_step` every `cluster` steps, stamped `sensor_time_ms`.
    pub fn scan(
        &mut self,
        geometry: &ScanGeometry,
        sensor_time_ms: u64,
        first_step: u32,
        cluster: u32,
        ranges_mm: &[u32],
        intensities: &[u32],
    ) -> &[u8] {
        let message = LaserScanOut::new(
            geometry,
            sensor_time_ms,
            first_step,
            cluster,
            ranges_mm,
            intensities,
        );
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
