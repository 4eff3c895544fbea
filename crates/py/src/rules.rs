//! Per-value rules of the conventions, for the training code: which points are no points, which
//! class index a gait code is. Thin wrappers over `geom`.

use crate::arrays::Floats;
use geom::GaitState;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Whether each point of `points (..., 2)` is no point (NaN in either coordinate, or 0,0 padding):
/// bool of shape `(...)`. The rule the raster, the augmentations and the dataset reader follow.
#[pyfunction]
fn is_no_point<'py>(py: Python<'py>, points: Floats<'py>) -> PyResult<Bound<'py, PyAny>> {
    let shape = points.shape();
    if shape.last() != Some(&2) {
        return Err(PyValueError::new_err(format!(
            "points must have shape (..., 2), got {shape:?}"
        )));
    }
    let empty: Vec<bool> = points
        .values()
        .chunks_exact(2)
        .map(|p| geom::is_no_point(p[0], p[1]))
        .collect();
    Ok(PyArray1::from_vec(py, empty)
        .reshape(&shape[..shape.len() - 1])?
        .into_any())
}

/// The gait model's class index of each file code: 1-4 → 0-3 (in `GAIT_STATES` order), 0
/// (unlabelled) → -1; int64 of the same shape. Any other code is a `ValueError` naming it.
#[pyfunction]
fn gait_classes<'py>(
    py: Python<'py>,
    codes: PyReadonlyArrayDyn<'py, u8>,
) -> PyResult<Bound<'py, PyAny>> {
    let view = codes.as_array();
    let shape = view.shape().to_vec();
    let classes = view
        .iter()
        .enumerate()
        .map(|(i, &code)| match (code, GaitState::from_code(code)) {
            (_, Some(state)) => Ok(state.index() as i64),
            (0, None) => Ok(-1),
            (_, None) => Err(PyValueError::new_err(format!(
                "gait code {code} at flat index {i}, expected 0 (unlabelled) or 1-{}",
                GaitState::ALL.len()
            ))),
        })
        .collect::<PyResult<Vec<i64>>>()?;
    Ok(PyArray1::from_vec(py, classes).reshape(shape)?.into_any())
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(is_no_point, m)?)?;
    m.add_function(wrap_pyfunction!(gait_classes, m)?)?;
    Ok(())
}
