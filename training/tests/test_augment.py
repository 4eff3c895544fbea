"""Augmentations for unseen patients, the translation-equivariant head, relative gait inputs, LOSO folds."""

from __future__ import annotations

from pathlib import Path

import ltgad
import numpy as np
import pytest
import torch
from tiny_models import tiny_config

from ltgad_train import augment as A
from ltgad_train import data as D
from ltgad_train.config import CNNConfig, DataConfig, GaitConfig, resolve_data
from ltgad_train.loo import fold_groups, subject_of
from ltgad_train.model import CNN, GaitNet

BOX = tuple(ltgad.DEFAULT_BOX)


def _inside(centers: np.ndarray, rows: np.ndarray, cols: np.ndarray, margin: float) -> np.ndarray:
    return np.asarray(ltgad.shift_keeps_inside(centers, rows, cols, box=BOX, size=112, margin=margin))


def test_box_shifts_reach_the_box_edges_and_stay_inside(rng: np.random.Generator) -> None:
    centers = np.tile([[-0.1, 0.6, 0.1, 0.8]], (4000, 1))
    rows, cols = A.box_shifts(centers, rng, 0.05)
    assert _inside(centers, rows, cols, 0.05).all()
    # the extremes drawn are within 2 px of the largest shifts the binding accepts
    for axis, values in (("rows", rows), ("cols", cols)):
        lo, hi = int(values.min()), int(values.max())
        r = np.array([lo - 2, hi + 2]) if axis == "rows" else np.zeros(2, np.int64)
        c = np.array([lo - 2, hi + 2]) if axis == "cols" else np.zeros(2, np.int64)
        assert not _inside(centers[:2], r, c, 0.05).any(), axis
    assert cols.min() < -30 and cols.max() > 30  # the legs reach x = -0.45 and 0.45 (fixed shifts: +-15 px)


def test_segment_shift_keeps_every_frame_inside(rng: np.random.Generator) -> None:
    centers = np.array([[-0.3, 0.4, -0.1, 0.5], [0.0, 0.9, 0.2, 1.0]])
    for _ in range(50):
        r, c = A.segment_box_shift(centers, rng, 0.05)
        assert _inside(centers, np.full(2, r), np.full(2, c), 0.05).all()


def test_rotation_and_scale_are_exact() -> None:
    points = np.array([[[0.1, 0.5], [np.nan, np.nan]]], np.float32)
    centers = np.array([[-0.1, 0.5, 0.1, 0.7]], np.float32)
    p, c = A.rotate_scale(points, centers, np.array([np.pi / 2]), np.array([1.0]))
    np.testing.assert_allclose(p[0, 0], [-0.5, 0.1], atol=1e-6)  # (x, y) -> (-y, x)
    np.testing.assert_allclose(c[0], [-0.5, -0.1, -0.7, 0.1], atol=1e-6)
    assert np.isnan(p[0, 1]).all()
    p, c = A.rotate_scale(points, centers, np.zeros(1), np.array([2.0]))
    np.testing.assert_allclose(c[0], [-0.2, 0.4, 0.2, 0.8], atol=1e-6)  # about the midpoint (0, 0.6)
    np.testing.assert_allclose(p[0, 0], [0.2, 0.4], atol=1e-6)


def test_crop_cuts_partial_legs_and_spares_hidden_ones(rng: np.random.Generator) -> None:
    cfg = tiny_config().data
    cfg.crop_p = 1.0
    # right leg straddles the crop's x = -0.25 edge; the left leg is inside
    right = [[-0.30, 0.60], [-0.27, 0.58], [-0.24, 0.58], [-0.21, 0.60]]
    left = [[0.00, 0.60], [0.03, 0.58], [0.06, 0.60]]
    points = np.array([right + left], np.float32)
    centers = np.array([[-0.255, 0.62, 0.03, 0.62]], np.float32)
    p, _ = A.perturb(points, centers, np.ones(1, bool), rng, cfg)
    np.testing.assert_array_equal(np.isnan(p[0, :, 0]), [True, True, False, False, False, False, False])
    # moved fully outside the crop, the leg would vanish: the frame keeps its points
    far = points.copy()
    far[0, :4, 0] -= 0.1
    p, _ = A.perturb(far, centers - np.array([0.1, 0, 0, 0], np.float32), np.ones(1, bool), rng, cfg)
    np.testing.assert_array_equal(p, far)


def test_a_leg_shifted_away_keeps_the_points_a_laser_sees_that_far(rng: np.random.Generator) -> None:
    # 400 points on an arc at 0.5 m, shifted 40 px (0.36 m) away from the laser: about 0.5 / 0.86 of them stay
    angle = np.linspace(-0.1, 0.1, 400)
    points = np.repeat(np.stack([0.5 * np.sin(angle), 0.5 * np.cos(angle)], -1)[None], 50, 0).astype(np.float32)
    points[:, -20:] = np.nan  # padding stays padding
    centers = np.tile(np.array([[-0.05, 0.52, 0.05, 0.52]], np.float32), (50, 1))
    codes, ones = np.zeros(50, np.uint8), np.ones(50, bool)
    away, moved, _, _ = D.augment(points, centers, codes, ones, ~ones, np.full(50, -40), np.zeros(50, np.int64), 0.05)
    thinned = A.thin_by_range(points, away, rng)
    ratio = np.hypot(points[:, :-20, 0], points[:, :-20, 1]) / np.hypot(away[:, :-20, 0], away[:, :-20, 1])
    kept = np.isfinite(thinned[..., 0]).sum(1)
    assert abs(kept.mean() / (380 * ratio.mean()) - 1) < 0.03, kept.mean()
    assert np.isnan(thinned[:, -20:]).all()
    kept_points = np.isfinite(thinned[..., 0])
    np.testing.assert_array_equal(thinned[kept_points], away[kept_points])  # the kept points do not move
    # shifted towards the laser, nothing is dropped
    near, back, _, _ = D.augment(away, moved, codes, ones, ~ones, np.full(50, 40), np.zeros(50, np.int64), 0.05)
    np.testing.assert_allclose(back, centers, atol=1e-5)
    np.testing.assert_array_equal(np.isnan(A.thin_by_range(away, near, rng)), np.isnan(near))


def test_legs_moved_apart_carry_their_points_and_leave_clutter(rng: np.random.Generator) -> None:
    right = [[-0.12, 0.50], [-0.10, 0.49], [-0.08, 0.50]]
    left = [[0.08, 0.50], [0.10, 0.49], [0.12, 0.50]]
    clutter = [[0.40, 1.10]]
    points = np.repeat(np.array([right + left + clutter], np.float32), 200, 0)
    centers = np.tile(np.array([[-0.10, 0.52, 0.10, 0.52]], np.float32), (200, 1))
    p, c = A.stride_apart(points, centers, rng, 1.0, 0.2, 0.05)
    d = c[:, 1] - c[:, 3]  # right minus left along y: drawn in [-0.2, 0.2]
    assert np.abs(d).max() <= 0.2 + 1e-6 and d.min() < -0.15 and d.max() > 0.15
    np.testing.assert_allclose(c[:, 1] + c[:, 3], 2 * 0.52, atol=1e-6)  # moved symmetrically about the middle
    np.testing.assert_allclose(c[:, [0, 2]], centers[:, [0, 2]])
    np.testing.assert_allclose(p[:, :3, 1] - points[:, :3, 1], np.repeat((c[:, 1] - 0.52)[:, None], 3, 1), atol=1e-6)
    np.testing.assert_allclose(p[:, 3:6, 1] - points[:, 3:6, 1], np.repeat((c[:, 3] - 0.52)[:, None], 3, 1), atol=1e-6)
    np.testing.assert_array_equal(p[:, 6], points[:, 6])  # not on a leg: stays
    # a leg with fewer than 3 points (hidden) is not moved into view, and p = 0 changes nothing
    hidden = points.copy()
    hidden[:, 4:6] = np.nan
    np.testing.assert_array_equal(A.stride_apart(hidden, centers, rng, 1.0, 0.2, 0.05)[1], centers)
    np.testing.assert_array_equal(A.stride_apart(points, centers, rng, 0.0, 0.2, 0.05)[0], points)
    close = centers + np.array([0.05, 0, -0.05, 0], np.float32)  # 10 cm apart: whose point is whose is unclear
    np.testing.assert_array_equal(A.stride_apart(points, close, rng, 1.0, 0.2, 0.05)[1], close)


def test_blackout_hides_one_leg_in_stretches_and_keeps_the_other_and_the_labels(rng: np.random.Generator) -> None:
    right = [[-0.12, 0.50], [-0.10, 0.49], [-0.08, 0.50]]
    left = [[0.08, 0.50], [0.10, 0.49], [0.12, 0.50]]
    clutter = [[0.40, 1.10]]
    n = 4000
    points = np.repeat(np.array([right + left + clutter], np.float32), n, 0)
    centers = np.tile(np.array([[-0.10, 0.52, 0.10, 0.52]], np.float32), (n, 1))
    p = A.blackout(points, centers, rng, 0.2, 40)
    gone = np.isnan(p[..., 0])
    right_gone, left_gone = gone[:, :3], gone[:, 3:6]
    # a leg loses all its points or none, the clutter point is never touched
    assert (right_gone.all(1) == right_gone.any(1)).all() and (left_gone.all(1) == left_gone.any(1)).all()
    assert not gone[:, 6].any()
    hidden = np.stack([right_gone.all(1), left_gone.all(1)], 1)
    # about the share asked for (stretches may overlap: 1 - exp(-0.2) = 18 %), in stretches of 2..40 frames
    assert 0.12 < hidden.mean() < 0.22
    for leg in (0, 1):
        edges = np.flatnonzero(np.diff(np.r_[0, hidden[:, leg].astype(int), 0]))
        lengths = edges[1::2] - edges[::2]
        assert lengths.min() >= 2
    np.testing.assert_array_equal(p[~gone], points[~gone])
    np.testing.assert_array_equal(A.blackout(points, centers, rng, 0.0, 40), points)  # off: unchanged


def test_quantised_simulation_matches_the_recordings_steps() -> None:
    cfg = tiny_config().data
    cfg.quantise_x = 0.01
    seg = D.simulate(150, 21, False, cfg)[0]
    x = seg.points[..., 0][~np.isnan(seg.points[..., 0])]
    np.testing.assert_allclose(x * 100, np.round(x * 100), atol=1e-4)
    cfg.quantise_x = 0.0
    raw = D.simulate(150, 21, False, cfg)[0].points[..., 0]
    assert np.abs(raw * 100 - np.round(raw * 100))[~np.isnan(raw)].max() > 0.1


def test_conv_head_is_translation_equivariant() -> None:
    torch.manual_seed(0)
    x = torch.zeros(2, 1, 112, 112)
    x[0, 0, 40:46, 40:46] = 1
    x[1, 0, 56:62, 56:62] = 1  # one cell (16 px) further down and right
    for head, conv2, equivariant in (("conv", "pooled", True), ("conv", "full", True), ("fc", "full", False)):
        torch.manual_seed(0)  # each network from the same draw
        net = CNN(CNNConfig(filters=8, head=head, conv2=conv2, out_activation="none")).eval()
        with torch.no_grad():
            g = net(x).reshape(2, 7, 7, 6)
        diff = float((g[0, :6, :6] - g[1, 1:, 1:]).abs().max() / g.abs().max())
        assert (diff < 0.05) == equivariant, (head, conv2, diff)


def test_relative_gait_ignores_where_the_patient_walks() -> None:
    torch.manual_seed(0)
    net = GaitNet(GaitConfig(hidden=8, inputs="relative")).eval()
    centers = torch.rand(1, 30, 4)
    moved = centers + torch.tensor([0.2, -0.1, 0.2, -0.1])  # the whole walk 20 cm to the left, 10 cm closer
    with torch.no_grad():
        torch.testing.assert_close(net(moved)[0], net(centers)[0])
        absolute = GaitNet(GaitConfig(hidden=8, inputs="absolute", velocity_lag=0, speed_window=0)).eval()
        assert float((absolute(moved)[0] - absolute(centers)[0]).abs().max()) > 1e-3
    np.testing.assert_allclose(net.features(torch.tensor([[1.0, 2.0, 4.0, 7.0]])).numpy(), [[3.0, 5.0]])


def test_subject_folds_hold_out_every_recording_of_a_subject() -> None:
    names = ["p11_2.a", "p11_3.a", "p17_2.a", "p17_3.a", "p18_2.a", "p18_3.a", "p1_2.a"]
    assert fold_groups(names, "subject") == {
        "s1": ["p1_2.a"],
        "s11": ["p11_2.a", "p11_3.a"],
        "s17": ["p17_2.a", "p17_3.a"],
        "s18": ["p18_2.a", "p18_3.a"],
    }
    assert fold_groups(names[:2], "recording") == {"p11_2.a": ["p11_2.a"], "p11_3.a": ["p11_3.a"]}
    assert subject_of("p3_10.a") == "s3"
    with pytest.raises(ValueError, match="p<subject>"):
        subject_of("walk.a")


def test_relative_data_paths_resolve_against_the_repository(tmp_path: Path, monkeypatch) -> None:
    # The repository root as this file's location says (not the package's own constant), and the
    # working directory plays no part.
    repo = Path(__file__).resolve().parents[2]
    assert (repo / "training" / "tests" / "test_augment.py").is_file()
    monkeypatch.chdir(tmp_path)
    assert resolve_data("../shared/data/x") == str(repo.parent / "shared" / "data" / "x")
    assert resolve_data("runs/mine") == str(repo / "runs" / "mine")
    assert resolve_data("/abs/path") == "/abs/path" and resolve_data("") == ""
    default = DataConfig().real  # no machine's own path: the shared data beside the repository
    assert default == "../shared/data/ltgad-real"
    assert resolve_data(default) == str(repo.parent / "shared" / "data" / "ltgad-real")


def test_error_breakdown_counts_every_leg_once(segments: list[D.Segment], tmp_path: Path) -> None:
    from ltgad_train.analysis import breakdown, leg_table, worst_frames
    from ltgad_train.evaluate import SegmentResult

    offset = np.array([0.03, 0.0, 0.0, -0.04], np.float32)  # right leg 3 cm off, left leg 4 cm off
    results = [SegmentResult(s, s.centers + offset, np.zeros(len(s), np.int64)) for s in segments]
    table = leg_table(results)
    legs = 2 * sum(int(s.labelled.sum()) for s in segments)
    np.testing.assert_allclose(np.sort(np.unique(table["error_cm"].round(4))), [3.0, 4.0])
    report = breakdown(table)
    for factor in report.values():
        assert sum(b["legs"] for b in factor.values()) == legs
    for code, name in enumerate(("unlabelled", "LDS", "LS/RW", "RDS", "RS/LW")):
        want = 2 * sum(int(((s.gait == code) & s.labelled).sum()) for s in segments)
        assert report["gait"][name]["legs"] == want
        if want:
            assert report["gait"][name]["mean_cm"] == pytest.approx(3.5, abs=1e-4)
    worst_frames(results, table, tmp_path / "w.png", "test")
    assert (tmp_path / "w.png").stat().st_size > 1000


def test_conv_head_and_relative_gait_export_with_parity(tmp_path: Path, segments: list[D.Segment]) -> None:
    import json

    from ltgad_train.config import to_dict
    from ltgad_train.export import export, parity
    from ltgad_train.model import Bundle

    cfg = tiny_config()
    cfg.cnn.head, cfg.gait.inputs = "conv", "relative"
    torch.manual_seed(1)
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait).eval()
    bundle.rnn.gain.data.uniform_(-1.0, 1.0)
    bundle.gait.set_normalisation(torch.tensor([0.2, 0.0]), torch.tensor([0.1, 0.2]))
    spec = export(bundle, to_dict(cfg), tmp_path)
    result = parity(bundle, tmp_path, [s.points[:60] for s in segments])
    assert max(result.values()) <= 1e-4
    assert spec["tracker"]["cnn_head"] == "conv" and "x_left - x_right" in spec["gait"]["input"]["features"]
    assert json.loads((tmp_path / "model-spec.json").read_text())["gait"]["input"]["shape"] == ["frames", 4]
