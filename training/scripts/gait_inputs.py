"""Which centres a LOSO fold's gait graph reads phases from best: tracked or annotated, on the same frames.

For every held-out recording of a LOSO run (`OUT/<fold>/model.pt`, the fold's own CNN, tracker and gait graph),
on the gait-labelled frames inside tracking segments (the frames end to end gait counts), this prints the phase
accuracy of the gait graph fed with
- `tracked`: the centres the fold's CNN and tracker decode from the laser points (end to end);
- `annotated`: the annotated centres (the tracked ones on frames whose annotation lies outside the box);
- `annotated+10mm`: the annotated centres with 1 cm of white noise, the size of the tracking's jitter;
- `half-way`: the annotated centres moved half-way to the tracked ones, in time order;
- `shuffled`: the annotated centres plus the tracked-minus-annotated differences shuffled in time (the same
  differences, not in step with the walk);
- `annotated-2f`, `annotated+2f`: the annotated centres of 2 frames (50 ms) earlier / later (a segment's ends held);
- `tracked±4f`: the tracked centres averaged over a centred window of ±4 frames (as smooth as the annotations);
and, per annotated phase, the mean tracked-minus-annotated offset of each leg (cm). Every input runs through the
graph over each tracking segment from a zero state, as end to end does; `evaluate`'s `gait_from_annotations_tracked`
runs the annotated centres over whole gait segments, so its figure differs a little from `annotated` here. A
phase read better from `half-way` than from `shuffled` is carried by a difference in step with the walk, that is
by the laser points rather than by noise.

    .venv/bin/python training/scripts/gait_inputs.py OUT [DATA_DIR]   (default ../shared/data/ltgad-real)
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ltgad_train.config import resolve_data
from ltgad_train.data import gait_classes
from ltgad_train.evaluate import TorchRunner, decode, load_recordings
from ltgad_train.loo import fold_groups
from ltgad_train.model import load_checkpoint

PHASES = ("LDS", "LS/RW", "RDS", "RS/LW")
INPUTS = (
    "tracked",
    "annotated",
    "annotated+10mm",
    "half-way",
    "shuffled",
    "annotated-2f",
    "annotated+2f",
    "tracked±4f",
)


def shifted(c: np.ndarray, k: int) -> np.ndarray:
    """(T, 4) centres of k frames later (k < 0: earlier), the segment's first / last frame held at its ends."""
    idx = np.clip(np.arange(len(c)) + k, 0, len(c) - 1)
    return c[idx]


def smoothed(c: np.ndarray, k: int) -> np.ndarray:
    """(T, 4) centres averaged over a centred window of ±k frames, the segment's ends held."""
    idx = np.clip(np.arange(len(c))[:, None] + np.arange(-k, k + 1)[None, :], 0, len(c) - 1)
    return c[idx].mean(1)


def inputs_of(seg, tracked: np.ndarray, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """The centre sequences (T, 4) of one tracking segment, as the module docstring lists them."""
    annotated = np.where(seg.labelled[:, None], seg.centers.astype(np.float64), tracked)
    diff = tracked - annotated
    return {
        "tracked": tracked,
        "annotated": annotated,
        "annotated+10mm": annotated + rng.normal(0.0, 0.010, annotated.shape),
        "half-way": annotated + 0.5 * diff,
        "shuffled": annotated + diff[rng.permutation(len(diff))],
        "annotated-2f": shifted(annotated, -2),
        "annotated+2f": shifted(annotated, 2),
        "tracked±4f": smoothed(tracked, 4),
    }


def recording_rows(runner: TorchRunner, tracking: list, rng: np.random.Generator) -> tuple[dict, np.ndarray]:
    """({input: (right, frames)}, (4 phases, 4) mean tracked-minus-annotated offsets in cm) of one recording."""
    hits = {k: [0, 0] for k in INPUTS}
    offsets, phases = [], []
    for seg in tracking:
        m = seg.gait > 0
        if not m.any():
            continue
        tracked = decode(runner.track(seg.points)).astype(np.float64)
        true = gait_classes(seg.gait[m])
        for name, centres in inputs_of(seg, tracked, rng).items():
            pred = runner.gait(centres.astype(np.float32), seg.period_ms).argmax(-1)[m]
            hits[name][0] += int((pred == true).sum())
            hits[name][1] += int(m.sum())
        both = m & seg.labelled
        offsets.append((tracked - seg.centers)[both])
        phases.append(gait_classes(seg.gait[both]))
    if not offsets:  # a recording without gait labels
        return hits, np.full((4, 4), np.nan)
    d, t = np.concatenate(offsets), np.concatenate(phases)
    table = np.array([d[t == k].mean(0) * 100 if (t == k).any() else np.full(4, np.nan) for k in range(4)])
    return hits, table


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out", type=Path, help="a LOSO run: OUT/<fold>/model.pt per subject")
    p.add_argument("data", nargs="?", default="../shared/data/ltgad-real")
    p.add_argument("--seed", type=int, default=0, help="seed of the noise and the shuffle")
    args = p.parse_args()
    recordings = {name: (tracking, gait) for name, tracking, gait in load_recordings([resolve_data(args.data)])}
    rng = np.random.default_rng(args.seed)
    folds: dict[str, dict] = {}
    accuracy = ["| fold | recording | frames | " + " | ".join(INPUTS) + " |", "|---" * (len(INPUTS) + 3) + "|"]
    offsets = ["| fold | recording | phase | right x | right y | left x | left y |", "|---" * 7 + "|"]
    for fold, names in fold_groups(sorted(recordings), "subject").items():
        ckpt = args.out / fold / "model.pt"
        if not ckpt.is_file():
            raise SystemExit(f"{ckpt}: no such checkpoint (a LOSO run has one folder per subject)")
        runner = TorchRunner(load_checkpoint(ckpt)[0])
        total = folds.setdefault(fold, {k: [0, 0] for k in INPUTS})
        for name in names:
            hits, table = recording_rows(runner, recordings[name][0], rng)
            if not hits["tracked"][1]:
                continue
            for k in INPUTS:
                total[k][0] += hits[k][0]
                total[k][1] += hits[k][1]
            cells = " | ".join(f"{100 * hits[k][0] / hits[k][1]:.1f}" for k in INPUTS)
            accuracy.append(f"| {fold} | {name} | {hits['tracked'][1]} | {cells} |")
            offsets += [f"| {fold} | {name} | {phase} | " + " | ".join(f"{v:+.2f}" for v in table[k]) + " |"
                        for k, phase in enumerate(PHASES)]  # fmt: skip
    means = {k: np.mean([100 * f[k][0] / f[k][1] for f in folds.values() if f[k][1]]) for k in INPUTS}
    print("Phase accuracy (%) on the gait-labelled frames inside tracking segments\n")
    print("\n".join(accuracy))
    print("\nmean over folds: " + ", ".join(f"{k} {v:.2f} %" for k, v in means.items()))
    print("\nMean tracked-minus-annotated offset (cm) by annotated phase\n")
    print("\n".join(offsets))


if __name__ == "__main__":
    main()
