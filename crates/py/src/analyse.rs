//! `ltgad.analyse`: the numbers of `ltgad report --json` for Python, from the same library
//! (`analysis`): MCAP recordings analysed from their recorded predictions, LTGAD recordings
//! tracked in batch at their own frame period. The result is typed ([`Analysis`] and its
//! [`WalkAnalysis`] list); `to_dict()` gives the whole document as `ltgad report --json` prints it.

use crate::errors::Raise;
use analysis::{Decoder, Document, FramePeriod, Inputs, Phases, Settings};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// An error of the analysis (its message names the file), as an `InferenceError`.
struct Failed(anyhow::Error);

impl Raise for Failed {
    fn raise(self) -> PyErr {
        let message = format!("{:#}", self.0);
        crate::errors::with_place::<crate::errors::InferenceError>(message, None, None)
    }
}

/// The JSON text of a document or one of its walks.
fn to_json<T: serde::Serialize>(value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The analysed walks: what `ltgad report --json` prints.
#[pyclass(module = "ltgad", name = "Analysis", frozen)]
pub struct Analysis {
    /// The program and version that made it.
    #[pyo3(get)]
    generator: String,
    /// The model directory, or `(recorded predictions)`.
    #[pyo3(get)]
    models: String,
    /// The decoder's name (`offline+unweighted`, ...).
    #[pyo3(get)]
    decoder: String,
    /// The walks.
    #[pyo3(get)]
    walks: Vec<Py<WalkAnalysis>>,
    /// What a reader must know about parameters whose accuracy on patients the models never saw
    /// misses its target (one sentence each; `to_dict()["accuracy"]` has the measurement).
    #[pyo3(get)]
    caveats: Vec<String>,
    json: String,
}

/// One analysed walk's main numbers; `to_dict()` has all of them (strides, steps, turns, data
/// quality, the comparison with annotations).
#[pyclass(module = "ltgad", name = "WalkAnalysis", frozen)]
pub struct WalkAnalysis {
    /// Recording name.
    #[pyo3(get)]
    name: String,
    /// Where it was read from.
    #[pyo3(get)]
    source: String,
    /// The patient (the recording's, or the `patient` given), if known.
    #[pyo3(get)]
    patient: Option<String>,
    /// The session (the recording's, or the `session` given), if known.
    #[pyo3(get)]
    session: Option<String>,
    /// `True` when the scans came from the built-in simulated walker (not a patient), `None`
    /// when the recording does not say (LTGAD recordings).
    #[pyo3(get)]
    simulated: Option<bool>,
    /// Duration, s.
    #[pyo3(get)]
    duration_s: f64,
    /// Time between frames, ms.
    #[pyo3(get)]
    period_ms: f64,
    /// Where the period came from: `recording`, `sensor`, `given` or `assumed`.
    #[pyo3(get)]
    period_source: String,
    /// What a reader must know about how the recording was read.
    #[pyo3(get)]
    notes: Vec<String>,
    /// Cadence, steps/min (`None` without included steps).
    #[pyo3(get)]
    cadence_steps_per_min: Option<f64>,
    /// Mean double support, % of the stride.
    #[pyo3(get)]
    double_support_pct: Option<f64>,
    /// Mean stride time, s.
    #[pyo3(get)]
    stride_time_s: Option<f64>,
    /// Mean step length, m (shin separation).
    #[pyo3(get)]
    step_length_m: Option<f64>,
    /// Included strides.
    #[pyo3(get)]
    strides: usize,
    /// Turns.
    #[pyo3(get)]
    turns: usize,
    json: String,
}

#[pymethods]
impl Analysis {
    /// The whole document as a dict (the JSON of `ltgad report --json`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (&self.json,))
    }

    fn __repr__(&self) -> String {
        format!(
            "Analysis({} walks, decoder {})",
            self.walks.len(),
            self.decoder
        )
    }
}

#[pymethods]
impl WalkAnalysis {
    /// This walk of the document as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?.call_method1("loads", (&self.json,))
    }

    fn __repr__(&self) -> String {
        format!(
            "WalkAnalysis({:?}, cadence {:?} steps/min, {} strides)",
            self.name, self.cadence_steps_per_min, self.strides
        )
    }
}

/// Analyses walks as `ltgad report` does: `files` are MCAP recordings of `ltgad run --record`,
/// `data` LTGAD recording folders (or folders of them, tracked with the models of `models`,
/// default `$LTGAD_MODELS`, else the models shipped inside the package). `phases` is `raw`, `online` or `offline`;
/// `period_ms` overrides the LTGAD recordings' own frame period; `patient` and `session` name
/// every walk in place of what its recording says.
#[pyfunction]
#[pyo3(
    signature = (files=Vec::new(), data=Vec::new(), models=None, ort_lib=None, phases="offline", lag=8, keep_class_weights=false, period_ms=None, threads=None, patient=None, session=None),
    text_signature = "(files=(), data=(), models=None, ort_lib=None, phases='offline', lag=8, keep_class_weights=False, period_ms=None, threads=None, patient=None, session=None)"
)]
#[allow(clippy::too_many_arguments)]
fn analyse(
    py: Python<'_>,
    files: Vec<PathBuf>,
    data: Vec<PathBuf>,
    models: Option<PathBuf>,
    ort_lib: Option<PathBuf>,
    phases: &str,
    lag: usize,
    keep_class_weights: bool,
    period_ms: Option<f64>,
    threads: Option<usize>,
    patient: Option<String>,
    session: Option<String>,
) -> PyResult<Analysis> {
    if files.is_empty() && data.is_empty() {
        return Err(PyValueError::new_err(
            "no walks named: give files (MCAP recordings), data (LTGAD recordings), or both",
        ));
    }
    let phases = match phases {
        "raw" => Phases::Raw,
        "online" => Phases::Online,
        "offline" => Phases::Offline,
        other => {
            return Err(PyValueError::new_err(format!(
                "phases={other:?}: expected 'raw', 'online' or 'offline'"
            )))
        }
    };
    let period = period_ms
        .map(|ms| FramePeriod::given(ms, "period_ms"))
        .transpose()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let library = ort_lib.or_else(|| crate::locate::python_onnxruntime(py));
    let (dir, class_weights) = if data.is_empty() {
        (PathBuf::from("(recorded predictions)"), None)
    } else {
        let dir = crate::locate::models_dir(py, models)?;
        let w = analysis::decode::class_weights(&dir).map_err(|e| Failed(e).raise())?;
        (dir, w)
    };
    let settings = Settings {
        models: dir,
        runtime: infer::RuntimeOptions { library },
        threads: threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .max(1),
        period,
        decoder: Decoder {
            phases,
            lag_frames: lag,
            class_weights: class_weights.filter(|_| !keep_class_weights),
            chain: gait::ChainConfig::at(analysis::period::LTGAD_DEFAULT_MS / 1000.0),
        },
        class_weights,
        unweight: !keep_class_weights,
        config: gait::Config::default(),
    };
    let inputs = Inputs {
        files,
        dirs: data,
        patient,
        session,
    };
    let doc = py
        .detach(|| {
            let walks = analysis::analyse(&inputs, &settings)?;
            Ok::<_, anyhow::Error>(Document::new(
                format!("ltgad.analyse {}", env!("CARGO_PKG_VERSION")),
                &walks,
                &settings,
            ))
        })
        .map_err(|e| Failed(e).raise())?;
    let mut walks = Vec::with_capacity(doc.walks.len());
    for w in &doc.walks {
        let mean = |s: Option<gait::Stat>| s.map(|s| s.mean);
        walks.push(Py::new(
            py,
            WalkAnalysis {
                name: w.name.clone(),
                source: w.source.clone(),
                patient: w.recording.patient.clone(),
                session: w.recording.session.clone(),
                simulated: w.recording.simulated,
                duration_s: w.duration_s,
                period_ms: w.period.ms,
                period_source: serde_json::to_value(w.period.source)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_owned))
                    .unwrap_or_default(),
                notes: w.notes.clone(),
                cadence_steps_per_min: w.summary.cadence_steps_per_min,
                double_support_pct: mean(w.summary.double_support_pct),
                stride_time_s: mean(w.summary.stride_time_s),
                step_length_m: mean(w.summary.step_length_m),
                strides: w.summary.strides,
                turns: w.summary.turns,
                json: to_json(w)?,
            },
        )?);
    }
    Ok(Analysis {
        generator: doc.generator.clone(),
        models: doc.models.clone(),
        decoder: doc.decoder_key.clone(),
        walks,
        caveats: doc
            .accuracy
            .iter()
            .filter_map(|a| a.caveat.clone())
            .collect(),
        json: to_json(&doc)?,
    })
}

/// Adds `analyse`, `Analysis` and `WalkAnalysis` to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(analyse, m)?)?;
    m.add_class::<Analysis>()?;
    m.add_class::<WalkAnalysis>()?;
    Ok(())
}
