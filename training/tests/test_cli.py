"""The command line: evaluate's JSON shape and counts on a simulated recording."""

from __future__ import annotations

import json
from pathlib import Path

import ltgad
import pytest

from ltgad_train import data as D
from ltgad_train.__main__ import main
from ltgad_train.model import Bundle

TRACK = {"mean_cm", "median_cm", "p95_cm", "max_cm", "swap_rate", "frames"}
GAIT = {"accuracy", "precision", "recall", "f1", "frames"}


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("data") / "sim_walk"
    ltgad.write_recording(str(path), ltgad.simulate(120, seed=5))
    return path


def test_evaluate_json_shape(
    exported: tuple[Bundle, Path], recording: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, models = exported
    assert main(["evaluate", "--data", str(recording), "--models", str(models), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report) == {"tracking", "gait", "gait_from_annotations"}
    assert set(report["tracking"]) == TRACK
    assert set(report["gait"]) == GAIT and set(report["gait_from_annotations"]) == GAIT
    rec = ltgad.read_recording(str(recording))
    segs = D.recording_segments(rec, "tracking", name="sim_walk")
    assert report["tracking"]["frames"] == sum(int(s.labelled.sum()) for s in segs)
    assert report["gait"]["frames"] == sum(int((s.gait > 0).sum()) for s in segs)
    assert 0.0 <= report["gait"]["accuracy"] <= 1.0
    assert report["tracking"]["max_cm"] >= report["tracking"]["p95_cm"] >= report["tracking"]["median_cm"]


def test_evaluate_torch_matches_onnx(
    exported: tuple[Bundle, Path], recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from conftest import tiny_config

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
    assert main(["evaluate", "--data", str(recording), "--models", str(tmp_path), "--json"]) == 2
    assert "model-spec.json" in capsys.readouterr().err
