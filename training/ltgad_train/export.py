"""ONNX export of the tracker and gait models plus the model spec the runtime validates.

Both models are stream models: they take T consecutive frames (T = 1 at run
time, any T for batch evaluation) and the recurrent state as named inputs,
and return the outputs and the new state:

    tracker.onnx: raster [T, 1, 112, 112], h_in [1, 1, 294], c_in [1, 1, 294] -> grid [T, 294], h_out, c_out
    gait.onnx:    centers [T, 4],         h_in [L, 1, H],   c_in [L, 1, H]   -> logits [T, 4], h_out, c_out

(GRU variants have no c_in / c_out.) BatchNorm is folded into the
convolutions, so the exported CNN is exactly the eval-mode network.
"""

from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path
from typing import Any

import ltgad
import numpy as np
import onnx
import torch
from torch import nn

from .config import json_safe, to_dict
from .evaluate import GAIT_PERIOD_MS, OnnxRunner, TorchRunner
from .model import Bundle, parameter_count

SPEC_FORMAT = "ltgad-model-spec"
SPEC_VERSION = 1


class _Stream(nn.Module):
    """Flat-signature wrapper for export: (x, h_in, c_in) -> (y, h_out, c_out)."""

    def __init__(self, model: nn.Module, batch_axis: bool) -> None:
        super().__init__()
        self.model = model
        self.batch_axis = batch_axis  # the model wants (1, T, ...) and returns (1, T, ...)

    def step(self, x: torch.Tensor, state: tuple[torch.Tensor, ...]) -> tuple[torch.Tensor, ...]:
        if self.batch_axis:
            y, new = self.model(x.unsqueeze(0), state)
            return (y.squeeze(0), *new)
        y, new = self.model(x, state)
        return (y, *new)

    def forward(self, x: torch.Tensor, h_in: torch.Tensor, c_in: torch.Tensor) -> tuple[torch.Tensor, ...]:
        return self.step(x, (h_in, c_in))


class _StreamGRU(_Stream):
    """Flat-signature wrapper for export: (x, h_in) -> (y, h_out)."""

    def forward(self, x: torch.Tensor, h_in: torch.Tensor) -> tuple[torch.Tensor, ...]:  # type: ignore[override]
        return self.step(x, (h_in,))


class _StreamPast(_Stream):
    """Flat-signature wrapper for a gait model that keeps earlier steps (per-walk normalisation, velocities):
    (x, h_in, c_in, past_in) -> (y, h_out, c_out, past_out)."""

    def forward(  # type: ignore[override]
        self, x: torch.Tensor, h_in: torch.Tensor, c_in: torch.Tensor, past_in: torch.Tensor
    ) -> tuple[torch.Tensor, ...]:
        return self.step(x, (h_in, c_in, past_in))


class _StreamPastGRU(_Stream):
    """Flat-signature wrapper for a GRU gait model that keeps earlier steps: (x, h_in, past_in) ->
    (y, h_out, past_out)."""

    def forward(self, x: torch.Tensor, h_in: torch.Tensor, past_in: torch.Tensor) -> tuple[torch.Tensor, ...]:  # type: ignore[override]
        return self.step(x, (h_in, past_in))


def strip_provenance(model: onnx.ModelProto) -> onnx.ModelProto:
    """Remove what the exporter records about the exporting machine, in place: every node's, value's and
    function's metadata (stack traces with absolute source paths, FX node text, module names) and doc strings.

    Names, operators, attributes and initialisers (the weights) are untouched, so the graph computes exactly
    what it computed before."""

    def clear(*protos: Any) -> None:
        for p in protos:
            p.ClearField("doc_string")
            del p.metadata_props[:]

    def graph(g: onnx.GraphProto) -> None:
        clear(g, *g.input, *g.output, *g.value_info, *g.initializer, *g.node)
        for n in g.node:
            for a in n.attribute:
                a.ClearField("doc_string")
                if a.HasField("g"):
                    graph(a.g)
                for sub in a.graphs:
                    graph(sub)

    clear(model)
    graph(model.graph)
    for f in model.functions:
        clear(f, *f.node)
    return model


def strip_file(path: Path) -> None:
    """`strip_provenance` on an ONNX file, rewritten in place (atomic rename)."""
    model = strip_provenance(onnx.load(str(path)))
    tmp = path.with_suffix(path.suffix + ".tmp")
    onnx.save(model, str(tmp))
    tmp.replace(path)


def _state_names(rnn: nn.RNNBase) -> list[tuple[str, str]]:
    return [("h_in", "h_out"), ("c_in", "c_out")] if isinstance(rnn, nn.LSTM) else [("h_in", "h_out")]


def _export_stream(
    model: nn.Module, rnn: nn.RNNBase, example: torch.Tensor, names: tuple[str, str], path: Path, batch_axis: bool
) -> dict[str, Any]:
    """Export one stream model with dynamic T; returns its spec entry."""
    lstm = isinstance(rnn, nn.LSTM)
    states = [torch.zeros(rnn.num_layers, 1, rnn.hidden_size) for _ in _state_names(rnn)]
    state_names = _state_names(rnn)
    if getattr(model, "past", 0):  # the earlier steps the gait inputs need, after the recurrent state
        states.append(model.past_state(1))
        state_names.append(("past_in", "past_out"))
        wrapper = (_StreamPast if lstm else _StreamPastGRU)(model, batch_axis).eval()
    else:
        wrapper = (_Stream if lstm else _StreamGRU)(model, batch_axis).eval()
    input_names = [names[0]] + [i for i, _ in state_names]
    output_names = [names[1]] + [o for _, o in state_names]
    frames = torch.export.Dim("frames", min=1, max=100_000)
    dynamic = {"x": {0: frames}, **{i: None for i, _ in state_names}}
    onnx_program = torch.onnx.export(
        wrapper,
        (example, *states),
        dynamo=True,
        input_names=input_names,
        output_names=output_names,
        dynamic_shapes=dynamic,
        external_data=False,
        optimize=True,
    )
    onnx_program.save(str(path), external_data=False)
    strip_file(path)  # no stack traces or source paths of the exporting machine in a shipped file
    with torch.no_grad():
        y = wrapper(example, *states)[0]
    return {
        "file": path.name,
        "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
        "input": {"name": names[0], "shape": ["frames", *example.shape[1:]], "dtype": "float32"},
        "output": {"name": names[1], "shape": ["frames", *y.shape[1:]], "dtype": "float32"},
        "state": [
            {"input": i, "output": o, "shape": list(t.shape), "dtype": "float32", "initial": "zeros"}
            for (i, o), t in zip(state_names, states, strict=True)
        ],
        "parameters": parameter_count(model),
    }


def export(bundle: Bundle, config: dict[str, Any], out: Path, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """Write tracker.onnx, gait.onnx and model-spec.json into `out`; returns the spec."""
    if bundle.gait.rnn.bidirectional:
        raise ValueError("a bidirectional gait model cannot stream frame by frame; export a unidirectional one")
    out.mkdir(parents=True, exist_ok=True)
    b = copy.deepcopy(bundle).eval()
    b.cnn.fold_batchnorm()
    tracker_spec = _export_stream(
        b.tracker(),
        b.rnn.rnn,
        torch.zeros(2, 1, ltgad.RASTER_SIZE, ltgad.RASTER_SIZE),
        ("raster", "grid"),
        out / "tracker.onnx",
        batch_axis=False,
    )
    tracker_spec["input"]["values"] = "binary occupancy (0 or 1) from ltgad rasterize, row 0 = y_max, col 0 = x_min"
    gait_spec = _export_stream(
        b.gait, b.gait.rnn, torch.zeros(2, 4), ("centers", "logits"), out / "gait.onnx", batch_axis=True
    )
    # the period of the real recordings the gait stage learns from (the LTGAD database's 40 Hz); the runtime
    # steps the graph once per period whatever the sensor's scan period
    gait_spec["frame_period_ms"] = GAIT_PERIOD_MS
    # graph steps by which the output lags the input: step t's phase is the output at step t + delay_steps (batch
    # tracking reads it in place; the live pipeline holds each frame back until its phase is there)
    gait_spec["delay_steps"] = b.gait.delay
    gait_spec["input"]["values"] = "decoded leg centres in metres (x_right, y_right, x_left, y_left), walker frame"
    gait_spec["output"]["values"] = "unnormalised scores of the gait classes (softmax for probabilities)"
    gait_spec["input"]["features"] = (
        "computed inside the graph: (x_left - x_right, y_left - y_right), normalised (independent of where in the "
        "box the patient walks)"
        if b.gait.relative
        else "the four centres, normalised inside the graph"
    )
    if b.gait.walk_window:
        gait_spec["input"]["features"] += (
            f"; with the same separation z-scored by its mean and spread over the last {b.gait.walk_window} graph steps"
        )
    if b.gait.velocity_lag:
        gait_spec["input"]["features"] += (
            f"; with each leg's velocity over the last {b.gait.velocity_lag} graph steps (m/s, zero before a "
            "segment's start)"
        )
    if b.gait.speed_window:
        gait_spec["input"]["features"] += (
            f"; with the same velocities divided by the legs' mean speed over the last {b.gait.speed_window} graph "
            "steps"
        )
    if b.gait.past:
        gait_spec["input"]["features"] += (
            f" (state past_in/past_out: the last {b.gait.past} steps' centres and 1 each, zeros before a segment's "
            "start)"
        )
    tracker_spec["cnn_head"] = config["cnn"].get("head", "fc")  # fc (thesis) | conv (cell-aligned, per cell)
    tracker_spec["cnn_conv2"] = config["cnn"].get("conv2", "full")  # full | separable | pooled
    # inside the graph: a leg whose best CNN cell is at least this confident keeps the CNN's values (0: off);
    # read from the exported module, so the spec says what the graph does
    tracker_spec["gate"] = float(b.rnn.gate)
    box = list(ltgad.DEFAULT_BOX)
    spec = {
        "format": SPEC_FORMAT,
        "version": SPEC_VERSION,
        "raster": {"box": box, "box_order": "x_min, x_max, y_min, y_max (m)", "size": ltgad.RASTER_SIZE},
        "grid": {
            "cells": ltgad.GRID_CELLS,
            "values_per_cell": ltgad.VALUES_PER_CELL,
            "values": ltgad.GRID_VALUES,
            "layout": "index = (cell_row * 7 + cell_col) * 6 + leg * 3 + k; leg 0 right, 1 left; "
            "k 0 confidence, 1 offset along rows, 2 offset along cols; row 0 = y_max, col 0 = x_min",
            "decode": "per leg the argmax-confidence cell plus its offsets (ltgad decode_labels)",
        },
        "gait_states": list(ltgad.GAIT_STATES),
        "gait_class": "class index = file code - 1 (codes 1..4: LDS, LS/RW, RDS, RS/LW)",
        "reset": "set every state input to zeros at the start of a segment (new recording, dropped connection)",
        "tracker": tracker_spec,
        "gait": gait_spec,
        "config": {k: config[k] for k in ("cnn", "tracker", "gait", "loss")},
        **(extra or {}),
    }
    # valid JSON: metrics without frames (NaN) are written as null
    (out / "model-spec.json").write_text(json.dumps(json_safe(spec), indent=2, allow_nan=False) + "\n")
    return spec


def parity(bundle: Bundle, model_dir: Path, points: list[np.ndarray]) -> dict[str, float]:
    """Largest |PyTorch - onnxruntime| over the tracker grids and gait logits of the given segments."""
    torch_runner, onnx_runner = TorchRunner(bundle), OnnxRunner(model_dir)
    grid_diff = gait_diff = 0.0
    rng = np.random.default_rng(0)
    for p in points:
        a, b = torch_runner.track(p), onnx_runner.track(p)
        grid_diff = max(grid_diff, float(np.abs(a - b).max()))
        centers = rng.uniform([-0.3, 0.3, -0.3, 0.3], [0.3, 0.9, 0.3, 0.9], (len(p), 4)).astype(np.float32)
        gait_diff = max(gait_diff, float(np.abs(torch_runner.gait(centers) - onnx_runner.gait(centers)).max()))
    return {"grid_max_abs_diff": grid_diff, "gait_max_abs_diff": gait_diff}


def training_record(ckpt: dict[str, Any]) -> dict[str, Any]:
    """The `training` entry of the spec: data, configuration and the summary of the run."""
    cfg = ckpt["config"]
    return {
        "data": cfg["data"],
        "stages": cfg["stages"],
        "summary": ckpt.get("summary", {}),
        "config": {k: cfg[k] for k in ("train_cnn", "train_tracker", "train_gait", "seed")},
    }


__all__ = ["export", "parity", "to_dict", "training_record"]
