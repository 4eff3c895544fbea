"""An independent numpy version of the documented raster and label mappings (README,
Conventions), written from the formulas and not from the Rust code: the oracle the binding's tests
compare against, also used by the binding benchmark (crates/py/bench/bench_binding.py)."""

import ltgad
import numpy as np


def numpy_batch(points: np.ndarray, centers: np.ndarray, size: int = 112) -> tuple[np.ndarray, np.ndarray]:
    """The documented raster and label mappings, vectorised in numpy."""
    x0, x1, y0, y1 = ltgad.DEFAULT_BOX
    frames = points.shape[0]
    img = np.zeros((frames, size, size), np.uint8)
    x = points[..., 0].astype(np.float64)
    y = points[..., 1].astype(np.float64)
    row = np.floor((y1 - y) / (y1 - y0) * size)
    col = np.floor((x - x0) / (x1 - x0) * size)
    ok = (row >= 0) & (row < size) & (col >= 0) & (col < size) & ~((x == 0) & (y == 0))
    f, _ = np.nonzero(ok)
    img[f, row[ok].astype(np.int64), col[ok].astype(np.int64)] = 1
    grid = np.zeros((frames, 7, 7, 2, 3), np.float32)
    c = centers.astype(np.float64).reshape(frames, 2, 2)
    r = (y1 - c[..., 1]) / (y1 - y0) * 7
    k = (c[..., 0] - x0) / (x1 - x0) * 7
    ri, ki = np.floor(r).astype(np.int64), np.floor(k).astype(np.int64)
    fi = np.repeat(np.arange(frames), 2)
    leg = np.tile([0, 1], frames)
    grid[fi, ri.ravel(), ki.ravel(), leg, 0] = 1.0
    grid[fi, ri.ravel(), ki.ravel(), leg, 1] = (r - ri).ravel()
    grid[fi, ri.ravel(), ki.ravel(), leg, 2] = (k - ki).ravel()
    return img, grid.reshape(frames, 294)
