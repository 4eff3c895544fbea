//! Walks recorded by `ltgad run --record`: the predictions of the live run (legs and phase
//! probabilities per scan, on the sensor clock) decoded and analysed like a batch-tracked LTGAD
//! recording. The class weights undone are those of the models that made the predictions (the
//! recording's `models` metadata), not of `--models`.

use super::walk::{quality_of, Decoder, Phases, Settings, Tracked, Walk};
use anyhow::{Context, Result};
use record::{Entry, Reader};
use std::path::Path;

/// Reads and analyses one MCAP recording.
pub fn walk(path: &Path, settings: &Settings) -> Result<Walk> {
    let mut predictions = Vec::new();
    let mut spec = None;
    let mut scan_period_ms = None;
    for entry in Reader::open(path)? {
        match entry.with_context(|| format!("reading {}", path.display()))? {
            Entry::Prediction(p) => predictions.push(p),
            Entry::Metadata { name, fields } if name == record::metadata::MODELS => {
                spec = fields.get("spec").cloned();
            }
            Entry::Metadata { name, fields } if name == record::metadata::SENSOR => {
                let parameters = record::metadata::parse_parameters(&fields)
                    .map_err(|e| anyhow::anyhow!("{}: sensor record: {e}", path.display()))?;
                scan_period_ms.get_or_insert(parameters.scan_period_ms());
            }
            _ => {}
        }
    }
    if predictions.is_empty() {
        anyhow::bail!(
            "{}: no predictions (/legs/track and /gait) recorded",
            path.display()
        );
    }
    let class_weights = match &spec {
        Some(text) => {
            let doc: serde_json::Value = serde_json::from_str(text).with_context(|| {
                format!("{}: the models metadata's spec is not JSON", path.display())
            })?;
            crate::models_args::class_weights_of(&doc, &path.display().to_string())?
        }
        None => None,
    };
    // The chain's phase durations in frames of this recording's sensor (as the live analysis
    // of `ltgad run` counts them), not of --period-ms (which is for LTGAD recordings).
    let mut chain = settings.decoder.chain;
    if let Some(ms) = scan_period_ms {
        chain.period_s = ms / 1000.0;
    }
    let decoder = Decoder {
        class_weights: class_weights.filter(|_| settings.unweight),
        chain,
        ..settings.decoder
    };
    // Segments: the recorded ones, and a new one wherever the sensor clock does not advance.
    let t0 = predictions[0].timestamp_ms;
    let mut segment = 0u64;
    let mut frames: Vec<Tracked> = Vec::with_capacity(predictions.len());
    let mut probabilities: Vec<Vec<[f32; 4]>> = vec![Vec::new()];
    for (k, p) in predictions.iter().enumerate() {
        if let Some(prev) = k.checked_sub(1).map(|i| &predictions[i]) {
            if p.segment != prev.segment || p.timestamp_ms <= prev.timestamp_ms {
                segment += 1;
                probabilities.push(Vec::new());
            }
        }
        let (r, l) = (&p.legs.right, &p.legs.left);
        frames.push(Tracked {
            frame: k,
            time_s: p.timestamp_ms.wrapping_sub(t0) as f64 / 1000.0,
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
        let top = decoder.with(Phases::Raw, decoder.class_weights).decode(p)?;
        for (phase, top) in phases.into_iter().zip(top) {
            frames[k].phase = phase;
            frames[k].top = top;
            k += 1;
        }
    }
    let analysis = gait::analyse(&super::walk::samples(&frames), &settings.config)
        .with_context(|| format!("analysing {}", path.display()))?;
    let duration_s = frames.last().map_or(0.0, |f| f.time_s);
    let gaps = probabilities.len() - 1;
    let quality = quality_of(&frames, frames.len(), gaps, untracked_s(&frames));
    Ok(Walk {
        name: path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        ),
        source: path.to_path_buf(),
        duration_s,
        frames,
        analysis,
        quality,
        vs_annotations: None,
    })
}

/// Time between segments (from the end of one to the start of the next), s.
fn untracked_s(frames: &[Tracked]) -> f64 {
    frames
        .windows(2)
        .filter(|w| w[0].segment != w[1].segment && w[1].time_s > w[0].time_s)
        .fold(0.0, |sum, w| sum + w[1].time_s - w[0].time_s)
}
