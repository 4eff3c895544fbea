//! `Recording`: an LTGAD recording as numpy arrays, and reading/writing recording folders.

use crate::arrays::{frames_with_trailing, point_frames, Floats};
use crate::errors::{InvalidRecording, Raise};
use dataset::{Recording as Inner, Segment};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

/// An LTGAD recording: per-frame laser points, leg centres, gait codes and segments.
#[pyclass(module = "ltgad", name = "Recording", frozen)]
pub struct Recording {
    /// The recording.
    pub inner: Inner,
    /// Per frame, laser points on the right/left leg (simulated recordings only; 0 = hidden).
    pub leg_hits: Option<Vec<[u16; 2]>>,
}

fn segments_from(list: Option<Vec<(usize, usize)>>) -> Vec<Segment> {
    list.unwrap_or_default()
        .into_iter()
        .map(|(start, end)| Segment { start, end })
        .collect()
}

fn segments_to(list: &[Segment]) -> Vec<(usize, usize)> {
    list.iter().map(|s| (s.start, s.end)).collect()
}

#[pymethods]
impl Recording {
    /// A recording from arrays: points (F, P, 2) (NaN or (0, 0) rows are no point), centers (F, 4),
    /// optional gait codes uint8 (F,), inclusive (start, end) segments, and the time between two
    /// frames in ms (`period_ms`, 1-10000; None: not stated, readers assume 25 ms).
    #[new]
    #[pyo3(
        signature = (points, centers, gait=None, segments=None, gait_segments=None, name=String::new(), period_ms=None),
        text_signature = "(points, centers, gait=None, segments=None, gait_segments=None, name='', period_ms=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        points: Floats<'_>,
        centers: Floats<'_>,
        gait: Option<PyReadonlyArray1<'_, u8>>,
        segments: Option<Vec<(usize, usize)>>,
        gait_segments: Option<Vec<(usize, usize)>>,
        name: String,
        period_ms: Option<f64>,
    ) -> PyResult<Self> {
        let (frames, per_frame) = point_frames("points", &points.shape())?;
        let n = frames_with_trailing("centers", &centers.shape(), &[4])?;
        if n != frames {
            return Err(PyValueError::new_err(format!(
                "centers has {n} frames, points has {frames}"
            )));
        }
        let pv = points.values();
        let cv = centers.values();
        let invalid = |e| InvalidRecording(&name, e).raise();
        let mut inner = Inner::new(name.clone());
        for f in 0..frames {
            let pts = pv[f * per_frame * 2..(f + 1) * per_frame * 2]
                .chunks_exact(2)
                .map(|p| [p[0] as f32, p[1] as f32]);
            let c = &cv[f * 4..f * 4 + 4];
            inner
                .push_frame(pts, [c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32])
                .map_err(invalid)?;
        }
        let mut parts = inner.into_parts();
        parts.gait = gait.map(|g| g.as_array().to_vec());
        parts.segments = segments_from(segments);
        parts.gait_segments = segments_from(gait_segments);
        parts.period_ms = period_ms;
        Ok(Recording {
            inner: Inner::from_parts(parts).map_err(invalid)?,
            leg_hits: None,
        })
    }

    /// Folder name or label.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Time between two frames in ms as the recording states it (its period.txt), or None
    /// (readers then assume the LTGAD database's 25 ms).
    #[getter]
    fn period_ms(&self) -> Option<f64> {
        self.inner.period_ms()
    }

    /// Points float32 (F, P, 2), P the largest point count of any frame, padded with NaN.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let frames = self.inner.frames();
        let per_frame = (0..frames)
            .map(|f| self.inner.frame_points(f).len())
            .max()
            .unwrap_or(0);
        let mut out = vec![f32::NAN; frames * per_frame * 2];
        for f in 0..frames {
            for (i, p) in self.inner.frame_points(f).iter().enumerate() {
                let at = (f * per_frame + i) * 2;
                out[at] = p[0];
                out[at + 1] = p[1];
            }
        }
        Ok(PyArray1::from_vec(py, out)
            .reshape([frames, per_frame, 2])?
            .into_any())
    }

    /// Points per frame, int64 (F,).
    #[getter]
    fn point_counts<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let n: Vec<i64> = self
            .inner
            .frame_starts()
            .windows(2)
            .map(|w| (w[1] - w[0]) as i64)
            .collect();
        PyArray1::from_vec(py, n).into_any()
    }

    /// Leg centres float32 (F, 4) = (x_right, y_right, x_left, y_left); zeros where unlabelled.
    #[getter]
    fn centers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f32> = self.inner.centers().iter().flatten().copied().collect();
        Ok(PyArray1::from_vec(py, flat)
            .reshape([self.inner.centers().len(), 4])?
            .into_any())
    }

    /// Gait codes uint8 (F,) (0 unlabelled, 1 LDS, 2 LS/RW, 3 RDS, 4 RS/LW), or None.
    #[getter]
    fn gait<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.inner
            .gait()
            .map(|g| PyArray1::from_vec(py, g.to_vec()).into_any())
    }

    /// Tracking segments (valid.txt) as inclusive (start, end) pairs.
    #[getter]
    fn segments(&self) -> Vec<(usize, usize)> {
        segments_to(self.inner.segments())
    }

    /// Segments with usable gait labels (gait_valid.txt) as inclusive (start, end) pairs.
    #[getter]
    fn gait_segments(&self) -> Vec<(usize, usize)> {
        segments_to(self.inner.gait_segments())
    }

    /// Per frame the laser points on the (right, left) leg, uint16 (F, 2), 0 where a leg is hidden;
    /// simulated recordings only, else None.
    #[getter]
    fn leg_hits<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let Some(h) = &self.leg_hits else {
            return Ok(None);
        };
        let flat: Vec<u16> = h.iter().flatten().copied().collect();
        Ok(Some(
            PyArray1::from_vec(py, flat)
                .reshape([h.len(), 2])?
                .into_any(),
        ))
    }

    fn __len__(&self) -> usize {
        self.inner.frames()
    }

    fn __repr__(&self) -> String {
        format!(
            "Recording(name={:?}, frames={}, points={}, segments={}, gait={})",
            self.inner.name(),
            self.inner.frames(),
            self.inner.points().len(),
            self.inner.segments().len(),
            self.inner.gait().is_some()
        )
    }
}

/// Reads an LTGAD recording folder.
#[pyfunction]
fn read_recording(py: Python<'_>, path: PathBuf) -> PyResult<Recording> {
    let inner = py
        .detach(|| dataset::read_recording(&path))
        .map_err(Raise::raise)?;
    Ok(Recording {
        inner,
        leg_hits: None,
    })
}

/// Writes a recording as an LTGAD folder (created if missing).
#[pyfunction]
fn write_recording(py: Python<'_>, path: PathBuf, recording: &Recording) -> PyResult<()> {
    py.detach(|| dataset::write_recording(&path, &recording.inner))
        .map_err(Raise::raise)
}

/// Adds the class and functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Recording>()?;
    m.add_function(wrap_pyfunction!(read_recording, m)?)?;
    m.add_function(wrap_pyfunction!(write_recording, m)?)?;
    Ok(())
}
