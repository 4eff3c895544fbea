//! `model-spec.json`: what the exported graphs expect, checked field by field against what this
//! runtime does before any graph is loaded. A mismatch is refused with the name of the field.

use crate::gait_clock::{DEFAULT_GAIT_PERIOD_MS, GAIT_PERIOD_RANGE_MS};
use crate::Error;
use geom::{GaitState, LabelGrid, Raster, GRID_VALUES, VALUES_PER_CELL};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The spec file's name inside a model directory.
pub const SPEC_FILE: &str = "model-spec.json";

/// One tensor of a graph: its name, shape (`None` for the dynamic `frames` axis) and dtype.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TensorSpec {
    /// Input or output name in the graph.
    pub name: String,
    /// Dimensions; `None` is a named dynamic dimension.
    pub shape: Vec<Option<usize>>,
    /// Element type (`float32` is the only one used).
    pub dtype: String,
}

/// A recurrent state tensor: fed as `input`, returned as `output`, zeros at a reset.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateSpec {
    /// Graph input carrying the state in.
    pub input: String,
    /// Graph output carrying the next state.
    pub output: String,
    /// Fixed shape.
    pub shape: Vec<usize>,
}

impl StateSpec {
    /// Number of values.
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// Whether the state has no values (never, for a valid spec).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One graph file of the spec.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GraphSpec {
    /// File name inside the model directory.
    pub file: String,
    /// Expected SHA-256 of the file, lower-case hex.
    pub sha256: String,
    /// The per-frame input.
    pub input: TensorSpec,
    /// The per-frame output.
    pub output: TensorSpec,
    /// The recurrent state tensors.
    pub state: Vec<StateSpec>,
}

/// A parsed and checked `model-spec.json`.
#[derive(Debug, Clone)]
pub struct ModelSpec {
    /// Where it was read from.
    pub path: PathBuf,
    /// The tracker (raster → grid).
    pub tracker: GraphSpec,
    /// The gait classifier (centres → logits).
    pub gait: GraphSpec,
    /// The frame period the gait graph was trained at (`gait.frame_period_ms`, ms;
    /// [`DEFAULT_GAIT_PERIOD_MS`] when the spec does not say): the runtime feeds it one step per
    /// period whatever the sensor's (see [`crate::gait_clock`]).
    pub gait_period_ms: f64,
    /// Graph steps by which the gait graph's output lags its input (`gait.delay_steps`; 0 when the
    /// spec does not say): the phase of step `t` is the graph's output at step `t + delay`.
    pub gait_delay_steps: usize,
    /// The whole document, for recording alongside the output.
    pub document: Value,
}

struct Reader<'a> {
    path: &'a Path,
}

impl Reader<'_> {
    fn missing(&self, field: &str, what: &str) -> Error {
        Error::SpecSyntax {
            path: self.path.to_path_buf(),
            message: format!("field `{field}`: missing or not {what}"),
        }
    }

    fn mismatch(&self, field: &str, expected: impl ToString, found: impl ToString) -> Error {
        Error::SpecMismatch {
            path: self.path.to_path_buf(),
            field: field.to_string(),
            expected: expected.to_string(),
            found: found.to_string(),
        }
    }

    fn get<'v>(&self, v: &'v Value, field: &str) -> Result<&'v Value, Error> {
        let mut cur = v;
        for key in field.split('.') {
            cur = cur.get(key).ok_or_else(|| self.missing(field, "present"))?;
        }
        Ok(cur)
    }

    fn str<'v>(&self, v: &'v Value, field: &str) -> Result<&'v str, Error> {
        self.get(v, field)?
            .as_str()
            .ok_or_else(|| self.missing(field, "a string"))
    }

    fn uint(&self, v: &Value, field: &str) -> Result<usize, Error> {
        self.get(v, field)?
            .as_u64()
            .map(|n| n as usize)
            .ok_or_else(|| self.missing(field, "a non-negative integer"))
    }

    fn shape(&self, v: &Value, field: &str) -> Result<Vec<Option<usize>>, Error> {
        let arr = self
            .get(v, field)?
            .as_array()
            .ok_or_else(|| self.missing(field, "an array"))?;
        arr.iter()
            .map(|d| match d {
                Value::String(_) => Ok(None),
                Value::Number(n) => n
                    .as_u64()
                    .map(|n| Some(n as usize))
                    .ok_or_else(|| self.missing(field, "dimensions (names or integers)")),
                _ => Err(self.missing(field, "dimensions (names or integers)")),
            })
            .collect()
    }

    fn tensor(&self, v: &Value, field: &str) -> Result<TensorSpec, Error> {
        Ok(TensorSpec {
            name: self.str(v, &format!("{field}.name"))?.to_string(),
            shape: self.shape(v, &format!("{field}.shape"))?,
            dtype: self.str(v, &format!("{field}.dtype"))?.to_string(),
        })
    }

    fn graph(&self, v: &Value, key: &str) -> Result<GraphSpec, Error> {
        let states = self
            .get(v, &format!("{key}.state"))?
            .as_array()
            .ok_or_else(|| self.missing(&format!("{key}.state"), "an array"))?;
        let mut state = Vec::new();
        for (i, s) in states.iter().enumerate() {
            let f = format!("{key}.state[{i}]");
            let shape = self
                .shape(s, "shape")
                .map_err(|_| self.missing(&format!("{f}.shape"), "fixed dimensions"))?;
            let shape: Option<Vec<usize>> = shape.into_iter().collect();
            let shape =
                shape.ok_or_else(|| self.missing(&format!("{f}.shape"), "fixed dimensions"))?;
            let dtype = s.get("dtype").and_then(Value::as_str).unwrap_or("");
            if dtype != "float32" {
                return Err(self.mismatch(&format!("{f}.dtype"), "float32", dtype));
            }
            if let Some(init) = s.get("initial").and_then(Value::as_str) {
                if init != "zeros" {
                    return Err(self.mismatch(&format!("{f}.initial"), "zeros", init));
                }
            }
            state.push(StateSpec {
                input: s
                    .get("input")
                    .and_then(Value::as_str)
                    .ok_or_else(|| self.missing(&format!("{f}.input"), "a string"))?
                    .to_string(),
                output: s
                    .get("output")
                    .and_then(Value::as_str)
                    .ok_or_else(|| self.missing(&format!("{f}.output"), "a string"))?
                    .to_string(),
                shape,
            });
        }
        Ok(GraphSpec {
            file: self.str(v, &format!("{key}.file"))?.to_string(),
            sha256: self.str(v, &format!("{key}.sha256"))?.to_ascii_lowercase(),
            input: self.tensor(v, &format!("{key}.input"))?,
            output: self.tensor(v, &format!("{key}.output"))?,
            state,
        })
    }

    /// A per-frame tensor must be `[frames, rest...]` float32.
    fn check_tensor(&self, t: &TensorSpec, field: &str, rest: &[usize]) -> Result<(), Error> {
        if t.dtype != "float32" {
            return Err(self.mismatch(&format!("{field}.dtype"), "float32", &t.dtype));
        }
        let want: Vec<Option<usize>> = std::iter::once(None)
            .chain(rest.iter().copied().map(Some))
            .collect();
        if t.shape != want {
            return Err(self.mismatch(
                &format!("{field}.shape"),
                fmt_shape(&want),
                fmt_shape(&t.shape),
            ));
        }
        Ok(())
    }
}

/// `[frames, 1, 112, 112]`-style text of a shape.
pub fn fmt_shape(shape: &[Option<usize>]) -> String {
    let dims: Vec<String> = shape
        .iter()
        .map(|d| d.map_or("frames".to_string(), |n| n.to_string()))
        .collect();
    format!("[{}]", dims.join(", "))
}

impl ModelSpec {
    /// Reads `dir/model-spec.json` and checks it against `raster` (the runtime's input geometry)
    /// and the project's label grid and gait codes, then checks each graph file's SHA-256.
    pub fn load(dir: &Path, raster: &Raster) -> Result<ModelSpec, Error> {
        let path = dir.join(SPEC_FILE);
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        let document: Value = serde_json::from_str(&text).map_err(|e| Error::SpecSyntax {
            path: path.clone(),
            message: format!(
                "not valid JSON: {e}{}",
                if text.contains("NaN") || text.contains("Infinity") {
                    " (NaN and Infinity are not JSON: re-export the models with the current \
                         training package, which writes null)"
                } else {
                    ""
                }
            ),
        })?;
        let r = Reader { path: &path };
        let format = r.str(&document, "format")?;
        if format != "ltgad-model-spec" {
            return Err(r.mismatch("format", "ltgad-model-spec", format));
        }
        let version = r.uint(&document, "version")?;
        if version != 1 {
            return Err(r.mismatch("version", 1, version));
        }
        check_raster(&r, &document, raster)?;
        check_grid(&r, &document)?;
        let states: Vec<&str> = r
            .get(&document, "gait_states")?
            .as_array()
            .ok_or_else(|| r.missing("gait_states", "an array"))?
            .iter()
            .map(|s| s.as_str().unwrap_or("?"))
            .collect();
        let want: Vec<&str> = GaitState::ALL.iter().map(|s| s.name()).collect();
        if states != want {
            return Err(r.mismatch("gait_states", want.join(", "), states.join(", ")));
        }
        let tracker = r.graph(&document, "tracker")?;
        r.check_tensor(
            &tracker.input,
            "tracker.input",
            &[1, raster.size, raster.size],
        )?;
        r.check_tensor(&tracker.output, "tracker.output", &[GRID_VALUES])?;
        let gait = r.graph(&document, "gait")?;
        r.check_tensor(&gait.input, "gait.input", &[4])?;
        r.check_tensor(&gait.output, "gait.output", &[GaitState::ALL.len()])?;
        for (key, g) in [("tracker", &tracker), ("gait", &gait)] {
            check_sha(&r, dir, key, g)?;
        }
        let gait_period_ms = gait_period(&r, &document)?;
        let gait_delay_steps = gait_delay(&r, &document)?;
        Ok(ModelSpec {
            path,
            tracker,
            gait,
            gait_period_ms,
            gait_delay_steps,
            document,
        })
    }
}

/// `gait.frame_period_ms`: absent means [`DEFAULT_GAIT_PERIOD_MS`]; present, a number of ms in
/// [`GAIT_PERIOD_RANGE_MS`].
fn gait_period(r: &Reader, doc: &Value) -> Result<f64, Error> {
    const FIELD: &str = "gait.frame_period_ms";
    match doc.get("gait").and_then(|g| g.get("frame_period_ms")) {
        None | Some(Value::Null) => Ok(DEFAULT_GAIT_PERIOD_MS),
        Some(v) => match v.as_f64() {
            Some(ms) if GAIT_PERIOD_RANGE_MS.contains(&ms) => Ok(ms),
            _ => Err(r.mismatch(
                FIELD,
                format!(
                    "a number of milliseconds from {} to {}",
                    GAIT_PERIOD_RANGE_MS.start(),
                    GAIT_PERIOD_RANGE_MS.end()
                ),
                v,
            )),
        },
    }
}

/// The longest gait delay a spec may ask for, in graph steps (2 s at 25 ms).
pub const MAX_GAIT_DELAY_STEPS: usize = 80;

/// `gait.delay_steps`: absent means 0; present, an integer of steps up to
/// [`MAX_GAIT_DELAY_STEPS`].
fn gait_delay(r: &Reader, doc: &Value) -> Result<usize, Error> {
    const FIELD: &str = "gait.delay_steps";
    match doc.get("gait").and_then(|g| g.get("delay_steps")) {
        None | Some(Value::Null) => Ok(0),
        Some(v) => match v.as_u64() {
            Some(n) if n as usize <= MAX_GAIT_DELAY_STEPS => Ok(n as usize),
            _ => Err(r.mismatch(
                FIELD,
                format!("a whole number of graph steps from 0 to {MAX_GAIT_DELAY_STEPS}"),
                v,
            )),
        },
    }
}

fn check_raster(r: &Reader, doc: &Value, raster: &Raster) -> Result<(), Error> {
    let b = raster.bbox;
    let want = [b.x_min, b.x_max, b.y_min, b.y_max];
    let found: Vec<f64> = r
        .get(doc, "raster.box")?
        .as_array()
        .ok_or_else(|| r.missing("raster.box", "an array"))?
        .iter()
        .map(|v| v.as_f64().unwrap_or(f64::NAN))
        .collect();
    if found.len() != 4 || found.iter().zip(want).any(|(a, b)| (a - b).abs() > 1e-9) {
        return Err(r.mismatch("raster.box", format!("{want:?}"), format!("{found:?}")));
    }
    let size = r.uint(doc, "raster.size")?;
    if size != raster.size {
        return Err(r.mismatch("raster.size", raster.size, size));
    }
    Ok(())
}

fn check_grid(r: &Reader, doc: &Value) -> Result<(), Error> {
    let grid = LabelGrid::default();
    for (field, want) in [
        ("grid.cells", grid.cells),
        ("grid.values_per_cell", VALUES_PER_CELL),
        ("grid.values", GRID_VALUES),
    ] {
        let found = r.uint(doc, field)?;
        if found != want {
            return Err(r.mismatch(field, want, found));
        }
    }
    Ok(())
}

fn check_sha(r: &Reader, dir: &Path, key: &str, g: &GraphSpec) -> Result<(), Error> {
    let file = dir.join(&g.file);
    let bytes = std::fs::read(&file).map_err(|source| Error::Io {
        path: file.clone(),
        source,
    })?;
    let digest: String = Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    if digest != g.sha256 {
        return Err(r.mismatch(
            &format!("{key}.sha256"),
            format!("the SHA-256 of {}: {digest}", file.display()),
            &g.sha256,
        ));
    }
    Ok(())
}
