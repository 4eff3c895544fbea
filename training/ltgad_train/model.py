"""The networks: leg-detector CNN, recurrent tracker, gait classifier.

Recurrent modules take and return their state explicitly,
``forward(x, state) -> (y, state)``, where a state is a tuple of tensors
(``(h, c)`` for an LSTM, ``(h,)`` for a GRU) and ``None`` means "start of a
segment" (zeros). This is the same contract the exported ONNX models expose
as ``h_in/c_in -> h_out/c_out``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import ltgad
import torch
from torch import nn

from .config import CNNConfig, GaitConfig, TrackerConfig

GRID_VALUES = ltgad.GRID_VALUES  # 7 x 7 cells x 2 legs x (confidence, row offset, col offset)
GAIT_CLASSES = len(ltgad.GAIT_STATES)  # LDS, LS/RW, RDS, RS/LW

State = tuple[torch.Tensor, ...]
# floor (m) of the spread that the per-walk normalisation divides by (a patient standing still has none)
WALK_MIN_SPREAD = 0.02
# the graph's step (s) and the speed (m/s) that the leg velocities are divided by (a swing foot: about 1 m/s)
GAIT_STEP_S = 0.025
VELOCITY_SCALE = 0.5
# floor (m/s) of the mean leg speed that the walk-relative velocities are divided by (a patient standing still)
SPEED_MIN = 0.05


def _conv_block(cin: int, cout: int, kernel: int, stride: int = 1, padding: int = 0) -> list[nn.Module]:
    return [nn.Conv2d(cin, cout, kernel, stride, padding), nn.BatchNorm2d(cout), nn.ReLU()]


def _conv2(f: int, kind: str) -> list[nn.Module]:
    """The aligned layout's second conv block: a full 3 x 3 conv, a depthwise 3 x 3 + pointwise
    1 x 1, or the full conv after the first max-pool."""
    if kind == "full":
        return _conv_block(f, f, 3, padding=1)
    if kind == "separable":  # the BatchNorm follows the pointwise conv, so export folds it there
        return [nn.Conv2d(f, f, 3, 1, 1, groups=f), nn.Conv2d(f, f, 1), nn.BatchNorm2d(f), nn.ReLU()]
    if kind == "pooled":  # the first max-pool moved before it: the same conv at 28 x 28
        return [nn.MaxPool2d(2), *_conv_block(f, f, 3, padding=1)]
    raise ValueError(f"cnn.conv2 must be full, separable or pooled, got {kind!r}")


class CNN(nn.Module):
    """Thesis CNN: 7 conv+BN+ReLU layers, two max-pools, two linear layers.

    Input (N, 1, 112, 112) binary raster (float); output (N, 294) grid.
    """

    def __init__(self, cfg: CNNConfig) -> None:
        super().__init__()
        f = cfg.filters
        if cfg.head == "conv":
            # the same seven convs, "same"-padded, with a third max-pool: feature (i, j) is centred on grid
            # cell (i, j) (stride 16 px, receptive field 81 px), so one per-cell head fits every cell
            if cfg.conv1_kernel not in (3, 5, 7) or cfg.convs28 < 1:
                raise ValueError(
                    "cnn.conv1_kernel must be 3, 5 or 7 and cnn.convs28 at least 1, "
                    f"got {cfg.conv1_kernel} and {cfg.convs28}"
                )
            k1 = cfg.conv1_kernel
            self.features = nn.Sequential(
                *_conv_block(1, f, k1, stride=2, padding=k1 // 2),  # (N, f, 56, 56)
                *_conv2(f, cfg.conv2),  # (N, f, 56, 56); pooled: (N, f, 28, 28)
                *([] if cfg.conv2 == "pooled" else [nn.MaxPool2d(2)]),  # (N, f, 28, 28)
                *[m for _ in range(cfg.convs28) for m in _conv_block(f, f, 3, padding=1)],  # (N, f, 28, 28)
                nn.MaxPool2d(2),  # (N, f, 14, 14)
                *_conv_block(f, f, 3, padding=1),
                *_conv_block(f, f, 3, padding=1),  # (N, f, 14, 14)
                nn.MaxPool2d(2),  # (N, f, 7, 7)
            )
        else:  # the thesis's layout: its 7 x 7 features are not aligned with the grid cells
            self.features = nn.Sequential(
                *_conv_block(1, f, 7, stride=2),  # (N, f, 53, 53)
                *_conv_block(f, f, 3, padding=2),  # (N, f, 55, 55)
                nn.MaxPool2d(2),  # (N, f, 27, 27)
                *_conv_block(f, f, 3, padding=1),  # (N, f, 27, 27)
                *_conv_block(f, f, 3),  # (N, f, 25, 25)
                *_conv_block(f, f, 3),  # (N, f, 23, 23)
                nn.MaxPool2d(2),  # (N, f, 11, 11)
                *_conv_block(f, f, 3),  # (N, f, 9, 9)
                *_conv_block(f, f, 3),  # (N, f, 7, 7)
            )
        if cfg.out_activation not in ("relu", "none"):
            raise ValueError(f"cnn.out_activation must be relu or none, got {cfg.out_activation!r}")
        out = nn.ReLU() if cfg.out_activation == "relu" else nn.Identity()
        if cfg.head == "fc":
            if cfg.conv2 != "full":
                raise ValueError(f"cnn.conv2={cfg.conv2!r} needs cnn.head=conv (not the thesis's layout)")
            self.head: nn.Module = nn.Sequential(
                nn.Flatten(),  # (N, f * 49)
                nn.Linear(f * 49, cfg.hidden),
                nn.Dropout(cfg.dropout),
                nn.ReLU(),
                nn.Linear(cfg.hidden, GRID_VALUES),
                out,
            )
        elif cfg.head == "conv":
            self.head = ConvHead(f, cfg.head_hidden, out)
        else:
            raise ValueError(f"cnn.head must be fc or conv, got {cfg.head!r}")

        self.mirror_average = cfg.mirror_average

    def forward(self, raster: torch.Tensor) -> torch.Tensor:
        if not self.mirror_average or self.training:
            return self.head(self.features(raster))
        n = raster.shape[0]  # one pass over the frames and their mirror images
        both = self.head(self.features(torch.cat([raster, raster.flip(-1)])))
        return 0.5 * (both[:n] + mirror_grid(both[n:]))

    def fold_batchnorm(self) -> CNN:
        """Fold every eval-mode BatchNorm into the conv before it (in place; for export)."""
        layers = list(self.features)
        folded: list[nn.Module] = []
        i = 0
        while i < len(layers):
            layer = layers[i]
            if isinstance(layer, nn.Conv2d) and i + 1 < len(layers) and isinstance(layers[i + 1], nn.BatchNorm2d):
                folded.append(nn.utils.fusion.fuse_conv_bn_eval(layer, layers[i + 1]))
                i += 2
            else:
                folded.append(layer)
                i += 1
        self.features = nn.Sequential(*folded)
        return self


def mirror_grid(grid: torch.Tensor) -> torch.Tensor:
    """The grid of the mirror image (x -> -x; the raster's columns reversed, as the box is symmetric in x):
    cell columns reversed, legs swapped (`ltgad.MIRRORED_LEG_SLOTS`), column offsets o -> 1 - o. (..., 294)."""
    cells, legs, k = ltgad.GRID_CELLS, ltgad.LEGS, ltgad.VALUES_PER_LEG
    g = grid.reshape(*grid.shape[:-1], cells, cells, legs, k).flip(-3)[..., list(ltgad.MIRRORED_LEG_SLOTS), :]
    return torch.cat([g[..., :2], 1.0 - g[..., 2:]], -1).reshape(grid.shape)


class ConvHead(nn.Module):
    """Per-cell head: the same small network at each of the 7x7 cells (translation-equivariant).

    Each cell sees its own features and the global max over all cells (which
    does not depend on where the legs are), through two 1x1 convolutions, and
    emits its 6 values; output (N, 294) in the grid layout [row, col, leg, k].
    """

    def __init__(self, filters: int, hidden: int, out: nn.Module) -> None:
        super().__init__()
        self.net = nn.Sequential(
            nn.Conv2d(2 * filters, hidden, 1), nn.ReLU(), nn.Conv2d(hidden, ltgad.VALUES_PER_CELL, 1), out
        )

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        glob = features.amax(dim=(2, 3), keepdim=True).expand_as(features)  # (N, f, 7, 7)
        y = self.net(torch.cat([features, glob], 1))  # (N, 6, 7, 7)
        return y.permute(0, 2, 3, 1).flatten(1)  # (N, 294) in (row, col, value) order


def _rnn(cell: str, inputs: int, hidden: int, layers: int, dropout: float, bidirectional: bool) -> nn.RNNBase:
    if cell not in ("lstm", "gru"):
        raise ValueError(f"recurrent cell must be lstm or gru, got {cell!r}")
    kind = nn.LSTM if cell == "lstm" else nn.GRU
    return kind(
        inputs, hidden, layers, batch_first=True, dropout=dropout if layers > 1 else 0.0, bidirectional=bidirectional
    )


def zero_state(rnn: nn.RNNBase, batch: int) -> State:
    """The start-of-segment state of `rnn` for `batch` sequences."""
    shape = (rnn.num_layers * (2 if rnn.bidirectional else 1), batch, rnn.hidden_size)
    h = torch.zeros(shape, device=rnn.weight_ih_l0.device)
    return (h, torch.zeros_like(h)) if isinstance(rnn, nn.LSTM) else (h,)


def _run(rnn: nn.RNNBase, x: torch.Tensor, state: State | None) -> tuple[torch.Tensor, State]:
    if state is None:
        state = zero_state(rnn, x.shape[0])
    if isinstance(rnn, nn.LSTM):
        y, (h, c) = rnn(x, (state[0], state[1]))
        return y, (h, c)
    y, h = rnn(x, state[0])
    return y, (h,)


class TrackerRNN(nn.Module):
    """One recurrent layer over the CNN grids; its hidden state is the revised grid.

    Input (B, T, 294) CNN grids; output (B, T, 294) revised grids.
    """

    def __init__(self, cfg: TrackerConfig) -> None:
        super().__init__()
        if cfg.hidden != GRID_VALUES:
            raise ValueError(f"tracker.hidden must be {GRID_VALUES} (the output is the hidden state)")
        self.rnn = _rnn(cfg.cell, GRID_VALUES, cfg.hidden, cfg.layers, 0.0, False)
        # residual variant: revised grid = CNN grid + gain * hidden state, gain starting at zero, so the
        # untrained tracker is exactly the CNN and training can only move it from there
        self.gain = nn.Parameter(torch.zeros(GRID_VALUES)) if cfg.residual else None
        self.gate = cfg.gate

    def forward(self, grid: torch.Tensor, state: State | None = None) -> tuple[torch.Tensor, State]:
        y, state = _run(self.rnn, grid, state)
        out = grid + self.gain * y if self.gain is not None else y
        # the gate is an inference rule (like dropout, off in training): the tracker stage fits every leg
        return (gated(grid, out, self.gate) if self.gate > 0 and not self.training else out), state


def gated(grid: torch.Tensor, revised: torch.Tensor, gate: float) -> torch.Tensor:
    """Per frame and leg: the CNN's own values where its best cell's confidence is at least `gate`, the
    revised values elsewhere. `grid`, `revised`: (..., 294) in the grid layout [row, col, leg, k]."""
    cells = grid.unflatten(-1, (-1, ltgad.LEGS, ltgad.VALUES_PER_LEG))  # (..., 49, 2, 3)
    sure = cells[..., 0].amax(dim=-2, keepdim=True) >= gate  # (..., 1, 2): the CNN sees the leg
    keep = sure.unsqueeze(-1).expand_as(cells).flatten(-3)  # (..., 294)
    return torch.where(keep, grid, revised)


class Tracker(nn.Module):
    """CNN + recurrent tracker for one stream: rasters (T, 1, 112, 112) -> grids (T, 294).

    This is the per-stream model that is exported: T is any number of
    consecutive frames (1 at run time), the state carries across calls.
    """

    def __init__(self, cnn: CNN, rnn: TrackerRNN) -> None:
        super().__init__()
        self.cnn = cnn
        self.rnn = rnn

    def forward(self, raster: torch.Tensor, state: State | None = None) -> tuple[torch.Tensor, State]:
        grid = self.cnn(raster)  # (T, 294)
        out, state = self.rnn(grid.unsqueeze(0), state)  # (1, T, 294)
        return out.squeeze(0), state


class GaitNet(nn.Module):
    """Stacked recurrent classifier: leg centres (B, T, 4) metres -> logits (B, T, 4).

    A fixed input normalisation (buffers, set from the training data) is part
    of the model, so the exported model takes centres in metres.
    """

    def __init__(self, cfg: GaitConfig) -> None:
        super().__init__()
        if not cfg.head and (cfg.hidden != GAIT_CLASSES or cfg.bidirectional):
            raise ValueError("gait.head=false needs gait.hidden=4 and a unidirectional model (thesis layout)")
        if cfg.inputs not in ("absolute", "relative"):
            raise ValueError(f"gait.inputs must be absolute or relative, got {cfg.inputs!r}")
        self.relative = cfg.inputs == "relative"
        if cfg.walk_window < 0 or (cfg.walk_window and (not self.relative or cfg.bidirectional)):
            raise ValueError("gait.walk_window must be 0, or >= 1 with relative, unidirectional inputs")
        if cfg.velocity_lag < 0 or (cfg.velocity_lag and (not self.relative or cfg.bidirectional)):
            raise ValueError("gait.velocity_lag must be 0, or >= 1 with relative, unidirectional inputs")
        if cfg.speed_window < 0 or (cfg.speed_window and not cfg.velocity_lag):
            raise ValueError("gait.speed_window must be 0, or >= 1 with gait.velocity_lag >= 1")
        self.walk_window = cfg.walk_window
        self.velocity_lag = cfg.velocity_lag
        self.speed_window = cfg.speed_window
        if cfg.delay < 0 or (cfg.delay and cfg.bidirectional):
            raise ValueError(f"gait.delay must be 0, or >= 1 with a unidirectional network, got {cfg.delay}")
        self.delay = cfg.delay
        # earlier steps the streaming state keeps (the `past` state tensor; 0 = none)
        self.past = max(self.walk_window - 1, self.velocity_lag + max(self.speed_window - 1, 0))
        n_in = 2 if self.relative else 4
        extra = (2 if self.walk_window else 0) + (4 if self.velocity_lag else 0) + (4 if self.speed_window else 0)
        n_rnn = n_in + extra
        self.rnn = _rnn(cfg.cell, n_rnn, cfg.hidden, cfg.layers, cfg.dropout, cfg.bidirectional)
        width = cfg.hidden * (2 if cfg.bidirectional else 1)
        self.head = nn.Linear(width, GAIT_CLASSES) if cfg.head else nn.Identity()
        self.register_buffer("mean", torch.zeros(n_in))
        self.register_buffer("std", torch.ones(n_in))

    def features(self, centers: torch.Tensor) -> torch.Tensor:
        """The network's inputs before normalisation: the centres, or (x_l - x_r, y_l - y_r) if relative."""
        if not self.relative:
            return centers
        return centers[..., 2:4] - centers[..., 0:2]

    def set_normalisation(self, mean: torch.Tensor, std: torch.Tensor) -> None:
        """Fix the input normalisation (per feature mean and std of `features`, metres)."""
        self.mean.copy_(mean)
        self.std.copy_(std.clamp_min(1e-3))

    def past_state(self, batch: int) -> torch.Tensor:
        """The start-of-segment history: (batch, past, 5) zeros, one row per earlier step (the four centres and 1
        for a step that happened; zeros = none yet)."""
        return torch.zeros(batch, self.past, 5, device=self.mean.device)

    def with_past(self, centers: torch.Tensor, past: torch.Tensor) -> torch.Tensor:
        """(B, past + T, 5): the history followed by this call's steps, each with its 1."""
        return torch.cat([past, torch.cat([centers, torch.ones_like(centers[..., :1])], -1)], 1)

    def walk_scores(self, seq: torch.Tensor, steps: int) -> torch.Tensor:
        """(B, T, 2) separations of the last `steps` rows of `seq` z-scored by the mean and spread of the last
        `walk_window` steps (this one included; the spread at least WALK_MIN_SPREAD m)."""
        seq = seq[:, seq.shape[1] - (self.walk_window - 1 + steps) :]
        valid = seq[..., 4:5]
        sep = self.features(seq[..., :4])
        sums = torch.cat([sep * valid, sep**2 * valid, valid], -1).transpose(1, 2)  # (B, 5, K - 1 + T)
        kernel = torch.ones(5, 1, self.walk_window, dtype=seq.dtype, device=seq.device)
        window = nn.functional.conv1d(sums, kernel, groups=5).transpose(1, 2)  # (B, T, 5): sums over K steps
        n = window[..., 4:5]
        mean = window[..., 0:2] / n
        spread = (window[..., 2:4] / n - mean**2).clamp_min(0.0).sqrt().clamp_min(WALK_MIN_SPREAD)
        return (sep[:, sep.shape[1] - steps :] - mean) / spread

    def velocities(self, seq: torch.Tensor, steps: int) -> torch.Tensor:
        """(B, T, 4) each leg's displacement over the last `velocity_lag` steps of `seq`'s last `steps` rows,
        in units of VELOCITY_SCALE m/s; zero where the earlier step is before the segment's start."""
        now = seq[:, seq.shape[1] - steps :]
        then = seq[:, seq.shape[1] - steps - self.velocity_lag : seq.shape[1] - self.velocity_lag]
        scale = self.velocity_lag * GAIT_STEP_S * VELOCITY_SCALE
        return (now[..., :4] - then[..., :4]) * then[..., 4:5] / scale

    def relative_velocities(self, seq: torch.Tensor, steps: int) -> tuple[torch.Tensor, torch.Tensor]:
        """The velocities of `velocities` for the last `steps` rows (B, T, 4), and the same divided by the legs' mean
        speed over the last `speed_window` steps (this one included; steps before the segment's start left out; at
        least SPEED_MIN m/s). Both from one pass over the window's velocities (few graph operations per step)."""
        k = self.speed_window - 1 + steps
        vel = self.velocities(seq, k)  # (B, K - 1 + T, 4), VELOCITY_SCALE units; zero before the segment's start
        valid = seq[:, seq.shape[1] - k - self.velocity_lag : seq.shape[1] - self.velocity_lag, 4]  # (B, K-1+T)
        speed = vel.unflatten(-1, (2, 2)).norm(dim=-1).mean(-1)  # (B, K - 1 + T): the two legs' mean speed
        kernel = torch.ones(2, 1, self.speed_window, dtype=seq.dtype, device=seq.device)
        window = nn.functional.conv1d(torch.stack([speed, valid], 1), kernel, groups=2)  # (B, 2, T): window sums
        mean = (window[:, 0] / window[:, 1].clamp_min(1.0)).clamp_min(SPEED_MIN / VELOCITY_SCALE)
        now = vel[:, vel.shape[1] - steps :]
        return now, now / mean.unsqueeze(-1)

    def forward(self, centers: torch.Tensor, state: State | None = None) -> tuple[torch.Tensor, State]:
        feats = self.features(centers)
        x = (feats - self.mean) / self.std  # (B, T, 4 or 2)
        if not self.past:
            y, state = _run(self.rnn, x, state)  # (B, T, hidden * directions)
            return self.head(y), state
        past = self.past_state(centers.shape[0]) if state is None else state[-1]
        seq = self.with_past(centers, past)
        steps = centers.shape[1]
        extra = [self.walk_scores(seq, steps)] if self.walk_window else []
        if self.speed_window:
            extra += self.relative_velocities(seq, steps)
        elif self.velocity_lag:
            extra.append(self.velocities(seq, steps))
        y, rnn_state = _run(self.rnn, torch.cat([x, *extra], -1), None if state is None else state[:-1])
        return self.head(y), (*rnn_state, seq[:, seq.shape[1] - self.past :])


def parameter_count(module: nn.Module) -> int:
    """Number of trainable parameters."""
    return sum(p.numel() for p in module.parameters())


class Bundle(nn.Module):
    """All three networks of a run, built from its `RunConfig`."""

    def __init__(self, cnn: CNNConfig, tracker: TrackerConfig, gait: GaitConfig) -> None:
        super().__init__()
        self.cnn = CNN(cnn)
        self.rnn = TrackerRNN(tracker)
        self.gait = GaitNet(gait)

    def tracker(self) -> Tracker:
        """The CNN and recurrent tracker as one stream model (shares parameters)."""
        return Tracker(self.cnn, self.rnn)


def save_checkpoint(path: Path, bundle: Bundle, config: dict[str, Any], **extra: Any) -> None:
    """Write a checkpoint that carries its own configuration (atomic rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save({"config": config, "model": bundle.state_dict(), **extra}, tmp)
    os.replace(tmp, path)


def load_checkpoint(path: Path) -> tuple[Bundle, Any, dict[str, Any]]:
    """(bundle, RunConfig, raw checkpoint dict) from a checkpoint written by `save_checkpoint`."""
    from .config import RunConfig, from_dict, saved_config

    if not Path(path).is_file():
        raise FileNotFoundError(f"{path}: no such checkpoint")
    ckpt = torch.load(path, map_location="cpu", weights_only=False)
    cfg = from_dict(RunConfig, saved_config(ckpt["config"]))
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)
    bundle.load_state_dict(ckpt["model"])
    bundle.eval()
    return bundle, cfg, ckpt
