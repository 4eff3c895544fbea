"""Annotated double support against a kinematic one read from the annotated centres of the real recordings.

In the walker frame a shin in swing moves towards the laser (its y falls). A frame is kinematic double support
when no shin moves towards the laser faster than `r` times the recording's swing speed (the 95th percentile of
the shins' speed towards the laser); the velocity is the centred difference over +-2 frames of the annotated
centres, on labelled frames inside the gait ranges. For each recording this prints the kinematic share at a few
`r`, its frame-by-frame agreement with the annotated LDS/RDS, and the `r` at which the two shares are equal.
r = 0 is the simulator's rule (both feet planted); a larger r counts the slow ends of a swing as support.

    .venv/bin/python training/scripts/ds_kinematic.py [DATA_DIR]   (default ../shared/data/ltgad-real)
"""

from __future__ import annotations

import sys

import numpy as np

from ltgad_train.config import resolve_data
from ltgad_train.data import DOUBLE_SUPPORT_CLASSES, gait_classes
from ltgad_train.evaluate import load_recordings

RATIOS = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)


def speeds_and_labels(segments: list) -> tuple[np.ndarray, np.ndarray]:
    """(frames, 2) speeds along y (m/s, + away from the laser) and (frames,) annotated double support."""
    speeds, labels = [], []
    for seg in segments:
        y = seg.centers.astype(np.float64).reshape(-1, 2, 2)[:, :, 1]
        v = np.full_like(y, np.nan)
        v[2:-2] = (y[4:] - y[:-4]) / (4 * seg.period_ms / 1000)
        good = (seg.gait > 0) & seg.labelled & np.isfinite(v).all(1)
        speeds.append(v[good])
        labels.append(np.isin(gait_classes(seg.gait[good]), DOUBLE_SUPPORT_CLASSES))
    return np.concatenate(speeds), np.concatenate(labels)


def kinematic_support(v: np.ndarray, r: float, swing: float) -> np.ndarray:
    """(frames,) no shin moving towards the laser faster than `r` x `swing` (m/s); `v` (frames, 2) speeds."""
    return (v > -r * swing).all(1)


def main() -> None:
    data = resolve_data(sys.argv[1] if len(sys.argv) > 1 else "../shared/data/ltgad-real")
    for name, _, gait_segments in load_recordings([data]):
        if not gait_segments:
            continue
        v, ds = speeds_and_labels(gait_segments)
        swing = float(np.percentile(-v, 95))
        cells = []
        for r in RATIOS:
            kin = kinematic_support(v, r, swing)
            cells.append(f"r {r:.1f}: {kin.mean() * 100:4.1f} % (agree {(kin == ds).mean() * 100:4.1f})")
        grid = np.linspace(0, 1, 201)
        match = grid[np.argmin([abs(kinematic_support(v, r, swing).mean() - ds.mean()) for r in grid])]
        print(f"{name}: swing {swing:.2f} m/s, annotated DS {ds.mean() * 100:4.1f} % | " + " | ".join(cells))
        print(f"    equal shares at r = {match:.2f}")


if __name__ == "__main__":
    main()
