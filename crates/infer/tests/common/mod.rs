//! Shared by the runtime's integration tests: the shipped models and a simulated walk.
#![allow(dead_code)]

use infer::{Models, RuntimeOptions};
use std::path::PathBuf;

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
