"""The binding as a Python user meets it: the arrays it hands out go back in as they are, the
models come with the package, angles are in degrees as on the command line, and every
signature and result is what the stubs (`ltgad/_ltgad.pyi`, `ltgad/types.py`) say."""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import ltgad
import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
MODELS = REPO / "models"
PACKAGE = Path(ltgad.__file__).parent


@pytest.fixture(scope="module")
def walk() -> ltgad.Recording:
    return ltgad.simulate(120, seed=8, occlusions=True)


def test_push_takes_the_recordings_own_float32_points(walk, undelayed_models):
    assert walk.points.dtype == np.float32
    # every frame final at its own scan: no smoothing, the gait graph read without its delay
    as32 = ltgad.Tracker(models=undelayed_models, smoothing_ms=0)
    as64 = ltgad.Tracker(models=undelayed_models, smoothing_ms=0)
    for frame in walk.points:  # (P, 2) float32 with NaN padding, as the recording holds it
        [a] = as32.push(frame)
        [b] = as64.push(frame.astype(np.float64))
        assert a["decoded"] == b["decoded"]
        np.testing.assert_array_equal(a["grid"], b["grid"])
    assert a["points_in_box"] > 0
    logits32 = as32.gait_logits(walk.centers[:50])
    logits64 = as32.gait_logits(walk.centers[:50].astype(np.float64))
    np.testing.assert_array_equal(logits32, logits64)
    with pytest.raises(ValueError, match=r"expected shape \(N, 2\)"):
        as32.push(np.zeros((3, 3), np.float32))
    with pytest.raises(ValueError, match=r"expected shape \(F, 4\)"):
        as32.gait_logits(np.zeros((3, 2), np.float32))
    with pytest.raises(ValueError, match=r"period_ms 0e0: expected milliseconds from 1 to 10000"):
        as32.gait_logits(walk.centers[:50], period_ms=0.0)


def test_a_recording_states_its_frame_period_and_keeps_it(tmp_path):
    urg = ltgad.simulate(20, seed=1, sensor="URG-04LX")
    assert urg.period_ms == 100.0
    ltgad.write_recording(tmp_path / "urg", urg)
    assert ltgad.read_recording(tmp_path / "urg").period_ms == 100.0
    made = ltgad.Recording(urg.points, urg.centers, period_ms=40.0)
    assert made.period_ms == 40.0
    assert ltgad.Recording(urg.points, urg.centers).period_ms is None
    with pytest.raises(ltgad.DatasetError, match="period_ms: 5e-1, expected milliseconds from 1 to 10000"):
        ltgad.Recording(urg.points, urg.centers, period_ms=0.5)


def test_gait_steps_is_the_runtimes_clock(walk):
    tracker = ltgad.Tracker(models=MODELS)
    centres = np.ascontiguousarray(walk.centers[:80])
    steps, last = ltgad.gait_steps(centres, 100.0)
    assert steps.shape == (1 + 79 * 4, 4) and last.tolist() == list(range(0, 317, 4))
    np.testing.assert_allclose(steps[2], (centres[0] + centres[1]) / 2, atol=1e-6)
    # the graph run on those steps, each frame its last step's output, is what the runtime gives a 100 ms walk
    one_step = tracker.gait_logits(steps)
    np.testing.assert_allclose(one_step[last], tracker.gait_logits(centres, period_ms=100.0), atol=1e-5)
    same, ident = ltgad.gait_steps(centres, 25.0)
    np.testing.assert_array_equal(same, centres)
    assert ident.tolist() == list(range(80))
    with pytest.raises(ValueError, match=r"expected shape \(F, 4\)"):
        ltgad.gait_steps(np.zeros((3, 2), np.float32), 25.0)


def _python(code: str, cwd: Path, **env: str) -> subprocess.CompletedProcess:
    """`code` run by this interpreter in `cwd`, without $LTGAD_MODELS unless given."""
    environ = {k: v for k, v in os.environ.items() if k != "LTGAD_MODELS"}
    return subprocess.run(
        [sys.executable, "-c", code],
        cwd=cwd,
        env={**environ, **env},
        capture_output=True,
        text=True,
        timeout=120,
    )


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_the_package_ships_the_repositorys_models():
    shipped = PACKAGE / "models"
    for name in ("model-spec.json", "tracker.onnx", "gait.onnx", "README.md"):
        assert (shipped / name).is_file(), f"{shipped / name} is missing from the installed package"
        assert _sha(shipped / name) == _sha(MODELS / name), f"{name}: the package's copy is stale"


def test_tracker_finds_its_models_from_any_working_directory(tmp_path):
    run = _python(
        "import ltgad, json; print(json.dumps(ltgad.Tracker().spec['tracker']['sha256']))", tmp_path
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().strip('"') in (MODELS / "model-spec.json").read_text()


def test_a_missing_model_directory_says_where_it_looked_and_what_to_do(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    run = _python("import ltgad; ltgad.Tracker()", tmp_path, LTGAD_MODELS=str(empty))
    assert run.returncode == 1
    assert f"$LTGAD_MODELS={empty}: no model-spec.json in it" in run.stderr, run.stderr
    with pytest.raises(ltgad.InferenceError, match="models=.*no model-spec.json") as info:
        ltgad.Tracker(models=empty)
    assert info.value.path == empty
    # A package without its models (a wheel built without them): the message says so.
    code = f"import ltgad; ltgad.__file__ = {str(empty / '__init__.py')!r}; ltgad.Tracker()"
    run = _python(code, tmp_path)
    assert run.returncode == 1
    assert "no models: this ltgad installation ships none" in run.stderr, run.stderr
    assert "LTGAD_MODELS=DIR" in run.stderr


def _rotate(points: np.ndarray, degrees: float) -> np.ndarray:
    a = np.radians(degrees)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return points @ r.T


def test_yaw_is_in_degrees_like_the_command_line():
    ranges = np.full(682, 800.0)
    ranges[300:360] = 600.0
    straight = ltgad.scan_to_points(ranges.astype(np.uint32))
    turned = ltgad.scan_to_points(ranges.astype(np.uint32), yaw_deg=30.0)
    # Counter-clockwise seen from above: x towards the user's left, y towards the user.
    np.testing.assert_allclose(turned, _rotate(straight, 30.0), atol=1e-9)
    # The tracker applies the same mounting to raw scans.
    mounted_tracker, by_hand_tracker = (
        ltgad.Tracker(models=MODELS, yaw_deg=30.0),
        ltgad.Tracker(models=MODELS),
    )
    [mounted] = mounted_tracker.push_scan(ranges) + mounted_tracker.reset()  # a one-scan segment
    [by_hand] = by_hand_tracker.push(turned) + by_hand_tracker.reset()
    assert mounted["decoded"] == by_hand["decoded"]
    for bad in (float("nan"), float("inf"), 180.5, -400.0):
        with pytest.raises(ValueError, match=r"yaw_deg must be a finite angle in \[-180, 180\]"):
            ltgad.Tracker(models=MODELS, yaw_deg=bad)
        with pytest.raises(ValueError, match="yaw_deg"):
            ltgad.scan_to_points([1000], yaw_deg=bad)
    with pytest.raises(TypeError, match="yaw"):
        ltgad.scan_to_points([1000], yaw=0.5)  # the old radians keyword is gone, not silently kept


def test_simulate_documents_every_option_and_none_keeps_the_default():
    import inspect

    options = [p for p in inspect.signature(ltgad.simulate).parameters.values() if p.kind is p.KEYWORD_ONLY]
    assert len(options) >= 18
    doc = ltgad.simulate.__doc__ or ""
    undocumented = [p.name for p in options if f"`{p.name}`" not in doc]
    assert not undocumented, f"simulate options missing from its docstring: {undocumented}"
    base = ltgad.simulate(40, seed=3)
    same = ltgad.simulate(40, seed=3, **{p.name: None for p in options if p.default is None})
    np.testing.assert_array_equal(base.points, same.points)
    assert not np.array_equal(ltgad.simulate(40, seed=3, noise_sigma=0.05).points, base.points)
    with pytest.raises(TypeError, match="bogus"):
        ltgad.simulate(10, bogus=1)


def test_simulated_walkers_stand_where_user_distance_says_with_the_points_a_laser_sees_there():
    def legs(walk) -> tuple[np.ndarray, np.ndarray]:
        hits = np.asarray(walk.leg_hits, dtype=float)
        return np.asarray(walk.centers)[:, 1::2].ravel(), hits.ravel()

    near_y, near_hits = legs(ltgad.simulate(400, seed=5, clean=True, user_distance=(0.45, 0.45)))
    far_y, far_hits = legs(ltgad.simulate(400, seed=5, clean=True, user_distance=(0.85, 0.85)))
    # the gait centre moves by 0.4 m; the legs swing about it
    assert abs((far_y.mean() - near_y.mean()) - 0.4) < 0.03, (near_y.mean(), far_y.mean())
    # points on a shin are spaced by the angular step times the range: about 0.53 times as many at 0.85 m
    ratio = far_hits[far_hits > 0].mean() / near_hits[near_hits > 0].mean()
    assert 0.4 < ratio < 0.7, ratio
    with pytest.raises(ltgad.SimulationError, match="gait.user_distance"):
        ltgad.simulate(10, user_distance=(0.9, 0.6))
