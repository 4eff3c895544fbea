"""Type stubs of the native module ltgad._ltgad."""

from collections.abc import Sequence
from os import PathLike
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ltgad.types import Frame, McapRecording, ModelSpec, Track, TrackerState

Box = tuple[float, float, float, float]
FloatArray = npt.NDArray[np.float32] | npt.NDArray[np.float64]
Ranges = npt.ArrayLike  # one range per beam, e.g. a list or an array of any numeric dtype
Shifts = Sequence[int] | npt.NDArray[np.integer]

DEFAULT_BOX: Box
RASTER_SIZE: int
ASSUMED_PERIOD_MS: float
GRID_CELLS: int
LEGS: int
VALUES_PER_LEG: int
VALUES_PER_CELL: int
GRID_VALUES: int
MIRRORED_LEG_SLOTS: tuple[int, int]
GAIT_STATES: tuple[str, str, str, str]
THESIS_SHIFTS: list[tuple[int, int]]

class LtgadError(Exception): ...
class DatasetError(LtgadError): ...
class LabelError(LtgadError): ...
class SimulationError(LtgadError): ...
class InferenceError(LtgadError): ...
class RecordingError(LtgadError): ...

class Tracker:
    """The inference pipeline (the Rust runtime of `ltgad run`) over a model directory
    (`models`, else `$LTGAD_MODELS`, else the models shipped with the package)."""

    def __init__(
        self,
        models: str | PathLike[str] | None = None,
        ort_lib: str | PathLike[str] | None = None,
        upside_down: bool = False,
        yaw_deg: float = 0.0,
        smoothing_ms: float = 100.0,
    ) -> None: ...
    def push(self, points: FloatArray, time_ms: int | None = None) -> list[Frame]: ...
    def push_scan(
        self,
        ranges_mm: Ranges,
        time_ms: int | None = None,
        sensor: str = "UBG-04LX-F01",
        first_step: int | None = None,
        cluster: int = 1,
    ) -> list[Frame]: ...
    def reset(self) -> list[Frame]: ...
    @property
    def lag_ms(self) -> float: ...
    @property
    def segment(self) -> int: ...
    @property
    def state(self) -> TrackerState: ...
    @state.setter
    def state(self, value: TrackerState) -> None: ...
    @property
    def spec(self) -> ModelSpec: ...
    def track(self, recording: Recording, threads: int = 2) -> Track: ...
    def gait_logits(self, centers: FloatArray, period_ms: float | None = None) -> npt.NDArray[np.float32]: ...

class Recording:
    def __init__(
        self,
        points: FloatArray,
        centers: FloatArray,
        gait: npt.NDArray[np.uint8] | None = None,
        segments: list[tuple[int, int]] | None = None,
        gait_segments: list[tuple[int, int]] | None = None,
        name: str = "",
        period_ms: float | None = None,
    ) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def period_ms(self) -> float | None: ...
    @property
    def points(self) -> npt.NDArray[np.float32]: ...
    @property
    def point_counts(self) -> npt.NDArray[np.int64]: ...
    @property
    def centers(self) -> npt.NDArray[np.float32]: ...
    @property
    def gait(self) -> npt.NDArray[np.uint8] | None: ...
    @property
    def segments(self) -> list[tuple[int, int]]: ...
    @property
    def gait_segments(self) -> list[tuple[int, int]]: ...
    @property
    def leg_hits(self) -> npt.NDArray[np.uint16] | None: ...
    def __len__(self) -> int: ...

def rasterize(
    points: FloatArray,
    box: Box | None = None,
    size: int = 112,
    out: npt.NDArray[np.uint8] | None = None,
) -> npt.NDArray[np.uint8]: ...
def encode_labels(centers: FloatArray, box: Box | None = None) -> npt.NDArray[np.float32]: ...
def decode_labels(
    grid: FloatArray, box: Box | None = None
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float32]]: ...
def centers_to_cells(centers: FloatArray, box: Box | None = None) -> npt.NDArray[np.float64]: ...
def cells_to_centers(cells: FloatArray, box: Box | None = None) -> npt.NDArray[np.float64]: ...
def mirror(
    points: FloatArray, centers: FloatArray, gait: npt.NDArray[np.uint8] | None = None
) -> tuple[FloatArray, FloatArray, npt.NDArray[np.uint8] | None]: ...
def shift(
    points: FloatArray,
    centers: FloatArray,
    rows: Shifts,
    cols: Shifts,
    box: Box | None = None,
    size: int = 112,
) -> tuple[FloatArray, FloatArray]: ...
def shift_keeps_inside(
    centers: FloatArray,
    rows: Shifts,
    cols: Shifts,
    box: Box | None = None,
    size: int = 112,
    margin: float = 0.05,
) -> npt.NDArray[np.bool_]: ...
def scan_to_points(
    ranges_mm: Ranges,
    sensor: str = "UBG-04LX-F01",
    first_step: int | None = None,
    cluster: int = 1,
    upside_down: bool = False,
    yaw_deg: float = 0.0,
    offset: tuple[float, float] = (0.0, 0.0),
) -> npt.NDArray[np.float64]: ...
def is_no_point(points: FloatArray) -> npt.NDArray[np.bool_]:
    """Whether each point of (..., 2) is no point (NaN in either coordinate, or 0,0 padding): bool (...)."""

def gait_classes(codes: npt.NDArray[np.uint8]) -> npt.NDArray[np.int64]:
    """Class index of each gait file code: 1-4 -> 0-3, 0 (unlabelled) -> -1; other codes raise ValueError."""

def gait_steps(
    centers: FloatArray, period_ms: float, graph_period_ms: float = 25.0
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.int64]]:
    """The gait graph's steps for centres (F, 4) whose frames are ``period_ms`` apart, the graph trained
    at ``graph_period_ms`` (``spec["gait"]["frame_period_ms"]``): ``(steps (S, 4), last (F,))``, ``last[k]``
    the step whose output frame k gets (the runtime's rule; at the graph's own period, the centres and
    ``arange(F)``)."""

def find_recordings(path: str | PathLike[str]) -> list[Path]: ...
def read_recording(path: str | PathLike[str]) -> Recording: ...
def read_mcap(path: str | PathLike[str], strict: bool = False) -> McapRecording:
    """An MCAP recording as arrays: ``scans`` (``host_time_ns``, ``sensor_time_ms``, ``first_step``,
    ``cluster``, ``beams`` (n,), ``ranges_mm`` uint32 (n, max beams), 0 = no return),
    ``predictions`` (``timestamp_ms``, ``host_time_ns``, ``segment``, ``latency_us`` (m,), ``legs``
    float64 (m, 2, 4) right/left x, y, vx, vy, ``confidence`` float32 (m, 2), ``occluded`` bool
    (m, 2), ``gait_code`` uint8 (m,), ``probabilities`` float32 (m, 4)), ``metadata`` (name → list
    of dicts), ``events`` (host time, event, detail), ``gait_parameters`` (one dict per completed
    stride, the ``/gait/parameters`` messages: ``timestamp_ms``, ``host_time_ns``, ``segment``,
    ``window_s``, ``parameters``) and ``error`` (None, or why reading stopped early;
    ``strict=True`` raises RecordingError instead)."""

def write_recording(path: str | PathLike[str], recording: Recording) -> None: ...
def simulate(
    frames: int,
    seed: int = 0,
    sensor: str | None = None,
    occlusions: bool = False,
    *,
    clean: bool = False,
    stance_fraction: float | None = None,
    support_swing_speed: float | None = None,
    centre_offset: float | None = None,
    noise_sigma: float | None = None,
    drop_probability: float | None = None,
    trails: bool | None = None,
    clutter: bool | None = None,
    asymmetry: float | None = None,
    cadence_spm: float | None = None,
    cadence_variation: float | None = None,
    margin: float | None = None,
    crop_to_box: bool | None = None,
    max_heading_deg: float | None = None,
    user_distance: tuple[float, float] | None = None,
    turn_every_s: float | None = None,
    turn_deg: float | None = None,
    turn_s: float | None = None,
    turn_first_s: float | None = None,
    turn_alternate: bool | None = None,
) -> Recording:
    """A labelled walk from the walker simulator (see ``help(ltgad.simulate)`` for every option);
    None keeps the simulator's own value."""

# The report's numbers (`ltgad report --json`), from the same library.
class WalkAnalysis:
    name: str
    source: str
    patient: str | None
    session: str | None
    simulated: bool | None
    duration_s: float
    period_ms: float
    period_source: str
    notes: list[str]
    cadence_steps_per_min: float | None
    double_support_pct: float | None
    stride_time_s: float | None
    step_length_m: float | None
    strides: int
    turns: int
    def to_dict(self) -> dict[str, object]: ...

class Analysis:
    generator: str
    models: str
    decoder: str
    walks: list[WalkAnalysis]
    caveats: list[str]
    def to_dict(self) -> dict[str, object]: ...

def analyse(
    files: Sequence[str | PathLike[str]] = (),
    data: Sequence[str | PathLike[str]] = (),
    models: str | PathLike[str] | None = None,
    ort_lib: str | PathLike[str] | None = None,
    phases: str = "offline",
    lag: int = 8,
    keep_class_weights: bool = False,
    period_ms: float | None = None,
    threads: int | None = None,
    patient: str | None = None,
    session: str | None = None,
) -> Analysis:
    """The numbers of `ltgad report --json` for MCAP recordings (`files`) and LTGAD recordings
    (`data`), typed; `to_dict()` gives the whole document."""
