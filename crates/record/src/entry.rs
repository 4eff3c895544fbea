//! What a recording holds, as the [`Reader`](crate::Reader) gives it back: [`Entry`] values, of
//! which [`RecordedScan`] is a scan as recorded.

use crate::encode::ScanValues;
use crate::foxglove::FrameTransform;
use crate::parameters::GaitParameters;
use crate::prediction::{Diagnostics, Prediction};
use crate::truth::Truth;
use scip::{Scan, ScanEncoding, ScanRange};
use std::collections::BTreeMap;

/// One scan as recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedScan {
    /// Host receive time, ns since the UNIX epoch (the message's log time).
    pub host_time_ns: u64,
    /// Sensor time, ms (the message's stamp).
    pub sensor_time_ms: u64,
    /// Step of the first value.
    pub first_step: u32,
    /// Steps per value.
    pub cluster: u32,
    /// Ranges in mm; 0 where the sensor reported no distance.
    pub ranges_mm: Vec<u32>,
    /// Intensities, if the stream had them.
    pub intensities: Vec<u32>,
}

impl RecordedScan {
    /// Its values, to record again.
    pub fn values(&self) -> ScanValues<'_> {
        ScanValues {
            sensor_time_ms: self.sensor_time_ms,
            host_time_ns: self.host_time_ns,
            first_step: self.first_step,
            cluster: self.cluster,
            ranges_mm: &self.ranges_mm,
            intensities: &self.intensities,
        }
    }

    /// The scan as the driver delivers it, for the pipeline.
    pub fn to_scan(&self) -> Scan {
        let mut scan = Scan::new();
        // Saturating: a crafted step count gives a range the driver's checks refuse, not a panic.
        let count = u32::try_from(self.ranges_mm.len()).unwrap_or(u32::MAX);
        let last =
            (count.max(1).saturating_mul(self.cluster.max(1))).saturating_add(self.first_step) - 1;
        scan.encoding = if self.intensities.is_empty() {
            ScanEncoding::Range
        } else {
            ScanEncoding::RangeIntensity
        };
        scan.range = ScanRange {
            start: self.first_step as u16,
            end: last.min(u32::from(u16::MAX)) as u16,
            cluster: self.cluster.min(99) as u8,
        };
        scan.timestamp = (self.sensor_time_ms % scip::time::SENSOR_TIME_MODULUS) as u32;
        scan.sensor_time_ms = self.sensor_time_ms;
        scan.host_time_ns = self.host_time_ns;
        scan.ranges.clone_from(&self.ranges_mm);
        scan.intensities.clone_from(&self.intensities);
        scan
    }
}

/// What a recording holds, in file order.
#[derive(Debug, Clone, PartialEq)]
pub enum Entry {
    /// A metadata record (`ltgad`, `sensor`, `models`, or another tool's).
    Metadata {
        /// Its name.
        name: String,
        /// Its fields.
        fields: BTreeMap<String, String>,
    },
    /// A `/scan` message.
    Scan(RecordedScan),
    /// A `/legs/track` message and the `/gait` message of the same scan, joined.
    Prediction(Prediction),
    /// A `/diagnostics` message.
    Diagnostics(Diagnostics),
    /// A `/gait/parameters` message.
    GaitParameters(Box<GaitParameters>),
    /// A `/truth` message (recordings of the built-in simulator).
    Truth(Box<Truth>),
    /// A `/tf` message.
    Transform(FrameTransform),
    /// Any other message (`/legs`, or a channel of another tool), with its log time.
    Other {
        /// The topic.
        topic: String,
        /// Log time, ns.
        log_time: u64,
    },
}
