"""The command line: evaluate's JSON shape and counts on a simulated recording."""

from __future__ import annotations

import json
from pathlib import Path

import ltgad
import pytest

from ltgad_train.__main__ import main
from ltgad_train.model import Bundle

TRACK = {"mean_cm", "median_cm", "p95_cm", "max_cm", "swap_rate", "frames"}
GAIT = {"accuracy", "precision", "recall", "f1", "frames"}


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("data") / "sim_walk"
    ltgad.write_recording(str(path), ltgad.simulate(120, seed=5))
    # two tracking segments with a gap of 20 frames inside the one gait segment: frames the gait labels cover
    # but the laser does not (as on real recordings)
    (path / "valid.txt").write_text("0 59\n80 119\n")
    return path


def _independent_reference(models: Path, recording: Path) -> dict[str, float]:
    """Tracking errors and gait accuracy recomputed from the raw files, onnxruntime and the binding's
    raster/decoder only (no ltgad_train code): the oracle for `evaluate`."""
    import numpy as np
    import onnxruntime as ort

    spec = json.loads((models / "model-spec.json").read_text())
    rec = ltgad.read_recording(str(recording))
    points, centers = np.asarray(rec.points), np.asarray(rec.centers)
    box = tuple(spec["raster"]["box"])
    tracker = ort.InferenceSession(str(models / "tracker.onnx"), providers=["CPUExecutionProvider"])
    gait = ort.InferenceSession(str(models / "gait.onnx"), providers=["CPUExecutionProvider"])

    def zeros(key: str) -> dict[str, np.ndarray]:
        return {s["input"]: np.zeros(s["shape"], np.float32) for s in spec[key]["state"]}

    errors, hits, frames, ds_true, ds_pred = [], 0, 0, 0, 0
    for start, end in rec.segments:
        raster = np.asarray(ltgad.rasterize(points[start : end + 1], box=box, size=112), np.float32)[:, None]
        grid = tracker.run(["grid"], {"raster": raster, **zeros("tracker")})[0]
        pred, _ = ltgad.decode_labels(grid, box=box)
        true = centers[start : end + 1]
        xs, ys = true[:, [0, 2]], true[:, [1, 3]]
        inside = ((xs > box[0]) & (xs < box[1]) & (ys > box[2]) & (ys < box[3])).all(1)
        errors.append(np.hypot(*(np.asarray(pred) - true).reshape(-1, 2, 2).transpose(2, 0, 1))[inside])
    codes = np.asarray(rec.gait)
    in_track = np.zeros(len(codes), bool)
    for start, end in rec.segments:
        in_track[start : end + 1] = True
    tracked_hits = tracked_frames = 0
    for start, end in rec.gait_segments:
        c = centers[start : end + 1].astype(np.float32)
        logits = gait.run(["logits"], {"centers": c, **zeros("gait")})[0]
        labelled = codes[start : end + 1] > 0
        right = logits.argmax(1) == codes[start : end + 1].astype(np.int64) - 1
        hits += int(right[labelled].sum())
        frames += int(labelled.sum())
        tracked = labelled & in_track[start : end + 1]
        tracked_hits += int(right[tracked].sum())
        tracked_frames += int(tracked.sum())
        ds_true += int(np.isin(codes[start : end + 1][labelled], (1, 3)).sum())  # file codes of LDS, RDS
        ds_pred += int(np.isin(logits.argmax(1)[labelled], (0, 2)).sum())
    e = np.concatenate(errors) * 100
    return {"mean_cm": e.mean(), "max_cm": e.max(), "frames": len(e), "accuracy": hits / frames, "gait_frames": frames,
            "ds_true": ds_true / frames, "ds_pred": ds_pred / frames,
            "tracked_accuracy": tracked_hits / tracked_frames, "tracked_gait_frames": tracked_frames}  # fmt: skip


def test_evaluate_json_matches_an_independent_computation(
    exported: tuple[Bundle, Path], recording: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, models = exported
    assert main(["evaluate", "--data", str(recording), "--models", str(models), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    sections = {"tracking", "gait", "gait_from_annotations", "gait_from_annotations_tracked", "double_support"}
    assert set(report) == sections
    assert set(report["tracking"]) == TRACK
    assert set(report["gait"]) == GAIT and set(report["gait_from_annotations"]) == GAIT
    assert set(report["gait_from_annotations_tracked"]) == GAIT
    ref = _independent_reference(models, recording)
    assert report["tracking"]["frames"] == ref["frames"]
    assert report["tracking"]["mean_cm"] == pytest.approx(ref["mean_cm"], abs=1e-4)
    assert report["tracking"]["max_cm"] == pytest.approx(ref["max_cm"], abs=1e-4)
    assert report["gait_from_annotations"]["frames"] == ref["gait_frames"]
    assert report["gait_from_annotations"]["accuracy"] == pytest.approx(ref["accuracy"], abs=1e-9)
    # the same graph outputs, scored on the frames inside tracking segments only (the gap's 20 frames left out)
    assert ref["tracked_gait_frames"] == ref["gait_frames"] - 20
    assert report["gait_from_annotations_tracked"]["frames"] == ref["tracked_gait_frames"]
    assert report["gait_from_annotations_tracked"]["accuracy"] == pytest.approx(ref["tracked_accuracy"], abs=1e-9)
    ds = report["double_support"]["from_annotations"]
    assert ds["frames"] == ref["gait_frames"]
    assert 0 < ref["ds_true"] < 1, "the walk must have double support and single support"
    assert ds["annotated"] == pytest.approx(ref["ds_true"], abs=1e-9)
    assert ds["predicted"] == pytest.approx(ref["ds_pred"], abs=1e-9)


def test_evaluate_torch_matches_onnx(
    exported: tuple[Bundle, Path], recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from tiny_models import tiny_config

    from ltgad_train.config import to_dict
    from ltgad_train.model import save_checkpoint

    bundle, models = exported
    save_checkpoint(tmp_path / "m.pt", bundle, to_dict(tiny_config()))
    main(["evaluate", "--data", str(recording), "--models", str(models), "--json"])
    onnx_report = json.loads(capsys.readouterr().out)
    main(["evaluate", "--data", str(recording), "--torch", str(tmp_path / "m.pt"), "--json", "--plots", str(tmp_path)])
    torch_report = json.loads(capsys.readouterr().out)
    assert torch_report["tracking"]["mean_cm"] == pytest.approx(onnx_report["tracking"]["mean_cm"], abs=1e-3)
    assert (tmp_path / "error_cdf.png").stat().st_size > 1000


def test_evaluate_reports_missing_models(tmp_path: Path, recording: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["evaluate", "--data", str(recording), "--models", str(tmp_path), "--json"]) == 1  # runtime error
    assert "model-spec.json" in capsys.readouterr().err


def test_malformed_spec_names_the_file_and_field(
    exported: tuple[Bundle, Path], recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, models = exported
    spec = json.loads((models / "model-spec.json").read_text())
    del spec["gait"]["output"]["name"]
    (tmp_path / "model-spec.json").write_text(json.dumps(spec))
    assert main(["evaluate", "--data", str(recording), "--models", str(tmp_path), "--json"]) == 1
    err = capsys.readouterr().err
    assert str(tmp_path / "model-spec.json") in err and "'gait.output.name'" in err
    (tmp_path / "model-spec.json").write_text("{not json")
    assert main(["evaluate", "--data", str(recording), "--models", str(tmp_path), "--json"]) == 1
    assert "not valid JSON" in capsys.readouterr().err


def test_usage_errors_exit_with_2(recording: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["train", "--out", "unused", "--set", "cnn.filterz=3"]) == 2
    assert "no field 'filterz'" in capsys.readouterr().err
    assert main(["evaluate", "--cnn-only", "--data", str(recording)]) == 2
    assert main(["evaluate"]) == 2
    assert "nothing to evaluate" in capsys.readouterr().err
