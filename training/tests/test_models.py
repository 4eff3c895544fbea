"""The shipped models: the files are the ones the spec names, the runtime contract holds, and they
reproduce the model card's numbers on one real recording."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import onnx
import pytest

from ltgad_train.config import REPO_ROOT, GaitConfig, resolve_data
from ltgad_train.evaluate import OnnxRunner, evaluate, load_recordings
from ltgad_train.model import GaitNet

MODELS = REPO_ROOT / "models"
SPEC = json.loads((MODELS / "model-spec.json").read_text())
REAL = Path(os.environ.get("LTGAD_REAL_DATA", resolve_data("../shared/data/ltgad-real")))
RECORDING = "p1_2.a"


def _dims(value_info: onnx.ValueInfoProto) -> list:
    return [d.dim_param or d.dim_value for d in value_info.type.tensor_type.shape.dim]


@pytest.mark.parametrize("key", ["tracker", "gait"])
def test_files_match_the_spec_sha256(key: str) -> None:
    entry = SPEC[key]
    assert hashlib.sha256((MODELS / entry["file"]).read_bytes()).hexdigest() == entry["sha256"]


def test_graphs_keep_the_runtime_contract() -> None:
    assert SPEC["raster"]["box"] == [-0.5, 0.5, 0.2, 1.2] and SPEC["raster"]["size"] == 112
    assert (SPEC["grid"]["cells"], SPEC["grid"]["values_per_cell"], SPEC["grid"]["values"]) == (7, 6, 294)
    # the gait graph keeps its last steps' centres for the leg velocities (`past`, after the recurrent state)
    past = ["past"] if GaitNet(GaitConfig(**SPEC["config"]["gait"])).past else []
    for key, x, x_shape, y, y_shape, names in (
        ("tracker", "raster", [1, 112, 112], "grid", [294], ["h", "c"]),
        ("gait", "centers", [4], "logits", [4], ["h", "c", *past]),
    ):
        graph = onnx.load(str(MODELS / SPEC[key]["file"])).graph
        inputs = {i.name: _dims(i) for i in graph.input}
        outputs = {o.name: _dims(o) for o in graph.output}
        states = SPEC[key]["state"]
        assert [s["input"] for s in states] == [f"{n}_in" for n in names]
        assert [s["output"] for s in states] == [f"{n}_out" for n in names]
        assert list(inputs) == [x, *(f"{n}_in" for n in names)] and list(outputs) == [y, *(f"{n}_out" for n in names)]
        assert inputs[x][1:] == x_shape and outputs[y][1:] == y_shape and isinstance(inputs[x][0], str)
        for s in states:
            assert inputs[s["input"]] == s["shape"] == outputs[s["output"]]
        assert all(i.type.tensor_type.elem_type == onnx.TensorProto.FLOAT for i in graph.input)


def test_models_reproduce_the_card_on_a_real_recording() -> None:
    path = REAL / RECORDING
    if not path.is_dir():
        if os.environ.get("LTGAD_REQUIRE_REAL_DATA") == "1":
            pytest.fail(f"{path}: real recordings required (LTGAD_REQUIRE_REAL_DATA=1) but absent")
        pytest.skip(f"{path}: real recordings absent (set LTGAD_REAL_DATA)")
    report, _ = evaluate(OnnxRunner(MODELS), load_recordings([str(path)]))
    card = SPEC["metrics"]["real_training_data"]["per_recording"][RECORDING]
    assert report["tracking"]["frames"] == card["tracking"]["frames"]
    assert report["tracking"]["mean_cm"] == pytest.approx(card["tracking"]["mean_cm"], abs=0.05)
    assert report["tracking"]["max_cm"] == pytest.approx(card["tracking"]["max_cm"], abs=0.05)
    assert report["gait"]["accuracy"] == pytest.approx(card["gait"]["accuracy"], abs=0.005)
