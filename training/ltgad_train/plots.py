"""PNG plots of an evaluation: error CDF, example frames, gait timeline."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from . import data as D
from .evaluate import Runner, SegmentResult
from .metrics import leg_errors


def error_cdf(raw: dict[str, list[SegmentResult]], path: Path) -> None:
    """Cumulative distribution of per-leg errors (cm), one curve per recording."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, results in raw.items():
        e = [leg_errors(r.pred[r.segment.labelled], r.segment.centers[r.segment.labelled]).ravel() for r in results]
        e = np.sort(np.concatenate(e)) * 100 if e else np.zeros(0)
        if e.size:
            ax.plot(e, np.arange(1, e.size + 1) / e.size, label=name)
    ax.set_xlabel("leg-centre error (cm)")
    ax.set_ylabel("fraction of legs")
    ax.set_xlim(0, 15)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def example_frames(result: SegmentResult, frames: list[int], path: Path) -> None:
    """Laser points, annotated centres (triangles) and predictions (crosses) of a few frames."""
    fig, axes = plt.subplots(1, len(frames), figsize=(3 * len(frames), 3.2), squeeze=False)
    seg = result.segment
    for ax, f in zip(axes[0], frames, strict=True):
        p = seg.points[f]
        ax.scatter(p[:, 0], p[:, 1], s=4, c="tab:blue")
        for leg, color in ((0, "tab:red"), (1, "goldenrod")):
            if seg.labelled[f]:
                ax.scatter(*seg.centers[f, 2 * leg : 2 * leg + 2], marker="^", s=50, c=color)
            ax.scatter(*result.pred[f, 2 * leg : 2 * leg + 2], marker="x", s=50, c=color)
        ax.set_xlim(D.BOX[0] / 2, D.BOX[1] / 2)
        ax.set_ylim(D.BOX[2], D.BOX[3] - 0.2)
        ax.set_aspect("equal")
        ax.set_title(f"{seg.name.split(':')[0]} +{f}", fontsize=8)
        ax.tick_params(labelsize=6)
    fig.suptitle("points; truth ^, prediction x (red right, yellow left)", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def gait_timeline(result: SegmentResult, path: Path, frames: int = 400) -> None:
    """True vs predicted gait state over the first `frames` labelled frames of a segment."""
    seg = result.segment
    idx = np.nonzero(seg.gait > 0)[0][:frames]
    fig, ax = plt.subplots(figsize=(9, 2.6))
    ax.step(idx, D.gait_classes(seg.gait[idx]), where="post", label="annotated", lw=2)
    ax.step(idx, result.gait_pred[idx], where="post", label="predicted", lw=1)
    ax.set_yticks(range(4), D.GAIT_STATES)
    ax.set_xlabel(f"frame of {seg.name}")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_plots(raw: dict[str, list[SegmentResult]], runner: Runner, out: Path) -> list[Path]:
    """error_cdf.png, frames_<rec>.png (worst and typical frames) and gait_<rec>.png."""
    out.mkdir(parents=True, exist_ok=True)
    written = [out / "error_cdf.png"]
    error_cdf(raw, written[0])
    for name, results in raw.items():
        if not results:
            continue
        longest = max(results, key=lambda r: len(r.segment))
        m = longest.segment.labelled
        if m.any():
            e = leg_errors(longest.pred, longest.segment.centers).max(1)
            e[~m] = -1
            worst = int(e.argmax())
            typical = [int(i) for i in np.nonzero(m)[0][:: max(1, m.sum() // 3)][:3]]
            example_frames(longest, [*typical, worst], out / f"frames_{name}.png")
            written.append(out / f"frames_{name}.png")
        gaited = [r for r in results if (r.segment.gait > 0).any()]
        if gaited:
            gait_timeline(max(gaited, key=lambda r: int((r.segment.gait > 0).sum())), out / f"gait_{name}.png")
            written.append(out / f"gait_{name}.png")
    return written
