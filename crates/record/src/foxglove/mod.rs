//! The Foxglove messages of a recording, built from the project's types: `/scan`
//! (`foxglove.LaserScan`), `/tf` (`foxglove.FrameTransform`) and `/legs` (`foxglove.SceneUpdate`).
//!
//! `/scan` is the scan in the `laser` frame: angle 0 along step `AFRT`, counter-clockwise as the
//! step angle of `geom`; `start_angle` and `end_angle` are the bearings of the first and the last
//! value (the middle of its cluster); ranges in metres, 0 where the sensor reported no distance
//! (a value outside `[DMIN, DMAX]`, which the pipeline drops too); intensities as sent (`GE`/`ME`
//! streams) or none. The stamp is the sensor's clock.

use crate::channels::{LASER_FRAME, WALKER_FRAME};
use crate::encode::ScanValues;
use crate::prediction::round_to;
use geom::{Mounting, ScanGeometry};
use serde::ser::SerializeSeq;
use serde::{Deserialize, Serialize, Serializer};

mod scene;
pub(crate) use scene::LegScene;

/// `time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds, 0-999 999 999.
    pub nsec: u32,
}

impl Time {
    /// The time `ns` nanoseconds after the clock's zero.
    pub fn from_ns(ns: u64) -> Time {
        Time {
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }

    /// Nanoseconds since the clock's zero (saturating).
    pub fn as_ns(self) -> u64 {
        self.sec
            .saturating_mul(1_000_000_000)
            .saturating_add(u64::from(self.nsec))
    }
}

/// `foxglove.Vector3`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `foxglove.Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Quaternion {
    /// No rotation.
    pub const IDENTITY: Quaternion = Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    };

    /// A turn of `angle` radians about `z`.
    pub fn about_z(angle: f64) -> Quaternion {
        let (s, c) = (angle / 2.0).sin_cos();
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }
}

/// `foxglove.Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

impl Pose {
    /// At `(x, y, z)`, turned `yaw` about `z`; rounded to 1 mm and 1e-3, plenty for a view
    /// (the exact values are in `/legs/track`) and half the size compressed.
    fn at(x: f64, y: f64, z: f64, yaw: f64) -> Pose {
        let r = |v| round_to(v, 1e3);
        let q = Quaternion::about_z(yaw);
        Pose {
            position: Vector3 {
                x: r(x),
                y: r(y),
                z: r(z),
            },
            orientation: Quaternion {
                x: r(q.x),
                y: r(q.y),
                z: r(q.z),
                w: r(q.w),
            },
        }
    }
}

/// `foxglove.LaserScan` as read back from a file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct LaserScan {
    /// Stamp (sensor clock).
    pub timestamp: Time,
    /// Frame of reference.
    pub frame_id: String,
    /// Origin of the scan in the frame.
    pub pose: Pose,
    /// Bearing of the first value, radians.
    pub start_angle: f64,
    /// Bearing of the last value, radians.
    pub end_angle: f64,
    /// Ranges, metres.
    pub ranges: Vec<f64>,
    /// Intensities.
    #[serde(default)]
    pub intensities: Vec<f64>,
}

/// `foxglove.LaserScan` as written: borrows the scan's values, converts while serializing.
#[derive(Serialize)]
pub(crate) struct LaserScanOut<'a> {
    timestamp: Time,
    frame_id: &'static str,
    pose: Pose,
    start_angle: f64,
    end_angle: f64,
    ranges: Metres<'a>,
    intensities: &'a [u32],
}

/// Millimetre ranges serialized as metres, 0 where invalid.
struct Metres<'a> {
    ranges_mm: &'a [u32],
    geometry: &'a ScanGeometry,
}

impl Serialize for Metres<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.ranges_mm.len()))?;
        for &mm in self.ranges_mm {
            if self.geometry.is_valid_range(mm) {
                seq.serialize_element(&(f64::from(mm) / 1000.0))?;
            } else {
                seq.serialize_element(&0u8)?;
            }
        }
        seq.end()
    }
}

/// The step (fractional: the middle of its cluster) of value `i` of a scan.
fn value_step(first_step: u32, cluster: u32, i: usize) -> f64 {
    let cluster = cluster.max(1);
    f64::from(first_step) + i as f64 * f64::from(cluster) + f64::from(cluster - 1) / 2.0
}

impl<'a> LaserScanOut<'a> {
    /// The message of one scan: values from `first_step` every `cluster` steps.
    pub(crate) fn new(geometry: &'a ScanGeometry, scan: &ScanValues<'a>) -> LaserScanOut<'a> {
        let ScanValues {
            sensor_time_ms,
            first_step,
            cluster,
            ranges_mm,
            intensities,
            ..
        } = *scan;
        let last = ranges_mm.len().saturating_sub(1);
        LaserScanOut {
            timestamp: Time::from_ns(sensor_time_ms.saturating_mul(1_000_000)),
            frame_id: LASER_FRAME,
            pose: Pose::at(0.0, 0.0, 0.0, 0.0),
            start_angle: geometry.step_angle(value_step(first_step, cluster, 0)),
            end_angle: geometry.step_angle(value_step(first_step, cluster, last)),
            ranges: Metres {
                ranges_mm,
                geometry,
            },
            intensities,
        }
    }
}

impl LaserScan {
    /// The scan's layout in sensor steps, `(first_step, cluster)`, recovered from its angles
    /// with the sensor's geometry; `None` if the angles fall off whole steps (not our layout).
    pub fn steps(&self, geometry: &ScanGeometry) -> Option<(u32, u32)> {
        let per_step = std::f64::consts::TAU / f64::from(geometry.ares);
        let to_step = |angle: f64| angle / per_step + f64::from(geometry.afrt);
        let (start, end) = (to_step(self.start_angle), to_step(self.end_angle));
        let n = self.ranges.len();
        let cluster = if n > 1 {
            (end - start) / (n - 1) as f64
        } else {
            1.0
        };
        let rounded = cluster.round();
        let first = start - (rounded - 1.0) / 2.0;
        let whole = |v: f64| (v - v.round()).abs() < 1e-6;
        (rounded >= 1.0 && whole(cluster) && whole(first) && first.round() >= 0.0)
            .then(|| (first.round() as u32, rounded as u32))
    }

    /// Ranges back in millimetres (0 stays 0, a no-return).
    pub fn ranges_mm(&self) -> Vec<u32> {
        self.ranges
            .iter()
            .map(|&m| (m * 1000.0).round().clamp(0.0, f64::from(u32::MAX)) as u32)
            .collect()
    }
}

/// `foxglove.FrameTransform`: the laser's frame in the walker frame (the mounting).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameTransform {
    /// Stamp: 0, so the transform holds at every time.
    pub timestamp: Time,
    /// `walker`.
    pub parent_frame_id: String,
    /// `laser`.
    pub child_frame_id: String,
    /// The laser's position in the walker frame, metres.
    pub translation: Vector3,
    /// The laser frame's orientation in the walker frame.
    pub rotation: Quaternion,
}

impl FrameTransform {
    /// The transform of a mounting ([`Mounting::laser_frame`]).
    pub fn of(mounting: &Mounting) -> FrameTransform {
        let ([x, y, z], [qx, qy, qz, qw]) = mounting.laser_frame();
        FrameTransform {
            timestamp: Time::default(),
            parent_frame_id: WALKER_FRAME.into(),
            child_frame_id: LASER_FRAME.into(),
            translation: Vector3 { x, y, z },
            rotation: Quaternion {
                x: qx,
                y: qy,
                z: qz,
                w: qw,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scip::Model;

    fn values(
        sensor_time_ms: u64,
        first_step: u32,
        cluster: u32,
        ranges: &[u32],
    ) -> ScanValues<'_> {
        ScanValues {
            sensor_time_ms,
            host_time_ns: 0,
            first_step,
            cluster,
            ranges_mm: ranges,
            intensities: &[],
        }
    }

    #[test]
    fn scan_angles_are_first_and_last_value_and_steps_come_back() {
        let g = ScanGeometry::from(&Model::Ubg04lxF01.parameters());
        let ranges = [1000, 19, 5601, 1234];
        for (first, cluster) in [(44, 1), (100, 3), (384, 2)] {
            let out = LaserScanOut::new(&g, &values(6_216_486, first, cluster, &ranges));
            let text = serde_json::to_string(&out).unwrap();
            let back: LaserScan = serde_json::from_str(&text).unwrap();
            assert_eq!(
                back.timestamp,
                Time {
                    sec: 6216,
                    nsec: 486_000_000
                }
            );
            assert_eq!(back.ranges, [1.0, 0.0, 0.0, 1.234]);
            assert_eq!(back.ranges_mm(), [1000, 0, 0, 1234]);
            let half = f64::from(cluster - 1) / 2.0;
            let last = f64::from(first + 3 * cluster) + half;
            assert_eq!(back.start_angle, g.step_angle(f64::from(first) + half));
            assert_eq!(back.end_angle, g.step_angle(last));
            assert_eq!(back.steps(&g), Some((first, cluster)));
        }
        let mut odd: LaserScan = serde_json::from_str(
            &serde_json::to_string(&LaserScanOut::new(&g, &values(0, 44, 1, &ranges))).unwrap(),
        )
        .unwrap();
        odd.start_angle += 0.001;
        assert_eq!(odd.steps(&g), None, "not on whole steps");
    }

    #[test]
    fn transform_is_the_mounting() {
        let m = Mounting {
            upside_down: true,
            yaw: 0.3,
            offset: [0.1, 0.0],
        };
        let t = FrameTransform::of(&m);
        assert_eq!(
            (t.parent_frame_id.as_str(), t.child_frame_id.as_str()),
            ("walker", "laser")
        );
        let (_, q) = m.laser_frame();
        assert_eq!([t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w], q);
    }
}
