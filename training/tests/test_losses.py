"""Grid and gait losses against hand-computed values and the binding's codec."""

from __future__ import annotations

import ltgad
import numpy as np
import pytest
import torch

from ltgad_train import data as D
from ltgad_train.losses import (
    class_weights,
    decode_cells,
    gait_loss,
    grid_loss,
    mirror_consistency_loss,
    mirror_grid,
)


def _targets(centers: np.ndarray) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    grid = ltgad.encode_labels(centers)
    conf = torch.from_numpy(np.asarray(grid).reshape(-1, 7, 7, 2, 3)[..., 0].copy())
    cells = torch.from_numpy(np.asarray(ltgad.centers_to_cells(centers), np.float32))
    return torch.from_numpy(np.asarray(grid)), conf, cells


def test_decode_cells_agrees_with_binding(rng: np.random.Generator) -> None:
    grid = rng.random((20, 294)).astype(np.float32)
    cells = decode_cells(torch.from_numpy(grid)).reshape(20, 4).double().numpy()
    centers, _ = ltgad.decode_labels(grid)
    np.testing.assert_allclose(ltgad.cells_to_centers(cells), centers, atol=1e-6)


def test_perfect_grid_has_zero_loss(rng: np.random.Generator) -> None:
    centers = np.column_stack(
        [rng.uniform(-0.3, -0.05, 8), rng.uniform(0.3, 1.0, 8), rng.uniform(0.05, 0.3, 8), rng.uniform(0.3, 1.0, 8)]
    )
    grid, conf, cells = _targets(centers)
    loss, parts = grid_loss(grid, conf, cells, torch.ones(8, dtype=torch.bool), alpha=5.0)
    assert float(loss) == pytest.approx(0.0, abs=1e-10)
    assert parts["det"] == pytest.approx(0.0, abs=1e-10)


def test_detection_loss_uses_the_argmax_cell() -> None:
    # right leg truly at cell (3, 3) + (0.5, 0.5); the network's most confident cell is (0, 0)
    cells = torch.tensor([[3.5, 3.5, 5.25, 1.5]])
    conf = torch.zeros(1, 7, 7, 2)
    conf[0, 3, 3, 0] = 1.0
    conf[0, 5, 1, 1] = 1.0
    grid = torch.zeros(1, 7, 7, 2, 3)
    grid[0, 3, 3, 0] = torch.tensor([1.0, 0.5, 0.5])  # true cell, right offsets, confidence 1
    grid[0, 0, 0, 0] = torch.tensor([2.0, 0.25, 0.75])  # wrong cell wins the argmax
    grid[0, 5, 1, 1] = torch.tensor([1.0, 0.25, 0.5])  # left leg perfect
    loss, parts = grid_loss(grid.reshape(1, 294), conf, cells, torch.ones(1, dtype=torch.bool), alpha=5.0)
    det = 3.25**2 + 2.75**2  # decoded (0.25, 0.75) vs true (3.5, 3.5)
    assert parts["conf"] == pytest.approx(4.0)  # (2 - 0)^2 in the wrong cell
    assert parts["det"] == pytest.approx(det)
    assert float(loss) == pytest.approx(4.0 + 5.0 * det)


def test_association_loss_and_mask() -> None:
    centers = np.array([[-0.2, 0.6, 0.2, 0.6], [-0.2, 0.6, 0.2, 0.6]])
    grid, conf, cells = _targets(centers)
    moved = grid.clone().reshape(2, 7, 7, 2, 3)
    moved[1, :, :, 0, 1] += 0.5  # frame 1: right leg's row offset +0.5 cell wherever it is
    seq = moved.reshape(1, 2, 294)
    mask = torch.ones(1, 2, dtype=torch.bool)
    _, parts = grid_loss(seq, conf.unsqueeze(0), cells.unsqueeze(0), mask, alpha=1.0, beta=0.1)
    assert parts["assoc"] == pytest.approx(0.25)
    assert parts["det"] == pytest.approx(0.25 / 2)  # mean over the two frames
    assert parts["loss"] == pytest.approx(0.125 + 0.1 * 0.25)
    mask[0, 1] = False  # the moved frame unlabelled: no detection loss, no pair for association
    _, parts = grid_loss(seq, conf.unsqueeze(0), cells.unsqueeze(0), mask, alpha=1.0, beta=0.1)
    assert parts["det"] == pytest.approx(0.0)
    assert parts["assoc"] == pytest.approx(0.0)


def test_class_weights_inverse_frequency() -> None:
    w = class_weights(torch.tensor([0, 0, 0, 1]))
    np.testing.assert_allclose(w.numpy(), [4 / 6, 2.0, 0.0, 0.0], rtol=1e-6)


def test_gait_loss_ignores_unlabelled_and_weights_classes() -> None:
    logits = torch.tensor([[[2.0, 0.0, 0.0, 0.0], [0.0, 2.0, 0.0, 0.0], [5.0, 0.0, 0.0, 0.0]]])
    labels = torch.tensor([[0, 0, -1]])
    w = torch.tensor([1.0, 1.0, 1.0, 1.0])
    ce = torch.nn.functional.cross_entropy(logits[0, :2], labels[0, :2])
    assert float(gait_loss(logits, labels, w)) == pytest.approx(float(ce))


def test_decode_cells_has_the_rust_decoders_nan_and_tie_rule(rng: np.random.Generator) -> None:
    grid = rng.random((30, 7, 7, 2, 3)).astype(np.float32)
    best = grid[..., 0].reshape(30, 49, 2).argmax(1)  # (30, leg)
    for f in range(0, 30, 3):  # the best cell turns NaN: the next best must win, as in geom's decoder
        r, c = divmod(int(best[f, 0]), 7)
        grid[f, r, c, 0, 0] = np.nan
    grid[1, :, :, 1, 0] = np.nan  # a leg with no finite confidence: cell 0
    grid[2, :, :, 0, 0] = 0.5  # a tie everywhere: the first cell
    flat = grid.reshape(30, 294)
    cells = decode_cells(torch.from_numpy(flat)).reshape(30, 4).double().numpy()
    centers, _ = ltgad.decode_labels(flat)
    np.testing.assert_allclose(ltgad.cells_to_centers(cells), centers, atol=1e-6)
    np.testing.assert_allclose(cells[1, 2:], grid[1, 0, 0, 1, 1:], atol=1e-6)
    np.testing.assert_allclose(cells[2, :2], grid[2, 0, 0, 0, 1:], atol=1e-6)


def _mirror(points: np.ndarray, centers: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    m = ltgad.mirror(points.astype(np.float32), centers.astype(np.float32), np.zeros(len(centers), np.uint8))
    return np.asarray(m[0]), np.asarray(m[1])


def test_mirror_grid_is_the_grid_of_the_mirror_image(rng: np.random.Generator) -> None:
    x, y = rng.uniform(-0.45, 0.45, (50, 2)), rng.uniform(0.25, 1.15, (50, 2))
    centers = np.column_stack([x[:, 0], y[:, 0], x[:, 1], y[:, 1]]).astype(np.float32)
    points = centers.reshape(-1, 2, 2)
    mp, mc = _mirror(points, centers)
    grid = torch.from_numpy(np.asarray(ltgad.encode_labels(centers)))
    want = torch.from_numpy(np.asarray(ltgad.encode_labels(mc)))
    got = mirror_grid(grid)
    # the same confidences everywhere and the same decoded centres (empty cells' offsets carry nothing)
    np.testing.assert_array_equal(got.view(-1, 7, 7, 2, 3)[..., 0].numpy(), want.view(-1, 7, 7, 2, 3)[..., 0].numpy())
    np.testing.assert_allclose(decode_cells(got).numpy(), decode_cells(want).numpy(), atol=1e-5)
    np.testing.assert_allclose(mirror_grid(mirror_grid(grid)).numpy(), grid.numpy(), atol=1e-6)
    # the raster of the mirror image is the raster with its columns reversed (the box is symmetric in x)
    np.testing.assert_array_equal(D.rasters(points)[..., ::-1], D.rasters(mp))


def test_mirror_consistency_is_zero_for_an_equivariant_pair_and_grows_with_disagreement(
    rng: np.random.Generator,
) -> None:
    grid = torch.from_numpy(np.asarray(ltgad.encode_labels(np.array([[-0.1, 0.5, 0.12, 0.7]], np.float32))))
    grid = grid + 0.05 * torch.from_numpy(rng.standard_normal(grid.shape).astype(np.float32))
    assert float(mirror_consistency_loss(grid, mirror_grid(grid), 5.0)) < 1e-10
    moved = mirror_grid(grid).clone()
    moved.view(1, 7, 7, 2, 3)[..., 2] += 0.1  # every column offset of the mirror's grid 0.1 cell off
    # the decoded centres differ by 0.1 cell along the columns for both legs: 5 * 2 * 0.01
    assert float(mirror_consistency_loss(grid, moved, 5.0)) == pytest.approx(0.1, rel=1e-4)
