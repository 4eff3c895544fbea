"""Staged training: CNN, then the tracker on the frozen CNN, then gait.

Each stage trains for its step count (`max_steps`; an optional wall-clock
limit `budget_minutes` stops it earlier), validates every
``eval_every`` steps, keeps the best-validation weights and checkpoints
``<stage>_last.pt`` (resumable) and ``<stage>.pt`` (best, final). The learning
rate is multiplied by 0.1 at the progress fractions ``decay_at`` (progress =
the larger of spent steps and spent time limit), the thesis's step schedule
compressed into the stage.
"""

from __future__ import annotations

import copy
import json
import sys
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import ltgad
import numpy as np
import torch
from tqdm import tqdm

from . import data as D
from .config import RunConfig, StageConfig, to_dict
from .evaluate import GAIT_PERIOD_MS, TorchRunner, decode, run_segments, tracking_of
from .losses import class_weights, double_support_loss, gait_loss, grid_loss
from .metrics import gait_summary
from .model import Bundle, load_checkpoint, save_checkpoint

StepFn = Callable[[np.random.Generator], tuple[torch.Tensor, dict[str, float]]]
ValFn = Callable[[], tuple[float, dict[str, float]]]


def log(out: Path, record: dict) -> None:
    """Append one JSON line to <out>/log.jsonl."""
    with open(out / "log.jsonl", "a") as f:
        f.write(json.dumps(record) + "\n")


def lr_factor(stage: StageConfig, progress: float) -> float:
    """0.1 ** (number of decay points passed)."""
    return 0.1 ** sum(progress >= d for d in stage.decay_at)


def fit(
    name: str,
    bundle: Bundle,
    module: torch.nn.Module,
    step_fn: StepFn,
    val_fn: ValFn,
    stage: StageConfig,
    cfg: RunConfig,
    out: Path,
    resume: bool,
) -> dict:
    """Train `module` (a part of `bundle`) with `step_fn`; keep the weights with the lowest `val_fn`."""
    params = [p for p in module.parameters() if p.requires_grad]
    opt = torch.optim.Adam(params, lr=stage.lr, weight_decay=stage.weight_decay)
    rng = np.random.default_rng([cfg.seed, zlib.crc32(name.encode())])
    step, elapsed, best, best_step, history = 0, 0.0, float("inf"), -1, []
    best_state = {k: v.clone() for k, v in bundle.state_dict().items()}
    last = out / f"{name}_last.pt"
    if resume and last.is_file():
        ckpt = torch.load(last, map_location="cpu", weights_only=False)
        try:
            bundle.load_state_dict(ckpt["model"])
        except RuntimeError as e:
            raise ValueError(
                f"{last}: written by a run whose networks differ from this configuration's (resume it with the "
                f"settings it started with, or remove it to start the {name} stage again): {e}"
            ) from None
        opt.load_state_dict(ckpt["optimizer"])
        step, elapsed, best, best_step = ckpt["step"], ckpt["elapsed"], ckpt["best"], ckpt["best_step"]
        history, best_state = ckpt["history"], ckpt["best_state"]
        rng.bit_generator.state = ckpt["rng"]
        torch.set_rng_state(ckpt["torch_rng"])
        print(f"[{name}] resumed at step {step}, {elapsed / 60:.1f} min spent", file=sys.stderr)
    budget = stage.budget_minutes * 60.0  # 0 = no time limit
    bar = tqdm(
        total=stage.max_steps, desc=name, unit="step", initial=step, mininterval=2 if sys.stderr.isatty() else 30
    )
    t0 = time.monotonic() - elapsed
    losses: list[float] = []
    evaluated = history[-1]["step"] if history else -1
    while True:
        elapsed = time.monotonic() - t0
        progress = max(elapsed / budget if budget > 0 else 0.0, step / stage.max_steps)
        done = progress >= 1.0
        if step > evaluated and (step % stage.eval_every == 0 or done):  # step 0: the starting point counts too
            evaluated = step
            module.eval()
            metric, info = val_fn()
            record = {
                "stage": name,
                "step": step,
                "elapsed_s": round(elapsed, 1),
                "train_loss": float(np.mean(losses)) if losses else None,
                "lr": opt.param_groups[0]["lr"],
                "val_metric": metric,
                **info,
            }
            losses = []
            history.append(record)
            log(out, record)
            if metric < best:
                best, best_step = metric, step
                best_state = {k: v.clone() for k, v in bundle.state_dict().items()}
            bar.set_postfix(val=f"{metric:.4g}", best=f"{best:.4g}", refresh=False)
            save_checkpoint(
                last,
                bundle,
                to_dict(cfg),
                optimizer=opt.state_dict(),
                step=step,
                elapsed=elapsed,
                best=best,
                best_step=best_step,
                history=history,
                best_state=best_state,
                rng=rng.bit_generator.state,
                torch_rng=torch.get_rng_state(),
            )
        if done:
            break
        for g in opt.param_groups:
            g["lr"] = stage.lr * lr_factor(stage, progress)
        module.train()
        loss, parts = step_fn(rng)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        if stage.grad_clip > 0:
            torch.nn.utils.clip_grad_norm_(params, stage.grad_clip)
        opt.step()
        losses.append(parts["loss"])
        step += 1
        bar.update(1)
    bar.close()
    bundle.load_state_dict(best_state)
    summary = {
        "stage": name,
        "steps": step,
        "minutes": round(elapsed / 60, 2),
        "best_val": best,
        "best_step": best_step,
    }
    save_checkpoint(out / f"{name}.pt", bundle, to_dict(cfg), finished=True, summary=summary, history=history)
    print(f"[{name}] {json.dumps(summary)}", file=sys.stderr)
    return summary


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
    # new lists: `D.simulate` returns its cached list, which `+=` would grow fold after fold
    syn_train = list(D.simulate(d.synthetic_frames, d.seed, False, d)) if d.synthetic_frames else []
    if d.occlusion_frames:
        syn_train += D.simulate(d.occlusion_frames, d.seed + 1000, True, d)
    syn_val = []
    if d.synthetic_val_frames:
        half = d.synthetic_val_frames // 2
        syn_val = list(D.simulate(d.synthetic_val_frames - half, d.seed + 5000, False, d))
        syn_val += D.simulate(half, d.seed + 6000, True, d)
    return Data(real_train, real_val, syn_train, syn_val)


def _val_tracking(runner: TorchRunner, data: Data, select: str) -> tuple[float, dict[str, float]]:
    """Mean error (cm) on the real and the simulated validation frames; `select` says which one decides."""
    info = {}
    if data.real_val:
        info["val_real_cm"] = tracking_of(run_segments(runner, data.real_val, with_gait=False))["mean_cm"]
    if data.syn_val:
        info["val_syn_cm"] = tracking_of(run_segments(runner, data.syn_val, with_gait=False))["mean_cm"]
    if select not in ("real", "synthetic", "mean"):
        raise ValueError(f"select must be real, synthetic or mean, got {select!r}")
    wanted = {"real": ["val_real_cm"], "synthetic": ["val_syn_cm"], "mean": ["val_real_cm", "val_syn_cm"]}[select]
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
        return grid_loss(bundle.cnn(b.raster), b.conf, b.cells, b.mask, cfg.loss.alpha)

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
        "tracker", bundle, bundle.rnn, step, lambda: _val_tracking(runner, data, cfg.select), st, cfg, out, resume
    )
    summary["cache_s"] = round(time.monotonic() - t - summary["minutes"] * 60, 1)
    for p in bundle.cnn.parameters():
        p.requires_grad_(True)
    return summary


GAIT_SOURCES = ("annotated", "tracked", "synthetic")


def gait_mix(text: str) -> dict[str, float]:
    """``annotated=0.45,tracked=0.35,synthetic=0.2`` -> {source: weight}; unnamed sources get weight 0."""
    mix = dict.fromkeys(GAIT_SOURCES, 0.0)
    for item in (i for i in text.split(",") if i.strip()):
        name, _, value = item.partition("=")
        if name.strip() not in mix:
            raise ValueError(f"gait_mix: unknown source {name.strip()!r} (sources: {', '.join(GAIT_SOURCES)})")
        try:
            mix[name.strip()] = float(value)
        except ValueError:
            raise ValueError(f"gait_mix: {item!r} is not source=weight") from None
    if any(w < 0 for w in mix.values()) or not any(mix.values()):
        raise ValueError(f"gait_mix: weights must be >= 0 and not all 0, got {text!r}")
    return mix


def gait_synthetic(cfg: RunConfig) -> list[D.Segment]:
    """The gait stage's own simulated walks (`gait_synthetic_frames`; seeds data.seed + 20000 ...)."""
    if cfg.gait_synthetic_frames <= 0:
        return []
    d = copy.copy(cfg.data)
    d.synthetic_chunk = cfg.gait_synthetic_chunk
    if cfg.gait_stance:
        if len(cfg.gait_stance) != 2:
            raise ValueError(f"gait_stance: expected min,max, got {cfg.gait_stance}")
        d.stance_min, d.stance_max = cfg.gait_stance
    if cfg.gait_turn_every_s > 0:
        d.turn_every_s = cfg.gait_turn_every_s
    return D.simulate(cfg.gait_synthetic_frames, cfg.data.seed + 20_000, False, d, "gait")


def _gait_sequences(bundle: Bundle, cfg: RunConfig, data: Data) -> dict[str, list[D.Segment]]:
    """Gait training/validation sequences: annotated, tracked (predicted centres) and synthetic."""
    mix = gait_mix(cfg.gait_mix)
    real = [s for segs in D.load_real(cfg.data, "gait").values() for s in segs]
    ann_train, ann_val = D.split_tail(real, cfg.data.val_fraction)
    runner = TorchRunner(bundle)

    def tracked(segs: list[D.Segment], mirror: bool) -> list[D.Segment]:
        if mirror and data.real_cache:  # reuse the tracker stage's CNN outputs (original and mirror)
            res = []
            for c in data.real_cache:
                if c.variant <= 1 and c.gait is not None and (c.gait > 0).any():
                    with torch.no_grad():
                        grid = bundle.rnn(c.feats.unsqueeze(0))[0].squeeze(0).numpy()
                    pred = decode(grid).astype(np.float32)
                    res.append(D.Segment(f"cached#v{c.variant}:0-{len(pred) - 1}", np.zeros((len(pred), 1, 2),
                               np.float32), pred, c.gait, c.mask.numpy(), None, False))  # fmt: skip
            return res
        res = []
        for s in segs:
            if not (s.gait > 0).any():
                continue
            variants = [s, D.augmented_segment(s, 1, np.random.default_rng(0), cfg.data)] if mirror else [s]
            for v in variants:
                pred = decode(runner.track(v.points)).astype(np.float32)
                res.append(D.Segment(v.name + "#tracked", v.points, pred, v.gait, v.labelled, None, False, v.period_ms))
        return res

    with_tracked = mix["tracked"] > 0
    synthetic = [s for s in [*data.syn_train, *gait_synthetic(cfg)] if (s.gait > 0).any()]
    return {
        "annotated": ann_train if mix["annotated"] > 0 else [],
        "tracked": tracked(data.real_train, True) if with_tracked else [],
        "synthetic": synthetic if mix["synthetic"] > 0 else [],
        "val_annotated": ann_val,
        "val_tracked": tracked(data.real_val, False) if with_tracked else [],
    }


def _gait_window(seg: D.Segment, length: int, rng: np.random.Generator, cfg: RunConfig, noise: bool):
    """A training window of `length` frames of `seg`: centres (length, 4) and classes (padding -1), mirrored,
    resampled in time (`gait_tempo`; `gait_clock`: from the segment's period to the graph's), with the legs'
    separation scaled (`gait_geometry`) and noise."""
    tempo = 1.0
    if cfg.gait_tempo > 0:
        tempo = float(np.exp(rng.uniform(-np.log1p(cfg.gait_tempo), np.log1p(cfg.gait_tempo))))
    if cfg.gait_clock:  # source frames per graph step
        tempo *= GAIT_PERIOD_MS / seg.period_ms
    span = int(np.ceil((length - 1) * tempo)) + 1
    start = int(rng.integers(0, max(1, len(seg) - span + 1)))
    c, g = np.asarray(seg.centers[start : start + span]), np.asarray(seg.gait[start : start + span])
    if tempo != 1.0:
        at = np.arange(length) * tempo
        at = at[at <= len(c) - 1]
        i0 = np.floor(at).astype(int)
        i1 = np.minimum(i0 + 1, len(c) - 1)
        a = (at - i0)[:, None]
        c, g = (1 - a) * c[i0] + a * c[i1], g[np.rint(at).astype(int)]
    if rng.random() < cfg.data.mirror_p:
        _, c, g = ltgad.mirror(np.full((len(c), 1, 2), np.nan, np.float32), np.asarray(c, np.float32), g)
    c = np.asarray(c, np.float32)
    ranges = [r if r else (1 - cfg.gait_geometry, 1 + cfg.gait_geometry) for r in (cfg.gait_width, cfg.gait_length)]
    if any(r != (1.0, 1.0) for r in ranges):
        scale = np.array([rng.uniform(*r) for r in ranges], np.float32)
        mid, half = (c[:, 0:2] + c[:, 2:4]) / 2, (c[:, 2:4] - c[:, 0:2]) / 2 * scale
        c = np.concatenate([mid - half, mid + half], 1)
    if noise:
        c = c + rng.normal(0.0, cfg.gait_noise, c.shape).astype(np.float32)
    y = D.gait_classes(np.asarray(g))
    pad = length - len(c)
    if pad:
        c = np.concatenate([c, np.repeat(c[-1:], pad, 0)])
        y = np.concatenate([y, np.full(pad, -1)])
    return c, y


def stage_gait(bundle: Bundle, cfg: RunConfig, data: Data, out: Path, resume: bool) -> dict:
    """Train the gait model on windows of annotated, tracked and synthetic centre sequences."""
    seqs = _gait_sequences(bundle, cfg, data)
    train_keys = [k for k in ("annotated", "tracked", "synthetic") if seqs[k]]
    if not train_keys:
        raise ValueError("no gait-labelled sequences to train on")
    mix = gait_mix(cfg.gait_mix)
    w = np.array([mix[k] for k in train_keys])
    # input normalisation from the real centres; from the simulated ones when there is no real recording
    real_centers = [s.centers[s.gait > 0] for k in train_keys for s in seqs[k] if not s.synthetic]
    ann = np.concatenate(real_centers or [s.centers for s in seqs[train_keys[0]]])
    feats = bundle.gait.features(torch.from_numpy(ann))
    bundle.gait.set_normalisation(feats.mean(0), feats.std(0))
    labels = np.concatenate([D.gait_classes(s.gait[s.gait > 0]) for k in train_keys for s in seqs[k]])
    weights = class_weights(torch.from_numpy(labels))
    st = cfg.train_gait

    def step(rng: np.random.Generator) -> tuple[torch.Tensor, dict[str, float]]:
        xs, ys = [], []
        for k in rng.choice(len(train_keys), st.batch, p=w / w.sum()):
            pool = seqs[train_keys[k]]
            lengths = np.array([len(s) for s in pool], np.float64)
            seg = pool[rng.choice(len(pool), p=lengths / lengths.sum())]
            x, y = _gait_window(seg, st.seq_len, rng, cfg, noise=train_keys[k] == "annotated")
            xs.append(x)
            ys.append(y)
        logits, _ = bundle.gait(torch.from_numpy(np.stack(xs)))
        labels = torch.from_numpy(np.stack(ys))
        loss = gait_loss(logits, labels, weights)
        parts = {}
        if cfg.gait_ds_loss > 0:
            ds = double_support_loss(logits, labels, weights)
            loss = loss + cfg.gait_ds_loss * ds
            parts["ds"] = float(ds.detach())
        return loss, {"loss": float(loss.detach()), **parts}

    runner = TorchRunner(bundle)

    def validate() -> tuple[float, dict[str, float]]:
        info, pred, true = {}, [], []
        for key in ("val_annotated", "val_tracked"):
            p, t = [], []
            for s in seqs[key]:
                m = s.gait > 0
                if m.any():
                    p.append(runner.gait(s.centers, s.period_ms).argmax(-1)[m])
                    t.append(D.gait_classes(s.gait[m]))
            if p:
                info[key + "_acc"] = gait_summary(np.concatenate(p), np.concatenate(t))["accuracy"]
                pred += p
                true += t
        if not pred:
            return float("nan"), info
        return 1.0 - gait_summary(np.concatenate(pred), np.concatenate(true))["accuracy"], info

    summary = fit("gait", bundle, bundle.gait, step, validate, st, cfg, out, resume)
    summary["class_weights"] = weights.tolist()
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
