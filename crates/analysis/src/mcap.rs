//! Walks recorded by `ltgad run --record`: the predictions of the live run (legs and phase
//! probabilities per scan) decoded and analysed like a batch-tracked LTGAD recording. The class
//! weights undone are those of the models that made the predictions (the recording's `models`
//! metadata), not of `--models`.
//!
//! Recordings as they really are: one cut short by a crash or a power loss is read up to the cut
//! (and the walk says so); a sensor whose clock restarted (replugged, power-cycled) starts a new
//! segment whose times continue from the host clock, so time only ever moves forward.

use crate::about::About;
use crate::compare::{compare_with, Labels, Reference};
use crate::decode::class_weights_of;
use crate::period::FramePeriod;
use crate::track::name_of;
use crate::walk::{quality_of, samples, Settings, Tracked, Walk};
use anyhow::{Context, Result};
use geom::Prediction;
use record::{Entry, Reader, RecordError};
use std::path::Path;

/// The predictions of a recording, with what a reader must be told about how they were read.
#[derive(Debug, Clone, Default)]
pub struct Recorded {
    /// The predictions in file order.
    pub predictions: Vec<Prediction>,
    /// The recording models' spec (JSON text), if recorded.
    pub spec: Option<String>,
    /// The sensor's scan period, ms, if recorded.
    pub scan_period_ms: Option<f64>,
    /// Plain-language notes (a recording cut short).
    pub notes: Vec<String>,
    /// The patient, the session, whether the scans were simulated.
    pub about: About,
    /// The built-in simulator's truth (`/truth`), in file order.
    pub truth: Vec<record::Truth>,
}

/// Reads the predictions of `path`, up to the cut of a truncated file.
pub fn read_predictions(path: &Path) -> Result<Recorded> {
    let mut out = Recorded::default();
    for entry in Reader::open(path)? {
        match entry {
            Ok(Entry::Prediction(p)) => out.predictions.push(p),
            Ok(Entry::Truth(t)) => out.truth.push(*t),
            Ok(Entry::Metadata { name, fields }) if name == record::metadata::MODELS => {
                out.spec = fields.get("spec").cloned();
            }
            Ok(Entry::Metadata { name, fields }) if name == record::metadata::RUN => {
                out.about.read_run_record(&fields);
            }
            Ok(Entry::Metadata { name, fields }) if name == record::metadata::SENSOR => {
                out.about.read_sensor_record(&fields);
                let parameters = record::metadata::parse_parameters(&fields)
                    .map_err(|e| anyhow::anyhow!("{}: sensor record: {e}", path.display()))?;
                out.scan_period_ms
                    .get_or_insert(parameters.scan_period_ms());
            }
            Ok(_) => {}
            Err(RecordError::Truncated { size, messages, .. }) => {
                out.notes.push(format!(
                    "the recording is cut short (a crash or power loss: {size} bytes, \
                     {messages} messages); analysed up to the cut"
                ));
                break;
            }
            Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
        }
    }
    Ok(out)
}

/// Where each prediction's segment and time come from: a new segment at every recorded segment
/// change and wherever the sensor clock does not advance; times continuous across segments,
/// from the sensor clock while it runs on and from the host clock across a restart. Returns per
/// prediction `(segment, time_s)` and the number of clock restarts.
pub fn timeline(predictions: &[Prediction], period: FramePeriod) -> (Vec<(u64, f64)>, usize) {
    let mut out = Vec::with_capacity(predictions.len());
    let (mut segment, mut time_s, mut restarts) = (0u64, 0.0f64, 0usize);
    for (k, p) in predictions.iter().enumerate() {
        if let Some(prev) = k.checked_sub(1).map(|i| &predictions[i]) {
            let advanced = p.timestamp_ms > prev.timestamp_ms;
            if p.segment != prev.segment || !advanced {
                segment += 1;
            }
            time_s += if advanced {
                (p.timestamp_ms - prev.timestamp_ms) as f64 / 1000.0
            } else {
                restarts += 1;
                let host_s = p.host_time_ns.saturating_sub(prev.host_time_ns) as f64 / 1e9;
                let both = p.host_time_ns > 0 && prev.host_time_ns > 0;
                if both && host_s > 0.0 {
                    host_s
                } else {
                    period.seconds()
                }
            };
        }
        out.push((segment, time_s));
    }
    (out, restarts)
}

/// Reads and analyses one MCAP recording.
pub fn mcap_walk(path: &Path, settings: &Settings) -> Result<Walk> {
    let recorded = read_predictions(path)?;
    let predictions = &recorded.predictions;
    if predictions.is_empty() {
        let cut = recorded
            .notes
            .first()
            .map_or(String::new(), |n| format!(" ({n})"));
        anyhow::bail!(
            "{}: no predictions (/legs/track and /gait) recorded{cut}",
            path.display()
        );
    }
    let class_weights = match &recorded.spec {
        Some(text) => {
            let doc: serde_json::Value = serde_json::from_str(text).with_context(|| {
                format!("{}: the models metadata's spec is not JSON", path.display())
            })?;
            class_weights_of(&doc, &path.display().to_string())?
        }
        None => None,
    };
    // The chain's phase durations in frames of this recording's sensor (as the live analysis
    // of `ltgad run` counts them).
    let period = match recorded.scan_period_ms {
        Some(ms) => FramePeriod::sensor(ms),
        None => settings.period.unwrap_or(FramePeriod {
            ms: crate::period::LTGAD_DEFAULT_MS,
            source: crate::period::PeriodSource::Assumed,
        }),
    };
    let mut notes = recorded.notes.clone();
    if recorded.scan_period_ms.is_none() {
        notes.push(format!(
            "no sensor record: phases smoothed at {} ms per scan (assumed)",
            period.ms
        ));
    }
    let mut decoder = settings.decoder_at(period);
    decoder.class_weights = class_weights.filter(|_| settings.unweight);
    let (timeline, restarts) = timeline(predictions, period);
    if restarts > 0 {
        notes.push(format!(
            "the sensor clock restarted {restarts} time(s) (a replugged or power-cycled sensor): \
             a new segment each time, timed from the host clock"
        ));
    }
    let mut frames: Vec<Tracked> = Vec::with_capacity(predictions.len());
    let mut probabilities: Vec<Vec<[f32; 4]>> = Vec::new();
    for (k, (p, &(segment, time_s))) in predictions.iter().zip(&timeline).enumerate() {
        if frames.last().is_none_or(|f| f.segment != segment) {
            probabilities.push(Vec::new());
        }
        let (r, l) = (&p.legs.right, &p.legs.left);
        frames.push(Tracked {
            frame: k,
            time_s,
            segment,
            legs: [r.x, r.y, l.x, l.y],
            occluded: [r.occluded, l.occluded],
            probabilities: p.gait.probabilities,
            top: p.gait.phase,
            phase: p.gait.phase,
        });
        probabilities
            .last_mut()
            .expect("a segment")
            .push(p.gait.probabilities);
    }
    let mut k = 0;
    for p in &probabilities {
        let phases = decoder.decode(p)?;
        let top = decoder.most_probable(p);
        for (phase, top) in phases.into_iter().zip(top) {
            frames[k].phase = phase;
            frames[k].top = top;
            k += 1;
        }
    }
    let analysis = gait::analyse(&samples(&frames), &settings.config)
        .with_context(|| format!("analysing {}", path.display()))?;
    let vs_annotations = if recorded.truth.is_empty() {
        None
    } else {
        let (codes, centres) = truth_labels(predictions, &recorded.truth);
        let labels = Labels {
            reference: Reference::SimulatorTruth,
            codes: &codes,
            centres: &centres,
            name: &path.display().to_string(),
        };
        // Compared with and without the recording models' class weights undone.
        let mut with_weights = settings.clone();
        with_weights.class_weights = class_weights;
        Some(compare_with(
            labels,
            &frames,
            &probabilities,
            &with_weights,
            decoder,
        )?)
    };
    let duration_s = frames.last().map_or(0.0, |f| f.time_s) + period.seconds();
    let gaps = probabilities.len() - 1;
    let quality = quality_of(&frames, frames.len(), gaps, untracked_s(&frames, period));
    Ok(Walk {
        name: name_of(path),
        source: path.to_path_buf(),
        about: recorded.about.clone(),
        duration_s,
        period,
        decoder,
        notes,
        frames,
        analysis,
        quality,
        vs_annotations,
    })
}

/// The simulator's truth of each prediction (matched by sensor time): its phase code (0 where
/// there is none) and the true centres.
fn truth_labels(predictions: &[Prediction], truth: &[record::Truth]) -> (Vec<u8>, Vec<[f32; 4]>) {
    let by_time: std::collections::HashMap<u64, &record::Truth> =
        truth.iter().map(|t| (t.timestamp_ms, t)).collect();
    predictions
        .iter()
        .map(|p| match by_time.get(&p.timestamp_ms) {
            Some(t) => (t.code, t.centres().map(|v| v as f32)),
            None => (0, [0.0; 4]),
        })
        .unzip()
}

/// Time between segments (from the end of one to the start of the next, less one scan), s.
fn untracked_s(frames: &[Tracked], period: FramePeriod) -> f64 {
    frames
        .windows(2)
        .filter(|w| w[0].segment != w[1].segment)
        .fold(0.0, |sum, w| {
            sum + (w[1].time_s - w[0].time_s - period.seconds()).max(0.0)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(timestamp_ms: u64, host_s: f64, segment: u64) -> Prediction {
        let mut p = infer::Frame::default().prediction;
        p.timestamp_ms = timestamp_ms;
        p.host_time_ns = (host_s * 1e9) as u64;
        p.segment = segment;
        p
    }

    #[test]
    fn a_sensor_clock_restart_starts_a_segment_timed_from_the_host_clock() {
        let period = FramePeriod::sensor(28.0);
        // 5991 ms then a replugged sensor at 1119 ms, 0.5 s later by the host clock.
        let p = [
            at(5963, 100.0, 0),
            at(5991, 100.028, 0),
            at(1119, 100.528, 0),
            at(1147, 100.556, 0),
            at(1175, 100.584, 1),
        ];
        let (t, restarts) = timeline(&p, period);
        assert_eq!(restarts, 1);
        let segments: Vec<u64> = t.iter().map(|x| x.0).collect();
        assert_eq!(segments, [0, 0, 1, 1, 2]);
        let times: Vec<f64> = t.iter().map(|x| x.1).collect();
        for (got, want) in times.iter().zip([0.0, 0.028, 0.528, 0.556, 0.584]) {
            assert!((got - want).abs() < 1e-9, "{times:?}");
        }
        // Without host times, one scan period.
        let q = [at(100, 0.0, 0), at(50, 0.0, 0)];
        assert!((timeline(&q, period).0[1].1 - 0.028).abs() < 1e-12);
    }
}
