//! Array arguments: accepting float32 or float64, checking shapes, box, raster and mounting
//! options.

use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::borrow::Cow;

/// A float array of either precision, read as f64.
#[derive(FromPyObject)]
pub enum Floats<'py> {
    /// float64 input.
    F64(PyReadonlyArrayDyn<'py, f64>),
    /// float32 input.
    F32(PyReadonlyArrayDyn<'py, f32>),
}

impl Floats<'_> {
    /// The array's shape.
    pub fn shape(&self) -> Vec<usize> {
        match self {
            Floats::F64(a) => a.shape().to_vec(),
            Floats::F32(a) => a.shape().to_vec(),
        }
    }

    /// The values in C order in their own precision, borrowed when the input is contiguous.
    pub fn slice(&self) -> FloatSlice<'_> {
        match self {
            Floats::F64(a) => FloatSlice::F64(match a.as_slice() {
                Ok(s) => Cow::Borrowed(s),
                Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
            }),
            Floats::F32(a) => FloatSlice::F32(match a.as_slice() {
                Ok(s) => Cow::Borrowed(s),
                Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
            }),
        }
    }

    /// The values in C order as f64 (borrowed when the input is contiguous float64).
    pub fn values(&self) -> Cow<'_, [f64]> {
        match self {
            Floats::F64(a) => match a.as_slice() {
                Ok(s) => Cow::Borrowed(s),
                Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
            },
            Floats::F32(a) => Cow::Owned(a.as_array().iter().map(|&v| f64::from(v)).collect()),
        }
    }
}

/// Float values in C order, in the precision they came in.
pub enum FloatSlice<'a> {
    /// float64 values.
    F64(Cow<'a, [f64]>),
    /// float32 values.
    F32(Cow<'a, [f32]>),
}

impl Floats<'_> {
    /// Leg centres `(F, 4)` (`x_r, y_r, x_l, y_l`) as float32 rows; `name` names the argument in
    /// the error for any other shape.
    pub fn centre_rows(&self, name: &str) -> PyResult<Vec<[f32; 4]>> {
        let shape = self.shape();
        if shape.len() != 2 || shape[1] != 4 {
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape (F, 4), got {shape:?}"
            )));
        }
        let values: Vec<f32> = match self.slice() {
            FloatSlice::F32(v) => v.into_owned(),
            FloatSlice::F64(v) => v.iter().map(|&x| x as f32).collect(),
        };
        Ok(values
            .chunks_exact(4)
            .map(|r| [r[0], r[1], r[2], r[3]])
            .collect())
    }
}

/// Checks that `shape` is `(F, trailing...)` and returns F.
pub fn frames_with_trailing(name: &str, shape: &[usize], trailing: &[usize]) -> PyResult<usize> {
    let ok = shape.len() == trailing.len() + 1 && shape[1..] == *trailing;
    if !ok {
        let want: Vec<String> = trailing.iter().map(|t| t.to_string()).collect();
        return Err(PyValueError::new_err(format!(
            "{name} must have shape (frames, {}), got {shape:?}",
            want.join(", ")
        )));
    }
    Ok(shape[0])
}

/// Checks that `shape` is `(F, P, 2)` and returns (F, P).
pub fn point_frames(name: &str, shape: &[usize]) -> PyResult<(usize, usize)> {
    if shape.len() != 3 || shape[2] != 2 {
        return Err(PyValueError::new_err(format!(
            "{name} must have shape (frames, points, 2), got {shape:?}"
        )));
    }
    Ok((shape[0], shape[1]))
}

/// The box argument: `None` for the default, else `(x_min, x_max, y_min, y_max)`.
pub fn bbox(value: Option<(f64, f64, f64, f64)>) -> PyResult<geom::BoundingBox> {
    match value {
        None => Ok(geom::BoundingBox::default()),
        Some((x0, x1, y0, y1)) => geom::BoundingBox::new(x0, x1, y0, y1).ok_or_else(|| {
            PyValueError::new_err(format!(
                "box ({x0}, {x1}, {y0}, {y1}) must be finite with x_max > x_min and y_max > y_min"
            ))
        }),
    }
}

/// A raster from the box and size arguments.
pub fn raster(bbox_arg: Option<(f64, f64, f64, f64)>, size: usize) -> PyResult<geom::Raster> {
    if size == 0 || size > 4096 {
        return Err(PyValueError::new_err(format!(
            "size must be in 1..=4096, got {size}"
        )));
    }
    Ok(geom::Raster {
        bbox: bbox(bbox_arg)?,
        size,
    })
}

/// A yaw in degrees as the mounting's radians, refused unless finite and within [-180, 180].
pub fn yaw_radians(yaw_deg: f64) -> PyResult<f64> {
    if yaw_deg.is_finite() && (-180.0..=180.0).contains(&yaw_deg) {
        Ok(yaw_deg.to_radians())
    } else {
        Err(PyValueError::new_err(format!(
            "yaw_deg must be a finite angle in [-180, 180] degrees, got {yaw_deg}"
        )))
    }
}

/// Per-frame integer shifts, checked against the frame count.
pub fn shifts(name: &str, values: Vec<i32>, frames: usize) -> PyResult<Vec<i32>> {
    if values.len() != frames {
        return Err(PyValueError::new_err(format!(
            "{name} has {} values for {frames} frames",
            values.len()
        )));
    }
    Ok(values)
}

/// A new array of `shape` holding `values`, in the precision of `like` (float32 in, float32 out).
pub fn float_array<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: &[usize],
    like: &Floats<'_>,
) -> PyResult<Bound<'py, PyAny>> {
    use numpy::{PyArray1, PyArrayMethods};
    Ok(match like {
        Floats::F64(_) => PyArray1::from_vec(py, values).reshape(shape)?.into_any(),
        Floats::F32(_) => {
            let v: Vec<f32> = values.into_iter().map(|x| x as f32).collect();
            PyArray1::from_vec(py, v).reshape(shape)?.into_any()
        }
    })
}
