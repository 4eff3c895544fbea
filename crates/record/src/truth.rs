//! The `/truth` message: what the built-in simulated walker really did during one scan (true shin
//! centres and gait phase), recorded by `ltgad run --simulate` so that a simulated run can be
//! scored against exact truth (`ltgad report`).

use geom::GaitState;
use serde::{Deserialize, Serialize};

/// One shin's truth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrueLeg {
    /// True centre, walker frame, m.
    pub x: f64,
    /// True centre, walker frame, m.
    pub y: f64,
    /// Laser returns on the shin (0: hidden).
    pub points: u32,
}

/// The truth of one scan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Truth {
    /// Sensor time of the scan, ms, unwrapped (that scan's prediction's `timestamp_ms`).
    pub timestamp_ms: u64,
    /// Host receive time of the scan, ns since the UNIX epoch (the log time).
    pub host_time_ns: u64,
    /// The right shin.
    pub right: TrueLeg,
    /// The left shin.
    pub left: TrueLeg,
    /// The true phase, as named in `/gait` (`LDS`, `LS/RW`, `RDS`, `RS/LW`).
    pub phase: String,
    /// The phase's LTGAD code (1-4).
    pub code: u8,
    /// The walker's heading since the walk began, degrees, positive to the left.
    pub walker_heading_deg: f64,
}

impl Truth {
    /// The truth of a scan: centres `[x_right, y_right, x_left, y_left]`, returns per shin,
    /// `state`, the walker's heading.
    pub fn new(
        timestamp_ms: u64,
        host_time_ns: u64,
        centres: [f64; 4],
        points: [u32; 2],
        state: GaitState,
        walker_heading_deg: f64,
    ) -> Truth {
        Truth {
            timestamp_ms,
            host_time_ns,
            right: TrueLeg {
                x: centres[0],
                y: centres[1],
                points: points[0],
            },
            left: TrueLeg {
                x: centres[2],
                y: centres[3],
                points: points[1],
            },
            phase: state.name().to_string(),
            code: state.code(),
            walker_heading_deg,
        }
    }

    /// The true phase, if the code is one.
    pub fn state(&self) -> Option<GaitState> {
        GaitState::from_code(self.code)
    }

    /// The centres as `[x_right, y_right, x_left, y_left]`.
    pub fn centres(&self) -> [f64; 4] {
        [self.right.x, self.right.y, self.left.x, self.left.y]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Topic;
    use serde_json::Value;

    #[test]
    fn the_schema_names_every_field_and_the_message_reads_back() {
        let t = Truth::new(
            1234,
            5,
            [-0.1, 0.4, 0.12, 0.45],
            [9, 0],
            GaitState::RsLw,
            -3.5,
        );
        let json = serde_json::to_value(&t).unwrap();
        let schema: Value = serde_json::from_str(Topic::Truth.schema()).unwrap();
        let keys = |v: &Value| {
            let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
            k.sort();
            k
        };
        assert_eq!(keys(&schema["properties"]), keys(&json));
        assert_eq!(
            keys(&schema["properties"]["right"]["properties"]),
            keys(&json["right"])
        );
        assert_eq!(json["phase"], "RS/LW");
        assert_eq!(json["code"], 4);
        let back: Truth = serde_json::from_value(json).unwrap();
        assert_eq!(back, t);
        assert_eq!(back.state(), Some(GaitState::RsLw));
        assert_eq!(back.centres(), [-0.1, 0.4, 0.12, 0.45]);
    }
}
