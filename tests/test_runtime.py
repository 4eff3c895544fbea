"""The Rust inference runtime (through `ltgad.Tracker` and `ltgad eval`) against onnxruntime-python
and the training package's evaluation, on the same models and inputs."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import ltgad
import numpy as np
import onnxruntime as ort
import pytest

REPO = Path(__file__).resolve().parent.parent
MODELS = REPO / "models"


def _spec() -> dict:
    return json.loads((MODELS / "model-spec.json").read_text())


class Reference:
    """onnxruntime-python on the shipped graphs, one frame or chunk per call, state carried."""

    def __init__(self) -> None:
        self.spec = _spec()
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = 1
        self.sessions = {
            k: ort.InferenceSession(
                str(MODELS / self.spec[k]["file"]), opts, providers=["CPUExecutionProvider"]
            )
            for k in ("tracker", "gait")
        }
        self.reset()

    def reset(self) -> None:
        self.states = {
            k: {s["input"]: np.zeros(s["shape"], np.float32) for s in self.spec[k]["state"]}
            for k in self.sessions
        }

    def run(self, key: str, x: np.ndarray) -> np.ndarray:
        s = self.spec[key]
        names = [s["output"]["name"]] + [t["output"] for t in s["state"]]
        y, *new = self.sessions[key].run(names, {s["input"]["name"]: x, **self.states[key]})
        self.states[key] = {t["input"]: v for t, v in zip(s["state"], new, strict=True)}
        return y


@pytest.fixture(scope="module")
def walk() -> ltgad.Recording:
    return ltgad.simulate(400, seed=21, occlusions=True)


def _frames(rec: ltgad.Recording) -> list[np.ndarray]:
    pts = np.asarray(rec.points, np.float64)
    return [p[~np.isnan(p).any(1)] for p in pts]


def test_frame_by_frame_matches_onnxruntime_python(walk, undelayed_models):
    # every frame final at its own scan: no smoothing, the gait graph read without its delay
    tracker, ref = ltgad.Tracker(models=undelayed_models, smoothing_ms=0), Reference()
    worst_grid = worst_logits = 0.0
    for points in _frames(walk):
        [frame] = tracker.push(points)  # unsmoothed: each scan's frame is final at once
        raster = ltgad.rasterize(points[None]).astype(np.float32)[:, None]
        grid = ref.run("tracker", raster)[0]
        centres = np.asarray([frame["decoded"]], np.float32)
        logits = ref.run("gait", centres)[0]
        worst_grid = max(worst_grid, float(np.abs(grid - frame["grid"]).max()))
        worst_logits = max(worst_logits, float(np.abs(logits - frame["gait_logits"]).max()))
        decoded, _ = ltgad.decode_labels(grid[None])
        if abs(float(np.sort(grid[0::6])[-1] - np.sort(grid[0::6])[-2])) > 1e-3:  # no near-tie of cells
            np.testing.assert_allclose(frame["decoded"][:2], np.asarray(decoded)[0, :2], atol=1e-5)
    assert worst_grid <= 1e-5, worst_grid
    assert worst_logits <= 1e-5, worst_logits


def test_batch_tracking_matches_frame_by_frame(walk):
    tracker = ltgad.Tracker(models=MODELS)
    batch = tracker.track(walk)
    stream = ltgad.Tracker(models=MODELS)
    times = [round(k * walk.period_ms) for k in range(len(walk))]
    live = [f for p, t in zip(_frames(walk), times, strict=True) for f in stream.push(p, t)] + stream.reset()
    assert [f["timestamp_ms"] for f in live] == [round(k * walk.period_ms) for k in range(len(walk))]
    decoded = np.asarray([f["decoded"] for f in live], np.float32)
    assert np.abs(batch["decoded"] - decoded).max() <= 1e-5
    # the smoothed legs too: live frames, 100 ms after their scans, are the batch ones
    centers = np.asarray([[f["legs"][s][c] for s in ("right", "left") for c in "xy"] for f in live])
    assert np.abs(batch["centers"] - centers).max() <= 1e-9
    raw = ltgad.Tracker(models=MODELS, smoothing_ms=0).track(walk)["centers"]
    assert np.abs(raw - centers).max() > 1e-3, "the default tracker smooths"
    assert (batch["segment"] == 0).all() and (batch["gait_code"] >= 1).all()
    np.testing.assert_allclose(batch["probabilities"].sum(1), 1.0, atol=1e-5)
    # The tracker's own gait graph on the same centres at the walk's period gives the same logits
    # (batch, zero state); the simulated walk is a UBG-04LX-F01's, 28 ms, and the graph runs at 25 ms.
    assert walk.period_ms == pytest.approx(28.0, abs=0.01)
    decoded = np.ascontiguousarray(batch["decoded"])
    again = tracker.gait_logits(decoded, period_ms=walk.period_ms)
    np.testing.assert_array_equal(again, batch["gait_logits"])
    # At the graph's own period (the default) each frame is one step: onnxruntime's own run agrees, read in
    # place (frame t from step t + delay, the last centre held for the tail).
    one_step = tracker.gait_logits(decoded)
    delay = _spec()["gait"]["delay_steps"]
    assert delay == 4
    held = np.concatenate([decoded, np.repeat(decoded[-1:], delay, 0)])
    ref = Reference()
    logits = np.concatenate([ref.run("gait", held[i : i + 128]) for i in range(0, len(held), 128)])
    assert np.abs(logits[delay:] - one_step).max() <= 1e-5
    assert np.abs(one_step - batch["gait_logits"]).max() > 1e-3, "28 ms frames are not 25 ms steps"


def test_state_is_visible_settable_and_reset(walk, undelayed_models):
    tracker = ltgad.Tracker(models=undelayed_models, smoothing_ms=0)
    spec = _spec()
    frames = _frames(walk)
    for p in frames[:20]:
        tracker.push(p)
    saved = tracker.state
    shapes = [int(np.prod(s["shape"])) for s in spec["tracker"]["state"]]
    assert [len(a) for a in saved["tracker"]] == shapes
    assert all(np.abs(a).sum() > 0 for a in saved["tracker"] + saved["gait"])
    after = [tracker.push(p)[0]["grid"] for p in frames[20:30]]
    assert tracker.reset() == []
    assert tracker.segment == 1
    assert all(np.abs(a).sum() == 0 for a in tracker.state["tracker"] + tracker.state["gait"])
    tracker.state = saved
    again = [tracker.push(p)[0]["grid"] for p in frames[20:30]]
    np.testing.assert_array_equal(np.asarray(after), np.asarray(again))
    with pytest.raises(ltgad.InferenceError):
        tracker.state = {"tracker": [np.zeros(3, np.float32)], "gait": saved["gait"]}


def test_bad_models_and_bad_scans_are_clear_errors(tmp_path):
    with pytest.raises(ltgad.InferenceError, match="model-spec.json"):
        ltgad.Tracker(models=tmp_path)
    tracker = ltgad.Tracker(models=MODELS)
    with pytest.raises(ltgad.InferenceError, match="ranges, expected"):
        tracker.push_scan(np.full(10, 500.0), first_step=0)
    assert tracker.push_scan(np.full(682, np.nan)) == [], "final 100 ms later"
    [frame] = tracker.reset()
    with pytest.raises(ltgad.InferenceError, match="smoothing window"):
        ltgad.Tracker(models=MODELS, smoothing_ms=-1)
    assert frame["points_in_box"] == 0 and frame["legs"]["right"]["occluded"]


def test_ltgad_eval_agrees_with_the_python_evaluation(tmp_path, ltgad_bin):
    rec_dir = tmp_path / "walk"
    ltgad.write_recording(rec_dir, ltgad.simulate(600, seed=5, occlusions=True))
    rust = json.loads(
        subprocess.run(
            [ltgad_bin, "eval", "--data", rec_dir, "--models", MODELS, "--json", "--per-recording"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    )
    py = json.loads(
        subprocess.run(
            [
                REPO / ".venv" / "bin" / "python",
                "-m",
                "ltgad_train",
                "evaluate",
                "--data",
                rec_dir,
                "--models",
                MODELS,
            ]
            + ["--json", "--per-recording"],
            check=True,
            capture_output=True,
            text=True,
        )
        .stdout.strip()
        .splitlines()[-1]
    )
    assert rust["tracking"]["frames"] == py["tracking"]["frames"] > 500
    for key in ("mean_cm", "median_cm", "p95_cm", "max_cm"):
        assert abs(rust["tracking"][key] - py["tracking"][key]) <= 0.01, key
    for section in ("gait", "gait_from_annotations"):
        assert rust[section]["frames"] == py[section]["frames"] > 0
        for key in ("accuracy", "precision", "recall", "f1"):
            assert abs(rust[section][key] - py[section][key]) <= 0.001, (section, key)
    assert (
        rust["per_recording"]["walk"]["tracking"]["frames"]
        == py["per_recording"]["walk"]["tracking"]["frames"]
    )
