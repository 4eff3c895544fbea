//! Raster, label grid, cell units and augmentation: thin wrappers over `geom`.

use crate::arrays::{
    float_array, frames_with_trailing, point_frames, raster, shifts, FloatSlice, Floats,
};
use crate::errors::label_error;
use geom::{
    mirror_centres, GaitState, LabelGrid, LegCentres, PixelShift, GRID_CELLS, GRID_VALUES,
    MIRRORED_LEG_SLOTS, RASTER_SIZE, THESIS_SHIFTS, VALUES_PER_CELL,
};
use numpy::ndarray::IntoDimension;
use numpy::{Element, PyArray1, PyArray3, PyArrayMethods, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::borrow::Cow;

type BoxArg = Option<(f64, f64, f64, f64)>;

/// Row `frame` of values `(F, 4)`.
fn four_of(values: &[f64], frame: usize) -> [f64; 4] {
    let v = &values[frame * 4..frame * 4 + 4];
    [v[0], v[1], v[2], v[3]]
}

fn centres_of(values: &[f64], frame: usize) -> LegCentres {
    LegCentres::from_array(four_of(values, frame))
}

/// The frames of an array `name` of shape `(F, 4)` (centres or cell units) and its values.
fn fours<'a>(name: &str, array: &'a Floats<'_>) -> PyResult<(usize, Cow<'a, [f64]>)> {
    let frames = frames_with_trailing(name, &array.shape(), &[4])?;
    Ok((frames, array.values()))
}

/// `values` as an array of `shape`.
fn shaped<T: Element, D: IntoDimension>(
    py: Python<'_>,
    values: Vec<T>,
    shape: D,
) -> PyResult<Bound<'_, PyAny>> {
    Ok(PyArray1::from_vec(py, values).reshape(shape)?.into_any())
}

/// Points `(F, P, 2)` as `[x, y]` pairs.
fn xy_pairs(points: &Floats<'_>) -> Vec<[f64; 2]> {
    points
        .values()
        .chunks_exact(2)
        .map(|p| [p[0], p[1]])
        .collect()
}

/// Frame `f`'s shift of per-frame `rows` and `cols`.
fn shift_at(rows: &[i32], cols: &[i32], f: usize) -> PixelShift {
    PixelShift {
        rows: rows[f],
        cols: cols[f],
    }
}

fn grid_of(bbox: BoxArg) -> PyResult<LabelGrid> {
    Ok(LabelGrid {
        bbox: crate::arrays::bbox(bbox)?,
        cells: GRID_CELLS,
    })
}

/// Marks the rasters of frames of `per_frame` points each into a zeroed batch buffer.
fn rasterize_frames<T: Copy + Into<f64>>(
    raster: &geom::Raster,
    values: &[T],
    per_frame: usize,
    out: &mut [u8],
) {
    for (f, img) in out.chunks_exact_mut(raster.pixels()).enumerate() {
        let pts = &values[f * per_frame * 2..(f + 1) * per_frame * 2];
        raster.mark_into(pts.chunks_exact(2).map(|p| (p[0].into(), p[1].into())), img);
    }
}

/// Binary occupancy rasters `uint8 (F, size, size)` of points `(F, P, 2)`.
/// With `out` (a C-contiguous uint8 array of that shape) the images are written there and `out`
/// is returned, so a training loop can reuse one buffer.
#[pyfunction]
#[pyo3(
    signature = (points, r#box=None, size=RASTER_SIZE, out=None),
    text_signature = "(points, box=None, size=112, out=None)"
)]
fn rasterize<'py>(
    py: Python<'py>,
    points: Floats<'py>,
    r#box: BoxArg,
    size: usize,
    out: Option<Bound<'py, PyArray3<u8>>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (frames, per_frame) = point_frames("points", &points.shape())?;
    let raster = raster(r#box, size)?;
    let values = points.slice();
    if let Some(out) = out {
        if out.shape() != [frames, size, size] {
            return Err(PyValueError::new_err(format!(
                "out has shape {:?}, expected ({frames}, {size}, {size})",
                out.shape()
            )));
        }
        let mut view = out.try_readwrite()?;
        let buf = view
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("out must be C-contiguous"))?;
        py.detach(|| {
            buf.fill(0);
            match &values {
                FloatSlice::F64(v) => rasterize_frames(&raster, v, per_frame, buf),
                FloatSlice::F32(v) => rasterize_frames(&raster, v, per_frame, buf),
            }
        });
        drop(view);
        return Ok(out.into_any());
    }
    let mut image = vec![0u8; frames * raster.pixels()];
    py.detach(|| match &values {
        FloatSlice::F64(v) => rasterize_frames(&raster, v, per_frame, &mut image),
        FloatSlice::F32(v) => rasterize_frames(&raster, v, per_frame, &mut image),
    });
    shaped(py, image, [frames, size, size])
}

/// Target grids `float32 (F, 294)` of centres `(F, 4)` = (x_right, y_right, x_left, y_left).
#[pyfunction]
#[pyo3(signature = (centers, r#box=None))]
fn encode_labels<'py>(
    py: Python<'py>,
    centers: Floats<'py>,
    r#box: BoxArg,
) -> PyResult<Bound<'py, PyAny>> {
    let (frames, values) = fours("centers", &centers)?;
    let grid = grid_of(r#box)?;
    let out = py.detach(|| {
        let mut out = vec![0f32; frames * GRID_VALUES];
        for (f, row) in out.chunks_exact_mut(GRID_VALUES).enumerate() {
            grid.encode_into(&centres_of(&values, f), row)
                .map_err(|e| (f, e))?;
        }
        Ok(out)
    });
    let out = out.map_err(|(f, e)| label_error(f, e))?;
    shaped(py, out, [frames, GRID_VALUES])
}

/// Decodes grids `(F, 294)` or `(F, 7, 7, 6)` to (centres float64 (F, 4), confidences float32 (F, 2)).
#[pyfunction]
#[pyo3(signature = (grid, r#box=None))]
fn decode_labels<'py>(
    py: Python<'py>,
    grid: Floats<'py>,
    r#box: BoxArg,
) -> PyResult<Bound<'py, PyTuple>> {
    let shape = grid.shape();
    let frames = frames_with_trailing("grid", &shape, &[GRID_VALUES]).or_else(|_| {
        frames_with_trailing("grid", &shape, &[GRID_CELLS, GRID_CELLS, VALUES_PER_CELL])
    })?;
    let label_grid = grid_of(r#box)?;
    let values = grid.values();
    let (centres, confidence) = py.detach(|| {
        let mut centres = Vec::with_capacity(frames * 4);
        let mut confidence = Vec::with_capacity(frames * 2);
        let mut row = vec![0f32; GRID_VALUES];
        for f in 0..frames {
            for (dst, &src) in row
                .iter_mut()
                .zip(&values[f * GRID_VALUES..(f + 1) * GRID_VALUES])
            {
                *dst = src as f32;
            }
            let d = label_grid.decode(&row);
            centres.extend(d.centres.to_array());
            confidence.extend(d.confidence);
        }
        (centres, confidence)
    });
    let centres = shaped(py, centres, [frames, 4])?;
    PyTuple::new(py, [centres, shaped(py, confidence, [frames, 2])?])
}

/// Each row of an array `name` of shape `(F, 4)` mapped by `f` in the label grid of `bbox`.
fn grid_map<'py>(
    py: Python<'py>,
    name: &str,
    array: &Floats<'py>,
    bbox: BoxArg,
    f: impl Fn(&LabelGrid, [f64; 4]) -> [f64; 4],
) -> PyResult<Bound<'py, PyAny>> {
    let (frames, values) = fours(name, array)?;
    let grid = grid_of(bbox)?;
    let out = (0..frames)
        .flat_map(|i| f(&grid, four_of(&values, i)))
        .collect();
    shaped(py, out, [frames, 4])
}

/// Centres `(F, 4)` in fractional cell units (row_right, col_right, row_left, col_left).
#[pyfunction]
#[pyo3(signature = (centers, r#box=None))]
fn centers_to_cells<'py>(
    py: Python<'py>,
    centers: Floats<'py>,
    r#box: BoxArg,
) -> PyResult<Bound<'py, PyAny>> {
    grid_map(py, "centers", &centers, r#box, |grid, c| {
        grid.to_cells(&LegCentres::from_array(c))
    })
}

/// Inverse of `centers_to_cells`: metres `(F, 4)` from cell units `(F, 4)`.
#[pyfunction]
#[pyo3(signature = (cells, r#box=None))]
fn cells_to_centers<'py>(
    py: Python<'py>,
    cells: Floats<'py>,
    r#box: BoxArg,
) -> PyResult<Bound<'py, PyAny>> {
    grid_map(py, "cells", &cells, r#box, |grid, c| {
        grid.from_cells(c).to_array()
    })
}

fn check_centres_frames(frames: usize, centers: &Floats<'_>) -> PyResult<()> {
    let n = frames_with_trailing("centers", &centers.shape(), &[4])?;
    if n != frames {
        return Err(PyValueError::new_err(format!(
            "centers has {n} frames, points has {frames}"
        )));
    }
    Ok(())
}

/// The mirror image (x → −x) of points, centres (legs swap) and gait codes (LDS↔RDS, LS/RW↔RS/LW).
#[pyfunction]
#[pyo3(signature = (points, centers, gait=None))]
fn mirror<'py>(
    py: Python<'py>,
    points: Floats<'py>,
    centers: Floats<'py>,
    gait: Option<PyReadonlyArray1<'py, u8>>,
) -> PyResult<Bound<'py, PyTuple>> {
    let shape = points.shape();
    let (frames, _) = point_frames("points", &shape)?;
    check_centres_frames(frames, &centers)?;
    let mut pts = xy_pairs(&points);
    geom::mirror_points(&mut pts);
    let cv = centers.values();
    let cen: Vec<f64> = (0..frames)
        .flat_map(|f| mirror_centres(&centres_of(&cv, f)).to_array())
        .collect();
    let pts_out = float_array(py, pts.into_iter().flatten().collect(), &shape, &points)?;
    let cen_out = float_array(py, cen, &[frames, 4], &centers)?;
    let gait_out = match gait {
        None => py.None().into_bound(py),
        Some(g) => {
            let codes: Vec<u8> = g
                .as_array()
                .iter()
                .map(|&c| GaitState::mirror_code(c))
                .collect();
            if codes.len() != frames {
                return Err(PyValueError::new_err(format!(
                    "gait has {} frames, points has {frames}",
                    codes.len()
                )));
            }
            PyArray1::from_vec(py, codes).into_any()
        }
    };
    PyTuple::new(py, [pts_out, cen_out, gait_out])
}

/// Shifts points `(F, P, 2)` and centres `(F, 4)` by whole pixels per frame (`rows`, `cols` of length F).
#[pyfunction]
#[pyo3(
    signature = (points, centers, rows, cols, r#box=None, size=RASTER_SIZE),
    text_signature = "(points, centers, rows, cols, box=None, size=112)"
)]
#[allow(clippy::too_many_arguments)]
fn shift<'py>(
    py: Python<'py>,
    points: Floats<'py>,
    centers: Floats<'py>,
    rows: Vec<i32>,
    cols: Vec<i32>,
    r#box: BoxArg,
    size: usize,
) -> PyResult<Bound<'py, PyTuple>> {
    let shape = points.shape();
    let (frames, per_frame) = point_frames("points", &shape)?;
    check_centres_frames(frames, &centers)?;
    let (rows, cols) = (shifts("rows", rows, frames)?, shifts("cols", cols, frames)?);
    let raster = raster(r#box, size)?;
    let mut pts = xy_pairs(&points);
    let cv = centers.values();
    let mut cen = Vec::with_capacity(frames * 4);
    for f in 0..frames {
        let s = shift_at(&rows, &cols, f);
        s.apply_points(&raster, &mut pts[f * per_frame..(f + 1) * per_frame]);
        cen.extend(s.apply_centres(&raster, &centres_of(&cv, f)).to_array());
    }
    let pts_out = float_array(py, pts.into_iter().flatten().collect(), &shape, &points)?;
    let cen_out = float_array(py, cen, &[frames, 4], &centers)?;
    PyTuple::new(py, [pts_out, cen_out])
}

/// Whether each frame's shift keeps both centres at least `margin` m inside the box: bool (F,).
#[pyfunction]
#[pyo3(
    signature = (centers, rows, cols, r#box=None, size=RASTER_SIZE, margin=0.05),
    text_signature = "(centers, rows, cols, box=None, size=112, margin=0.05)"
)]
fn shift_keeps_inside<'py>(
    py: Python<'py>,
    centers: Floats<'py>,
    rows: Vec<i32>,
    cols: Vec<i32>,
    r#box: BoxArg,
    size: usize,
    margin: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let (frames, cv) = fours("centers", &centers)?;
    let (rows, cols) = (shifts("rows", rows, frames)?, shifts("cols", cols, frames)?);
    let raster = raster(r#box, size)?;
    let ok: Vec<bool> = (0..frames)
        .map(|f| shift_at(&rows, &cols, f).keeps_inside(&raster, &centres_of(&cv, f), margin))
        .collect();
    Ok(PyArray1::from_vec(py, ok).into_any())
}

/// Adds the functions and constants to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let b = geom::BoundingBox::default();
    m.add("DEFAULT_BOX", (b.x_min, b.x_max, b.y_min, b.y_max))?;
    m.add("RASTER_SIZE", RASTER_SIZE)?;
    // a recording without period.txt: its frames are taken to be this far apart (ms)
    m.add("ASSUMED_PERIOD_MS", analysis::period::LTGAD_DEFAULT_MS)?;
    m.add("GRID_CELLS", GRID_CELLS)?;
    m.add("LEGS", geom::LEGS)?;
    m.add("VALUES_PER_LEG", geom::VALUES_PER_LEG)?;
    m.add("VALUES_PER_CELL", VALUES_PER_CELL)?;
    m.add("GRID_VALUES", GRID_VALUES)?;
    m.add(
        "MIRRORED_LEG_SLOTS",
        PyTuple::new(m.py(), MIRRORED_LEG_SLOTS)?,
    )?;
    let names: Vec<&str> = GaitState::ALL.iter().map(|s| s.name()).collect();
    m.add("GAIT_STATES", PyTuple::new(m.py(), names)?)?;
    let shifts: Vec<(i32, i32)> = THESIS_SHIFTS.iter().map(|s| (s.rows, s.cols)).collect();
    m.add("THESIS_SHIFTS", shifts)?;
    m.add_function(wrap_pyfunction!(rasterize, m)?)?;
    m.add_function(wrap_pyfunction!(encode_labels, m)?)?;
    m.add_function(wrap_pyfunction!(decode_labels, m)?)?;
    m.add_function(wrap_pyfunction!(centers_to_cells, m)?)?;
    m.add_function(wrap_pyfunction!(cells_to_centers, m)?)?;
    m.add_function(wrap_pyfunction!(mirror, m)?)?;
    m.add_function(wrap_pyfunction!(shift, m)?)?;
    m.add_function(wrap_pyfunction!(shift_keeps_inside, m)?)?;
    Ok(())
}
