"""Gait-stage options: windows whose double supports are shorter or longer (`gait_ds_warp`), class weights, a
gait graph whose phases lag its input (`gait.delay`), the gait stage's own simulated walks."""

from __future__ import annotations

from pathlib import Path

import ltgad
import numpy as np
import pytest
import torch
from tiny_models import tiny_bundle, tiny_config

from ltgad_train import data as D
from ltgad_train.config import to_dict
from ltgad_train.evaluate import OnnxRunner, TorchRunner
from ltgad_train.export import export
from ltgad_train.gait_stage import _gait_sequences, _gait_window, delayed, ds_warp_positions, gait_synthetic, stage_gait
from ltgad_train.model import Bundle
from ltgad_train.train import Data


def _walk(n: int) -> D.Segment:
    """Left leg moving 1 mm per frame along y (its y names the source frame); gait codes 1..4 in turn, 7 frames
    each, so half the frames are double support (codes 1 and 3)."""
    t = np.arange(n, dtype=np.float32)
    centers = np.stack([np.full(n, -0.1), np.full(n, 0.8), np.full(n, 0.12), 0.3 + 0.001 * t], 1).astype(np.float32)
    gait = (np.arange(n) // 7 % 4 + 1).astype(np.int64)
    return D.Segment("walk", np.zeros((n, 1, 2), np.float32), centers, gait, np.ones(n, bool), None, False)


def _ds_share(codes: np.ndarray) -> float:
    cls = D.gait_classes(codes)
    return float(np.isin(cls[cls >= 0], D.DOUBLE_SUPPORT_CLASSES).mean())


def test_stretched_double_supports_change_their_share_and_keep_the_strides_time() -> None:
    codes = _walk(2800).gait
    for stretch in (1.2, 1 / 1.2):
        want = 0.5 * stretch  # the duration is kept, so the share scales with the stretch
        at = ds_warp_positions(codes, stretch, 0.1, 20000)  # 10 steps per frame: fine enough to count time
        assert len(at) == 20000 and np.all(np.diff(at) > 0)
        assert abs(_ds_share(codes[np.floor(at + 1e-9).astype(int)]) - want) < 0.01
        assert abs(at[-1] - 2000) < 15  # a stride keeps its duration: 20000 steps still cover about 2000 frames
    np.testing.assert_allclose(ds_warp_positions(codes, 1.0, 1.0, 100), np.arange(100))
    np.testing.assert_allclose(ds_warp_positions(codes, 1.0, 2.0, 100), np.arange(100) * 2.0)  # tempo on top
    # unlabelled frames keep their own duration
    np.testing.assert_allclose(ds_warp_positions(np.zeros(50, np.int64), 1.5, 1.0, 30), np.arange(30))


def test_warped_windows_keep_labels_with_their_frames_and_vary_the_double_support() -> None:
    cfg = tiny_config()
    cfg.data.mirror_p = 0.0
    cfg.gait_ds_warp = 0.5
    seg = _walk(600)
    shares = []
    for seed in range(30):
        c, y = _gait_window(seg, 128, np.random.default_rng(seed), cfg, noise=False)
        assert c.shape == (128, 4) and y.shape == (128,)
        source = (c[:, 3] - 0.3) / 0.001  # the source frame each step was resampled from
        assert np.all(np.diff(source) > 0)
        np.testing.assert_array_equal(y, D.gait_classes(seg.gait[np.floor(source + 1e-3).astype(int)]))
        shares.append(float(np.isin(y, D.DOUBLE_SUPPORT_CLASSES).mean()))
    assert min(shares) < 0.42 and max(shares) > 0.58, f"double-support shares {min(shares):.2f}..{max(shares):.2f}"
    cfg.gait_ds_warp = 0.0  # off: the window is the plain one
    c, y = _gait_window(seg, 128, np.random.default_rng(0), cfg, noise=False)
    np.testing.assert_allclose(np.diff((c[:, 3] - 0.3) / 0.001), 1.0, atol=1e-3)


@pytest.mark.parametrize("weighted", [True, False])
def test_gait_stage_weighs_classes_only_when_asked(segments: list[D.Segment], tmp_path: Path, weighted: bool) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.gait_mix = "synthetic=1"
    cfg.gait_class_weights = weighted
    cfg.train_gait.max_steps, cfg.train_gait.eval_every, cfg.train_gait.seq_len = 2, 2, 32
    summary = stage_gait(tiny_bundle(), cfg, Data([], [], list(segments), []), tmp_path, resume=False)
    w = np.array(summary["class_weights"])
    if weighted:  # inverse class frequency: double supports are rarer than single supports in a walk
        assert w[list(D.DOUBLE_SUPPORT_CLASSES)].min() > w[[1, 3]].max()
    else:
        np.testing.assert_array_equal(w, np.ones(4))


def test_a_delayed_gait_graph_learns_each_step_late_and_is_read_back_in_place(tmp_path: Path) -> None:
    labels = np.array([[0, 1, 2, 3, 0, 1], [3, -1, 2, 2, 1, 0]])
    np.testing.assert_array_equal(delayed(labels, 2), [[-1, -1, 0, 1, 2, 3], [-1, -1, 3, -1, 2, 2]])
    np.testing.assert_array_equal(delayed(labels, 0), labels)
    cfg = tiny_config()
    cfg.gait.delay = 3
    bundle = Bundle(cfg.cnn, cfg.tracker, cfg.gait)
    runner = TorchRunner(bundle)
    centers = np.random.default_rng(0).uniform(-0.3, 0.9, (12, 4)).astype(np.float32)
    logits = runner.gait(centers)
    assert logits.shape == (12, 4)
    with torch.no_grad():  # frame t is the graph's output at step t + 3; the last centre is held for the tail
        held = np.concatenate([centers, np.repeat(centers[-1:], 3, 0)])
        raw = bundle.gait(torch.from_numpy(held).unsqueeze(0))[0].squeeze(0).numpy()
    np.testing.assert_allclose(logits, raw[3:], atol=1e-6)
    for moved, changes in ((7, True), (8, False)):  # frame 4 sees frames up to 7, not 8
        later = centers.copy()
        later[moved] += 0.2
        assert (np.abs(runner.gait(later)[4] - logits[4]).max() > 1e-5) == changes, moved
    spec = export(bundle, to_dict(cfg), tmp_path)  # the runtime reads it in place too
    assert spec["gait"]["delay_steps"] == 3
    np.testing.assert_allclose(OnnxRunner(tmp_path).gait(centers), logits, atol=1e-4)
    rust = ltgad.Tracker(tmp_path, smoothing_ms=0)  # and the runtime, whose live frames wait 3 steps
    np.testing.assert_allclose(rust.gait_logits(centers), logits, atol=1e-4)
    assert rust.lag_ms == 75.0
    cfg.gait.delay = -1
    with pytest.raises(ValueError, match=r"gait\.delay must"):
        Bundle(cfg.cnn, cfg.tracker, cfg.gait)


def test_the_gait_stages_own_walks_take_their_own_swing_speed_and_keep_the_labels(tmp_path: Path) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.gait_synthetic_frames, cfg.gait_synthetic_chunk, cfg.gait_stance = 400, 400, (0.65, 0.65)
    plain = gait_synthetic(cfg)
    cfg.gait_support_swing_speed = 1 / 3
    late = gait_synthetic(cfg)
    assert cfg.data.support_swing_speed == 0.0  # the CNN's walks keep theirs
    assert len(plain) == len(late) == 1
    np.testing.assert_array_equal(plain[0].gait, late[0].gait)  # the same labels ...
    moved = np.abs(plain[0].centers - late[0].centers).max(1)
    assert (moved > 0.01).mean() > 0.2  # ... the legs move differently in a good share of the frames


def test_a_gait_stage_without_the_cnns_walks_needs_its_own(segments: list[D.Segment], tmp_path: Path) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.gait_mix, cfg.gait_cnn_walks, cfg.gait_synthetic_frames = "synthetic=1", False, 0
    with pytest.raises(ValueError, match="gait_synthetic_frames"):
        stage_gait(tiny_bundle(), cfg, Data([], [], list(segments), []), tmp_path, resume=False)


def test_strata_lay_the_gait_stages_walks_over_every_cell_of_cadence_and_stance(tmp_path: Path) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.gait_synthetic_frames, cfg.gait_synthetic_chunk = 4 * 480, 480
    cfg.gait_stance, cfg.gait_cadence, cfg.gait_strata = (0.55, 0.75), (50.0, 110.0), (2, 2)
    walks = gait_synthetic(cfg)
    assert len(walks) == 4

    def measured(seg: D.Segment) -> tuple[float, float]:
        """(steps/min, double-support share) from the walk's labels: a step begins at each double support."""
        codes = seg.gait[seg.gait > 0]
        onsets = np.flatnonzero(np.isin(codes[1:], (1, 3)) & ~np.isin(codes[:-1], (1, 3)))
        minutes = (onsets[-1] - onsets[0]) * seg.period_ms / 60_000
        return (len(onsets) - 1) / minutes, float(np.isin(codes, (1, 3)).mean())

    # cadence-major cells: walks 0 and 1 at 50-80 steps/min, 2 and 3 at 80-110; 0 and 2 with a stance share of
    # 0.55-0.65 (double support 10-30 %), 1 and 3 of 0.65-0.75 (30-50 %); measured from 480 frames, within 4 steps/min
    # and 3 points (the walks' own cadence varies a little)
    cells = [((50, 80), (0.10, 0.30)), ((50, 80), (0.30, 0.50)), ((80, 110), (0.10, 0.30)), ((80, 110), (0.30, 0.50))]
    for k, (walk, ((c_lo, c_hi), (d_lo, d_hi))) in enumerate(zip(walks, cells, strict=True)):
        cadence, ds = measured(walk)
        assert c_lo - 4 <= cadence <= c_hi + 4 and d_lo - 0.03 <= ds <= d_hi + 0.03, (k, cadence, ds)
    cfg.gait_strata = (2, 0)
    with pytest.raises(ValueError, match="gait_strata: expected CADENCES,STANCES"):
        gait_synthetic(cfg)


def test_the_tracked_simulated_source_is_the_same_walks_through_the_runs_cnn_and_tracker(tmp_path: Path) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.gait_synthetic_frames, cfg.gait_synthetic_chunk = 300, 300
    cfg.gait_mix = "synthetic=0.5,synthetic_tracked=0.5"
    seqs = _gait_sequences(tiny_bundle(), cfg, Data([], [], [], []))
    (true,), (tracked,) = seqs["synthetic"], seqs["synthetic_tracked"]
    assert tracked.name == f"{true.name}#tracked" and tracked.synthetic
    np.testing.assert_array_equal(tracked.gait, true.gait)  # the exact phases ...
    np.testing.assert_array_equal(tracked.points, true.points)
    assert np.abs(tracked.centers - true.centers).max() > 0.05  # ... with the (untrained) tracker's centres
    cfg.gait_synthetic_frames = 0
    cfg.gait_mix = "annotated=0.5,synthetic_tracked=0.5"
    with pytest.raises(ValueError, match="synthetic_tracked needs simulated walks"):
        _gait_sequences(tiny_bundle(), cfg, Data([], [], [], []))


def test_augmented_copies_join_the_tracked_source_after_the_recording_and_its_mirror(
    segments: list[D.Segment], tmp_path: Path
) -> None:
    cfg = tiny_config(str(tmp_path))
    cfg.gait_mix, cfg.gait_tracked_cnn = "annotated=0.5,tracked=0.5", False
    data = Data(segments, [], [], [])
    two = _gait_sequences(tiny_bundle(), cfg, data)["tracked"]
    cfg.gait_tracked_variants = 4
    four = _gait_sequences(tiny_bundle(), cfg, data)["tracked"]
    assert [s.name.split("#")[1] for s in two] == ["tracked", "v1", "tracked", "v1"]
    assert len(four) == 2 * len(two)
    for a, b in zip(two, [s for s in four if "#v2" not in s.name and "#v3" not in s.name], strict=True):
        assert a.name == b.name  # the recording and its mirror as before ...
        np.testing.assert_array_equal(a.centers, b.centers)
    for seg in segments:
        copies = {s.name.split("#")[1]: s for s in four if s.name.startswith(seg.name)}
        assert set(copies) == {"tracked", "v1", "v2", "v3"}
        # ... then copies elsewhere in the box, each with its own shift, tracked by the same models
        for k in ("v2", "v3"):
            assert not np.allclose(copies[k].points, copies["tracked"].points, equal_nan=True)
            assert not np.allclose(copies[k].points, copies["v1"].points, equal_nan=True)
        assert not np.allclose(copies["v2"].points, copies["v3"].points, equal_nan=True)
    for bad in (0, 2.5):
        cfg.gait_tracked_variants = bad
        with pytest.raises(ValueError, match="gait_tracked_variants"):
            _gait_sequences(tiny_bundle(), cfg, data)
