"""Rasterise + encode labels through the binding vs a straightforward numpy version of the same
mapping, on batches of real frames (or simulated ones where the real recordings are absent).

Run: scripts/bench-binding (also runs the criterion benchmark of the Rust side).
One thread, best of several repetitions; prints frames/s and the speed-up.
"""

import argparse
import os
import sys
import time
from pathlib import Path

import ltgad
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tests"))
from numpy_reference import numpy_batch  # noqa: E402  (the tests' independent numpy oracle)

REAL = Path(__file__).resolve().parents[4] / "shared" / "data" / "ltgad-real"


def numpy_per_frame(
    points: np.ndarray, centers: np.ndarray, size: int = 112
) -> tuple[np.ndarray, np.ndarray]:
    """The straightforward version: one frame at a time, as a dataset's __getitem__ would."""
    imgs = np.zeros((points.shape[0], size, size), np.uint8)
    grids = np.zeros((points.shape[0], 294), np.float32)
    for f in range(points.shape[0]):
        img, grid = numpy_batch(points[f : f + 1], centers[f : f + 1], size)
        imgs[f], grids[f] = img[0], grid[0]
    return imgs, grids


def binding_into(points: np.ndarray, centers: np.ndarray, out: np.ndarray) -> None:
    ltgad.rasterize(points, out=out)
    ltgad.encode_labels(centers)


def binding_batch(points: np.ndarray, centers: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return ltgad.rasterize(points), ltgad.encode_labels(centers)


def frames_for_bench(n: int) -> tuple[np.ndarray, np.ndarray, str]:
    if REAL.is_dir():
        pts, cen = [], []
        for folder in ltgad.find_recordings(REAL):
            rec = ltgad.read_recording(folder)
            idx = np.concatenate([np.arange(s, e + 1) for s, e in rec.segments])
            pts.append(np.nan_to_num(rec.points[idx], nan=0.0))
            cen.append(rec.centers[idx])
        width = max(p.shape[1] for p in pts)
        p = np.concatenate([np.pad(x, ((0, 0), (0, width - x.shape[1]), (0, 0))) for x in pts])
        c = np.concatenate(cen)
        source = f"real recordings ({len(p)} frames, {width} point slots each)"
    else:
        rec = ltgad.simulate(n, seed=1)
        p, c = np.nan_to_num(rec.points, nan=0.0), rec.centers
        source = f"simulated walk ({len(p)} frames, {p.shape[1]} point slots each)"
    reps = int(np.ceil(n / len(p)))
    return np.tile(p, (reps, 1, 1))[:n], np.tile(c, (reps, 1))[:n], source


def best_rate(fn, *args, repeat: int = 5) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn(*args)
        best = min(best, time.perf_counter() - t)
    return args[0].shape[0] / best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--frames", type=int, default=20_000)
    args = ap.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    points, centers, source = frames_for_bench(args.frames)
    img_b, grid_b = binding_batch(points, centers)
    img_n, grid_n = numpy_batch(points, centers)
    assert np.array_equal(img_b, img_n), "binding and numpy rasters differ"
    assert np.abs(grid_b - grid_n).max() < 1e-6, "binding and numpy label grids differ"
    img_f, grid_f = numpy_per_frame(points[:500], centers[:500])
    assert np.array_equal(img_f, img_n[:500]) and np.array_equal(grid_f, grid_n[:500])
    out = np.zeros_like(img_b)
    b = best_rate(binding_batch, points, centers)
    bo = best_rate(binding_into, points, centers, out)
    nb = best_rate(numpy_batch, points, centers)
    nf = best_rate(numpy_per_frame, points[:2000], centers[:2000], repeat=3)
    print(f"data: {source}")
    print(f"binding rasterize+encode_labels, new arrays:       {b:>12,.0f} frames/s")
    print(f"binding rasterize(out=reused)+encode_labels:       {bo:>12,.0f} frames/s")
    print(f"numpy, whole batch vectorised:                     {nb:>12,.0f} frames/s")
    print(f"numpy, frame by frame (straightforward):           {nf:>12,.0f} frames/s")
    print(f"speed-up over frame-by-frame numpy: {b / nf:.0f}x (new arrays), {bo / nf:.0f}x (reused buffer)")
    print(f"speed-up over batch-vectorised numpy: {b / nb:.1f}x (new arrays), {bo / nb:.1f}x (reused buffer)")
    t = time.perf_counter()
    rec = ltgad.simulate(5000, seed=2)
    dt = time.perf_counter() - t
    print(f"simulator: {len(rec) / dt:,.0f} frames/s (5000 frames, UBG-04LX-F01, through the binding)")


if __name__ == "__main__":
    main()
