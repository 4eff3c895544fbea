"""The gait stage: the gait network on windows of annotated, tracked and simulated leg-centre sequences."""

from __future__ import annotations

import copy
import typing
from pathlib import Path

import ltgad
import numpy as np
import torch

from . import data as D
from .config import RunConfig
from .evaluate import GAIT_PERIOD_MS, TorchRunner, decode
from .fit import fit
from .losses import class_weights, double_support_loss, gait_loss
from .metrics import gait_summary
from .model import Bundle

if typing.TYPE_CHECKING:
    from .train import Data


GAIT_SOURCES = ("annotated", "tracked", "synthetic", "synthetic_tracked")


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
    """The gait stage's own simulated walks (`gait_synthetic_frames`; seeds data.seed + 20000 ...), each drawn from
    the whole `gait_stance` and `gait_cadence` ranges or, with `gait_strata`, within its own cell of them."""
    if cfg.gait_synthetic_frames <= 0:
        return []
    d = copy.copy(cfg.data)
    d.synthetic_chunk = cfg.gait_synthetic_chunk
    if cfg.gait_stance:
        if len(cfg.gait_stance) != 2:
            raise ValueError(f"gait_stance: expected min,max, got {cfg.gait_stance}")
        d.stance_min, d.stance_max = cfg.gait_stance
    if cfg.gait_cadence:
        d.cadence = cfg.gait_cadence
    if cfg.gait_turn_every_s > 0:
        d.turn_every_s = cfg.gait_turn_every_s
    if cfg.gait_support_swing_speed >= 0:
        d.support_swing_speed = cfg.gait_support_swing_speed
    seed = cfg.data.seed + 20_000
    if not cfg.gait_strata:
        return D.simulate(cfg.gait_synthetic_frames, seed, False, d, "gait")
    cells = strata_cells(cfg.gait_strata, (d.stance_min, d.stance_max), d.cadence)
    out: list[D.Segment] = []
    frames, k = cfg.gait_synthetic_frames, 0
    while frames > 0:  # walk k: the seed it has without strata, its settings drawn within its cell
        w = copy.copy(d)
        (w.stance_min, w.stance_max), w.cadence = cells[k % len(cells)]
        out += D.simulate(min(frames, d.synthetic_chunk), seed + k, False, w, "gait")
        frames -= d.synthetic_chunk
        k += 1
    return out


def tracked_variants(cfg: RunConfig) -> int:
    """`gait_tracked_variants`, checked: a whole number of copies, at least 1."""
    n = cfg.gait_tracked_variants
    if n != int(n) or n < 1:
        raise ValueError(f"gait_tracked_variants: expected a whole number of copies >= 1, got {n}")
    return int(n)


def strata_cells(
    strata: tuple[int, ...], stance: tuple[float, float], cadence: tuple[float, ...]
) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """`gait_strata`'s cells: (stance range, cadence range) of each, cadence-major."""
    if len(strata) != 2 or min(strata) < 1 or any(n != int(n) for n in strata) or len(cadence) != 2:
        raise ValueError(
            f"gait_strata: expected CADENCES,STANCES (two counts >= 1) with a cadence range, got {strata} "
            f"(cadence {cadence})"
        )

    def edges(lo: float, hi: float, n: int) -> list[tuple[float, float]]:
        return [(lo + (hi - lo) * i / n, lo + (hi - lo) * (i + 1) / n) for i in range(n)]

    return [(s, c) for c in edges(*cadence, int(strata[0])) for s in edges(*stance, int(strata[1]))]


def cnn_walks(cfg: RunConfig, data: Data) -> list[D.Segment]:
    """The CNN's simulated training walks as the gait stage learns from them (none without `gait_cnn_walks`):
    `data.syn_train`, or, when `gait_support_swing_speed` sets another swing speed, the same walks (the same
    seeds and settings) simulated with it, so every simulated window ends its double supports the same way."""
    if not cfg.gait_cnn_walks:
        return []
    d = cfg.data
    if cfg.gait_support_swing_speed < 0 or cfg.gait_support_swing_speed == d.support_swing_speed:
        return data.syn_train
    d = copy.copy(d)
    d.support_swing_speed = cfg.gait_support_swing_speed
    return D.training_walks(d)


def _gait_sequences(bundle: Bundle, cfg: RunConfig, data: Data) -> dict[str, list[D.Segment]]:
    """Gait training/validation sequences: annotated, tracked (predicted centres) and synthetic."""
    mix = gait_mix(cfg.gait_mix)
    real = [s for segs in D.load_real(cfg.data, "gait").values() for s in segs]
    ann_train, ann_val = D.split_tail(real, cfg.data.val_fraction)
    cnn = TorchRunner(bundle, cnn_only=True)

    def centres(grid: torch.Tensor, with_cnn: bool) -> dict[str, np.ndarray]:
        """Leg centres of one walk from its CNN grids (T, 294): through the tracker ("tracked") and, with
        `with_cnn`, from the grids themselves ("cnn")."""
        with torch.no_grad():
            out = {"tracked": bundle.rnn(grid.unsqueeze(0))[0].squeeze(0).numpy()}
        if with_cnn:
            out["cnn"] = grid.numpy()
        return {tag: decode(g).astype(np.float32) for tag, g in out.items()}

    def tracked(segs: list[D.Segment], mirror: bool) -> list[D.Segment]:
        """`segs` through the run's CNN and tracker, labels kept; with `mirror` (training windows), their
        `gait_tracked_variants` copies (the mirror image, then augmented copies)."""
        with_cnn = mirror and cfg.gait_tracked_cnn  # training windows only; validation stays the tracker's
        wanted = range(tracked_variants(cfg) if mirror else 1)
        res = []
        cached = {c.variant for c in data.real_cache} if mirror and data.real_cache else set()
        for c in data.real_cache if cached else []:  # reuse the tracker stage's CNN outputs of the same copies
            if c.variant in wanted and c.gait is not None and (c.gait > 0).any():
                for tag, pred in centres(c.feats, with_cnn).items():
                    res.append(D.Segment(f"cached#v{c.variant}:0-{len(pred) - 1}#{tag}", np.zeros((len(pred), 1, 2),
                               np.float32), pred, c.gait, c.mask.numpy(), None, False))  # fmt: skip
        for i, s in enumerate(segs):
            if not (s.gait > 0).any():
                continue
            variants = [
                s if k == 0 else D.augmented_segment(s, k, np.random.default_rng(0 if k == 1 else (k, i)), cfg.data)
                for k in wanted
                if k not in cached
            ]
            for v in variants:
                for tag, pred in centres(torch.from_numpy(cnn.track(v.points)), with_cnn).items():
                    res.append(
                        D.Segment(f"{v.name}#{tag}", v.points, pred, v.gait, v.labelled, None, v.synthetic, v.period_ms)
                    )
        return res

    with_tracked = mix["tracked"] > 0
    if mix["synthetic"] > 0 and not cfg.gait_cnn_walks and cfg.gait_synthetic_frames <= 0:
        raise ValueError("gait_cnn_walks=false leaves the synthetic gait source empty: set gait_synthetic_frames > 0")
    synthetic = [s for s in [*cnn_walks(cfg, data), *gait_synthetic(cfg)] if (s.gait > 0).any()]
    if mix["synthetic_tracked"] > 0 and not synthetic:
        raise ValueError("gait_mix: synthetic_tracked needs simulated walks (gait_synthetic_frames or gait_cnn_walks)")
    return {
        "annotated": ann_train if mix["annotated"] > 0 else [],
        "tracked": tracked(data.real_train, True) if with_tracked else [],
        "synthetic": synthetic if mix["synthetic"] > 0 else [],
        # the same walks as the run's own CNN and tracker see them: exact phases with the tracking's errors
        "synthetic_tracked": tracked(synthetic, False) if mix["synthetic_tracked"] > 0 else [],
        "val_annotated": ann_val,
        "val_tracked": tracked(data.real_val, False) if with_tracked else [],
    }


MAX_SS_SQUEEZE = 2.0  # single-support frames are at most this many times faster under `gait_ds_warp`


def ds_warp_positions(codes: np.ndarray, stretch: float, tempo: float, length: int) -> np.ndarray:
    """Source-frame positions (fractional, ascending, at most `length`; a step belongs to the frame at its floor)
    of a window whose double-support frames last `stretch` times as long and whose single-support frames are
    squeezed or stretched so that the window's labelled frames keep their total duration (a stride keeps its
    time, its double-support share changes); unlabelled frames keep theirs; `tempo` source frames per step on
    top. `codes`: the source frames' gait file codes."""
    cls = D.gait_classes(np.asarray(codes))
    ds = np.isin(cls, D.DOUBLE_SUPPORT_CLASSES)
    ss = (cls >= 0) & ~ds
    d = ds.sum() / max(1, ds.sum() + ss.sum())
    squeeze = (1.0 - d * stretch) / (1.0 - d) if d < 1.0 else 1.0
    squeeze = float(np.clip(squeeze, 1.0 / MAX_SS_SQUEEZE, MAX_SS_SQUEEZE))
    steps = np.where(ds, stretch, np.where(ss, squeeze, 1.0)) / tempo  # graph steps each source frame lasts
    t = np.concatenate([[0.0], np.cumsum(steps[:-1])])  # when each source frame starts, in graph steps
    out = np.arange(length, dtype=np.float64)
    return np.interp(out[out <= t[-1]], t, np.arange(len(codes), dtype=np.float64))


def _gait_window(seg: D.Segment, length: int, rng: np.random.Generator, cfg: RunConfig, noise: bool):
    """A training window of `length` frames of `seg`: centres (length, 4) and classes (padding -1), mirrored,
    resampled in time (`gait_tempo`; `gait_clock`: from the segment's period to the graph's), with the legs'
    separation scaled (`gait_geometry`) and noise."""
    tempo = 1.0
    if cfg.gait_tempo > 0:
        tempo = float(np.exp(rng.uniform(-np.log1p(cfg.gait_tempo), np.log1p(cfg.gait_tempo))))
    if cfg.gait_clock:  # source frames per graph step
        tempo *= GAIT_PERIOD_MS / seg.period_ms
    stretch = 1.0
    if cfg.gait_ds_warp > 0:
        stretch = float(np.exp(rng.uniform(-np.log1p(cfg.gait_ds_warp), np.log1p(cfg.gait_ds_warp))))
    # source frames a warped window may need: its fastest frames advance max(1 + warp, MAX_SS_SQUEEZE) per step
    reach = 1.0 if stretch == 1.0 else max(1.0 + cfg.gait_ds_warp, MAX_SS_SQUEEZE)
    span = int(np.ceil((length - 1) * tempo * reach)) + 1
    start = int(rng.integers(0, max(1, len(seg) - span + 1)))
    c, g = np.asarray(seg.centers[start : start + span]), np.asarray(seg.gait[start : start + span])
    if stretch != 1.0:
        at = ds_warp_positions(g, stretch, tempo, length)
        i0 = np.floor(at + 1e-9).astype(int)  # + 1e-9: a step on a frame's start is that frame's
        i1 = np.minimum(i0 + 1, len(c) - 1)
        a = (at - i0)[:, None]
        c, g = (1 - a) * c[i0] + a * c[i1], g[i0]  # a step's label: the source frame whose time holds it
    elif tempo != 1.0:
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


def delayed(labels: np.ndarray, delay: int) -> np.ndarray:
    """(B, T) window classes as the targets of a graph whose output lags by `delay` steps: step t's target is
    step t - delay's class; the first `delay` steps have none (-1)."""
    if not delay:
        return labels
    out = np.full_like(labels, -1)
    out[:, delay:] = labels[:, :-delay]
    return out


def stage_gait(bundle: Bundle, cfg: RunConfig, data: Data, out: Path, resume: bool) -> dict:
    """Train the gait model on windows of annotated, tracked and synthetic centre sequences."""
    seqs = _gait_sequences(bundle, cfg, data)
    train_keys = [k for k in GAIT_SOURCES if seqs[k]]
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
    weights = class_weights(torch.from_numpy(labels)) if cfg.gait_class_weights else torch.ones(len(ltgad.GAIT_STATES))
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
        labels = torch.from_numpy(delayed(np.stack(ys), bundle.gait.delay))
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
