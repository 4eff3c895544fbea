//! `ltgad.gait_steps`: the runtime's rule for running the gait graph at its own period whatever
//! the frames' period (`infer::gait_clock`), for Python code that runs the graph itself
//! (onnxruntime or PyTorch) and must give each frame what `ltgad run` gives it.

use crate::arrays::Floats;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The gait graph's steps for centres (F, 4) whose frames are `period_ms` apart, the graph
/// trained at `graph_period_ms` (a model spec's `gait.frame_period_ms`): `(steps, last)` with
/// `steps` (S, 4) float32 the graph's inputs in order (centres interpolated between the frames
/// around each step's time) and `last` (F,) int64 the step whose output each frame gets. At the
/// graph's own period the steps are the centres and `last` is `arange(F)`.
#[pyfunction]
#[pyo3(
    signature = (centers, period_ms, graph_period_ms=infer::DEFAULT_GAIT_PERIOD_MS),
    text_signature = "(centers, period_ms, graph_period_ms=25.0)"
)]
fn gait_steps<'py>(
    py: Python<'py>,
    centers: Floats<'py>,
    period_ms: f64,
    graph_period_ms: f64,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let c = centers.centre_rows("centers")?;
    analysis::FramePeriod::given(period_ms, "period_ms")
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let range = infer::gait_clock::GAIT_PERIOD_RANGE_MS;
    if !range.contains(&graph_period_ms) {
        return Err(PyValueError::new_err(format!(
            "graph_period_ms {graph_period_ms:e}: expected milliseconds from {} to {}",
            range.start(),
            range.end()
        )));
    }
    if c.is_empty() {
        return Ok((
            PyArray1::<f32>::zeros(py, 0, false)
                .reshape([0, 4])?
                .into_any(),
            PyArray1::<i64>::zeros(py, 0, false).into_any(),
        ));
    }
    let (steps, last) = infer::gait_clock::schedule(&c, period_ms, graph_period_ms);
    let n = steps.len();
    let flat: Vec<f32> = steps.into_iter().flatten().collect();
    let last: Vec<i64> = last.into_iter().map(|i| i as i64).collect();
    Ok((
        PyArray1::from_vec(py, flat).reshape([n, 4])?.into_any(),
        PyArray1::from_vec(py, last).into_any(),
    ))
}

/// Adds the function to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(gait_steps, m)?)
}
