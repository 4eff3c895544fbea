"""ONNX export: round trip, PyTorch/onnxruntime parity, streaming, spec contents."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import ltgad
import numpy as np
import onnx
import pytest
import torch
from tiny_models import tiny_bundle, tiny_config

from ltgad_train import data as D
from ltgad_train.config import REPO_ROOT, GaitConfig, to_dict
from ltgad_train.evaluate import OnnxRunner, TorchRunner
from ltgad_train.export import export, parity, strip_provenance
from ltgad_train.model import Bundle, GaitNet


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


def _provenance(path: Path) -> list[str]:
    """What in an ONNX file names the exporting machine: source paths, stack traces, per-node metadata."""
    data = path.read_bytes()
    found = [m.decode() for m in (b"stack_trace", b'File "', b".py", str(REPO_ROOT).encode()) if m in data]
    model = onnx.load(str(path))
    if any(n.metadata_props or n.doc_string for n in model.graph.node):
        found.append("node metadata")
    return found


def test_exported_graphs_name_no_source_path(exported: tuple[Bundle, Path]) -> None:
    _, out = exported
    for name in ("tracker.onnx", "gait.onnx"):
        assert _provenance(out / name) == [], name


def test_shipped_graphs_name_no_source_path_and_match_their_spec() -> None:
    models = REPO_ROOT / "models"
    spec = json.loads((models / "model-spec.json").read_text())
    for key in ("tracker", "gait"):
        path = models / spec[key]["file"]
        assert _provenance(path) == [], path
        assert hashlib.sha256(path.read_bytes()).hexdigest() == spec[key]["sha256"], path


def test_stripping_keeps_the_weights_and_outputs(exported: tuple[Bundle, Path], tmp_path: Path) -> None:
    import onnxruntime as ort

    _, out = exported
    model = onnx.load(str(out / "gait.onnx"))
    node = model.graph.node[0]
    node.doc_string = "File /somewhere/model.py"
    node.metadata_props.add(key="pkg.torch.onnx.stack_trace", value='File "/home/x/model.py", line 1')
    dirty = tmp_path / "dirty.onnx"
    onnx.save(model, str(dirty))
    assert _provenance(dirty)
    clean = tmp_path / "clean.onnx"
    onnx.save(strip_provenance(onnx.load(str(dirty))), str(clean))
    assert _provenance(clean) == []
    a, b = onnx.load(str(dirty)), onnx.load(str(clean))
    assert [t.SerializeToString() for t in a.graph.initializer] == [t.SerializeToString() for t in b.graph.initializer]
    feeds = {"centers": np.random.default_rng(0).uniform(-0.3, 0.9, (9, 4)).astype(np.float32)}
    feeds |= {i.name: np.zeros([d.dim_value for d in i.type.tensor_type.shape.dim], np.float32)
              for i in a.graph.input[1:]}  # fmt: skip
    ya = ort.InferenceSession(str(dirty), providers=["CPUExecutionProvider"]).run(None, feeds)
    yb = ort.InferenceSession(str(clean), providers=["CPUExecutionProvider"]).run(None, feeds)
    for x, y in zip(ya, yb, strict=True):
        np.testing.assert_array_equal(x, y)


def _strict_json(text: str) -> object:
    def refuse(token: str) -> None:
        raise ValueError(f"not JSON: {token}")

    return json.loads(text, parse_constant=refuse)


def test_spec_is_valid_json_when_a_metric_has_no_frames(tmp_path: Path) -> None:
    bundle = tiny_bundle(1)
    export(bundle, to_dict(tiny_config()), tmp_path, extra={"metrics": {"gait": {"accuracy": float("nan")}}})
    spec = _strict_json((tmp_path / "model-spec.json").read_text())
    assert spec["metrics"]["gait"]["accuracy"] is None


def test_shipped_spec_is_valid_json() -> None:
    _strict_json((REPO_ROOT / "models" / "model-spec.json").read_text())


def test_per_walk_normalisation_streams_and_ignores_the_walks_scale(tmp_path: Path) -> None:
    cfg = tiny_config()
    cfg.gait.inputs, cfg.gait.walk_window = "relative", 16
    torch.manual_seed(0)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    t = np.linspace(0, 12, 120, dtype=np.float32)
    walk = np.stack([-0.07 + 0 * t, 0.6 + 0.15 * np.sin(t), 0.07 + 0 * t, 0.6 - 0.15 * np.sin(t)], -1)
    longer = walk.copy()
    longer[:, [1, 3]] = 0.6 + 2 * (walk[:, [1, 3]] - 0.6)  # steps twice as long, same rhythm
    g = bundle.gait
    seqs = [g.with_past(torch.from_numpy(w)[None], g.past_state(1)) for w in (walk, longer)]
    z = [g.walk_scores(seq, len(walk))[0].numpy() for seq in seqs]
    np.testing.assert_allclose(z[0][16:, 1], z[1][16:, 1], atol=1e-4)  # a full window: the same z-scores
    assert np.abs(z[0][16:, 1]).max() > 1.0  # and they are not a constant
    spec = export(bundle, to_dict(cfg), tmp_path)
    assert [s["input"] for s in spec["gait"]["state"]] == ["h_in", "c_in", "past_in"]
    assert spec["gait"]["state"][2]["shape"] == [1, 15, 5]
    runner = OnnxRunner(tmp_path)
    whole = TorchRunner(bundle).gait(walk)
    np.testing.assert_allclose(runner.gait(walk), whole, atol=1e-5)
    frames = [walk[i : i + 1].astype(np.float32) for i in range(len(walk))]
    np.testing.assert_allclose(runner._stream("gait", frames), whole, atol=1e-5)  # one step at a time, state carried
    # the Rust runtime (through the binding) takes the third state tensor from the spec like the other two
    rust = np.asarray(ltgad.Tracker(models=tmp_path).gait_logits(walk))
    np.testing.assert_allclose(rust, whole, atol=1e-4)


@pytest.mark.parametrize("walk_window", [0, 16])
def test_leg_velocities_stream_and_read_a_steady_drift(tmp_path: Path, walk_window: int) -> None:
    cfg = tiny_config()
    cfg.gait.inputs, cfg.gait.walk_window, cfg.gait.velocity_lag = "relative", walk_window, 4
    torch.manual_seed(0)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    g = bundle.gait
    t = np.arange(60, dtype=np.float32)
    walk = np.stack([-0.07 + 0 * t, 0.5 + 0.005 * t, 0.07 + 0 * t, 0.6 - 0.0025 * t], -1)  # +0.2, -0.1 m/s along y
    v = g.velocities(g.with_past(torch.from_numpy(walk)[None], g.past_state(1)), len(walk))[0].numpy()
    np.testing.assert_array_equal(v[:4], 0)  # no earlier step yet: nothing measured
    np.testing.assert_allclose(v[4:], np.tile([0, 0.2 / 0.5, 0, -0.1 / 0.5], (56, 1)), atol=1e-4)
    spec = export(bundle, to_dict(cfg), tmp_path)
    assert [s["input"] for s in spec["gait"]["state"]] == ["h_in", "c_in", "past_in"]
    assert spec["gait"]["state"][2]["shape"] == [1, max(walk_window - 1, 4), 5]
    assert "velocity over the last 4 graph steps" in spec["gait"]["input"]["features"]
    whole = TorchRunner(bundle).gait(walk)
    runner = OnnxRunner(tmp_path)
    frames = [walk[i : i + 1] for i in range(len(walk))]
    np.testing.assert_allclose(runner._stream("gait", frames), whole, atol=1e-5)  # one step at a time, state carried
    np.testing.assert_allclose(np.asarray(ltgad.Tracker(models=tmp_path).gait_logits(walk)), whole, atol=1e-4)


def test_walk_relative_velocities_stream_and_read_alike_at_any_speed(tmp_path: Path) -> None:
    cfg = tiny_config()
    cfg.gait.inputs, cfg.gait.velocity_lag, cfg.gait.speed_window = "relative", 4, 20
    torch.manual_seed(0)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    g = bundle.gait
    assert g.past == 4 + 19
    t = np.arange(120, dtype=np.float32) * 0.025
    walk = np.stack([-0.07 + 0 * t, 0.6 + 0.15 * np.sin(4 * t), 0.07 + 0 * t, 0.6 - 0.15 * np.sin(4 * t)], -1)
    faster = walk.copy()
    faster[:, [1, 3]] = 0.6 + 2 * (walk[:, [1, 3]] - 0.6)  # the same rhythm, the legs twice as fast

    def relative(w: np.ndarray) -> np.ndarray:
        return g.relative_velocities(g.with_past(torch.from_numpy(w)[None], g.past_state(1)), len(w))[1][0].numpy()

    r, rf = relative(walk), relative(faster)
    np.testing.assert_array_equal(r[:4], 0)  # no earlier step yet: nothing measured
    np.testing.assert_allclose(r[4:], rf[4:], atol=1e-5)  # divided by the walk's own speed: alike
    assert np.abs(r[30:, 1]).max() > 1.0  # and not a constant
    v = g.velocities(g.with_past(torch.from_numpy(walk)[None], g.past_state(1)), len(walk))[0].numpy()
    speed = (np.linalg.norm(v[5:25, 0:2], axis=1) + np.linalg.norm(v[5:25, 2:4], axis=1)) / 2  # steps 5-24
    np.testing.assert_allclose(r[24], v[24] / speed.mean(), rtol=1e-4)  # step 24's window: its 20 steps 5-24
    still = np.tile(walk[:1], (40, 1))  # a patient standing still: divided by the floor, not by zero
    assert np.isfinite(relative(still)).all() and not relative(still).any()
    spec = export(bundle, to_dict(cfg), tmp_path)
    assert spec["gait"]["state"][2]["shape"] == [1, 23, 5]
    assert "mean speed over the last 20 graph steps" in spec["gait"]["input"]["features"]
    whole = TorchRunner(bundle).gait(walk)
    frames = [walk[i : i + 1] for i in range(len(walk))]
    np.testing.assert_allclose(OnnxRunner(tmp_path)._stream("gait", frames), whole, atol=1e-5)
    np.testing.assert_allclose(np.asarray(ltgad.Tracker(models=tmp_path).gait_logits(walk)), whole, atol=1e-4)


def test_walk_relative_velocities_need_the_velocities() -> None:
    with pytest.raises(ValueError, match=r"gait\.speed_window"):
        GaitNet(GaitConfig(velocity_lag=0, speed_window=20))


def _conv_multiply_adds(cnn: torch.nn.Module) -> int:
    """Multiply-adds of the convolutions of `cnn.features` on one 112 x 112 raster (twice with mirror averaging)."""
    total, x = 0, torch.zeros(1, 1, 112, 112)
    for layer in cnn.features:
        y = layer(x)
        if isinstance(layer, torch.nn.Conv2d):
            k = layer.kernel_size[0] * layer.kernel_size[1]
            total += y.numel() * layer.in_channels // layer.groups * k
        x = y
    return total * (2 if getattr(cnn, "mirror_average", False) else 1)


def test_a_smaller_first_conv_and_fewer_28_px_convs_keep_the_grid_aligned_and_cost_less() -> None:
    from ltgad_train.config import CNNConfig
    from ltgad_train.model import CNN

    shipped = _conv_multiply_adds(CNN(CNNConfig()))
    assert 10e6 < shipped < 11e6, shipped
    small = CNN(CNNConfig(conv1_kernel=5, convs28=1, mirror_average=True)).eval()
    # conv 1: 2.46 -> 1.25 M, two 1.8 M convs fewer; both orientations: 2 x 5.77 M, within the 16.7 M budget
    assert 11.0e6 < _conv_multiply_adds(small) < 12.0e6, _conv_multiply_adds(small)
    assert small(torch.zeros(2, 1, 112, 112)).shape == (2, 294)
    # a leg's points at the centre of grid cell (row 2, col 5) reach that cell's feature most (16 px per cell)
    features = small.features.eval()
    x = torch.zeros(1, 1, 112, 112)
    x[..., 2 * 16 + 6 : 2 * 16 + 10, 5 * 16 + 6 : 5 * 16 + 10] = 1
    with torch.no_grad():
        for m in features.modules():
            if isinstance(m, torch.nn.Conv2d):
                m.weight.fill_(0.01)
                m.bias.zero_()
        f = features(x)[0, 0]
    assert f.shape == (7, 7) and divmod(int(f.argmax()), 7) == (2, 5)
    for bad in ({"conv1_kernel": 4}, {"convs28": 0}):
        with pytest.raises(ValueError, match=r"cnn\.conv1_kernel"):
            CNN(CNNConfig(**bad))


def test_separable_conv2_costs_less_folds_exactly_and_runs_in_onnxruntime(tmp_path: Path) -> None:
    from onnxruntime import InferenceSession

    from ltgad_train.config import CNNConfig
    from ltgad_train.model import CNN

    torch.manual_seed(0)
    full, sep = CNN(CNNConfig(conv2="full")).eval(), CNN(CNNConfig(conv2="separable")).eval()
    macs = _conv_multiply_adds(full), _conv_multiply_adds(sep)
    assert 15.5e6 < macs[0] < 16.5e6 and macs[0] - macs[1] > 5.5e6, macs  # conv 2: 7.2 -> 1.3 M
    pooled = CNN(CNNConfig(conv2="pooled")).eval()
    assert _conv_multiply_adds(pooled) < macs[0] - 5e6  # conv 2 at 28 x 28: 7.2 -> 1.8 M
    assert pooled(torch.zeros(1, 1, 112, 112)).shape == (1, 294)
    x = (torch.rand(3, 1, 112, 112) > 0.98).float()
    with torch.no_grad():
        for m in sep.modules():  # running statistics other than the identity, so folding has work to do
            if isinstance(m, torch.nn.BatchNorm2d):
                m.running_mean.uniform_(-0.5, 0.5)
                m.running_var.uniform_(0.5, 2.0)
        before = sep(x)
        folded = sep.fold_batchnorm()
        assert not any(isinstance(m, torch.nn.BatchNorm2d) for m in folded.modules())
        torch.testing.assert_close(folded(x), before, atol=1e-5, rtol=1e-5)
    path = tmp_path / "cnn.onnx"
    torch.onnx.export(folded, x[:1], path, dynamo=False, input_names=["raster"])
    out = InferenceSession(str(path), providers=["CPUExecutionProvider"]).run(None, {"raster": x[:1].numpy()})[0]
    np.testing.assert_allclose(out, before[:1].numpy(), atol=1e-4)
    with pytest.raises(ValueError, match=r"cnn\.conv2"):
        CNN(CNNConfig(conv2="depthwise"))
    with pytest.raises(ValueError, match=r"cnn\.conv2"):
        CNN(CNNConfig(conv2="separable", head="fc"))


def test_gated_tracker_exports_its_gate_and_keeps_parity(tmp_path: Path, segments: list[D.Segment]) -> None:
    bundle = tiny_bundle(2)
    points = segments[0].points
    with torch.no_grad():
        cnn = TorchRunner(bundle, cnn_only=True).track(points)  # (T, 294)
        plain = TorchRunner(bundle).track(points)
    sure = cnn.reshape(len(cnn), 49, 2, 3)[..., 0].max(1)  # (T, 2) each leg's best confidence
    cfg = tiny_config()
    cfg.tracker.gate = bundle.rnn.gate = float(np.median(sure))  # the gate acts on about half the legs
    export(bundle, to_dict(cfg), tmp_path)
    gated = OnnxRunner(tmp_path).track(points).reshape(len(cnn), 49, 2, 3)
    for source, legs in [(cnn, sure >= cfg.tracker.gate), (plain, sure < cfg.tracker.gate)]:
        assert 0 < legs.sum() < legs.size
        np.testing.assert_allclose(
            gated.transpose(0, 2, 1, 3)[legs], source.reshape(gated.shape).transpose(0, 2, 1, 3)[legs], atol=1e-4
        )
    spec = json.loads((tmp_path / "model-spec.json").read_text())
    assert spec["config"]["tracker"]["gate"] == spec["tracker"]["gate"] == cfg.tracker.gate


def test_mirror_averaged_cnn_is_equivariant_and_keeps_parity_in_both_runtimes(
    tmp_path: Path, segments: list[D.Segment]
) -> None:
    from ltgad_train.model import mirror_grid

    seg = segments[0]
    points = seg.points[:40]
    mirrored = np.asarray(ltgad.mirror(points, seg.centers[:40], seg.gait[:40])[0], np.float32)
    bundle = tiny_bundle(3)

    def cnn_grids(x: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return TorchRunner(bundle, cnn_only=True).track(x)

    def mirrored_back(grid: np.ndarray) -> np.ndarray:
        return mirror_grid(torch.from_numpy(grid)).numpy()

    plain, plain_of_mirror = cnn_grids(points), cnn_grids(mirrored)
    assert np.abs(mirrored_back(plain_of_mirror) - plain).max() > 1e-2  # a random CNN is not equivariant
    cfg = tiny_config()
    cfg.cnn.mirror_average = bundle.cnn.mirror_average = True
    averaged = cnn_grids(points)
    np.testing.assert_allclose(mirrored_back(cnn_grids(mirrored)), averaged, atol=1e-5)
    # the mean of the frame's grid and the mirrored grid of its mirror image
    np.testing.assert_allclose(averaged, 0.5 * (plain + mirrored_back(plain_of_mirror)), atol=1e-5)
    bundle.cnn.train()  # training runs the frames alone: one pass, the batch's own BatchNorm statistics
    x = torch.from_numpy(D.rasters(points[:8]))
    with torch.no_grad():  # the same dropout draws for both
        torch.manual_seed(1)
        trained = bundle.cnn(x)
        torch.manual_seed(1)
        np.testing.assert_allclose(trained, bundle.cnn.head(bundle.cnn.features(x)), atol=1e-6)
    bundle.cnn.eval()
    export(bundle, to_dict(cfg), tmp_path)
    torch_grid = TorchRunner(bundle).track(points)
    np.testing.assert_allclose(OnnxRunner(tmp_path).track(points), torch_grid, atol=1e-4)
    rust = ltgad.Tracker(models=tmp_path, smoothing_ms=0)
    rust_grid = np.stack([np.asarray(rust.push(p[np.isfinite(p).all(1)])[0]["grid"]) for p in points])
    np.testing.assert_allclose(rust_grid, torch_grid, atol=1e-4)
    spec = json.loads((tmp_path / "model-spec.json").read_text())
    assert spec["config"]["cnn"]["mirror_average"] is True
