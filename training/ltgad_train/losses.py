"""Training losses (method.md, Losses).

The grid layout is the binding's (binding-api.md): a (..., 294) grid viewed
as (..., 7, 7, 2, 3) is [cell row, cell col, leg, k] with k = confidence,
row offset, col offset. Decoding here is the differentiable twin of
`ltgad.decode_labels` (argmax cell plus its offsets, in cell units); targets
come from `ltgad.encode_labels` / `ltgad.centers_to_cells`.
"""

from __future__ import annotations

import ltgad
import torch
import torch.nn.functional as F

from .data import DOUBLE_SUPPORT_CLASSES
from .model import mirror_grid

CELLS = ltgad.GRID_CELLS
LEGS = ltgad.LEGS
K = ltgad.VALUES_PER_LEG  # confidence, row offset, col offset


def decode_cells(grid: torch.Tensor) -> torch.Tensor:
    """Leg centres in cell units from a grid: (..., 294) -> (..., 2, 2) as [leg, (row, col)].

    The cell is each leg's argmax confidence (not differentiable); the
    offsets are, so gradients reach the chosen cell's offsets. The cell rule
    is the Rust decoder's: the first cell on ties, and a NaN confidence never
    wins (all NaN: cell 0).
    """
    g = grid.reshape(*grid.shape[:-1], CELLS * CELLS, LEGS, K)  # (..., 49, leg, k)
    conf = g[..., 0].detach()
    idx = torch.where(conf.isnan(), float("-inf"), conf).argmax(dim=-2, keepdim=True)  # (..., 1, leg)
    offsets = torch.gather(g[..., 1:], -3, idx.unsqueeze(-1).expand(*idx.shape, K - 1)).squeeze(-3)  # (..., leg, 2)
    idx = idx.squeeze(-2)  # (..., leg)
    base = torch.stack((idx // CELLS, idx % CELLS), dim=-1).to(grid.dtype)  # (..., leg, 2)
    return base + offsets


def grid_loss(
    grid: torch.Tensor,
    target_conf: torch.Tensor,
    target_cells: torch.Tensor,
    mask: torch.Tensor,
    alpha: float,
    beta: float = 0.0,
) -> tuple[torch.Tensor, dict[str, float]]:
    """Confidence + alpha * detection (+ beta * association) loss, mean over labelled frames.

    grid: (B, T, 294) or (B, 294) network output; target_conf: same leading
    shape + (7, 7, 2), 1 in each leg's true cell; target_cells: (..., 4) true
    centres in cell units (r_right, c_right, r_left, c_left); mask: (...) bool,
    frames with labels. The association term (needs a time axis) is the
    squared move of each decoded centre between consecutive frames.
    """
    conf = grid.reshape(*grid.shape[:-1], CELLS, CELLS, LEGS, K)[..., 0]  # (..., 7, 7, 2)
    m = mask.to(grid.dtype)
    frames = m.sum().clamp_min(1.0)
    conf_loss = ((conf - target_conf) ** 2).sum(dim=(-1, -2, -3))  # (...)
    decoded = decode_cells(grid)  # (..., 2, 2)
    true = target_cells.reshape(*target_cells.shape[:-1], LEGS, 2).to(grid.dtype)
    det_loss = ((decoded - true) ** 2).sum(dim=(-1, -2))  # (...)
    loss = ((conf_loss + alpha * det_loss) * m).sum() / frames
    parts = {
        "conf": float((conf_loss.detach() * m).sum() / frames),
        "det": float((det_loss.detach() * m).sum() / frames),
    }
    if beta > 0.0 and grid.dim() == 3 and grid.shape[1] > 1:
        step = ((decoded[:, 1:] - decoded[:, :-1]) ** 2).sum(dim=(-1, -2))  # (B, T-1)
        pair = m[:, 1:] * m[:, :-1]
        assoc = (step * pair).sum() / pair.sum().clamp_min(1.0)
        loss = loss + beta * assoc
        parts["assoc"] = float(assoc.detach())
    parts["loss"] = float(loss.detach())
    return loss, parts


def mirror_consistency_loss(grid: torch.Tensor, grid_of_mirror: torch.Tensor, alpha: float) -> torch.Tensor:
    """Mean over frames of how far a frame's grid is from the mirrored grid of its mirror image: the squared
    confidence differences summed over cells plus `alpha` times the squared distance of the decoded centres
    (cell units), as in `grid_loss`. No labels needed; both grids get gradients. (B, 294) each."""
    other = mirror_grid(grid_of_mirror)
    shape = (*grid.shape[:-1], CELLS, CELLS, LEGS, K)
    conf = ((grid.reshape(shape)[..., 0] - other.reshape(shape)[..., 0]) ** 2).sum(dim=(-1, -2, -3))
    det = ((decode_cells(grid) - decode_cells(other)) ** 2).sum(dim=(-1, -2))
    return (conf + alpha * det).mean()


def class_weights(labels: torch.Tensor, classes: int = len(ltgad.GAIT_STATES)) -> torch.Tensor:
    """Weights inversely proportional to class frequency (mean weight 1 over present classes)."""
    counts = torch.bincount(labels.flatten(), minlength=classes).to(torch.float64)
    present = counts > 0
    w = torch.zeros(classes, dtype=torch.float64)
    w[present] = counts[present].sum() / (counts[present] * present.sum())
    return w.to(torch.float32)


def gait_loss(logits: torch.Tensor, labels: torch.Tensor, weights: torch.Tensor) -> torch.Tensor:
    """Class-weighted cross-entropy; labels are class indices 0..3, -1 = unlabelled (ignored)."""
    return F.cross_entropy(logits.reshape(-1, logits.shape[-1]), labels.reshape(-1), weight=weights, ignore_index=-1)


def double_support_loss(
    logits: torch.Tensor, labels: torch.Tensor, weights: torch.Tensor, min_frames: int = 16
) -> torch.Tensor:
    """Mean over windows of (predicted - annotated double-support share)², over each window's labelled frames.

    `logits` (B, T, 4), `labels` (B, T) class indices (-1 unlabelled). The predicted share is the mean
    probability of LDS + RDS after the class weights are undone (softmax of logits - log weights: what the
    phase decoder reads); windows with fewer than `min_frames` labelled frames are left out.
    """
    m = (labels >= 0).to(logits.dtype)  # (B, T)
    n = m.sum(-1)
    keep = n >= min_frames
    if not bool(keep.any()):
        return logits.sum() * 0.0
    p = torch.softmax(logits - torch.log(weights.clamp_min(1e-6)), dim=-1)
    ds = list(DOUBLE_SUPPORT_CLASSES)
    pred = (p[..., ds].sum(-1) * m).sum(-1) / n.clamp_min(1.0)
    true = ((labels == ds[0]) | (labels == ds[1])).to(logits.dtype).mul(m).sum(-1) / n.clamp_min(1.0)
    return ((pred - true) ** 2)[keep].mean()
