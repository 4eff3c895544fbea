"""Per-frame latency of the same weights in PyTorch eager, onnxruntime-python and ltgad, one thread each.

The three run in one process on the same frames (a simulated walk, or a real recording with --data):
points -> raster -> tracker (CNN + LSTM) -> decode -> gait, with recurrent state carried frame to
frame. The weights are a training checkpoint (--checkpoint) or, by default, a model built from the
shipped spec's configuration; either way they are exported once with the training package's
exporter, so PyTorch, onnxruntime-python and ltgad run exactly the same weights.

    scripts/bench-runtime [--checkpoint runs/final/model.pt] [--frames 2000] [--data DIR]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import ltgad
import numpy as np
import onnxruntime as ort
import torch
from ltgad_train.config import CNNConfig, GaitConfig, TrackerConfig, from_dict
from ltgad_train.export import export
from ltgad_train.model import Bundle, load_checkpoint

ROOT = Path(__file__).resolve().parents[3]


def bundle_and_config(checkpoint: str | None) -> tuple[Bundle, dict]:
    if checkpoint:
        bundle, _, ckpt = load_checkpoint(Path(checkpoint))
        return bundle, ckpt["config"]
    spec = json.loads((ROOT / "models" / "model-spec.json").read_text())
    cfg = spec["config"]
    bundle = Bundle(
        from_dict(CNNConfig, cfg["cnn"]),
        from_dict(TrackerConfig, cfg["tracker"]),
        from_dict(GaitConfig, cfg["gait"]),
    )
    return bundle.eval(), cfg


def frames_of(args: argparse.Namespace) -> list[np.ndarray]:
    rec = ltgad.read_recording(args.data) if args.data else ltgad.simulate(args.frames + 200, seed=3)
    pts = np.asarray(rec.points, np.float64)
    return [p[~np.isnan(p).any(1)] for p in pts[: args.frames + 200]]


def time_frames(step, frames: list[np.ndarray]) -> np.ndarray:
    out = []
    for p in frames:
        t = time.perf_counter()
        step(p)
        out.append(time.perf_counter() - t)
    return np.asarray(out[200:]) * 1e3  # ms, after 200 warm-up frames


def torch_eager(bundle: Bundle):
    tracker, gait = bundle.tracker().eval(), bundle.gait.eval()
    state = {"tracker": None, "gait": None}

    @torch.no_grad()
    def step(points: np.ndarray) -> None:
        r = torch.from_numpy(ltgad.rasterize(points[None]).astype(np.float32))[:, None]  # (1, 1, 112, 112)
        grid, state["tracker"] = tracker(r, state["tracker"])
        centers, _ = ltgad.decode_labels(grid.numpy())
        logits, state["gait"] = gait(torch.from_numpy(np.asarray(centers, np.float32))[None], state["gait"])

    return step


def onnxruntime_python(model_dir: Path):
    spec = json.loads((model_dir / "model-spec.json").read_text())
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    opts.inter_op_num_threads = 1
    sessions = {
        k: ort.InferenceSession(str(model_dir / spec[k]["file"]), opts, providers=["CPUExecutionProvider"])
        for k in ("tracker", "gait")
    }
    states = {k: {s["input"]: np.zeros(s["shape"], np.float32) for s in spec[k]["state"]} for k in sessions}

    def run(key: str, x: np.ndarray) -> np.ndarray:
        s = spec[key]
        y, *new = sessions[key].run(
            [s["output"]["name"]] + [t["output"] for t in s["state"]], {s["input"]["name"]: x, **states[key]}
        )
        states[key] = {t["input"]: v for t, v in zip(s["state"], new, strict=True)}
        return y

    def step(points: np.ndarray) -> None:
        r = ltgad.rasterize(points[None]).astype(np.float32)[:, None]
        centers, _ = ltgad.decode_labels(run("tracker", r))
        run("gait", np.asarray(centers, np.float32))

    return step


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument(
        "--checkpoint",
        help="training checkpoint (default: weights built from models/model-spec.json's config)",
    )
    p.add_argument("--frames", type=int, default=2000, help="timed frames (after 200 warm-up frames)")
    p.add_argument("--data", help="a real recording to take the frames from (default: a simulated walk)")
    args = p.parse_args()
    torch.set_num_threads(1)
    bundle, config = bundle_and_config(args.checkpoint)
    frames = frames_of(args)
    with tempfile.TemporaryDirectory() as tmp:
        export(bundle, config, Path(tmp))
        tracker = ltgad.Tracker(models=tmp)
        runs = {
            "pytorch-eager": torch_eager(bundle),
            "onnxruntime-python": onnxruntime_python(Path(tmp)),
            "ltgad": lambda pts: tracker.push(pts),
        }
        times = {name: time_frames(step, frames) for name, step in runs.items()}
    print(f"{len(frames) - 200} frames, one thread each, points -> raster -> tracker -> decode -> gait")
    print(f"{'runtime':<20} {'p50 ms':>8} {'p99 ms':>8} {'mean ms':>8}")
    for name, t in times.items():
        print(f"{name:<20} {np.percentile(t, 50):8.3f} {np.percentile(t, 99):8.3f} {t.mean():8.3f}")
    base = np.percentile(times["ltgad"], 50)
    for name in ("pytorch-eager", "onnxruntime-python"):
        print(f"ltgad is {np.percentile(times[name], 50) / base:.2f}x faster than {name} (p50)")


if __name__ == "__main__":
    main()
