//! The typed messages of the project channels: one [`Prediction`] per scan (the line
//! `ltgad run --format jsonl` prints, split into `/legs/track` and `/gait`) and [`Diagnostics`].

use geom::GaitState;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// What the pipeline says about one scan: both legs and the gait phase.
///
/// Serialized, it is one line of `ltgad run --format jsonl` (the layout of `infer::Frame`, field
/// for field and type for type, so the two serialize to the same bytes). In a recording it is split: the
/// timestamps, `segment`, `legs` and `latency_us` go to `/legs/track` ([`Prediction::track_json`]),
/// the timestamps, `segment` and `gait` to `/gait` ([`Prediction::gait_json`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Prediction {
    /// Sensor time of the scan, milliseconds (unwrapped).
    pub timestamp_ms: u64,
    /// Host receive time of the scan, nanoseconds since the UNIX epoch.
    pub host_time_ns: u64,
    /// Tracking segment: grows by one at every discontinuity (recurrent state reset).
    pub segment: u64,
    /// Both legs.
    pub legs: Legs,
    /// The gait phase.
    pub gait: Gait,
    /// Time from the scan's arrival to this prediction, microseconds.
    pub latency_us: u64,
}

/// The two legs of one scan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Legs {
    /// The right leg (`x < 0` in the walker frame).
    pub right: Leg,
    /// The left leg.
    pub left: Leg,
}

/// One tracked leg, walker frame. A leg without an estimate yet has NaN position and velocity,
/// `null` in JSON (as `serde_json` writes non-finite numbers).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Leg {
    /// Centre, metres (towards the user's left).
    #[serde(deserialize_with = "number_or_null")]
    pub x: f64,
    /// Centre, metres (from the laser towards the user).
    #[serde(deserialize_with = "number_or_null")]
    pub y: f64,
    /// Velocity along x, m/s.
    #[serde(deserialize_with = "number_or_null")]
    pub vx: f64,
    /// Velocity along y, m/s.
    #[serde(deserialize_with = "number_or_null")]
    pub vy: f64,
    /// Detection confidence, 0-1.
    pub confidence: f32,
    /// Hidden in this scan; the centre is predicted.
    pub occluded: bool,
}

/// The gait phase of one scan.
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

/// `v` rounded to `1/scale` (what the scene of `/legs` carries: a view needs no more).
pub(crate) fn round_to(v: f64, scale: f64) -> f64 {
    let r = (v * scale).round() / scale;
    // No "-0": the sign of a value that rounds to zero says nothing.
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// The JSON form of [`Gait`]: `{"phase": "LS/RW", "code": 2, "probabilities": [..]}`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GaitJson<'a> {
    phase: &'a str,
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GaitJsonOwned {
    phase: String,
    code: u8,
    probabilities: [f32; 4],
}

/// `/legs/track`: everything of a [`Prediction`] but the gait.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TrackMessage {
    pub timestamp_ms: u64,
    pub host_time_ns: u64,
    pub segment: u64,
    pub legs: Legs,
    pub latency_us: u64,
}

/// `/gait`: the timestamps, the segment and the gait of a [`Prediction`].
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GaitMessage {
    pub timestamp_ms: u64,
    pub host_time_ns: u64,
    pub segment: u64,
    pub gait: Gait,
}

impl Prediction {
    /// The `/legs/track` message.
    pub(crate) fn track(&self) -> TrackMessage {
        TrackMessage {
            timestamp_ms: self.timestamp_ms,
            host_time_ns: self.host_time_ns,
            segment: self.segment,
            legs: self.legs,
            latency_us: self.latency_us,
        }
    }

    /// The `/gait` message.
    pub(crate) fn gait_message(&self) -> GaitMessage {
        GaitMessage {
            timestamp_ms: self.timestamp_ms,
            host_time_ns: self.host_time_ns,
            segment: self.segment,
            gait: self.gait,
        }
    }

    /// The prediction a `/legs/track` and a `/gait` message of the same scan came from.
    pub(crate) fn join(track: TrackMessage, gait: &GaitMessage) -> Option<Prediction> {
        let same = (track.timestamp_ms, track.host_time_ns, track.segment)
            == (gait.timestamp_ms, gait.host_time_ns, gait.segment);
        same.then_some(Prediction {
            timestamp_ms: track.timestamp_ms,
            host_time_ns: track.host_time_ns,
            segment: track.segment,
            legs: track.legs,
            gait: gait.gait,
            latency_us: track.latency_us,
        })
    }
}

/// Why a [`Diagnostics`] message was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DiagnosticEvent {
    /// The once-a-second report.
    Periodic,
    /// Connected to the sensor.
    Connected,
    /// Connected again after a lost link.
    Reconnected,
    /// Scans were lost.
    Discontinuity,
    /// A reconnect attempt failed.
    Retrying,
}

/// Latency percentiles over a window of predictions, microseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Latency {
    /// Predictions in the window.
    pub count: u64,
    /// Median.
    pub p50: u64,
    /// 99th percentile.
    pub p99: u64,
    /// Largest.
    pub max: u64,
}

impl Latency {
    /// Percentiles of `samples` (sorted in place); all 0 without samples.
    pub fn of(samples: &mut [u64]) -> Latency {
        if samples.is_empty() {
            return Latency::default();
        }
        samples.sort_unstable();
        let at = |q: f64| samples[((samples.len() - 1) as f64 * q).round() as usize];
        Latency {
            count: samples.len() as u64,
            p50: at(0.5),
            p99: at(0.99),
            max: samples[samples.len() - 1],
        }
    }
}

/// One `/diagnostics` message.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Diagnostics {
    /// Sensor time of the last scan before the report, ms (0 before the first).
    pub timestamp_ms: u64,
    /// Host time of the report, ns since the UNIX epoch.
    pub host_time_ns: u64,
    /// Why it was written.
    pub event: DiagnosticEvent,
    /// What happened, in words (empty for periodic reports).
    pub detail: String,
    /// Driver counters since the start of the run.
    pub counters: scip::Stats,
    /// Prediction latency since the previous periodic report.
    pub latency_us: Latency,
    /// Messages the recorder dropped because its queue was full, since the start.
    pub dropped_messages: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn sample() -> Prediction {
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
        let track = serde_json::to_vec(&p.track()).unwrap();
        let gait = serde_json::to_vec(&p.gait_message()).unwrap();
        let joined = Prediction::join(
            serde_json::from_slice(&track).unwrap(),
            &serde_json::from_slice(&gait).unwrap(),
        );
        assert_eq!(joined, Some(p));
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
    fn latency_percentiles() {
        let mut samples: Vec<u64> = (1..=200).rev().collect();
        let l = Latency::of(&mut samples);
        assert_eq!((l.count, l.p50, l.p99, l.max), (200, 101, 198, 200));
        assert_eq!(Latency::of(&mut []), Latency::default());
    }
}
