"""The binding's raster, label grid, cell units and augmentations (ltgad-geom through pyo3)."""

import json
from pathlib import Path

import ltgad
import numpy as np
import pytest
from numpy_reference import numpy_batch

MODELS = Path(__file__).resolve().parent.parent / "models"


def numpy_raster(points: np.ndarray) -> np.ndarray:
    return numpy_batch(points, np.tile([-0.1, 0.6, 0.1, 0.6], (points.shape[0], 1)))[0]


def test_constants_describe_the_grid():
    assert ltgad.DEFAULT_BOX == (-0.5, 0.5, 0.2, 1.2)
    assert (ltgad.RASTER_SIZE, ltgad.GRID_CELLS, ltgad.VALUES_PER_CELL) == (112, 7, 6)
    assert ltgad.GRID_VALUES == 294
    assert ltgad.GAIT_STATES == ("LDS", "LS/RW", "RDS", "RS/LW")
    assert (-15, 10) in ltgad.THESIS_SHIFTS and len(ltgad.THESIS_SHIFTS) == 6


def test_rasterize_orientation_and_padding():
    pts = np.array([[[-0.5, 1.2], [0.0, 1.0], [0.0, 0.0], [np.nan, np.nan], [0.6, 0.5]]])
    img = ltgad.rasterize(pts)
    assert img.shape == (1, 112, 112) and img.dtype == np.uint8
    assert img[0, 0, 0] == 1, "far right corner is row 0, col 0"
    assert img[0, 22, 56] == 1
    assert img.sum() == 2, "padding, NaN and outside points are dropped"


def test_rasterize_matches_the_documented_mapping_in_both_precisions():
    rng = np.random.default_rng(3)
    pts = rng.uniform([-0.6, 0.1], [0.6, 1.3], size=(50, 80, 2))
    pts[:, ::7] = 0.0
    want = numpy_raster(pts)
    np.testing.assert_array_equal(ltgad.rasterize(pts), want)
    f32 = pts.astype(np.float32)
    np.testing.assert_array_equal(ltgad.rasterize(f32), numpy_raster(f32))


def test_rasterize_rejects_bad_shapes_and_boxes():
    with pytest.raises(ValueError, match=r"\(frames, points, 2\)"):
        ltgad.rasterize(np.zeros((3, 4)))
    with pytest.raises(ValueError, match="x_max > x_min"):
        ltgad.rasterize(np.zeros((1, 1, 2)), box=(0.5, -0.5, 0.2, 1.2))


def test_custom_box_and_size():
    img = ltgad.rasterize(np.array([[[0.9, 0.1]]]), box=(0.0, 1.0, 0.0, 1.0), size=10)
    assert img.shape == (1, 10, 10) and img[0, 9, 9] == 1


def test_labels_round_trip_within_a_micrometre():
    rng = np.random.default_rng(1)
    centers = rng.uniform([-0.49, 0.21, -0.49, 0.21], [0.49, 1.19, 0.49, 1.19], size=(500, 4))
    grid = ltgad.encode_labels(centers)
    assert grid.shape == (500, 294) and grid.dtype == np.float32
    cells = grid.reshape(500, 7, 7, 2, 3)
    np.testing.assert_array_equal(cells[..., 0].sum(axis=(1, 2)), np.ones((500, 2)))
    back, conf = ltgad.decode_labels(grid)
    assert np.abs(back - centers).max() < 1e-6
    np.testing.assert_array_equal(conf, np.ones((500, 2), np.float32))
    np.testing.assert_allclose(grid, numpy_batch(np.zeros((500, 0, 2)), centers)[1], atol=1e-6)
    back2, _ = ltgad.decode_labels(grid.reshape(500, 7, 7, 6))
    np.testing.assert_array_equal(back, back2)


def test_label_layout_is_row_col_leg_value():
    grid = ltgad.encode_labels(np.array([[-0.2, 0.9, 0.25, 0.45]]))
    cells = grid.reshape(7, 7, 2, 3)
    assert cells[2, 2, 0, 0] == 1.0, "right leg: row 2.1, col 2.1"
    assert cells[5, 5, 1, 0] == 1.0, "left leg: row 5.25, col 5.25"
    assert cells[5, 5, 1, 1] == pytest.approx(0.25, abs=1e-6)
    rc = ltgad.centers_to_cells(np.array([[-0.2, 0.9, 0.25, 0.45]]))
    np.testing.assert_allclose(rc, [[2.1, 2.1, 5.25, 5.25]], atol=1e-12)
    np.testing.assert_allclose(ltgad.cells_to_centers(rc), [[-0.2, 0.9, 0.25, 0.45]], atol=1e-12)


def test_encoding_outside_the_box_names_the_frame():
    centers = np.array([[-0.1, 0.5, 0.1, 0.5], [-0.1, 0.5, 0.1, 1.5]])
    with pytest.raises(ltgad.LabelError, match="frame 1: left leg"):
        ltgad.encode_labels(centers)
    with pytest.raises(ltgad.LtgadError):
        ltgad.encode_labels(np.array([[np.nan, 0.5, 0.1, 0.5]]))


def test_mirror_swaps_legs_and_states_and_twice_is_identity():
    pts = np.array([[[0.1, 0.5], [-0.2, 0.6], [0.0, 0.0]]], np.float32)
    cen = np.array([[-0.1, 0.6, 0.15, 0.5]], np.float32)
    gait = np.array([1], np.uint8)
    p1, c1, g1 = ltgad.mirror(pts, cen, gait)
    assert p1.dtype == np.float32
    np.testing.assert_array_equal(p1[0, :2], np.array([[-0.1, 0.5], [0.2, 0.6]], np.float32))
    np.testing.assert_array_equal(p1[0, 2], [0.0, 0.0])
    np.testing.assert_array_equal(c1, np.array([[-0.15, 0.5, 0.1, 0.6]], np.float32))
    assert g1.tolist() == [3]
    p2, c2, g2 = ltgad.mirror(p1, c1, g1)
    np.testing.assert_array_equal(p2, pts)
    np.testing.assert_array_equal(c2, cen)
    assert g2.tolist() == [1]
    codes = np.array([0, 1, 2, 3, 4], np.uint8)
    assert ltgad.mirror(np.zeros((5, 0, 2)), np.zeros((5, 4)), codes)[2].tolist() == [0, 3, 4, 1, 2]


def test_shift_moves_the_raster_by_whole_pixels():
    rng = np.random.default_rng(5)
    pts = rng.uniform([-0.3, 0.4], [0.3, 0.9], size=(4, 30, 2))
    cen = np.tile([-0.1, 0.6, 0.1, 0.6], (4, 1))
    rows, cols = [3, -5, 0, 10], [-2, 7, 4, 0]
    sp, sc = ltgad.shift(pts, cen, rows, cols)
    before, after = ltgad.rasterize(pts), ltgad.rasterize(sp)
    for f in range(4):
        rolled = np.roll(before[f], (rows[f], cols[f]), axis=(0, 1))
        assert (after[f] != rolled).sum() <= 2, "at most a rounding edge pixel differs"
    cells = ltgad.centers_to_cells(sc) - ltgad.centers_to_cells(cen)
    np.testing.assert_allclose(cells[:, 0], np.array(rows) / 16, atol=1e-9)
    np.testing.assert_allclose(cells[:, 1], np.array(cols) / 16, atol=1e-9)
    keep = ltgad.shift_keeps_inside(np.array([[-0.1, 0.3, 0.1, 0.3]] * 2), [10, -10], [0, 0])
    assert keep.tolist() == [False, True]


def test_rasterize_into_a_reused_buffer():
    pts = np.array([[[0.0, 1.0]], [[-0.5, 1.2]]])
    out = np.full((2, 112, 112), 9, np.uint8)
    back = ltgad.rasterize(pts, out=out)
    assert back is out
    assert out.sum() == 2 and out[0, 22, 56] == 1 and out[1, 0, 0] == 1
    with pytest.raises(ValueError, match="out has shape"):
        ltgad.rasterize(pts, out=np.zeros((1, 112, 112), np.uint8))


def test_constants_are_the_ones_the_runtime_checks_the_models_against():
    # The runtime (infer::ModelSpec) refuses a model-spec.json whose raster and grid differ from geom's;
    # the shipped spec therefore holds geom's values, and the binding must export the same.
    spec = json.loads((MODELS / "model-spec.json").read_text())
    assert ltgad.DEFAULT_BOX == tuple(spec["raster"]["box"])
    assert ltgad.RASTER_SIZE == spec["raster"]["size"]
    assert ltgad.GRID_CELLS == spec["grid"]["cells"]
    assert ltgad.VALUES_PER_CELL == spec["grid"]["values_per_cell"]
    assert ltgad.GRID_VALUES == spec["grid"]["values"] == spec["tracker"]["output"]["shape"][-1]
    assert ltgad.GAIT_STATES == tuple(spec["gait_states"])
    assert ltgad.LEGS * ltgad.VALUES_PER_LEG == ltgad.VALUES_PER_CELL
    assert (ltgad.LEGS, ltgad.VALUES_PER_LEG) == (2, 3)


def test_layout_constants_locate_every_encoded_value():
    # index = (row * GRID_CELLS + col) * VALUES_PER_CELL + leg * VALUES_PER_LEG + k, with the cells
    # computed here from the box (row 0 = y_max, col 0 = x_min), not by the binding.
    rng = np.random.default_rng(11)
    centers = rng.uniform([-0.49, 0.21, -0.49, 0.21], [0.49, 1.19, 0.49, 1.19], size=(50, 4))
    grid = ltgad.encode_labels(centers)
    x0, x1, y0, y1 = ltgad.DEFAULT_BOX
    n = ltgad.GRID_CELLS
    for f in range(len(centers)):
        for leg in range(ltgad.LEGS):
            x, y = centers[f, 2 * leg : 2 * leg + 2]
            r, c = (y1 - y) / (y1 - y0) * n, (x - x0) / (x1 - x0) * n
            base = (int(r) * n + int(c)) * ltgad.VALUES_PER_CELL + leg * ltgad.VALUES_PER_LEG
            np.testing.assert_allclose(grid[f, base : base + 3], [1.0, r - int(r), c - int(c)], atol=1e-5)


def test_is_no_point_is_nan_or_padding():
    pts = np.array([[[0.0, 0.0], [0.0, 0.5], [0.3, 0.0], [np.nan, 0.5], [0.2, np.nan], [-0.1, 0.6]]])
    np.testing.assert_array_equal(ltgad.is_no_point(pts), [[True, False, False, True, True, False]])
    assert ltgad.is_no_point(pts.astype(np.float32)[0]).shape == (6,)
    rec = ltgad.Recording(pts.astype(np.float32), np.zeros((1, 4), np.float32))
    assert rec.point_counts.tolist() == [3], "the reader keeps exactly the points that are not no points"
    with pytest.raises(ValueError, match=r"\(\.\.\., 2\)"):
        ltgad.is_no_point(np.zeros((2, 3)))


def test_gait_classes_follow_the_state_order():
    codes = np.array([[0, 1, 2], [3, 4, 0]], np.uint8)
    np.testing.assert_array_equal(ltgad.gait_classes(codes), [[-1, 0, 1], [2, 3, -1]])
    names = [ltgad.GAIT_STATES[c] for c in ltgad.gait_classes(np.array([2, 4], np.uint8))]
    assert names == ["LS/RW", "RS/LW"]
    with pytest.raises(ValueError, match="gait code 5"):
        ltgad.gait_classes(np.array([1, 5], np.uint8))


def test_mirrored_leg_slots_describe_how_mirror_moves_the_legs():
    assert ltgad.MIRRORED_LEG_SLOTS == (1, 0), "the mirror swaps right and left"
    cen = np.array([[-0.1, 0.6, 0.15, 0.5], [-0.3, 0.9, 0.05, 0.4]])
    _, mirrored, _ = ltgad.mirror(np.zeros((2, 0, 2)), cen)
    for slot, source in enumerate(ltgad.MIRRORED_LEG_SLOTS):
        np.testing.assert_array_equal(mirrored[:, 2 * slot], -cen[:, 2 * source])
        np.testing.assert_array_equal(mirrored[:, 2 * slot + 1], cen[:, 2 * source + 1])
