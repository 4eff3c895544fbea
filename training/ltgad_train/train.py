"""Staged training: CNN, then the tracker on the frozen CNN, then gait (`gait_stage`); every stage runs the
shared optimisation loop of `fit` (step counts, validation, best weights, resumable checkpoints).
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from . import data as D
from .config import RunConfig, to_dict
from .evaluate import TorchRunner, run_segments, tracking_of
from .fit import fit
from .gait_stage import stage_gait
from .losses import grid_loss, mirror_consistency_loss
from .model import Bundle, load_checkpoint, save_checkpoint


@dataclass
class Data:
    """Tracking segments of one run, split into train and validation."""

    real_train: list[D.Segment]
    real_val: list[D.Segment]
    syn_train: list[D.Segment]
    syn_val: list[D.Segment]
    real_cache: list[Cached] | None = None  # frozen-CNN outputs of real_train (filled by the tracker stage)


def prepare(cfg: RunConfig) -> Data:
    """Read the real recordings and simulate the synthetic ones (seeds: train base+0.., occlusions base+1000..,
    validation base+5000.. and base+6000..)."""
    d = cfg.data
    real = [s for segs in D.load_real(d).values() for s in segs]
    real_train, real_val = D.split_tail(real, d.val_fraction)
    syn_train = D.training_walks(d)
    syn_val = []
    if d.synthetic_val_frames:
        half = d.synthetic_val_frames // 2
        syn_val = list(D.simulate(d.synthetic_val_frames - half, d.seed + 5000, False, d))
        syn_val += D.simulate(half, d.seed + 6000, True, d)
    return Data(real_train, real_val, syn_train, syn_val)


def _val_tracking(runner: TorchRunner, data: Data, select: str) -> tuple[float, dict[str, float]]:
    """Mean error (cm) on the real and the simulated validation frames; `select` says which one decides (``last``:
    none does, the stage keeps its last step, and the mean of both is logged)."""
    info = {}
    if data.real_val:
        info["val_real_cm"] = tracking_of(run_segments(runner, data.real_val, with_gait=False))["mean_cm"]
    if data.syn_val:
        info["val_syn_cm"] = tracking_of(run_segments(runner, data.syn_val, with_gait=False))["mean_cm"]
    both = ["val_real_cm", "val_syn_cm"]
    choices = {"real": ["val_real_cm"], "synthetic": ["val_syn_cm"], "mean": both, "last": both}
    if select not in choices:
        raise ValueError(f"select must be {', '.join(choices)}, got {select!r}")
    wanted = choices[select]
    values = [info[k] for k in wanted if k in info] or list(info.values())
    return (float(np.mean(values)) if values else float("nan")), info


def stage_cnn(bundle: Bundle, cfg: RunConfig, data: Data, out: Path, resume: bool) -> dict:
    """Train the CNN on i.i.d. augmented frames of real and synthetic segments."""
    if cfg.init_cnn and not (resume and (out / "cnn_last.pt").is_file()):
        init, _, _ = load_checkpoint(Path(cfg.init_cnn))
        bundle.cnn.load_state_dict(init.cnn.state_dict())
    pools = []
    frac = cfg.data.synthetic_fraction if data.real_train else 1.0
    if data.real_train:
        pools.append((D.FramePool(data.real_train), 1.0 - frac))
    if data.syn_train and frac > 0:
        pools.append((D.FramePool(data.syn_train), frac))

    def step(rng: np.random.Generator) -> tuple[torch.Tensor, dict[str, float]]:
        b = D.frame_batch(pools, cfg.train_cnn.batch, rng, cfg.data)
        if cfg.loss.mirror <= 0:
            return grid_loss(bundle.cnn(b.raster), b.conf, b.cells, b.mask, cfg.loss.alpha)
        n, half = len(b.raster), len(b.raster) // 2  # one forward pass: the batch, then its first half mirrored
        y = bundle.cnn(torch.cat([b.raster, b.raster[:half].flip(-1)]))
        loss, parts = grid_loss(y[:n], b.conf, b.cells, b.mask, cfg.loss.alpha)
        mc = mirror_consistency_loss(y[:half], y[n:], cfg.loss.alpha)
        loss = loss + cfg.loss.mirror * mc
        return loss, {**parts, "mirror": float(mc.detach()), "loss": float(loss.detach())}

    runner = TorchRunner(bundle, cnn_only=True)
    return fit(
        "cnn",
        bundle,
        bundle.cnn,
        step,
        lambda: _val_tracking(runner, data, cfg.select_cnn),
        cfg.train_cnn,
        cfg,
        out,
        resume,
        keep_last=cfg.select_cnn == "last",
    )


@dataclass
class Cached:
    """CNN outputs and targets of one (augmented) segment."""

    feats: torch.Tensor  # (T, 294)
    conf: torch.Tensor  # (T, 7, 7, 2)
    cells: torch.Tensor  # (T, 4)
    mask: torch.Tensor  # (T,) bool
    gait: np.ndarray | None = None  # (T,) gait codes of the (possibly mirrored) segment
    variant: int = 0  # 0 original, 1 mirror, >= 2 random mirror + shift


@torch.no_grad()
def cache(
    bundle: Bundle, segments: list[D.Segment], variants: int, rng: np.random.Generator, cfg: RunConfig
) -> list[Cached]:
    """Frozen-CNN outputs of `variants` augmented copies of every segment."""
    runner = TorchRunner(bundle, cnn_only=True)
    out = []
    for seg in segments:
        for v in range(variants):
            aug = D.augmented_segment(seg, v, rng, cfg.data)
            conf, cells = D.targets(aug.centers, aug.labelled)
            feats = torch.from_numpy(runner.track(aug.points))
            mask = torch.from_numpy(aug.labelled)
            out.append(Cached(feats, torch.from_numpy(conf), torch.from_numpy(cells), mask, aug.gait, v))
    return out


def _synthetic_subset(segments: list[D.Segment], frames: int) -> list[D.Segment]:
    """About `frames` frames of simulated segments, half from normal and half from occlusion-heavy walks."""
    out = []
    for occluded in (False, True):
        left = frames // 2
        for s in segments:
            if ("-occ" in s.name) == occluded and left > 0:
                out.append(s)
                left -= len(s)
    return out


def sequence_batch(pools: list[tuple[list[Cached], float]], n: int, length: int, rng: np.random.Generator) -> Cached:
    """`n` windows of `length` frames (zero-padded and masked past a segment's end), (B, T, ...) tensors."""
    weights = np.array([w for _, w in pools])
    picks = rng.choice(len(pools), n, p=weights / weights.sum())
    items = []
    for p in picks:
        segs = pools[p][0]
        lengths = np.array([len(s.feats) for s in segs], np.float64)
        s = segs[rng.choice(len(segs), p=lengths / lengths.sum())]
        start = int(rng.integers(0, max(1, len(s.feats) - length + 1)))
        items.append((s, start))

    def stack(get: Callable[[Cached], torch.Tensor]) -> torch.Tensor:
        rows = []
        for s, start in items:
            x = get(s)[start : start + length]
            pad = length - len(x)
            rows.append(torch.cat([x, x.new_zeros((pad, *x.shape[1:]))]) if pad else x)
        return torch.stack(rows)

    return Cached(stack(lambda s: s.feats), stack(lambda s: s.conf), stack(lambda s: s.cells), stack(lambda s: s.mask))


def stage_tracker(bundle: Bundle, cfg: RunConfig, data: Data, out: Path, resume: bool) -> dict:
    """Train the recurrent tracker on cached outputs of the frozen (eval-mode) CNN."""
    for p in bundle.cnn.parameters():
        p.requires_grad_(False)
    bundle.cnn.eval()
    t = time.monotonic()
    rng = np.random.default_rng([cfg.seed, 7])
    pools = []
    frac = cfg.data.synthetic_fraction if data.real_train else 1.0
    if data.real_train:
        data.real_cache = cache(bundle, data.real_train, cfg.tracker_variants, rng, cfg)
        pools.append((data.real_cache, 1.0 - frac))
    if data.syn_train and frac > 0:
        syn = _synthetic_subset(data.syn_train, cfg.tracker_synthetic_frames)
        pools.append((cache(bundle, syn, 1, rng, cfg), frac))
    print(f"[tracker] cached CNN outputs in {time.monotonic() - t:.0f} s", file=sys.stderr)
    st = cfg.train_tracker

    def step(rng: np.random.Generator) -> tuple[torch.Tensor, dict[str, float]]:
        b = sequence_batch(pools, st.batch, st.seq_len, rng)
        y, _ = bundle.rnn(b.feats)
        return grid_loss(y, b.conf, b.cells, b.mask, cfg.loss.alpha, cfg.loss.beta)

    runner = TorchRunner(bundle)
    summary = fit(
        "tracker",
        bundle,
        bundle.rnn,
        step,
        lambda: _val_tracking(runner, data, cfg.select),
        st,
        cfg,
        out,
        resume,
        keep_last=cfg.select == "last",
    )
    summary["cache_s"] = round(time.monotonic() - t - summary["minutes"] * 60, 1)
    for p in bundle.cnn.parameters():
        p.requires_grad_(True)
    return summary


STAGES = {"cnn": stage_cnn, "tracker": stage_tracker, "gait": stage_gait}
PARTS = {"cnn": "cnn", "tracker": "rnn", "gait": "gait"}  # the Bundle attribute each stage trains


def run(cfg: RunConfig, resume: bool = False) -> Path:
    """Run the configured stages; returns the path of the final checkpoint (<out>/model.pt)."""
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    stages = [s for s in cfg.stages.split(",") if s]
    unknown = [s for s in stages if s not in STAGES]
    if unknown:
        raise ValueError(f"unknown stages {unknown}; known: {list(STAGES)}")
    (out / "config.json").write_text(json.dumps(to_dict(cfg), indent=2))
    t0 = time.monotonic()
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)
    data = prepare(cfg)
    summaries: dict = {
        "prepare_s": round(time.monotonic() - t0, 1),
        "frames": {
            "real_train": sum(map(len, data.real_train)),
            "real_val": sum(map(len, data.real_val)),
            "synthetic_train": sum(map(len, data.syn_train)),
            "synthetic_val": sum(map(len, data.syn_val)),
        },
        "threads": cfg.threads,
    }
    print(f"data (frames): {json.dumps(summaries['frames'])}", file=sys.stderr)
    for name in stages:
        done = out / f"{name}.pt"
        if resume and done.is_file():
            ckpt = torch.load(done, map_location="cpu", weights_only=False)
            if ckpt.get("finished"):
                part = PARTS[name]  # only this stage's network: later stages may be configured differently
                getattr(bundle, part).load_state_dict(
                    {k[len(part) + 1 :]: v for k, v in ckpt["model"].items() if k.startswith(part + ".")}
                )
                summaries[name] = ckpt["summary"]
                print(f"[{name}] already finished, loaded {done}", file=sys.stderr)
                continue
        summaries[name] = STAGES[name](bundle, cfg, data, out, resume)
    summaries["total_minutes"] = round((time.monotonic() - t0) / 60, 2)
    final = out / "model.pt"
    save_checkpoint(final, bundle, to_dict(cfg), finished=True, summary=summaries)
    (out / "summary.json").write_text(json.dumps(summaries, indent=2))
    return final
