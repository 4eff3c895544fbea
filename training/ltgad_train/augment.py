"""Augmentations for unseen patients and walkers, beyond the binding's mirror and pixel shifts.

Shifts over the whole box, small rotations about the laser (walker yaw, sensor
mounting), scaling about the legs' midpoint (shin size, stance width), point
dropout, the authors' crop at the box edges (partial legs) and the 1 cm
quantisation of the real points' x. Pixel shifts and mirroring stay the
binding's (`ltgad.shift`, `ltgad.mirror`); cell coordinates come from
`ltgad.centers_to_cells`.

The binding has no rotation, scaling, dropout or crop; they are written here
(metres in the walker frame, NaN = no point) until it does.
"""

from __future__ import annotations

import ltgad
import numpy as np

from .config import DataConfig

BOX = tuple(ltgad.DEFAULT_BOX)
SIZE = ltgad.RASTER_SIZE
NEAR = 0.12  # m: a laser point this close to a labelled centre counts as a point on that leg


def box_shifts(centers: np.ndarray, rng: np.random.Generator, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """Per frame of (F, 4) centres a (rows, cols) pixel shift drawn uniformly from all shifts that keep both
    legs `margin` m inside the box (`ltgad.shift` convention: +rows = away from the far edge); (0, 0) when none
    does."""
    cells = np.asarray(ltgad.centers_to_cells(centers.astype(np.float64), box=BOX))  # (F, 4) row_r, col_r, row_l, col_l
    px = cells * (SIZE / ltgad.GRID_CELLS)
    m_rows = margin * SIZE / (BOX[3] - BOX[2])
    m_cols = margin * SIZE / (BOX[1] - BOX[0])
    rows_px, cols_px = px[:, [0, 2]], px[:, [1, 3]]
    lo_r = np.ceil(m_rows - rows_px.min(1)).astype(np.int64)
    hi_r = np.floor(SIZE - m_rows - rows_px.max(1)).astype(np.int64)
    lo_c = np.ceil(m_cols - cols_px.min(1)).astype(np.int64)
    hi_c = np.floor(SIZE - m_cols - cols_px.max(1)).astype(np.int64)
    ok = (lo_r <= hi_r) & (lo_c <= hi_c)
    rows = np.where(ok, lo_r + np.floor(rng.random(len(px)) * (hi_r - lo_r + 1)).astype(np.int64), 0)
    cols = np.where(ok, lo_c + np.floor(rng.random(len(px)) * (hi_c - lo_c + 1)).astype(np.int64), 0)
    bad = ~np.asarray(ltgad.shift_keeps_inside(centers, rows, cols, box=BOX, size=SIZE, margin=margin))
    rows[bad], cols[bad] = 0, 0  # the binding decides at the rounding edge
    return rows, cols


def segment_box_shift(centers: np.ndarray, rng: np.random.Generator, margin: float) -> tuple[int, int]:
    """One (rows, cols) shift for a whole segment keeping every frame's legs `margin` m inside the box."""
    if not len(centers):
        return 0, 0
    x, y = centers[:, [0, 2]], centers[:, [1, 3]]
    corners = np.array([[x.min(), y.min(), x.max(), y.max()]])  # the segment's extent as one "frame"
    r, c = box_shifts(corners, rng, margin)
    return int(r[0]), int(c[0])


def rotate_scale(
    points: np.ndarray, centers: np.ndarray, angle: np.ndarray, scale: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Rotate every frame by `angle` (rad, counter-clockwise seen from above) about the laser, then scale it
    by `scale` about its legs' midpoint. (F, P, 2) points, (F, 4) centres, (F,) angle and scale."""
    cos, sin = np.cos(angle)[:, None], np.sin(angle)[:, None]

    def rot(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return x * cos - y * sin, x * sin + y * cos

    px, py = rot(points[..., 0], points[..., 1])
    rx, ry = rot(centers[:, [0]], centers[:, [1]])
    lx, ly = rot(centers[:, [2]], centers[:, [3]])
    mx, my = (rx + lx) / 2, (ry + ly) / 2
    s = scale[:, None]
    out_points = np.stack([mx + s * (px - mx), my + s * (py - my)], -1).astype(np.float32)
    out_centers = np.concatenate([mx + s * (rx - mx), my + s * (ry - my), mx + s * (lx - mx), my + s * (ly - my)], 1)
    return out_points, out_centers.astype(np.float32)


def points_near(points: np.ndarray, centers: np.ndarray, radius: float = NEAR) -> np.ndarray:
    """(F, 2) number of points within `radius` m of each leg's centre (right, left)."""
    out = []
    for leg in (0, 1):
        d = np.linalg.norm(points - centers[:, None, 2 * leg : 2 * leg + 2], axis=-1)
        out.append((d < radius).sum(1))  # NaN distances compare False
    return np.stack(out, 1)


def crop(points: np.ndarray, window: tuple[float, ...]) -> np.ndarray:
    """The points outside window (x0, x1, y0, y1) set to NaN (the recordings keep only those inside)."""
    x0, x1, y0, y1 = window
    x, y = points[..., 0], points[..., 1]
    keep = (x > x0) & (x < x1) & (y > y0) & (y < y1)
    return np.where(keep[..., None], points, np.nan).astype(np.float32)


def thin_by_range(before: np.ndarray, after: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """`after` (points moved by a shift, (F, P, 2)) with each point that moved away from the laser dropped with
    probability 1 - r_before / r_after: a laser's points on a shin are spaced by its angular step times the
    range, so a leg shifted further away keeps as many points as one that far away has (a pixel shift alone
    keeps its near-range count). Points that moved closer are kept (missing points cannot be made up)."""
    r0 = np.hypot(before[..., 0], before[..., 1])
    r1 = np.hypot(after[..., 0], after[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        drop = rng.random(r1.shape) < 1.0 - r0 / r1  # NaN (no point) compares False: stays NaN
    return np.where(drop[..., None], np.nan, after).astype(np.float32)


def stride_apart(
    points: np.ndarray, centers: np.ndarray, rng: np.random.Generator, p: float, max_m: float, margin: float
) -> tuple[np.ndarray, np.ndarray]:
    """Longer and shorter steps: in each frame, with probability `p`, the two legs' points and centres are moved
    apart along y by d ~ U(-max_m, max_m) (the right leg by +d/2, the left by -d/2), so that legs far apart
    along the walk (one near the laser, one far) are seen with every subject's shins. A point belongs to the
    leg it is nearer to, within NEAR; others (clutter) stay. Left as it was: a frame with a leg of fewer than 3
    points (a hidden leg would be moved into view without points), whose legs are or would be within NEAR of
    each other, or would leave the box (`margin`)."""
    n = len(points)
    d = rng.uniform(-max_m, max_m, n) * (rng.random(n) < p)
    dist = np.stack([np.linalg.norm(points - centers[:, None, 2 * k : 2 * k + 2], axis=-1) for k in (0, 1)], -1)
    with np.errstate(invalid="ignore"):
        nearest = np.where(dist[..., 0] <= dist[..., 1], 0, 1)
        on_leg = np.nanmin(np.where(np.isnan(dist), np.inf, dist), -1) < NEAR
    moved_c = centers.astype(np.float32).copy()
    moved_c[:, 1] += d / 2
    moved_c[:, 3] -= d / 2
    zeros = np.zeros(n, np.int64)
    inside = np.asarray(ltgad.shift_keeps_inside(moved_c, zeros, zeros, box=BOX, size=SIZE, margin=margin))

    def gap(c: np.ndarray) -> np.ndarray:
        return np.hypot(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])

    apart = (gap(moved_c) >= NEAR) & (gap(centers) >= NEAR)
    ok = (d != 0) & inside & apart & (points_near(points, centers) >= 3).all(1)
    dy = np.where(nearest == 0, d[:, None] / 2, -d[:, None] / 2) * (on_leg & ok[:, None])
    out = points.astype(np.float32).copy()
    out[..., 1] += dy.astype(np.float32)
    return out, np.where(ok[:, None], moved_c, centers).astype(np.float32)


def blackout(
    points: np.ndarray, centers: np.ndarray, rng: np.random.Generator, share: float, max_frames: int
) -> np.ndarray:
    """Hidden legs on real motion: for each leg, stretches of 2..`max_frames` consecutive frames drawn to cover
    about `share` of its frames (less where two overlap), in which its points (within NEAR of its centre and
    nearer to it than to the other leg) are removed, as when the other leg or the walker's frame hides it; the
    labels stay. (F, P, 2) points, (F, 4) centres."""
    n = len(points)
    if share <= 0 or n == 0:
        return points
    dist = np.stack([np.linalg.norm(points - centers[:, None, 2 * k : 2 * k + 2], axis=-1) for k in (0, 1)], -1)
    hide = np.zeros((n, 2), bool)
    mean_len = (2 + max_frames) / 2
    for leg in (0, 1):
        for _ in range(rng.poisson(share * n / mean_len)):
            length = int(rng.integers(2, max_frames + 1))
            start = int(rng.integers(0, max(1, n - length + 1)))
            hide[start : start + length, leg] = True
    with np.errstate(invalid="ignore"):
        own = [(dist[..., k] < NEAR) & (dist[..., k] <= dist[..., 1 - k]) & hide[:, [k]] for k in (0, 1)]
    gone = own[0] | own[1]
    return np.where(gone[..., None], np.nan, points).astype(np.float32)


def quantise_x(points: np.ndarray, step: float) -> np.ndarray:
    """Points with x rounded to multiples of `step` m (the real recordings: 0.01); step 0 = unchanged."""
    if step <= 0:
        return points
    out = points.copy()
    out[..., 0] = np.round(out[..., 0] / step) * step
    return out


def perturb(
    points: np.ndarray,
    centers: np.ndarray,
    labelled: np.ndarray,
    rng: np.random.Generator,
    cfg: DataConfig,
    per_frame: bool = True,
) -> tuple[np.ndarray, np.ndarray]:
    """Rotation + scaling, point dropout and the edge crop of `cfg` on (F, P, 2) points and (F, 4) centres.

    Draws per frame (`per_frame`) or once for the whole sequence. A rotation
    or scaling that takes a labelled frame's legs out of the box (`shift_margin`),
    or a crop that leaves a visible leg fewer than 2 points, is undone for that frame.
    """
    n = len(points)
    k = n if per_frame else 1
    points, centers = points.astype(np.float32), centers.astype(np.float32)
    if cfg.rotate_deg > 0 or cfg.scale > 0:
        angle = np.broadcast_to(np.deg2rad(rng.uniform(-cfg.rotate_deg, cfg.rotate_deg, k)), (n,))
        scale = np.broadcast_to(rng.uniform(1 - cfg.scale, 1 + cfg.scale, k), (n,))
        p, c = rotate_scale(points, centers, np.asarray(angle), np.asarray(scale))
        zeros = np.zeros(n, np.int64)
        inside = ltgad.shift_keeps_inside(c, zeros, zeros, box=BOX, size=SIZE, margin=cfg.shift_margin)
        ok = ~labelled | np.asarray(inside)
        points = np.where(ok[:, None, None], p, points)
        centers = np.where(ok[:, None], c, centers)
    if cfg.dropout_max > 0:
        rate = np.broadcast_to(rng.uniform(0, cfg.dropout_max, k), (n,))
        drop = rng.random(points.shape[:2]) < rate[:, None]
        points = np.where(drop[..., None], np.nan, points).astype(np.float32)
    if cfg.crop_p > 0:
        on = np.broadcast_to(rng.random(k) < cfg.crop_p, (n,))
        cropped = crop(points, cfg.crop)
        before, after = points_near(points, centers), points_near(cropped, centers)
        ok = on & ~(labelled[:, None] & (before >= 2) & (after < 2)).any(1)
        points = np.where(ok[:, None, None], cropped, points)
    return points, centers
