//! Shared by the runtime's integration tests: the shipped models and a simulated walk.
#![allow(dead_code)]

use infer::{Models, RuntimeOptions};
use std::path::{Path, PathBuf};

/// The repository's shipped models.
pub fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../models")
}

/// The shipped models, loaded (ONNX Runtime from the project's .venv, which `scripts/setup` makes).
pub fn models() -> Models {
    Models::load(&models_dir(), &RuntimeOptions::default()).expect("load the shipped models")
}

/// A copy of the shipped models in a fresh temporary folder, to break.
pub fn models_copy(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ltgad-models-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["model-spec.json", "tracker.onnx", "gait.onnx"] {
        std::fs::copy(models_dir().join(name), dir.join(name)).unwrap();
    }
    dir
}

/// Rewrites the `model-spec.json` of `dir` with `f`.
pub fn edit(dir: &Path, f: impl FnOnce(&mut serde_json::Value)) {
    let path = dir.join("model-spec.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    f(&mut v);
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
}

/// The shipped graphs read without their gait delay (`gait.delay_steps` set to 0 in a copy of the
/// spec): every scan's frame is final at once, for checks scan by scan. The phase is then the
/// graph's output at the scan's own step, which the shipped graph means for a step 4 earlier.
pub fn undelayed() -> Models {
    let dir = models_copy(&format!("undelayed-{:?}", std::thread::current().id()));
    edit(&dir, |v| v["gait"]["delay_steps"] = 0.into());
    let models = Models::load(&dir, &RuntimeOptions::default()).expect("load the undelayed copy");
    let _ = std::fs::remove_dir_all(&dir);
    models
}

/// A simulated walk of `model` at its own scan period (seed `seed`): the frames' points and the
/// period, ms.
pub fn sensor_walk(model: hokuyo::Model, frames: usize, seed: u64) -> (Vec<Vec<[f32; 2]>>, f64) {
    let sim = walker::simulate(&walker::Options {
        frames,
        seed,
        model,
        ..walker::Options::default()
    })
    .unwrap();
    let rec = &sim.recording;
    let period = rec
        .period_ms()
        .expect("simulated recordings state their period");
    assert_eq!(period, model.parameters().scan_period_ms());
    let points = (0..rec.frames())
        .map(|i| rec.frame_points(i).to_vec())
        .collect();
    (points, period)
}
