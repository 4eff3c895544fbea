//! The `ltgad` exception hierarchy and the one mapping from Rust errors to it.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    ltgad,
    LtgadError,
    PyException,
    "Base class of every ltgad error."
);
create_exception!(
    ltgad,
    DatasetError,
    LtgadError,
    "A recording could not be read or written; the message names the file and line."
);
create_exception!(
    ltgad,
    LabelError,
    LtgadError,
    "Leg centres that cannot be encoded (outside the box, not finite)."
);
create_exception!(
    ltgad,
    SimulationError,
    LtgadError,
    "Invalid walker-simulator options."
);

create_exception!(
    ltgad,
    RecordingError,
    LtgadError,
    "An MCAP recording could not be read; the message names the file and what is wrong where."
);

create_exception!(
    ltgad,
    InferenceError,
    LtgadError,
    "The inference runtime failed: no ONNX Runtime, models missing, corrupt or mismatched, bad input."
);

/// An inference-runtime error as a Python `ltgad.InferenceError`.
pub fn runtime_error(err: infer::Error) -> PyErr {
    InferenceError::new_err(err.to_string())
}

/// Adds the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("LtgadError", py.get_type::<LtgadError>())?;
    m.add("DatasetError", py.get_type::<DatasetError>())?;
    m.add("LabelError", py.get_type::<LabelError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("InferenceError", py.get_type::<InferenceError>())?;
    m.add("RecordingError", py.get_type::<RecordingError>())?;
    Ok(())
}

/// A label error of one frame, as a Python `LabelError`.
pub fn label_error(frame: usize, err: geom::LabelError) -> PyErr {
    LabelError::new_err(format!("frame {frame}: {err}"))
}
