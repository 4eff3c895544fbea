//! One ONNX graph with a per-frame input, a per-frame output and recurrent state tensors.
//!
//! Two ways to run it:
//! - [`Graph::step`]: one frame, into input and output tensors allocated once when the graph is
//!   loaded, through ONNX Runtime's C `Run` with preallocated outputs: nothing is allocated on the
//!   Rust side per frame.
//! - [`Graph::run_frames`]: many frames in one call (the CNN batched over them, the LSTM in
//!   order inside the graph), for offline work.
//!
//! Both take and update a caller-owned [`RecurrentState`].

use crate::spec::{fmt_shape, GraphSpec};
use crate::state::RecurrentState;
use crate::Error;
use ort::session::Session;
use ort::sys::{OrtStatus, OrtValue};
use ort::value::{Tensor, TensorRef, ValueType};
use ort::AsPointer;
use std::ffi::{c_char, CStr, CString};
use std::path::Path;

/// A loaded graph and its preallocated per-frame buffers.
pub struct Graph {
    /// `tracker` or `gait`, for messages.
    key: &'static str,
    spec: GraphSpec,
    session: Session,
    /// Values per frame of the input and of the output.
    frame_in: usize,
    frame_out: usize,
    step: Step,
}

/// The single-frame tensors and the C arrays naming them. Raw pointers point into the tensors
/// and name strings owned by the same struct, which never move their heap data.
struct Step {
    input: Tensor<f32>,
    states_in: Vec<Tensor<f32>>,
    output: Tensor<f32>,
    states_out: Vec<Tensor<f32>>,
    _names: Vec<CString>,
    in_names: Vec<*const c_char>,
    out_names: Vec<*const c_char>,
    in_values: Vec<*const OrtValue>,
    out_values: Vec<*mut OrtValue>,
}

// SAFETY: the raw pointers refer only to ONNX Runtime values and strings owned by the same `Step`;
// moving the struct to another thread moves their owners with it, and ONNX Runtime sessions may
// be used from any thread (one call at a time, which `&mut self` guarantees).
unsafe impl Send for Step {}
// SAFETY: the pointers are only read in `Graph::step`, which takes `&mut self`; nothing reachable
// through a shared reference touches them.
unsafe impl Sync for Step {}

impl std::fmt::Debug for Graph {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Graph")
            .field("key", &self.key)
            .field("file", &self.spec.file)
            .finish()
    }
}

impl Graph {
    /// Loads `dir/spec.file` into a session built by `builder` and checks its inputs and outputs
    /// against the spec.
    pub fn load(
        key: &'static str,
        dir: &Path,
        spec: &GraphSpec,
        session: Session,
    ) -> Result<Graph, Error> {
        check_io(key, dir, spec, &session)?;
        let frame_in = per_frame(&spec.input.shape);
        let frame_out = per_frame(&spec.output.shape);
        let step = Step::new(key, spec, &session, frame_in, frame_out)?;
        Ok(Graph {
            key,
            spec: spec.clone(),
            session,
            frame_in,
            frame_out,
            step,
        })
    }

    /// The graph's spec.
    pub fn spec(&self) -> &GraphSpec {
        &self.spec
    }

    /// Values per frame of the input.
    pub fn frame_in(&self) -> usize {
        self.frame_in
    }

    /// Values per frame of the output.
    pub fn frame_out(&self) -> usize {
        self.frame_out
    }

    /// A zero state for this graph.
    pub fn zero_state(&self) -> RecurrentState {
        RecurrentState::zeros(&self.spec.state)
    }

    /// The single-frame input buffer: fill it, then call [`Graph::step`].
    pub fn input_mut(&mut self) -> &mut [f32] {
        self.step.input.extract_tensor_mut().1
    }

    /// Runs one frame on the input buffer with `state`, which is replaced by the next state.
    /// Returns the frame's output.
    pub fn step(&mut self, state: &mut RecurrentState) -> Result<&[f32], Error> {
        self.check_state(state)?;
        for (t, s) in self.step.states_in.iter_mut().zip(&state.tensors) {
            t.extract_tensor_mut().1.copy_from_slice(s);
        }
        let api = ort::api();
        // SAFETY: names and values are valid for the session's inputs and outputs (checked at
        // load), the output tensors are preallocated with the exact shapes the graph produces
        // for one frame, and `&mut self` keeps anyone else from touching them during the call.
        let status = unsafe {
            (api.Run)(
                self.session.ptr().cast_mut(),
                std::ptr::null(),
                self.step.in_names.as_ptr(),
                self.step.in_values.as_ptr(),
                self.step.in_names.len(),
                self.step.out_names.as_ptr(),
                self.step.out_names.len(),
                self.step.out_values.as_mut_ptr(),
            )
        };
        if !status.0.is_null() {
            return Err(Error::ort(
                format!("running {} on one frame", self.spec.file),
                take_status(status.0),
            ));
        }
        for (t, s) in self.step.states_out.iter().zip(&mut state.tensors) {
            s.copy_from_slice(t.extract_tensor().1);
        }
        Ok(self.step.output.extract_tensor().1)
    }

    /// The output of the last [`Graph::step`] (zeros before the first).
    pub fn last_output(&self) -> &[f32] {
        self.step.output.extract_tensor().1
    }

    /// Runs `frames` frames (`input.len() == frames · frame_in`) in one call from `state`, which
    /// is replaced by the state after the last frame. Returns `frames · frame_out` values.
    pub fn run_frames(
        &mut self,
        input: &[f32],
        state: &mut RecurrentState,
    ) -> Result<Vec<f32>, Error> {
        self.check_state(state)?;
        if !input.len().is_multiple_of(self.frame_in) {
            return Err(Error::Input(format!(
                "{}: {} input values is not a whole number of frames of {}",
                self.key,
                input.len(),
                self.frame_in
            )));
        }
        let frames = input.len() / self.frame_in;
        if frames == 0 {
            return Ok(Vec::new());
        }
        let ctx = || format!("running {} on {frames} frames", self.spec.file);
        let mut shape: Vec<usize> = vec![frames];
        shape.extend(self.spec.input.shape.iter().skip(1).map(|d| d.unwrap_or(1)));
        let mut feeds = vec![(
            self.spec.input.name.clone(),
            ort::session::SessionInputValue::from(
                TensorRef::from_array_view((shape, input)).map_err(|e| Error::ort(ctx(), e))?,
            ),
        )];
        for (s, values) in self.spec.state.iter().zip(&state.tensors) {
            let t = TensorRef::from_array_view((s.shape.clone(), values.as_slice()))
                .map_err(|e| Error::ort(ctx(), e))?;
            feeds.push((s.input.clone(), t.into()));
        }
        let outputs = self.session.run(feeds).map_err(|e| Error::ort(ctx(), e))?;
        let (_, out) = outputs[self.spec.output.name.as_str()]
            .try_extract_tensor::<f32>()
            .map_err(|e| Error::ort(ctx(), e))?;
        let out = out.to_vec();
        for (s, values) in self.spec.state.iter().zip(&mut state.tensors) {
            let (_, v) = outputs[s.output.as_str()]
                .try_extract_tensor::<f32>()
                .map_err(|e| Error::ort(ctx(), e))?;
            values.copy_from_slice(v);
        }
        Ok(out)
    }

    fn check_state(&self, state: &RecurrentState) -> Result<(), Error> {
        let ok = state.tensors.len() == self.spec.state.len()
            && state
                .tensors
                .iter()
                .zip(&self.spec.state)
                .all(|(t, s)| t.len() == s.len());
        if ok {
            Ok(())
        } else {
            Err(Error::Input(format!(
                "{}: state of {} tensors does not match the graph's {} state tensors",
                self.key,
                state.tensors.len(),
                self.spec.state.len()
            )))
        }
    }
}

impl Step {
    fn new(
        key: &str,
        spec: &GraphSpec,
        session: &Session,
        frame_in: usize,
        frame_out: usize,
    ) -> Result<Step, Error> {
        let alloc = session.allocator();
        let ctx = || format!("allocating the one-frame tensors of {key}");
        let one = |shape: &[Option<usize>]| -> Vec<usize> {
            shape.iter().map(|d| d.unwrap_or(1)).collect()
        };
        let input =
            Tensor::<f32>::new(alloc, one(&spec.input.shape)).map_err(|e| Error::ort(ctx(), e))?;
        let output =
            Tensor::<f32>::new(alloc, one(&spec.output.shape)).map_err(|e| Error::ort(ctx(), e))?;
        debug_assert_eq!(input.shape().num_elements(), frame_in);
        debug_assert_eq!(output.shape().num_elements(), frame_out);
        let mut states_in = Vec::new();
        let mut states_out = Vec::new();
        for s in &spec.state {
            states_in.push(
                Tensor::<f32>::new(alloc, s.shape.clone()).map_err(|e| Error::ort(ctx(), e))?,
            );
            states_out.push(
                Tensor::<f32>::new(alloc, s.shape.clone()).map_err(|e| Error::ort(ctx(), e))?,
            );
        }
        let mut names = Vec::new();
        let mut push = |n: &str| -> Result<*const c_char, Error> {
            let c = CString::new(n)
                .map_err(|_| Error::Input(format!("{key}: tensor name {n:?} contains NUL")))?;
            let p = c.as_ptr();
            names.push(c);
            Ok(p)
        };
        let mut in_names = vec![push(&spec.input.name)?];
        let mut out_names = vec![push(&spec.output.name)?];
        for s in &spec.state {
            in_names.push(push(&s.input)?);
            out_names.push(push(&s.output)?);
        }
        let mut step = Step {
            input,
            states_in,
            output,
            states_out,
            _names: names,
            in_names,
            out_names,
            in_values: Vec::new(),
            out_values: Vec::new(),
        };
        step.in_values.push(step.input.ptr());
        step.in_values
            .extend(step.states_in.iter().map(|t| t.ptr()));
        step.out_values.push(step.output.ptr().cast_mut());
        step.out_values
            .extend(step.states_out.iter().map(|t| t.ptr().cast_mut()));
        step.input.extract_tensor_mut().1.fill(0.0);
        Ok(step)
    }
}

/// Values per frame of a `[frames, ...]` shape.
fn per_frame(shape: &[Option<usize>]) -> usize {
    shape.iter().skip(1).map(|d| d.unwrap_or(1)).product()
}

/// The message of a failed call's status, releasing it.
fn take_status(status: *mut OrtStatus) -> String {
    let api = ort::api();
    // SAFETY: `status` is a non-null status returned by ONNX Runtime and released exactly once.
    unsafe {
        let msg = CStr::from_ptr((api.GetErrorMessage)(status))
            .to_string_lossy()
            .into_owned();
        (api.ReleaseStatus)(status);
        msg
    }
}

/// The graph's inputs and outputs must be exactly the spec's: names, float32, compatible shapes.
fn check_io(key: &str, dir: &Path, spec: &GraphSpec, session: &Session) -> Result<(), Error> {
    let path = dir.join(&spec.file);
    let mismatch = |field: String, expected: String, found: String| Error::SpecMismatch {
        path: path.clone(),
        field,
        expected,
        found,
    };
    let mut want_in = vec![(&spec.input.name, spec.input.shape.clone())];
    let mut want_out = vec![(&spec.output.name, spec.output.shape.clone())];
    for s in &spec.state {
        want_in.push((&s.input, s.shape.iter().map(|&d| Some(d)).collect()));
        want_out.push((&s.output, s.shape.iter().map(|&d| Some(d)).collect()));
    }
    for (side, want, have) in [
        ("inputs", &want_in, session.inputs()),
        ("outputs", &want_out, session.outputs()),
    ] {
        let names: Vec<&str> = have.iter().map(|o| o.name()).collect();
        let mut wanted: Vec<&str> = want.iter().map(|(n, _)| n.as_str()).collect();
        let mut sorted = names.clone();
        sorted.sort_unstable();
        wanted.sort_unstable();
        if sorted != wanted {
            return Err(mismatch(
                format!("{key}.{side}"),
                format!("graph {side} {}", wanted.join(", ")),
                format!("{} in {}", names.join(", "), spec.file),
            ));
        }
        for (name, shape) in want {
            let outlet = have
                .iter()
                .find(|o| o.name() == name.as_str())
                .expect("checked above");
            let ValueType::Tensor {
                ty, shape: dims, ..
            } = outlet.dtype()
            else {
                return Err(mismatch(
                    format!("{key}.{name}"),
                    "a tensor".into(),
                    format!("{:?}", outlet.dtype()),
                ));
            };
            if *ty != ort::value::TensorElementType::Float32 {
                return Err(mismatch(
                    format!("{key}.{name}.dtype"),
                    "float32".into(),
                    format!("{ty:?} in {}", spec.file),
                ));
            }
            let ok = dims.len() == shape.len()
                && dims.iter().zip(shape).all(|(&g, s)| match s {
                    None => g != 0,
                    Some(n) => g < 0 || g as usize == *n,
                });
            if !ok {
                let found: Vec<Option<usize>> = dims
                    .iter()
                    .map(|&d| (d >= 0).then_some(d as usize))
                    .collect();
                return Err(mismatch(
                    format!("{key}.{name}.shape"),
                    fmt_shape(shape),
                    format!("{} in {}", fmt_shape(&found), spec.file),
                ));
            }
        }
    }
    Ok(())
}
