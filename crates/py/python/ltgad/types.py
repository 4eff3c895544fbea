"""The shapes of the dicts the binding returns, as ``TypedDict`` classes for type checkers and
editors (at run time the results are plain dicts; these classes only describe them).

``tests/test_binding_types.py`` checks every result against these classes, key by key and dtype
by dtype, and the gait parameters against the ``ltgad.GaitParameters`` JSON schema of the
recorder, so they cannot drift from what the binding returns.
"""

from __future__ import annotations

from typing import Any, TypedDict

import numpy as np
import numpy.typing as npt

__all__ = [
    "Frame",
    "FrameLegs",
    "FrameGait",
    "Leg",
    "TrackerState",
    "FrameLegsAndGait",
    "Track",
    "McapRecording",
    "McapScans",
    "McapPredictions",
    "GaitParametersMessage",
    "GaitSummary",
    "Statistic",
    "Symmetry",
    "ModelSpec",
]


class Leg(TypedDict):
    """One leg in the walker frame: position (m) and velocity (m/s) from the per-leg Kalman
    filter, the tracker's confidence, and whether the leg is hidden."""

    x: float
    y: float
    vx: float
    vy: float
    confidence: float
    occluded: bool


class FrameLegs(TypedDict):
    """Both legs of a frame."""

    right: Leg
    left: Leg


class FrameGait(TypedDict):
    """The gait phase of a frame: its name (``GAIT_STATES``), its code (1 LDS, 2 LS/RW, 3 RDS,
    4 RS/LW) and the four class probabilities."""

    phase: str
    code: int
    probabilities: list[float]


class Frame(TypedDict):
    """One frame of ``Tracker.push``/``push_scan``: the JSON object of ``ltgad run --format
    jsonl`` plus the tracker's own outputs."""

    timestamp_ms: int
    """Sensor time, milliseconds."""
    host_time_ns: int
    """Host receive time, nanoseconds (0 for frames pushed from Python)."""
    segment: int
    """Tracking segment (increments at every ``reset``)."""
    legs: FrameLegs
    gait: FrameGait
    latency_us: int
    """Time in the pipeline, microseconds."""
    decoded: list[float]
    """The tracker's decoded centres ``x_r, y_r, x_l, y_l`` (m), before the Kalman filter."""
    points_in_box: int
    """Points of the frame inside the raster box."""
    grid: npt.NDArray[np.float32]
    """The tracker graph's raw 294-value label grid."""
    gait_logits: npt.NDArray[np.float32]
    """The gait graph's 4 logits."""


class TrackerState(TypedDict):
    """The recurrent state of both graphs, each a list of float32 tensors (``h``, ``c``)."""

    tracker: list[npt.NDArray[np.float32]]
    gait: list[npt.NDArray[np.float32]]


class FrameLegsAndGait(TypedDict):
    """What ``Track`` and ``McapPredictions`` share: per frame, the legs' confidence and occlusion and the
    gait phase with its probabilities."""

    confidence: npt.NDArray[np.float32]
    """(frames, 2) right, left."""
    occluded: npt.NDArray[np.bool_]
    """(frames, 2) right, left."""
    gait_code: npt.NDArray[np.uint8]
    """(frames,) 1-4 (LDS, LS/RW, RDS, RS/LW), 0 where there is no phase (outside tracking segments)."""
    probabilities: npt.NDArray[np.float32]
    """(frames, 4) gait class probabilities."""


class Track(FrameLegsAndGait):
    """``Tracker.track``: arrays over all F frames of a recording (NaN, 0 or -1 outside the
    tracking segments)."""

    decoded: npt.NDArray[np.float32]
    """(F, 4) the tracker's decoded centres ``x_r, y_r, x_l, y_l``, m."""
    centers: npt.NDArray[np.float64]
    """(F, 4) filtered centres, m."""
    velocities: npt.NDArray[np.float64]
    """(F, 4) filtered velocities, m/s."""
    gait_logits: npt.NDArray[np.float32]
    """(F, 4) gait graph logits."""
    segment: npt.NDArray[np.int64]
    """(F,) tracking segment, -1 outside segments."""


class McapScans(TypedDict):
    """The ``/scan`` messages of an MCAP recording, n scans."""

    host_time_ns: npt.NDArray[np.uint64]
    sensor_time_ms: npt.NDArray[np.uint64]
    first_step: npt.NDArray[np.uint32]
    cluster: npt.NDArray[np.uint32]
    beams: npt.NDArray[np.uint32]
    """(n,) ranges in each scan."""
    ranges_mm: npt.NDArray[np.uint32]
    """(n, max beams) ranges, mm; 0 = no return (and padding past ``beams``)."""


class McapPredictions(FrameLegsAndGait):
    """The recorded predictions (``/legs/track`` with ``/gait``) of an MCAP recording, m frames."""

    timestamp_ms: npt.NDArray[np.uint64]
    host_time_ns: npt.NDArray[np.uint64]
    segment: npt.NDArray[np.uint64]
    latency_us: npt.NDArray[np.uint64]
    legs: npt.NDArray[np.float64]
    """(m, 2, 4) right/left ``x, y, vx, vy``."""


class Statistic(TypedDict):
    """Mean, sample standard deviation (None below two values), coefficient of variation (%) and
    count of one gait parameter."""

    mean: float
    sd: float | None
    cv_pct: float | None
    n: int


class Symmetry(TypedDict):
    """Left/right symmetry indices, percent (None where a side has no value)."""

    step_time_pct: float | None
    stance_pct: float | None
    swing_pct: float | None
    step_length_pct: float | None


class _GaitSummaryAbsentInOlderRecordings(TypedDict, total=False):
    turns: int
    """Turns: runs of consecutive turning strides the same way; absent, like ``turning_strides``,
    in recordings made before turns were found."""
    turning_strides: int
    """Strides left out as turns (counted in ``strides_excluded``); absent in recordings made
    before turns were found."""


class GaitSummary(_GaitSummaryAbsentInOlderRecordings):
    """The gait parameters of a window of walking (the ``parameters`` of
    ``ltgad.GaitParameters``; every field is described in ``crates/record/schemas``)."""

    strides: int
    strides_excluded: int
    steps: int
    steps_excluded: int
    bouts: int
    walking_time_s: float
    cadence_steps_per_min: float | None
    stride_time_s: Statistic | None
    step_time_s: Statistic | None
    step_time_left_s: Statistic | None
    step_time_right_s: Statistic | None
    double_support_pct: Statistic | None
    stance_left_pct: Statistic | None
    stance_right_pct: Statistic | None
    swing_left_pct: Statistic | None
    swing_right_pct: Statistic | None
    step_length_m: Statistic | None
    step_length_left_m: Statistic | None
    step_length_right_m: Statistic | None
    step_width_m: Statistic | None
    speed_m_per_s: Statistic | None
    symmetry: Symmetry


class GaitParametersMessage(TypedDict):
    """One ``/gait/parameters`` message: the parameters of the last ``window_s`` seconds of
    walking, committed after a stride at ``timestamp_ms``."""

    timestamp_ms: int
    host_time_ns: int
    segment: int
    window_s: float
    parameters: GaitSummary


class McapRecording(TypedDict):
    """``read_mcap``: an MCAP recording of ``ltgad run --record`` as arrays."""

    scans: McapScans
    predictions: McapPredictions
    metadata: dict[str, list[dict[str, str]]]
    """Metadata record name (``ltgad``, ``sensor``, ``models``) → its records' fields."""
    events: list[tuple[int, str, str]]
    """Link events: host time (ns), event (connected, discontinuity, retrying, reconnected),
    detail."""
    gait_parameters: list[GaitParametersMessage]
    error: str | None
    """None for a complete file, else why reading stopped early."""


# A JSON document (``model-spec.json``): its fields are described in models/README.md.
ModelSpec = dict[str, Any]
