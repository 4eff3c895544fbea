"""Evaluation of a tracker + gait model on recordings.

Two interchangeable runners: `OnnxRunner` runs the exported models through
onnxruntime (what ships, the default) and `TorchRunner` runs a PyTorch
checkpoint. Both process one segment at a time from a zero state, in chunks
whose recurrent state is carried across, exactly like the frame-by-frame
runtime.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import ltgad
import numpy as np
import torch

from . import data as D
from .metrics import gait_summary, leg_errors, swapped, tracking_summary
from .model import Bundle, State

CHUNK = 256  # frames per inference call (state carried across calls)


class Runner(Protocol):
    """What the evaluation needs from a model: grids for a segment, gait logits for centres."""

    def track(self, points: np.ndarray) -> np.ndarray:
        """(T, P, 2) points of one segment -> (T, 294) revised grids."""
        ...

    def gait(self, centers: np.ndarray, period_ms: float | None = None) -> np.ndarray:
        """(T, 4) leg centres of one segment, `period_ms` apart (None: the graph's period) -> (T, 4) gait logits."""
        ...


def raster_chunks(points: np.ndarray, chunk: int = CHUNK):
    """Yield (chunk, 1, 112, 112) float32 rasters of consecutive frames."""
    for i in range(0, len(points), chunk):
        yield D.rasters(points[i : i + chunk])


# the frame period the gait graph is trained at: the real recordings' (they carry no period.txt, so theirs is the
# readers' assumed 40 Hz); exported as model-spec.json's gait.frame_period_ms, by which the runtime steps the graph
# whatever the sensor's period
GAIT_PERIOD_MS = ltgad.ASSUMED_PERIOD_MS


def read_in_place(run, steps: np.ndarray, delay: int) -> np.ndarray:
    """`run` (the gait graph over a sequence of steps) for a graph whose output lags its input by `delay` steps
    (`gait.delay`, the spec's `gait.delay_steps`): the last step held `delay` more times, so that the tail is
    read too, and step t's logits read from the graph's output at step t + delay (the runtime's
    `Models::gait_logits`)."""
    c = np.asarray(steps, np.float32)
    if not delay or not len(c):
        return run(c)
    return run(np.concatenate([c, np.repeat(c[-1:], delay, 0)]))[delay:]


def on_graph_clock(run, centers: np.ndarray, period_ms: float | None, graph_period_ms: float) -> np.ndarray:
    """`run` (the gait graph over a sequence of steps) at the graph's own period, given centres `period_ms` apart
    (None: that period): the runtime's steps (`ltgad.gait_steps`), each frame the output of its last step."""
    c = np.ascontiguousarray(centers, np.float32)
    if period_ms is None or len(c) == 0:
        return run(c)
    steps, last = ltgad.gait_steps(c, period_ms, graph_period_ms)
    return run(steps)[last]


class TorchRunner:
    """Runs a `Bundle` in eval mode; `cnn_only` skips the recurrent tracker (ablation)."""

    def __init__(self, bundle: Bundle, cnn_only: bool = False) -> None:
        self.bundle = bundle.eval()
        self.cnn_only = cnn_only

    @torch.no_grad()
    def track(self, points: np.ndarray) -> np.ndarray:
        state: State | None = None
        out = []
        for r in raster_chunks(points):
            grid = self.bundle.cnn(torch.from_numpy(r))  # (n, 294)
            if not self.cnn_only:
                y, state = self.bundle.rnn(grid.unsqueeze(0), state)  # (1, n, 294)
                grid = y.squeeze(0)
            out.append(grid.numpy())
        return np.concatenate(out) if out else np.zeros((0, ltgad.GRID_VALUES), np.float32)

    @torch.no_grad()
    def _gait(self, centers: np.ndarray) -> np.ndarray:
        def run(c: np.ndarray) -> np.ndarray:
            logits, _ = self.bundle.gait(torch.from_numpy(c).unsqueeze(0))  # (1, T, 4)
            return logits.squeeze(0).numpy()

        return read_in_place(run, centers, self.bundle.gait.delay)

    def gait(self, centers: np.ndarray, period_ms: float | None = None) -> np.ndarray:
        """Gait logits (T, 4) of centres `period_ms` apart (None: the graph's own period), as the runtime runs it."""
        return on_graph_clock(self._gait, centers, period_ms, GAIT_PERIOD_MS)


SPEC_FIELDS = ("tracker.file", "tracker.input.name", "tracker.output.name", "tracker.output.shape", "tracker.state",
               "gait.file", "gait.input.name", "gait.output.name", "gait.output.shape", "gait.state")  # fmt: skip


def read_spec(path: Path) -> dict:
    """`model-spec.json` with the fields the runners use; a missing or malformed one names the file and field."""
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no model spec (run `python -m ltgad_train export` first)")
    try:
        spec = json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: not valid JSON ({err})") from None
    for field in SPEC_FIELDS:
        node = spec
        for part in field.split("."):
            if not isinstance(node, dict) or part not in node:
                raise ValueError(f"{path}: missing field {field!r}")
            node = node[part]
    for key in ("tracker", "gait"):
        for i, state in enumerate(spec[key]["state"]):
            for part in ("input", "output", "shape"):
                if not isinstance(state, dict) or part not in state:
                    raise ValueError(f"{path}: missing field '{key}.state[{i}].{part}'")
    return spec


class OnnxRunner:
    """Runs the exported `tracker.onnx` / `gait.onnx` described by `model-spec.json` in `model_dir`."""

    def __init__(self, model_dir: Path) -> None:
        import onnxruntime as ort

        self.spec = read_spec(Path(model_dir) / "model-spec.json")
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = 1
        self.sessions = {}
        for key in ("tracker", "gait"):
            path = Path(model_dir) / self.spec[key]["file"]
            if not path.is_file():
                raise FileNotFoundError(f"{path}: missing (named by {key}.file in {model_dir}/model-spec.json)")
            self.sessions[key] = ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])

    def _stream(self, key: str, inputs: list[np.ndarray]) -> np.ndarray:
        spec = self.spec[key]
        sess = self.sessions[key]
        state = {s["input"]: np.zeros(s["shape"], np.float32) for s in spec["state"]}
        out = []
        for x in inputs:
            feeds = {spec["input"]["name"]: x, **state}
            names = [spec["output"]["name"]] + [s["output"] for s in spec["state"]]
            y, *new = sess.run(names, feeds)
            state = {s["input"]: v for s, v in zip(spec["state"], new, strict=True)}
            out.append(y)
        return np.concatenate(out) if out else np.zeros((0, spec["output"]["shape"][-1]), np.float32)

    def track(self, points: np.ndarray) -> np.ndarray:
        return self._stream("tracker", list(raster_chunks(points)))

    def _gait(self, centers: np.ndarray) -> np.ndarray:
        def run(c: np.ndarray) -> np.ndarray:
            return self._stream("gait", [c[i : i + CHUNK] for i in range(0, len(c), CHUNK)])

        return read_in_place(run, centers, int(self.spec["gait"].get("delay_steps", 0)))

    def gait(self, centers: np.ndarray, period_ms: float | None = None) -> np.ndarray:
        """Gait logits (T, 4) of centres `period_ms` apart (None: the graph's own period), as the runtime runs it."""
        return on_graph_clock(self._gait, centers, period_ms, self.spec["gait"].get("frame_period_ms", GAIT_PERIOD_MS))


def decode(grids: np.ndarray) -> np.ndarray:
    """(T, 294) grids -> (T, 4) centres in metres (the binding's decoder)."""
    if len(grids) == 0:
        return np.zeros((0, 4))
    centers, _ = ltgad.decode_labels(np.ascontiguousarray(grids, np.float32), box=D.BOX)
    return np.asarray(centers)


@dataclass
class SegmentResult:
    """Per-frame outcome on one tracking segment."""

    segment: D.Segment
    pred: np.ndarray  # (T, 4) decoded centres
    gait_pred: np.ndarray  # (T,) predicted class from the predicted centres
    gait_logits: np.ndarray | None = None  # (T, 4) gait logits from the predicted centres


def run_segments(runner: Runner, segments: list[D.Segment], with_gait: bool = True) -> list[SegmentResult]:
    """Track every segment from a zero state (and classify gait from the tracked centres)."""
    out = []
    for seg in segments:
        pred = decode(runner.track(seg.points))
        logits = runner.gait(pred, seg.period_ms) if with_gait and len(pred) else None
        gait = logits.argmax(-1) if logits is not None else np.zeros(len(pred), np.int64)
        out.append(SegmentResult(seg, pred, gait, logits))
    return out


def tracking_of(results: list[SegmentResult]) -> dict[str, float | int]:
    """Tracking summary over the labelled frames of `results`."""
    errs, swaps = [np.zeros((0, 2))], [np.zeros(0, bool)]
    for r in results:
        m = r.segment.labelled
        errs.append(leg_errors(r.pred[m], r.segment.centers[m]))
        swaps.append(swapped(r.pred[m], r.segment.centers[m]))
    return tracking_summary(np.concatenate(errs), np.concatenate(swaps))


def occluded_of(results: list[SegmentResult]) -> tuple[dict[str, float | int], dict[str, float | int]]:
    """(all legs on frames where a leg is hidden, the hidden legs only) for simulated segments."""
    frames_e, frames_s, hidden_e = [np.zeros((0, 2))], [np.zeros(0, bool)], [np.zeros(0)]
    for r in results:
        if r.segment.hidden is None:
            continue
        h = r.segment.hidden & r.segment.labelled[:, None]  # (T, 2)
        f = h.any(1)
        e = leg_errors(r.pred, r.segment.centers)
        frames_e.append(e[f])
        frames_s.append(swapped(r.pred[f], r.segment.centers[f]))
        hidden_e.append(e[h])
    frames = tracking_summary(np.concatenate(frames_e), np.concatenate(frames_s))
    hidden = tracking_summary(np.concatenate(hidden_e), np.zeros(0, bool))
    hidden["frames"] = int(sum(len(e) for e in hidden_e))
    return frames, hidden


def gait_of(results: list[SegmentResult]) -> dict[str, float | int]:
    """End-to-end gait summary over frames with laser points and a gait label."""
    pred = [r.gait_pred[r.segment.gait > 0] for r in results]
    true = [D.gait_classes(r.segment.gait[r.segment.gait > 0]) for r in results]
    return gait_summary(np.concatenate(pred or [np.zeros(0)]), np.concatenate(true or [np.zeros(0)]))


def annotated_logits(runner: Runner, segments: list[D.Segment]) -> list[np.ndarray]:
    """Gait logits (T, 4) from the annotated centres of each gait segment, the graph run over the whole segment."""
    return [runner.gait(s.centers, s.period_ms) if len(s) else np.zeros((0, 4), np.float32) for s in segments]


def gait_annotated(
    segments: list[D.Segment], logits: list[np.ndarray], within: list[np.ndarray] | None = None
) -> dict[str, float | int]:
    """Gait summary from annotated centres over gait segments, from their `annotated_logits`; `within` (one (T,)
    bool mask per segment) keeps only those frames, such as the frames inside tracking segments (`tracked_frames`)."""
    preds, true = [np.zeros(0, np.int64)], [np.zeros(0, np.int64)]
    for i, (seg, lg) in enumerate(zip(segments, logits, strict=True)):
        m = (seg.gait > 0) & (True if within is None else within[i])
        preds.append(lg.argmax(-1)[m])
        true.append(D.gait_classes(seg.gait[m]))
    return gait_summary(np.concatenate(preds), np.concatenate(true))


def tracked_frames(gait_segments: list[D.Segment], tracking: list[D.Segment]) -> list[np.ndarray]:
    """Per gait segment, which of its frames lie inside one of the same recording's `tracking` segments: the
    frames end to end gait is scored on (frames outside have no usable laser points)."""
    spans: dict[str, list[tuple[int, int]]] = {}
    for seg in tracking:
        rec, first, last = D.frame_span(seg)
        spans.setdefault(rec, []).append((first, last))
    out = []
    for seg in gait_segments:
        rec, first, _ = D.frame_span(seg)
        frames = np.arange(first, first + len(seg))
        mask = np.zeros(len(seg), bool)
        for a, b in spans.get(rec, []):
            mask |= (frames >= a) & (frames <= b)
        out.append(mask)
    return out


def double_support(
    logits: list[np.ndarray], codes: list[np.ndarray], class_weights: np.ndarray | None = None
) -> dict[str, float | int]:
    """Share of double-support frames (LDS + RDS) over the gait-labelled frames: annotated, predicted (most
    probable class) and, with `class_weights`, predicted after the weights are undone (logits - log weights,
    the report's default reading)."""
    lg = [lo[c > 0] for lo, c in zip(logits, codes, strict=True) if lo is not None]
    true = [D.gait_classes(c[c > 0]) for lo, c in zip(logits, codes, strict=True) if lo is not None]
    frames = int(sum(len(t) for t in true))
    out: dict[str, float | int] = {"frames": frames}
    if not frames:
        return {**out, "annotated": float("nan"), "predicted": float("nan")}
    lg_all, true_all = np.concatenate(lg), np.concatenate(true)
    ds = np.array(D.DOUBLE_SUPPORT_CLASSES)
    out["annotated"] = float(np.isin(true_all, ds).mean())
    out["predicted"] = float(np.isin(lg_all.argmax(-1), ds).mean())
    if class_weights is not None:
        bias = np.log(np.clip(np.asarray(class_weights, np.float64), 1e-6, None))
        out["predicted_unweighted"] = float(np.isin((lg_all - bias).argmax(-1), ds).mean())
    return out


def load_recordings(paths: list[str]) -> list[tuple[str, list[D.Segment], list[D.Segment]]]:
    """(name, tracking segments, gait segments) of every recording under `paths`."""
    out = []
    for path in (found for p in paths for found in ltgad.find_recordings(p)):
        rec = ltgad.read_recording(str(path))
        tracking = D.recording_segments(rec, "tracking", name=path.name)
        out.append((path.name, tracking, D.recording_segments(rec, "gait", name=path.name)))
    return out


def _double_support_of(
    results: list[SegmentResult], gait_segs: list[D.Segment], ann: list[np.ndarray], class_weights: np.ndarray | None
) -> dict[str, dict[str, float | int]]:
    """Double-support shares end to end (tracked frames) and from annotated centres (gait segments, their
    `annotated_logits` `ann`)."""
    return {
        "end_to_end": double_support(
            [r.gait_logits for r in results], [r.segment.gait for r in results], class_weights
        ),
        "from_annotations": double_support(ann, [s.gait for s in gait_segs], class_weights),
    }


def evaluate(
    runner: Runner,
    recordings: list[tuple[str, list[D.Segment], list[D.Segment]]],
    per_recording: bool = False,
    class_weights: np.ndarray | None = None,
) -> tuple[dict, dict[str, list[SegmentResult]]]:
    """Metrics over all recordings (and per recording); also returns the raw results for plots.

    Gait from annotated centres is read over every gait-labelled frame (`gait_from_annotations`) and over the
    frames inside tracking segments only (`gait_from_annotations_tracked`, the frames end to end gait counts).
    `class_weights` (the gait stage's, from its checkpoint or spec) adds double-support shares read with the
    weights undone."""
    all_track, all_gait_segs, all_ann, all_within, raw = [], [], [], [], {}
    report: dict = {}
    per: dict = {}
    for name, tracking, gait_segs in recordings:
        res = run_segments(runner, tracking)
        ann = annotated_logits(runner, gait_segs)
        within = tracked_frames(gait_segs, tracking)
        raw[name] = res
        all_track.extend(res)
        all_gait_segs.extend(gait_segs)
        all_ann.extend(ann)
        all_within.extend(within)
        if per_recording:
            per[name] = {
                "tracking": tracking_of(res),
                "gait": gait_of(res),
                "gait_from_annotations": gait_annotated(gait_segs, ann),
                "gait_from_annotations_tracked": gait_annotated(gait_segs, ann, within),
                "double_support": _double_support_of(res, gait_segs, ann, class_weights),
            }
    report["tracking"] = tracking_of(all_track)
    report["gait"] = gait_of(all_track)
    report["gait_from_annotations"] = gait_annotated(all_gait_segs, all_ann)
    report["gait_from_annotations_tracked"] = gait_annotated(all_gait_segs, all_ann, all_within)
    report["double_support"] = _double_support_of(all_track, all_gait_segs, all_ann, class_weights)
    if any(r.segment.hidden is not None for r in all_track):
        report["tracking_occluded"], report["tracking_hidden_leg"] = occluded_of(all_track)
    if per_recording:
        report["per_recording"] = per
    return report, raw


def synthetic_test_set(frames: int, seed: int, cfg: D.DataConfig) -> list[tuple[str, list[D.Segment], list[D.Segment]]]:
    """Held-out simulated walks: half normal, half occlusion-heavy (seeds disjoint from training)."""
    normal = D.simulate(frames - frames // 2, seed, False, cfg)
    occluded = D.simulate(frames // 2, seed + 10_000, True, cfg)
    return [("synthetic", normal, normal), ("synthetic-occlusions", occluded, occluded)]
