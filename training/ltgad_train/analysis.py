"""Error analysis of held-out folds: where the tracker fails.

Per leg and frame of a fold's test recordings: the error against how many
laser points lie near the annotated leg, against the leg's distance from the
box centre, and against the annotated gait phase; plus a plot of the frames
with the largest errors. `analyse_loo` does it for every fold of a
`loo --by subject` (or `--by recording`) run, each with its own held-out model.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import ltgad
import matplotlib.pyplot as plt
import numpy as np

from . import augment as A
from . import data as D
from .config import resolve_data
from .evaluate import SegmentResult, TorchRunner, load_recordings, run_segments
from .metrics import leg_errors
from .model import load_checkpoint

POINT_BINS = (0, 3, 6, 11, 21, 10_000)  # points within 12 cm of the annotated leg: 0-2, 3-5, 6-10, 11-20, 21+
DIST_BINS = (0.0, 0.1, 0.2, 0.3, 0.4, 10.0)  # m from the box centre
PHASES = ("unlabelled", *D.GAIT_STATES)


def _bins(edges: tuple, unit: str) -> list[str]:
    """Half-open bin labels, "[lo, hi) unit", the last one ">= lo unit"."""
    last = len(edges) - 2
    labels = [f"[{edges[i]:g}, {edges[i + 1]:g}) {unit}" for i in range(last)]
    return [*labels, f">= {edges[last]:g} {unit}"]


def leg_table(results: list[SegmentResult]) -> dict[str, np.ndarray]:
    """Per labelled leg: error (cm), points near it, distance from the box centre (m), gait code, frame ids."""
    centre = np.array([(D.BOX[0] + D.BOX[1]) / 2, (D.BOX[2] + D.BOX[3]) / 2])
    cols: dict[str, list[np.ndarray]] = {k: [] for k in ("error_cm", "points", "dist_m", "gait", "segment", "frame")}
    for i, r in enumerate(results):
        m = r.segment.labelled
        if not m.any():
            continue
        c = r.segment.centers[m]
        cols["error_cm"].append(leg_errors(r.pred[m], c).ravel() * 100)
        cols["points"].append(A.points_near(r.segment.points[m], c).ravel())
        cols["dist_m"].append(np.linalg.norm(c.reshape(-1, 2, 2) - centre, axis=-1).ravel())
        cols["gait"].append(np.repeat(r.segment.gait[m], 2))
        cols["segment"].append(np.full(2 * int(m.sum()), i))
        cols["frame"].append(np.repeat(np.nonzero(m)[0], 2))
    return {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}


def breakdown(table: dict[str, np.ndarray]) -> dict[str, dict[str, dict[str, float]]]:
    """Mean / median error (cm), share of legs over 10 cm and count per bin of each factor."""

    def stats(sel: np.ndarray) -> dict[str, float]:
        e = table["error_cm"][sel]
        if not e.size:
            return {"legs": 0, "mean_cm": float("nan"), "median_cm": float("nan"), "over_10cm": float("nan")}
        return {"legs": int(e.size), "mean_cm": float(e.mean()), "median_cm": float(np.median(e)),
                "over_10cm": float((e > 10).mean())}  # fmt: skip

    out: dict[str, dict[str, dict[str, float]]] = {"points_near_leg": {}, "distance_from_box_centre": {}, "gait": {}}
    for name, lo, hi in zip(_bins(POINT_BINS, "points"), POINT_BINS[:-1], POINT_BINS[1:], strict=True):
        out["points_near_leg"][name] = stats((table["points"] >= lo) & (table["points"] < hi))
    for name, lo, hi in zip(_bins(DIST_BINS, "m"), DIST_BINS[:-1], DIST_BINS[1:], strict=True):
        out["distance_from_box_centre"][name] = stats((table["dist_m"] >= lo) & (table["dist_m"] < hi))
    for code, name in enumerate(PHASES):
        out["gait"][name] = stats(table["gait"] == code)
    return out


def worst_frames(
    results: list[SegmentResult], table: dict[str, np.ndarray], path: Path, title: str, k: int = 6
) -> None:
    """Plot the `k` frames with the largest leg error (distinct frames): points, truth ^, prediction x."""
    order = np.argsort(-table["error_cm"])
    picked: list[tuple[int, int, float]] = []
    for i in order:
        key = (int(table["segment"][i]), int(table["frame"][i]))
        if all(abs(key[1] - f) > 10 or key[0] != s for s, f, _ in picked):  # not the same moment twice
            picked.append((*key, float(table["error_cm"][i])))
        if len(picked) == k:
            break
    fig, axes = plt.subplots(1, max(1, len(picked)), figsize=(2.6 * max(1, len(picked)), 3.2), squeeze=False)
    for ax, (s, f, err) in zip(axes[0], picked, strict=False):
        seg, pred = results[s].segment, results[s].pred
        ax.scatter(seg.points[f, :, 0], seg.points[f, :, 1], s=4, c="tab:blue")
        for leg, color in ((0, "tab:red"), (1, "goldenrod")):
            ax.scatter(*seg.centers[f, 2 * leg : 2 * leg + 2], marker="^", s=50, c=color)
            ax.scatter(*pred[f, 2 * leg : 2 * leg + 2], marker="x", s=50, c=color)
        ax.set_xlim(D.BOX[0], D.BOX[1])
        ax.set_ylim(D.BOX[2], D.BOX[3])
        ax.set_aspect("equal")
        ax.set_title(f"{seg.name.split(':')[0]} +{f}\n{err:.1f} cm", fontsize=7)
        ax.tick_params(labelsize=6)
    fig.suptitle(f"{title}: largest errors (red right, yellow left; truth ^, prediction x)", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def analyse_loo(loo_dir: Path, data: str, plots: Path | None = None) -> dict[str, dict]:
    """Breakdown per fold of a `loo` run (each fold's own model on its held-out recordings); writes
    `<loo_dir>/analysis.json` and, with `plots`, `<plots>/<run>_<fold>_worst.png`."""
    report: dict[str, dict] = {}
    paths = {p.name: p for p in ltgad.find_recordings(resolve_data(data))}
    for result in sorted(loo_dir.glob("*/result.json")):
        fold = result.parent.name
        tested = json.loads(result.read_text()).get("recordings", [fold])
        bundle, _, _ = load_checkpoint(result.parent / "model.pt")
        runner = TorchRunner(bundle)
        results = [r for _, tr, _ in load_recordings([str(paths[t]) for t in tested]) for r in run_segments(runner, tr)]
        table = leg_table(results)
        report[fold] = breakdown(table)
        if plots is not None:
            plots.mkdir(parents=True, exist_ok=True)
            worst_frames(results, table, plots / f"{loo_dir.name}_{fold}_worst.png", f"{fold} (held out)")
    (loo_dir / "analysis.json").write_text(json.dumps(report, indent=2))
    return report


def markdown(report: dict[str, dict]) -> str:
    """One table per factor: rows = bins, columns = folds (mean cm / share of legs over 10 cm / legs)."""
    folds = list(report)
    lines = []
    for factor in ("points_near_leg", "distance_from_box_centre", "gait"):
        lines += [f"**{factor.replace('_', ' ')}** (mean error cm / legs > 10 cm / legs)", ""]
        lines += ["| bin | " + " | ".join(folds) + " |", "|---" * (len(folds) + 1) + "|"]
        for name in next(iter(report.values()))[factor]:
            cells = []
            for f in folds:
                s = report[f][factor][name]
                cells.append(f"{s['mean_cm']:.2f} / {100 * s['over_10cm']:.0f} % / {s['legs']}" if s["legs"] else "-")
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)
