"""Frames, segments and augmentation, all through the `ltgad` binding.

Real recordings are read with `ltgad.read_recording`, synthetic ones come
from `ltgad.simulate`; rasters, label grids, cell coordinates, mirroring and
pixel shifts are the binding's (one source of truth for every convention).
This module only slices arrays, samples and batches.
"""

from __future__ import annotations

from dataclasses import dataclass

import ltgad
import numpy as np
import torch

from . import augment as A
from .config import DataConfig, resolve_data

BOX = tuple(ltgad.DEFAULT_BOX)
SIZE = ltgad.RASTER_SIZE
GAIT_STATES = tuple(ltgad.GAIT_STATES)
GRID_SHAPE = (ltgad.GRID_CELLS, ltgad.GRID_CELLS, ltgad.LEGS, ltgad.VALUES_PER_LEG)  # a flat grid as [row, col, leg, k]


@dataclass
class Segment:
    """A contiguous run of frames (recurrent state resets at its start)."""

    name: str  # "<recording>:<first>-<last>" (inclusive frame numbers)
    points: np.ndarray  # (T, P, 2) float32 metres, NaN-padded
    centers: np.ndarray  # (T, 4) float32 (x_right, y_right, x_left, y_left), zeros where unlabelled
    gait: np.ndarray  # (T,) uint8 file codes 0..4 (0 = unlabelled)
    labelled: np.ndarray  # (T,) bool: centres are a usable tracking label (inside the box)
    hidden: np.ndarray | None  # (T, 2) bool: leg hidden from the laser (simulated only)
    synthetic: bool
    period_ms: float = ltgad.ASSUMED_PERIOD_MS  # time between two frames (the recording's period.txt)

    def __len__(self) -> int:
        return len(self.centers)

    def slice(self, start: int, end: int, suffix: str = "") -> Segment:
        """Frames [start, end) as a new segment."""
        base, first, _ = frame_span(self)
        return Segment(
            f"{base}{suffix}:{first + start}-{first + end - 1}",
            self.points[start:end],
            self.centers[start:end],
            self.gait[start:end],
            self.labelled[start:end],
            None if self.hidden is None else self.hidden[start:end],
            self.synthetic,
            self.period_ms,
        )


def frame_span(seg: Segment) -> tuple[str, int, int]:
    """(recording, first frame, last frame) of a segment named ``<recording>:<first>-<last>``; a name without
    a span is the whole of ``name`` from frame 0."""
    base, sep, span = seg.name.rpartition(":")
    if not sep:
        return seg.name, 0, len(seg) - 1
    first, _, last = span.partition("-")
    try:
        return base, int(first), int(last)
    except ValueError:
        raise ValueError(f"segment {seg.name!r}: expected <recording>:<first>-<last> frame numbers") from None


DOUBLE_SUPPORT_CLASSES = (0, 2)  # class indices of LDS and RDS (`gait_classes`)


def gait_classes(codes: np.ndarray) -> np.ndarray:
    """File codes 1..4 -> class indices 0..3; 0 (unlabelled) -> -1 (the binding's `ltgad.gait_classes`)."""
    return np.asarray(ltgad.gait_classes(np.ascontiguousarray(codes, np.uint8)))


def mirror_legs(per_leg: np.ndarray) -> np.ndarray:
    """(F, 2, ...) per-leg values (right, left) as seen in the mirror: the slots of `ltgad.MIRRORED_LEG_SLOTS`."""
    return per_leg[:, list(ltgad.MIRRORED_LEG_SLOTS)]


def inside(centers: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """(F,) bool: both legs' centres lie in the box (the binding's test, zero shift)."""
    zeros = np.zeros(len(centers), dtype=np.int64)
    return np.asarray(ltgad.shift_keeps_inside(centers, zeros, zeros, box=BOX, size=SIZE, margin=margin))


def _compact(points: np.ndarray) -> np.ndarray:
    """Drop all-empty point columns (no points, `ltgad.is_no_point`, move last; width shrinks to the fullest frame)."""
    empty = np.asarray(ltgad.is_no_point(points))  # (F, P)
    order = np.argsort(empty, axis=1, kind="stable")
    pts = np.take_along_axis(points, order[..., None], axis=1)
    width = max(1, int((~empty).sum(1).max(initial=0)))
    pts = pts[:, :width].copy()
    pts[np.take_along_axis(empty, order, axis=1)[:, :width]] = np.nan
    return pts.astype(np.float32)


def _hidden(rec: ltgad.Recording) -> np.ndarray | None:
    hits = getattr(rec, "leg_hits", None)
    return None if hits is None else np.asarray(hits) == 0


def recording_segments(
    rec: ltgad.Recording, which: str, synthetic: bool = False, name: str | None = None
) -> list[Segment]:
    """The tracking (`which="tracking"`, valid.txt) or gait (`"gait"`, gait_valid.txt) segments of `rec`."""
    name = rec.name if name is None else name
    spans = rec.segments if which == "tracking" else rec.gait_segments
    points = np.asarray(rec.points)
    centers = np.asarray(rec.centers, dtype=np.float32)
    gait = np.zeros(len(rec), np.uint8)
    if rec.gait is not None:  # labels count only inside gait_valid.txt ranges
        codes = np.asarray(rec.gait, dtype=np.uint8)
        for start, end in rec.gait_segments:
            gait[start : end + 1] = codes[start : end + 1]
    hidden = _hidden(rec)
    period = rec.period_ms or ltgad.ASSUMED_PERIOD_MS
    out = []
    for start, end in spans:
        sl = slice(start, end + 1)
        c = centers[sl]
        out.append(
            Segment(
                f"{name}:{start}-{end}",
                _compact(points[sl]),
                c,
                gait[sl].copy(),
                inside(c),
                None if hidden is None else hidden[sl],
                synthetic,
                period,
            )
        )
    return out


def split_tail(segments: list[Segment], fraction: float, min_len: int = 50) -> tuple[list[Segment], list[Segment]]:
    """Split the trailing `fraction` of every segment off as validation (segments shorter than 2*min_len stay whole)."""
    train, val = [], []
    for s in segments:
        n_val = round(len(s) * fraction)
        if fraction <= 0 or len(s) < 2 * min_len or n_val < min_len:
            train.append(s)
            continue
        train.append(s.slice(0, len(s) - n_val))
        val.append(s.slice(len(s) - n_val, len(s)))
    return train, val


_SIMULATED: dict[tuple, list[Segment]] = {}  # simulate() results, reused across leave-one-out folds


def simulate(frames: int, seed: int, occlusions: bool, cfg: DataConfig, which: str = "tracking") -> list[Segment]:
    """Simulated walks of `cfg.synthetic_chunk` frames each, seeds seed, seed+1, ...; stance fraction varies."""
    key = (frames, seed, occlusions, cfg.synthetic_chunk, cfg.stance_min, cfg.stance_max, cfg.centre_offset, which,
           cfg.quantise_x, tuple(cfg.user_distance), cfg.turn_every_s, tuple(cfg.cadence),
           cfg.support_swing_speed)  # fmt: skip
    if key not in _SIMULATED:
        _SIMULATED[key] = _simulate(frames, seed, occlusions, cfg, which)
    return _SIMULATED[key]


def training_walks(cfg: DataConfig) -> list[Segment]:
    """The simulated training walks of a run: `cfg.synthetic_frames` of normal walks (seeds cfg.seed ...), then
    `cfg.occlusion_frames` of occlusion-heavy ones (seeds cfg.seed + 1000 ...). A new list each call: `simulate`
    returns its cached list, which `+=` would grow fold after fold."""
    walks = list(simulate(cfg.synthetic_frames, cfg.seed, False, cfg)) if cfg.synthetic_frames else []
    if cfg.occlusion_frames:
        walks += simulate(cfg.occlusion_frames, cfg.seed + 1000, True, cfg)
    return walks


def _simulate(frames: int, seed: int, occlusions: bool, cfg: DataConfig, which: str) -> list[Segment]:
    if cfg.user_distance and len(cfg.user_distance) != 2:
        raise ValueError(f"data.user_distance must be two distances MIN,MAX (m) or empty, got {cfg.user_distance}")
    if cfg.cadence and (len(cfg.cadence) != 2 or not 20 <= cfg.cadence[0] <= cfg.cadence[1] <= 200):
        raise ValueError(f"data.cadence must be MIN,MAX steps/min within 20-200 or empty, got {cfg.cadence}")
    out: list[Segment] = []
    rng = np.random.default_rng(seed)
    k = 0
    while frames > 0:
        n = min(frames, cfg.synthetic_chunk)
        stance = float(rng.uniform(cfg.stance_min, cfg.stance_max))
        # drawn only when set, so that the default walks keep the random stream they always had
        cadence = float(rng.uniform(*cfg.cadence)) if cfg.cadence else None
        rec = ltgad.simulate(
            n, seed=seed + k, occlusions=occlusions, stance_fraction=stance, centre_offset=cfg.centre_offset,
            user_distance=tuple(cfg.user_distance) if cfg.user_distance else None,
            turn_every_s=cfg.turn_every_s if cfg.turn_every_s > 0 else None, cadence_spm=cadence,
            support_swing_speed=cfg.support_swing_speed,
        )  # fmt: skip
        name = f"sim{'-occ' if occlusions else ''}-{seed + k}"
        for seg in recording_segments(rec, which, synthetic=True, name=name):
            seg.points = A.quantise_x(seg.points, cfg.quantise_x)  # like the real recordings' 1 cm steps
            out.append(seg)
        frames -= n
        k += 1
    return out


def load_real(cfg: DataConfig, which: str = "tracking") -> dict[str, list[Segment]]:
    """Segments of every real recording not excluded, by recording name."""
    if not cfg.real:
        return {}
    excluded = {e for e in cfg.exclude.split(",") if e}
    out = {}
    recordings = ltgad.find_recordings(resolve_data(cfg.real))
    for path in recordings:
        if path.name in excluded:
            continue
        rec = ltgad.read_recording(str(path))
        out[path.name] = recording_segments(rec, which, name=path.name)
    unknown = excluded - {p.name for p in recordings}
    if unknown:
        raise ValueError(f"data.exclude names unknown recordings: {sorted(unknown)}")
    return out


def augment(
    points: np.ndarray,
    centers: np.ndarray,
    gait: np.ndarray,
    labelled: np.ndarray,
    mirror: np.ndarray,
    rows: np.ndarray,
    cols: np.ndarray,
    margin: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Mirror the frames flagged in `mirror`, then shift every frame by (rows, cols) pixels.

    A shift that would take a labelled frame's legs within `margin` of the box
    edge is dropped (that frame stays unshifted). Returns points, centers,
    gait codes and the (rows, cols) actually applied, as one (F, 2) array.
    """
    points, centers, gait = points.copy(), centers.copy(), gait.copy()
    if mirror.any():
        p, c, g = ltgad.mirror(points[mirror], centers[mirror], gait[mirror])
        points[mirror], centers[mirror], gait[mirror] = p, c, g
    rows, cols = rows.astype(np.int64).copy(), cols.astype(np.int64).copy()
    ok = np.asarray(ltgad.shift_keeps_inside(centers, rows, cols, box=BOX, size=SIZE, margin=margin))
    drop = labelled & ~ok
    rows[drop] = 0
    cols[drop] = 0
    shifted_points, shifted_centers = ltgad.shift(points, centers, rows, cols, box=BOX, size=SIZE)
    centers = np.where(labelled[:, None], shifted_centers, centers).astype(np.float32)
    return np.asarray(shifted_points, np.float32), centers, gait, np.stack([rows, cols], 1)


def random_shifts(centers: np.ndarray, rng: np.random.Generator, cfg: DataConfig) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame pixel shifts of (F, 4) centres: with probability shift_p, uniform in [-max_shift, max_shift]^2
    (`shift_mode="fixed"`) or over every shift keeping the legs inside the box (`"box"`); else none."""
    n = len(centers)
    on = rng.random(n) < cfg.shift_p
    if cfg.shift_mode == "box":
        rows, cols = A.box_shifts(centers, rng, cfg.shift_margin)
        return rows * on, cols * on
    if cfg.shift_mode != "fixed":
        raise ValueError(f"data.shift_mode must be fixed or box, got {cfg.shift_mode!r}")
    rows = rng.integers(-cfg.max_shift, cfg.max_shift + 1, n) * on
    cols = rng.integers(-cfg.max_shift, cfg.max_shift + 1, n) * on
    return rows, cols


def targets(centers: np.ndarray, labelled: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Confidence targets (F, 7, 7, 2) and true cells (F, 4); unlabelled frames get a dummy (mask them)."""
    c = centers.astype(np.float64).copy()
    dummy = np.array([(BOX[0] + BOX[1]) / 2, (BOX[2] + BOX[3]) / 2] * 2)
    c[~labelled] = dummy
    grid = np.asarray(ltgad.encode_labels(c, box=BOX)).reshape(len(c), *GRID_SHAPE)  # [row, col, leg, k]
    cells = np.asarray(ltgad.centers_to_cells(c, box=BOX), np.float32)
    return np.ascontiguousarray(grid[..., 0], np.float32), cells


def rasters(points: np.ndarray) -> np.ndarray:
    """(F, P, 2) points -> (F, 1, 112, 112) float32 occupancy."""
    return np.asarray(ltgad.rasterize(points, box=BOX, size=SIZE), np.float32)[:, None]


@dataclass
class Batch:
    """One supervised batch of frames (leading shape (B,) or (B, T))."""

    raster: torch.Tensor  # (..., 1, 112, 112) float32
    conf: torch.Tensor  # (..., 7, 7, 2)
    cells: torch.Tensor  # (..., 4) true centres in cell units
    mask: torch.Tensor  # (...) bool


class FramePool:
    """Labelled frames of many segments, padded to one point width, for i.i.d. CNN batches."""

    def __init__(self, segments: list[Segment]) -> None:
        segments = [s for s in segments if s.labelled.any()]
        if not segments:
            raise ValueError("no labelled frames to train on")
        width = max(s.points.shape[1] for s in segments)
        pts, cen = [], []
        for s in segments:
            p = np.full((int(s.labelled.sum()), width, 2), np.nan, np.float32)
            p[:, : s.points.shape[1]] = s.points[s.labelled]
            pts.append(p)
            cen.append(s.centers[s.labelled])
        self.points = np.concatenate(pts)
        self.centers = np.concatenate(cen)

    def __len__(self) -> int:
        return len(self.centers)

    def sample(self, n: int, rng: np.random.Generator, cfg: DataConfig) -> tuple[np.ndarray, np.ndarray]:
        """`n` random frames, augmented (mirror, shift, then `augment.perturb`)."""
        idx = rng.integers(0, len(self), n)
        ones, zeros, codes = np.ones(n, bool), np.zeros(n, np.int64), np.zeros(n, np.uint8)
        mirror = rng.random(n) < cfg.mirror_p
        pts, cen, _, _ = augment(self.points[idx], self.centers[idx], codes, ones, mirror, zeros, zeros, 0.0)
        rows, cols = random_shifts(cen, rng, cfg)
        moved, cen, _, _ = augment(pts, cen, codes, ones, ~ones, rows, cols, cfg.shift_margin)
        if cfg.range_thinning:
            moved = A.thin_by_range(pts, moved, rng)
        if cfg.stride_p > 0:
            moved, cen = A.stride_apart(moved, cen, rng, cfg.stride_p, cfg.stride_m, cfg.shift_margin)
        return A.perturb(moved, cen, ones, rng, cfg)


def frame_batch(pools: list[tuple[FramePool, float]], n: int, rng: np.random.Generator, cfg: DataConfig) -> Batch:
    """A CNN batch of `n` frames drawn from the pools in the given proportions."""
    weights = np.array([w for _, w in pools], np.float64)
    counts = rng.multinomial(n, weights / weights.sum())
    pts, cen = [], []
    for (pool, _), k in zip(pools, counts, strict=True):
        if k:
            p, c = pool.sample(int(k), rng, cfg)
            pts.append(p)
            cen.append(c)
    width = max(p.shape[1] for p in pts)
    points = np.concatenate([np.pad(p, ((0, 0), (0, width - p.shape[1]), (0, 0)), constant_values=np.nan) for p in pts])
    centers = np.concatenate(cen)
    labelled = np.ones(len(centers), bool)
    conf, cells = targets(centers, labelled)
    return Batch(
        torch.from_numpy(rasters(points)), torch.from_numpy(conf), torch.from_numpy(cells), torch.from_numpy(labelled)
    )


def segment_batch(seg: Segment) -> Batch:
    """A whole segment as a (T,)-shaped batch (for validation and caching)."""
    conf, cells = targets(seg.centers, seg.labelled)
    return Batch(
        torch.from_numpy(rasters(seg.points)),
        torch.from_numpy(conf),
        torch.from_numpy(cells),
        torch.from_numpy(seg.labelled.copy()),
    )


def augmented_segment(seg: Segment, variant: int, rng: np.random.Generator, cfg: DataConfig) -> Segment:
    """Variant 0 = the segment, 1 = its mirror, >= 2 = random mirror + one shift for the whole segment."""
    n = len(seg)
    if variant == 0:
        return seg
    mirror = variant == 1 or rng.random() < cfg.mirror_p
    rows = cols = 0
    if variant >= 2 and cfg.shift_mode == "box":
        c = seg.centers[seg.labelled]
        if mirror:
            c = np.asarray(ltgad.mirror(np.full((len(c), 1, 2), np.nan, np.float32), c, seg.gait[seg.labelled])[1])
        rows, cols = A.segment_box_shift(c, rng, cfg.shift_margin)
    elif variant >= 2:
        for _ in range(20):
            r, c = rng.integers(-cfg.max_shift, cfg.max_shift + 1, 2)
            ok = ltgad.shift_keeps_inside(
                seg.centers[seg.labelled],
                np.full(int(seg.labelled.sum()), r),
                np.full(int(seg.labelled.sum()), c),
                box=BOX,
                size=SIZE,
                margin=cfg.shift_margin,
            )
            if np.all(ok):
                rows, cols = int(r), int(c)
                break
    pts, cen, gait, _ = augment(
        seg.points,
        seg.centers,
        seg.gait,
        seg.labelled,
        np.full(n, mirror),
        np.full(n, rows),
        np.full(n, cols),
        cfg.shift_margin,
    )
    if variant >= 2:
        if cfg.range_thinning:
            pts = A.thin_by_range(seg.points, pts, rng)  # mirroring keeps every point's range
        pts, cen = A.perturb(pts, cen, seg.labelled, rng, cfg, per_frame=False)
        pts = A.blackout(pts, cen, rng, cfg.blackout, cfg.blackout_frames)
    hidden = None if seg.hidden is None else (mirror_legs(seg.hidden) if mirror else seg.hidden)
    return Segment(f"{seg.name}#v{variant}", pts, cen, gait, seg.labelled, hidden, seg.synthetic, seg.period_ms)
