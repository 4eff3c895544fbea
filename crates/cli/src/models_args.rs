//! Options shared by the commands that run the models: where they are and where ONNX Runtime is.

use anyhow::Context;
use std::path::PathBuf;

/// `--models DIR` and `--ort-lib PATH`.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Model directory with model-spec.json (default: $LTGAD_MODELS, ./models, models beside the executable).
    #[arg(long, value_name = "DIR")]
    pub models: Option<PathBuf>,
    /// ONNX Runtime library to load (default: $ORT_DYLIB_PATH, the onnxruntime package of the
    /// project's .venv, beside the executable, system paths).
    #[arg(long, value_name = "PATH")]
    pub ort_lib: Option<PathBuf>,
}

impl ModelArgs {
    /// The runtime options these arguments name.
    pub fn runtime(&self) -> infer::RuntimeOptions {
        infer::RuntimeOptions {
            library: self.ort_lib.clone(),
        }
    }

    /// The model directory these arguments name.
    pub fn dir(&self) -> anyhow::Result<PathBuf> {
        Ok(infer::resolve_models_dir(self.models.as_deref())?)
    }

    /// Loads and checks the models.
    pub fn load(&self) -> anyhow::Result<infer::Models> {
        let dir = self.dir()?;
        infer::Models::load(&dir, &self.runtime())
            .with_context(|| format!("loading the models of {}", dir.display()))
    }
}

/// The gait network's training class weights recorded in the model spec of `dir`
/// (`training.summary.gait.class_weights`), if it has them: decoders undo them (see
/// [`gait::unweight`]).
pub fn class_weights(dir: &std::path::Path) -> anyhow::Result<Option<[f32; 4]>> {
    let spec = infer::ModelSpec::load(dir, &geom::Raster::default())?;
    class_weights_of(&spec.document, &spec.path.display().to_string())
}

/// [`class_weights`] of a model spec document read from `origin`.
pub fn class_weights_of(
    spec: &serde_json::Value,
    origin: &str,
) -> anyhow::Result<Option<[f32; 4]>> {
    let w = &spec["training"]["summary"]["gait"]["class_weights"];
    let Some(values) = w.as_array() else {
        return Ok(None);
    };
    let parsed: Vec<f32> = values
        .iter()
        .filter_map(|v| v.as_f64())
        .filter(|v| v.is_finite() && *v > 0.0)
        .map(|v| v as f32)
        .collect();
    match <[f32; 4]>::try_from(parsed) {
        Ok(w) => Ok(Some(w)),
        Err(_) => anyhow::bail!(
            "{origin}: training.summary.gait.class_weights is {w}, expected 4 positive numbers"
        ),
    }
}
