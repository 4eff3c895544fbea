"""The data pipeline's use of the binding's conventions: no points, gait classes, leg slots."""

from __future__ import annotations

import ltgad
import numpy as np
import pytest
from tiny_models import tiny_config

from ltgad_train import data as D


def test_compacting_drops_exactly_the_no_points() -> None:
    points = np.array([[[0.0, 0.0], [0.1, 0.5], [np.nan, np.nan]], [[0.0, 0.5], [0.0, 0.0], [-0.2, 0.7]]], np.float32)
    compact = D._compact(points)
    assert compact.shape == (2, 2, 2), "the width shrinks to the fullest frame"
    np.testing.assert_array_equal(compact[0, 0], points[0, 1])
    assert np.isnan(compact[0, 1]).all(), "0,0 padding becomes NaN"
    np.testing.assert_array_equal(compact[1], points[1, [0, 2]])  # x = 0 alone is a point
    rec = ltgad.Recording(points, np.tile([-0.1, 0.6, 0.1, 0.6], (2, 1)).astype(np.float32), segments=[(0, 1)])
    (seg,) = D.recording_segments(rec, "tracking")
    np.testing.assert_array_equal(seg.points, compact)


def test_gait_classes_are_code_minus_one_and_unlabelled_is_ignored() -> None:
    np.testing.assert_array_equal(D.gait_classes(np.array([4, 0, 1, 3], np.uint8)), [3, -1, 0, 2])


def test_mirrored_segments_swap_the_hidden_flags_with_the_legs() -> None:
    centers = np.tile([-0.2, 0.6, 0.1, 0.5], (3, 1)).astype(np.float32)
    hidden = np.array([[True, False], [False, False], [False, True]])
    seg = D.Segment("s:0-2", np.full((3, 1, 2), np.nan, np.float32), centers, np.array([1, 2, 3], np.uint8),
                    np.ones(3, bool), hidden, True)  # fmt: skip
    m = D.augmented_segment(seg, 1, np.random.default_rng(0), tiny_config().data)
    np.testing.assert_allclose(m.centers[:, 0], -centers[:, 2])  # the right slot holds the mirrored left leg
    np.testing.assert_array_equal(m.hidden, hidden[:, ::-1])
    assert m.gait.tolist() == [3, 4, 1]


def test_simulated_training_walks_turn_and_stand_where_the_data_config_says() -> None:
    cfg = tiny_config().data
    cfg.synthetic_chunk = 900
    straight = D.simulate(900, 4242, False, cfg, "gait")[0]
    cfg.turn_every_s, cfg.user_distance = 10.0, (0.8, 0.8)
    moved = D.simulate(900, 4242, False, cfg, "gait")[0]
    stance = float(np.random.default_rng(4242).uniform(cfg.stance_min, cfg.stance_max))
    direct = ltgad.simulate(900, seed=4242, stance_fraction=stance, centre_offset=cfg.centre_offset,
                            turn_every_s=10.0, user_distance=(0.8, 0.8))  # fmt: skip
    np.testing.assert_allclose(moved.centers, np.asarray(direct.centers)[moved.labelled], atol=1e-6)
    assert abs(moved.centers[:, 1::2].mean() - straight.centers[:, 1::2].mean()) > 0.1


def test_simulated_walks_take_their_cadence_from_the_data_config() -> None:
    cfg = tiny_config().data
    cfg.synthetic_chunk = 900
    default = D.simulate(900, 4343, False, cfg, "gait")[0]
    cfg.cadence = (50.0, 50.0)
    slow = D.simulate(900, 4343, False, cfg, "gait")[0]
    rng = np.random.default_rng(4343)
    stance = float(rng.uniform(cfg.stance_min, cfg.stance_max))
    assert float(rng.uniform(50.0, 50.0)) == 50.0
    direct = ltgad.simulate(900, seed=4343, stance_fraction=stance, centre_offset=cfg.centre_offset, cadence_spm=50.0)
    np.testing.assert_allclose(slow.centers, np.asarray(direct.centers)[slow.labelled], atol=1e-6)
    # a 50 steps/min walk changes phase less often than the simulator's default 70-110 steps/min
    changes = [int((np.diff(s.gait.astype(int)) != 0).sum()) for s in (slow, default)]
    assert changes[0] < changes[1], changes
    cfg.cadence = (50.0,)
    with pytest.raises(ValueError, match=r"data\.cadence"):
        D.simulate(900, 4343, False, cfg, "gait")
