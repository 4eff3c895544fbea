"""ONNX export: round trip, PyTorch/onnxruntime parity, streaming, spec contents."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import onnx
import pytest
import torch
from conftest import tiny_bundle, tiny_config

from ltgad_train import data as D
from ltgad_train.config import to_dict
from ltgad_train.evaluate import OnnxRunner, TorchRunner
from ltgad_train.export import export, parity
from ltgad_train.model import Bundle


def test_parity_torch_vs_onnxruntime(exported: tuple[Bundle, Path], segments: list[D.Segment]) -> None:
    bundle, out = exported
    result = parity(bundle, out, [s.points for s in segments])
    assert result["grid_max_abs_diff"] <= 1e-4
    assert result["gait_max_abs_diff"] <= 1e-4


def test_frame_by_frame_equals_chunked(exported: tuple[Bundle, Path], segments: list[D.Segment]) -> None:
    _, out = exported
    runner = OnnxRunner(out)
    points = segments[0].points[:40]
    chunked = runner._stream("tracker", [D.rasters(points)])
    single = runner._stream("tracker", [D.rasters(points[i : i + 1]) for i in range(len(points))])
    np.testing.assert_allclose(single, chunked, atol=1e-5)
    centers = segments[0].centers[:40]
    np.testing.assert_allclose(
        runner._stream("gait", [centers[i : i + 1] for i in range(40)]), runner.gait(centers), atol=1e-5
    )


def test_state_is_carried_not_reset(exported: tuple[Bundle, Path], segments: list[D.Segment]) -> None:
    _, out = exported
    runner = OnnxRunner(out)
    points = segments[0].points[:20]
    streamed = runner._stream("tracker", [D.rasters(points[:10]), D.rasters(points[10:])])
    restarted = runner._stream("tracker", [D.rasters(points[10:])])
    assert np.abs(streamed[10:] - restarted).max() > 1e-3


def test_spec_describes_the_graphs(exported: tuple[Bundle, Path]) -> None:
    _, out = exported
    spec = json.loads((out / "model-spec.json").read_text())
    assert spec["format"] == "ltgad-model-spec" and spec["version"] == 1
    assert spec["raster"]["box"] == [-0.5, 0.5, 0.2, 1.2] and spec["raster"]["size"] == 112
    assert spec["gait_states"] == ["LDS", "LS/RW", "RDS", "RS/LW"]
    assert spec["metrics"] == {"note": "test"}
    for key, x, y, state in (("tracker", "raster", "grid", [1, 1, 294]), ("gait", "centers", "logits", [2, 1, 8])):
        entry = spec[key]
        model = onnx.load(str(out / entry["file"]))
        inputs = {i.name: [d.dim_param or d.dim_value for d in i.type.tensor_type.shape.dim] for i in model.graph.input}
        outputs = [o.name for o in model.graph.output]
        assert list(inputs) == [x, "h_in", "c_in"] and outputs == [y, "h_out", "c_out"]
        assert entry["input"]["name"] == x and entry["output"]["name"] == y
        assert [s["shape"] for s in entry["state"]] == [state, state]
        assert inputs["h_in"] == state
        assert isinstance(inputs[x][0], str)  # dynamic frame count
        assert not [i for i in model.graph.initializer if i.data_location == onnx.TensorProto.EXTERNAL]


def test_batchnorm_folding_is_exact() -> None:
    bundle = tiny_bundle(3)
    x = (torch.rand(5, 1, 112, 112) > 0.98).float()
    with torch.no_grad():
        before = bundle.cnn(x)
        folded = bundle.cnn.fold_batchnorm()
        assert not any(isinstance(m, torch.nn.BatchNorm2d) for m in folded.modules())
        torch.testing.assert_close(folded(x), before, atol=1e-5, rtol=1e-5)


def test_bidirectional_gait_is_refused(tmp_path: Path) -> None:
    cfg = tiny_config()
    cfg.gait.bidirectional = True
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)
    with pytest.raises(ValueError, match="bidirectional"):
        export(bundle, to_dict(cfg), tmp_path)
    centers = np.random.default_rng(0).uniform(-0.3, 0.9, (7, 4)).astype(np.float32)
    later = centers.copy()
    later[-1] += 0.2
    runner = TorchRunner(bundle)
    # the first frame's logits depend on the last frame: the model looks ahead, so it cannot stream
    assert np.abs(runner.gait(centers)[0] - runner.gait(later)[0]).max() > 1e-4
    cfg.gait.bidirectional = False
    causal = TorchRunner(Bundle(cfg.cnn, cfg.tracker, cfg.gait))
    np.testing.assert_array_equal(causal.gait(centers)[0], causal.gait(later)[0])
