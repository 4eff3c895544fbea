//! What the pipeline says about one scan: both legs and the gait phase, as one [`Prediction`].
//!
//! Serialized with `serde_json`, a prediction is one line of `ltgad run --format jsonl`; the
//! recordings split it into their `/legs/track` and `/gait` channels and join it back on reading.
//!
//! ```
//! use geom::{GaitState, Prediction};
//! let line = concat!(
//!     r#"{"timestamp_ms":1028,"host_time_ns":1700000000123456789,"segment":2,"legs":{"#,
//!     r#""right":{"x":-0.11,"y":0.6,"vx":0.01,"vy":-0.4,"confidence":0.93,"occluded":false},"#,
//!     r#""left":{"x":null,"y":null,"vx":null,"vy":null,"confidence":0.0,"occluded":true}},"#,
//!     r#""gait":{"phase":"LS/RW","code":2,"probabilities":[0.05,0.8,0.1,0.05]},"latency_us":812}"#,
//! );
//! let p: Prediction = serde_json::from_str(line).unwrap();
//! assert_eq!(p.gait.phase, GaitState::LsRw);
//! assert!(p.legs.left.x.is_nan(), "no estimate yet");
//! assert_eq!(serde_json::to_string(&p).unwrap(), line);
//! ```

use crate::GaitState;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// What the pipeline says about one scan: both legs and the gait phase.
///
/// Serialized, it is one line of `ltgad run --format jsonl`:
/// `{"timestamp_ms":..,"host_time_ns":..,"segment":..,"legs":{"right":{..},"left":{..}},"gait":{..},"latency_us":..}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// Sensor time of the scan, milliseconds (unwrapped).
    pub timestamp_ms: u64,
    /// Host receive time of the scan, nanoseconds since the UNIX epoch (0 when unknown).
    pub host_time_ns: u64,
    /// Tracking segment: grows by one at every reset of the recurrent state (reconnect, gap, new
    /// recording segment).
    pub segment: u64,
    /// Both legs.
    pub legs: Legs,
    /// The gait phase.
    pub gait: Gait,
    /// Time spent in the pipeline on this scan, from its arrival to this prediction, microseconds.
    pub latency_us: u64,
}

/// The two legs of one scan; slot identity is part of the model's output (right is always the
/// right leg).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Legs {
    /// The right leg (`x < 0` in the walker frame).
    pub right: Leg,
    /// The left leg.
    pub left: Leg,
}

/// One tracked leg, walker frame: the filtered position and velocity, the confidence of its grid
/// cell and whether it is occluded. A leg without an estimate yet has NaN position and velocity,
/// `null` in JSON (as `serde_json` writes non-finite numbers).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Leg {
    /// Centre, metres (positive towards the user's left).
    #[serde(deserialize_with = "number_or_null")]
    pub x: f64,
    /// Centre, metres (distance from the laser, towards the user).
    #[serde(deserialize_with = "number_or_null")]
    pub y: f64,
    /// Velocity along x, m/s.
    #[serde(deserialize_with = "number_or_null")]
    pub vx: f64,
    /// Velocity along y, m/s.
    #[serde(deserialize_with = "number_or_null")]
    pub vy: f64,
    /// The tracker's confidence in the leg's cell, 0-1.
    pub confidence: f32,
    /// No laser point supports the leg in this scan, or its confidence is low: the position is
    /// the tracker's estimate through an occlusion.
    pub occluded: bool,
}

impl Leg {
    /// A leg without an estimate: NaN position and velocity, confidence 0, occluded.
    pub const NONE: Leg = Leg {
        x: f64::NAN,
        y: f64::NAN,
        vx: f64::NAN,
        vy: f64::NAN,
        confidence: 0.0,
        occluded: true,
    };
}

/// The gait phase of one scan, with the probability of each phase.
///
/// In JSON `{"phase": "LS/RW", "code": 2, "probabilities": [..]}`: the phase's name and its code
/// (1-4, as in `gait_states.csv`), which must agree when read back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gait {
    /// The most probable phase.
    pub phase: GaitState,
    /// Probability of each phase, in code order (LDS, LS/RW, RDS, RS/LW).
    pub probabilities: [f32; 4],
}

/// A number, or NaN for `null`.
fn number_or_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The JSON form of [`Gait`]: `{"phase": "LS/RW", "code": 2, "probabilities": [..]}`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GaitJson<'a> {
    phase: &'a str,
    code: u8,
    probabilities: [f32; 4],
}

/// [`GaitJson`] with an owned phase name, for reading.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GaitJsonOwned {
    phase: String,
    code: u8,
    probabilities: [f32; 4],
}

impl Serialize for Gait {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        GaitJson {
            phase: self.phase.name(),
            code: self.phase.code(),
            probabilities: self.probabilities,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Gait {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Gait, D::Error> {
        use serde::de::Error;
        let json = GaitJsonOwned::deserialize(d)?;
        let phase = GaitState::from_code(json.code)
            .ok_or_else(|| D::Error::custom(format!("gait code {}, expected 1-4", json.code)))?;
        if phase.name() != json.phase {
            return Err(D::Error::custom(format!(
                "gait phase {:?} does not match code {} ({})",
                json.phase,
                json.code,
                phase.name()
            )));
        }
        Ok(Gait {
            phase,
            probabilities: json.probabilities,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Prediction {
        let leg = |x: f64, occluded| Leg {
            x,
            y: 0.6,
            vx: 0.01,
            vy: -0.4,
            confidence: 0.93,
            occluded,
        };
        Prediction {
            timestamp_ms: 1028,
            host_time_ns: 1_700_000_000_123_456_789,
            segment: 2,
            legs: Legs {
                right: leg(-0.11, false),
                left: leg(0.12, true),
            },
            gait: Gait {
                phase: GaitState::LsRw,
                probabilities: [0.05, 0.8, 0.1, 0.05],
            },
            latency_us: 812,
        }
    }

    #[test]
    fn jsonl_line_has_the_documented_layout_and_round_trips() {
        let p = sample();
        let text = serde_json::to_string(&p).unwrap();
        assert!(text.starts_with(r#"{"timestamp_ms":1028,"host_time_ns":1700000000123456789,"segment":2,"legs":{"right":{"x":-0.11,"y":0.6,"vx":0.01,"vy":-0.4,"confidence":0.93,"occluded":false}"#), "{text}");
        assert!(text.ends_with(r#""gait":{"phase":"LS/RW","code":2,"probabilities":[0.05,0.8,0.1,0.05]},"latency_us":812}"#), "{text}");
        assert_eq!(serde_json::from_str::<Prediction>(&text).unwrap(), p);
    }

    #[test]
    fn the_line_of_a_leg_without_an_estimate_is_exactly_the_documented_one() {
        let mut p = sample();
        p.legs.left = Leg::NONE;
        let text = serde_json::to_string(&p).unwrap();
        let want = concat!(
            r#"{"timestamp_ms":1028,"host_time_ns":1700000000123456789,"segment":2,"legs":{"#,
            r#""right":{"x":-0.11,"y":0.6,"vx":0.01,"vy":-0.4,"confidence":0.93,"occluded":false},"#,
            r#""left":{"x":null,"y":null,"vx":null,"vy":null,"confidence":0.0,"occluded":true}},"#,
            r#""gait":{"phase":"LS/RW","code":2,"probabilities":[0.05,0.8,0.1,0.05]},"latency_us":812}"#,
        );
        assert_eq!(text, want);
        let back: Prediction = serde_json::from_str(&text).unwrap();
        let l = back.legs.left;
        assert!(l.x.is_nan() && l.y.is_nan() && l.vx.is_nan() && l.vy.is_nan());
        assert_eq!((back.legs.right, back.gait), (p.legs.right, p.gait));
        assert_eq!(serde_json::to_string(&back).unwrap(), want);
    }

    #[test]
    fn a_leg_without_an_estimate_is_null_and_comes_back_nan() {
        let mut p = sample();
        p.legs.left.x = f64::NAN;
        p.legs.left.vy = f64::NAN;
        let text = serde_json::to_string(&p).unwrap();
        assert!(
            text.contains(r#""left":{"x":null,"y":0.6,"vx":0.01,"vy":null"#),
            "{text}"
        );
        let back: Prediction = serde_json::from_str(&text).unwrap();
        assert!(back.legs.left.x.is_nan() && back.legs.left.vy.is_nan());
        assert_eq!(serde_json::to_string(&back).unwrap(), text);
    }

    #[test]
    fn gait_phase_and_code_must_agree() {
        let bad = r#"{"phase":"RDS","code":2,"probabilities":[0,1,0,0]}"#;
        let err = serde_json::from_str::<Gait>(bad).unwrap_err().to_string();
        assert!(err.contains("\"RDS\" does not match code 2"), "{err}");
        let bad = r#"{"phase":"RDS","code":7,"probabilities":[0,1,0,0]}"#;
        let err = serde_json::from_str::<Gait>(bad).unwrap_err().to_string();
        assert!(err.contains("gait code 7"), "{err}");
    }

    #[test]
    fn unknown_fields_are_refused() {
        let line = serde_json::to_string(&sample()).unwrap();
        let extra = line.replace(r#""occluded":false"#, r#""occluded":false,"z":1"#);
        assert!(serde_json::from_str::<Prediction>(&extra).is_err());
    }
}
