//! `ltgad.Tracker`: the runtime's inference pipeline (the same Rust code as `ltgad run`), frame
//! by frame or over a whole recording in batch mode, with its recurrent state readable and
//! settable. The GIL is released while the models run.

use crate::arrays::{yaw_radians, Floats};
use crate::errors::{unknown_sensor, Raise};
use crate::locate;
use crate::recording::Recording;
use infer::{
    Frame, Models, Pipeline, PipelineConfig, RecurrentState, RuntimeOptions, ScanInput, State,
};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;

/// Frame period assumed when `push` is given no time: the LTGAD database's 25 ms (40 Hz).
const DEFAULT_PERIOD_MS: u64 = analysis::period::LTGAD_DEFAULT_MS as u64;

/// The inference pipeline over the models of a directory.
#[pyclass(module = "ltgad", name = "Tracker")]
pub struct Tracker {
    pipeline: Pipeline,
    dir: PathBuf,
    options: RuntimeOptions,
    next_ms: u64,
}

fn leg_dict<'py>(py: Python<'py>, leg: &geom::Leg) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("x", leg.x)?;
    d.set_item("y", leg.y)?;
    d.set_item("vx", leg.vx)?;
    d.set_item("vy", leg.vy)?;
    d.set_item("confidence", leg.confidence)?;
    d.set_item("occluded", leg.occluded)?;
    Ok(d)
}

/// A frame as the dict of `ltgad run --format jsonl`, plus `decoded` (the tracker's centres).
fn frame_dict<'py>(py: Python<'py>, frame: &Frame) -> PyResult<Bound<'py, PyDict>> {
    let f = &frame.prediction;
    let legs = PyDict::new(py);
    legs.set_item("right", leg_dict(py, &f.legs.right)?)?;
    legs.set_item("left", leg_dict(py, &f.legs.left)?)?;
    let gait = PyDict::new(py);
    gait.set_item("phase", f.gait.phase.name())?;
    gait.set_item("code", f.gait.phase.code())?;
    gait.set_item("probabilities", f.gait.probabilities.to_vec())?;
    let d = PyDict::new(py);
    d.set_item("timestamp_ms", f.timestamp_ms)?;
    d.set_item("host_time_ns", f.host_time_ns)?;
    d.set_item("segment", f.segment)?;
    d.set_item("legs", legs)?;
    d.set_item("gait", gait)?;
    d.set_item("latency_us", f.latency_us)?;
    d.set_item("decoded", frame.decoded.to_vec())?;
    d.set_item("points_in_box", frame.points_in_box)?;
    Ok(d)
}

fn state_list<'py>(py: Python<'py>, s: &RecurrentState) -> PyResult<Bound<'py, PyList>> {
    let arrays: Vec<Bound<'py, PyArray1<f32>>> = s
        .tensors
        .iter()
        .map(|t| PyArray1::from_slice(py, t))
        .collect();
    PyList::new(py, arrays)
}

fn state_from(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<RecurrentState> {
    let list = obj.get_item(key)?;
    let tensors: Vec<Vec<f32>> = list.extract()?;
    Ok(RecurrentState { tensors })
}

impl Tracker {
    /// The frames the pipeline's last call made final, each the frame's dict plus the raw `grid`
    /// (294) of its scan and the `gait_logits` (4) its phase comes from.
    fn ready<'py>(&self, py: Python<'py>, frames: &[Frame]) -> PyResult<Bound<'py, PyList>> {
        let dicts = frames
            .iter()
            .zip(self.pipeline.ready_grids())
            .map(|(frame, grid)| {
                let d = frame_dict(py, frame)?;
                d.set_item("grid", PyArray1::from_slice(py, grid))?;
                d.set_item("gait_logits", PyArray1::from_slice(py, &frame.gait_logits))?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, dicts)
    }
}

#[pymethods]
impl Tracker {
    /// Loads the models of `models` (default: `$LTGAD_MODELS`, else the models shipped inside the
    /// package) on ONNX Runtime (`ort_lib`, else `$ORT_DYLIB_PATH`, else this interpreter's
    /// `onnxruntime` package, else the runtime's own search). The laser is mounted
    /// `upside_down` or not and turned by `yaw_deg` degrees (counter-clockwise seen from above,
    /// in [-180, 180]; the CLI's `--yaw-deg`). The legs' positions are averaged over
    /// ±`smoothing_ms` (0-1000 ms; 0: each frame's own), as in `ltgad run`.
    #[new]
    #[pyo3(
        signature = (models=None, ort_lib=None, upside_down=false, yaw_deg=0.0, smoothing_ms=infer::DEFAULT_SMOOTHING_MS),
        text_signature = "(models=None, ort_lib=None, upside_down=False, yaw_deg=0.0, smoothing_ms=100.0)"
    )]
    fn new(
        py: Python<'_>,
        models: Option<PathBuf>,
        ort_lib: Option<PathBuf>,
        upside_down: bool,
        yaw_deg: f64,
        smoothing_ms: f64,
    ) -> PyResult<Tracker> {
        let yaw = yaw_radians(yaw_deg)?;
        let library = ort_lib.or_else(|| {
            std::env::var_os("ORT_DYLIB_PATH")
                .is_none()
                .then(|| locate::python_onnxruntime(py))
                .flatten()
        });
        let options = RuntimeOptions { library };
        let dir = locate::models_dir(py, models)?;
        let loaded = py
            .detach(|| Models::load(&dir, &options))
            .map_err(Raise::raise)?;
        let config = PipelineConfig {
            mounting: geom::Mounting {
                upside_down,
                yaw,
                offset: [0.0, 0.0],
            },
            smoothing_ms,
            ..PipelineConfig::default()
        };
        Ok(Tracker {
            pipeline: Pipeline::new(loaded, config).map_err(Raise::raise)?,
            dir,
            options,
            next_ms: 0,
        })
    }

    /// Runs one frame of walker-frame points, float32 or float64 (N, 2) metres (NaN and (0, 0)
    /// rows are no points, so a frame of `Recording.points` goes in as it is) taken at `time_ms`
    /// (default: 25 ms after the previous frame). Returns the frames that became final, oldest
    /// first: none while a frame waits for the scans after it (the smoothing window, a delayed
    /// gait graph), more than one when a segment ended (a time earlier than the last). Each is
    /// the JSON object of `ltgad run --format jsonl` plus `decoded`, `points_in_box`, the raw
    /// `grid` of its scan and the `gait_logits` of its phase.
    #[pyo3(signature = (points, time_ms=None))]
    fn push<'py>(
        &mut self,
        py: Python<'py>,
        points: Floats<'py>,
        time_ms: Option<u64>,
    ) -> PyResult<Bound<'py, PyList>> {
        let shape = points.shape();
        if shape.len() != 2 || shape[1] != 2 {
            return Err(PyValueError::new_err(format!(
                "points: expected shape (N, 2), got {shape:?}"
            )));
        }
        let pts: Vec<[f64; 2]> = points
            .values()
            .chunks_exact(2)
            .map(|r| [r[0], r[1]])
            .collect();
        let t = time_ms.unwrap_or(self.next_ms);
        self.next_ms = t + DEFAULT_PERIOD_MS;
        let pipeline = &mut self.pipeline;
        let frames = py
            .detach(|| pipeline.push_points(&pts, t, 0).map(<[Frame]>::to_vec))
            .map_err(Raise::raise)?;
        self.ready(py, &frames)
    }

    /// Runs one raw scan of `sensor`: `ranges_mm` (one value per cluster of steps from
    /// `first_step`, default the model's AMIN; values outside [DMIN, DMAX], NaN, infinite or
    /// negative are no returns) at sensor time `time_ms`. Returns the frames that became final,
    /// as `push`.
    #[pyo3(signature = (ranges_mm, time_ms=None, sensor="UBG-04LX-F01", first_step=None, cluster=1))]
    fn push_scan<'py>(
        &mut self,
        py: Python<'py>,
        ranges_mm: Vec<f64>,
        time_ms: Option<u64>,
        sensor: &str,
        first_step: Option<u32>,
        cluster: u32,
    ) -> PyResult<Bound<'py, PyList>> {
        let model = hokuyo::Model::parse(sensor).map_err(unknown_sensor)?;
        let params = model.parameters();
        let geometry = geom::ScanGeometry::from(&params);
        let ranges: Vec<u32> = ranges_mm
            .iter()
            .map(|&r| {
                if r.is_finite() && r >= 0.0 && r <= f64::from(u32::MAX) {
                    r as u32
                } else {
                    0
                }
            })
            .collect();
        let first = first_step.unwrap_or(params.amin);
        let cluster = cluster.max(1);
        let last = first + (ranges.len() as u32).saturating_sub(1) * cluster + cluster - 1;
        let t = time_ms.unwrap_or(self.next_ms);
        self.next_ms = t + DEFAULT_PERIOD_MS;
        let scan = ScanInput {
            ranges_mm: &ranges,
            first_step: first,
            last_step: last.min(params.amax.max(first)),
            cluster,
            sensor_time_ms: t,
            host_time_ns: 0,
        };
        let pipeline = &mut self.pipeline;
        let frames = py
            .detach(|| pipeline.push_scan(&geometry, &scan).map(<[Frame]>::to_vec))
            .map_err(Raise::raise)?;
        self.ready(py, &frames)
    }

    /// Ends the segment: returns its frames not yet returned (as `push`), then starts a new one
    /// (zero recurrent state, filters restarted, `segment` + 1 if the segment had a frame). Call
    /// it at the end of a walk.
    fn reset<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let frames = self.pipeline.reset().map_err(Raise::raise)?.to_vec();
        self.ready(py, &frames)
    }

    /// How long a frame waits for the scans after it at most, ms (the smoothing window's
    /// half-width or the gait graph's delay, plus up to one scan).
    #[getter]
    fn lag_ms(&self) -> f64 {
        self.pipeline.lag_ms()
    }

    /// The segment the next frame belongs to.
    #[getter]
    fn segment(&self) -> u64 {
        self.pipeline.segment()
    }

    /// The recurrent state: `{"tracker": [h, c], "gait": [h, c]}` as float32 arrays (copies).
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.pipeline.state();
        let d = PyDict::new(py);
        d.set_item("tracker", state_list(py, &s.tracker)?)?;
        d.set_item("gait", state_list(py, &s.gait)?)?;
        Ok(d)
    }

    /// Replaces the recurrent state with one of the form `state` returns.
    #[setter]
    fn set_state(&mut self, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let state = State {
            tracker: state_from(value, "tracker")?,
            gait: state_from(value, "gait")?,
        };
        self.pipeline.set_state(state).map_err(Raise::raise)
    }

    /// The model spec (`model-spec.json`) as a dict.
    #[getter]
    fn spec<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.pipeline.models().spec.document.to_string();
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Tracks a whole recording in batch mode, every tracking segment from zero state on
    /// `threads` threads (frames the recording's period apart: its period.txt, else 25 ms). Returns arrays over all frames: `decoded` (F, 4),
    /// `centers` (F, 4) and `velocities` (F, 4) filtered (NaN outside segments), `confidence`
    /// (F, 2), `occluded` (F, 2) bool, `gait_code` (F,) uint8 (0 outside segments),
    /// `probabilities` (F, 4), `gait_logits` (F, 4), `segment` (F,) int64 (-1 outside segments).
    #[pyo3(signature = (recording, threads=2))]
    fn track<'py>(
        &self,
        py: Python<'py>,
        recording: &Recording,
        threads: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let rec = &recording.inner;
        let raster = self.pipeline.models().raster;
        let config = *self.pipeline.config();
        let (dir, options) = (&self.dir, &self.options);
        let per_segment = py
            .detach(|| {
                let tracking = analysis::track::Tracking {
                    models: dir,
                    runtime: options,
                    threads,
                    raster,
                    pipeline: config,
                };
                let period = analysis::FramePeriod::of_recording(rec);
                analysis::track::track_recordings(&[(rec, period)], &tracking)
            })
            .map_err(Raise::raise)?
            .pop()
            .unwrap_or_default();
        let n = rec.frames();
        let mut decoded = vec![f32::NAN; n * 4];
        let mut centers = vec![f64::NAN; n * 4];
        let mut velocities = vec![f64::NAN; n * 4];
        let mut confidence = vec![f32::NAN; n * 2];
        let mut occluded = vec![false; n * 2];
        let mut code = vec![0u8; n];
        let mut probabilities = vec![f32::NAN; n * 4];
        let mut logits = vec![f32::NAN; n * 4];
        let mut segment = vec![-1i64; n];
        for tracked in &per_segment {
            let (frames, seg_logits) = (&tracked.frames, &tracked.track.gait_logits);
            for (k, f) in frames.iter().enumerate() {
                let i = tracked.range.start + k;
                decoded[4 * i..4 * i + 4].copy_from_slice(&f.decoded);
                let p = &f.prediction;
                let legs = [p.legs.right, p.legs.left];
                for (j, l) in legs.iter().enumerate() {
                    centers[4 * i + 2 * j] = l.x;
                    centers[4 * i + 2 * j + 1] = l.y;
                    velocities[4 * i + 2 * j] = l.vx;
                    velocities[4 * i + 2 * j + 1] = l.vy;
                    confidence[2 * i + j] = l.confidence;
                    occluded[2 * i + j] = l.occluded;
                }
                code[i] = p.gait.phase.code();
                probabilities[4 * i..4 * i + 4].copy_from_slice(&p.gait.probabilities);
                logits[4 * i..4 * i + 4].copy_from_slice(&seg_logits[k]);
                segment[i] = p.segment as i64;
            }
        }
        let d = PyDict::new(py);
        d.set_item("decoded", PyArray1::from_vec(py, decoded).reshape([n, 4])?)?;
        d.set_item("centers", PyArray1::from_vec(py, centers).reshape([n, 4])?)?;
        d.set_item(
            "velocities",
            PyArray1::from_vec(py, velocities).reshape([n, 4])?,
        )?;
        d.set_item(
            "confidence",
            PyArray1::from_vec(py, confidence).reshape([n, 2])?,
        )?;
        d.set_item(
            "occluded",
            PyArray1::from_vec(py, occluded).reshape([n, 2])?,
        )?;
        d.set_item("gait_code", PyArray1::from_vec(py, code))?;
        d.set_item(
            "probabilities",
            PyArray1::from_vec(py, probabilities).reshape([n, 4])?,
        )?;
        d.set_item(
            "gait_logits",
            PyArray1::from_vec(py, logits).reshape([n, 4])?,
        )?;
        d.set_item("segment", PyArray1::from_vec(py, segment))?;
        Ok(d)
    }

    /// Gait logits (F, 4) float32 of a sequence of centres (F, 4) `x_r, y_r, x_l, y_l` (m,
    /// float32 or float64; the graph runs in float32) from zero state, on this tracker's gait
    /// graph. `period_ms` is the time between two of the centres' frames (1-10000 ms; None: the
    /// graph's own period, `spec["gait"]["frame_period_ms"]`, one graph step per frame); at any
    /// other period the graph runs at its own period on centres interpolated between the frames,
    /// as `track` and `push` do.
    #[pyo3(signature = (centers, period_ms=None))]
    fn gait_logits<'py>(
        &mut self,
        py: Python<'py>,
        centers: Floats<'py>,
        period_ms: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let period_ms = match period_ms {
            None => self.pipeline.models().spec.gait_period_ms,
            Some(ms) => {
                analysis::FramePeriod::given(ms, "period_ms")
                    .map_err(|e| PyValueError::new_err(e.to_string()))?
                    .ms
            }
        };
        let c = centers.centre_rows("centers")?;
        let models = self.pipeline.models_mut();
        let logits = py
            .detach(|| models.gait_logits(&c, period_ms))
            .map_err(Raise::raise)?;
        let n = logits.len();
        let flat: Vec<f32> = logits.into_iter().flatten().collect();
        Ok(PyArray1::from_vec(py, flat).reshape([n, 4])?.into_any())
    }
}

/// Adds the class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Tracker>()
}
