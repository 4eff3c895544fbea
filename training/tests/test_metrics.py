"""Metrics on hand-made cases with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from ltgad_train.metrics import confusion, gait_summary, leg_errors, swapped, tracking_summary


def test_leg_errors_per_leg() -> None:
    pred = np.array([[0.03, 0.54, 0.10, 0.50]])
    true = np.array([[0.00, 0.50, 0.10, 0.45]])
    np.testing.assert_allclose(leg_errors(pred, true), [[0.05, 0.05]])


def test_tracking_summary_known_values() -> None:
    errors = np.array([[0.01, 0.02], [0.03, 0.04]])
    s = tracking_summary(errors, np.array([False, True]))
    assert s["mean_cm"] == pytest.approx(2.5)
    assert s["median_cm"] == pytest.approx(2.5)
    assert s["p95_cm"] == pytest.approx(3.85)
    assert s["max_cm"] == pytest.approx(4.0)
    assert s["swap_rate"] == pytest.approx(0.5)
    assert s["frames"] == 2


def test_swapped_needs_both_legs_exchanged() -> None:
    true = np.array([[-0.1, 0.5, 0.1, 0.5]] * 3)
    pred = np.array(
        [
            [0.1, 0.5, -0.1, 0.5],  # exchanged
            [-0.09, 0.51, 0.1, 0.49],  # correct with noise
            [0.0, 0.5, 0.1, 0.5],  # both on the left leg: a miss, not a swap
        ]
    )
    assert swapped(pred, true).tolist() == [True, False, False]


def test_gait_summary_weighted_known_values() -> None:
    true = np.array([0, 0, 1, 1, 2, 3])
    pred = np.array([0, 1, 1, 1, 2, 2])
    s = gait_summary(pred, true)
    assert s["accuracy"] == pytest.approx(4 / 6)
    assert s["precision"] == pytest.approx((2 * 1 + 2 * 2 / 3 + 1 * 0.5 + 0) / 6)
    assert s["recall"] == pytest.approx(4 / 6)
    assert s["f1"] == pytest.approx((2 * 2 / 3 + 2 * 0.8 + 1 * 2 / 3 + 0) / 6)
    assert s["frames"] == 6
    assert confusion(pred, true)[0].tolist() == [1, 1, 0, 0]


def test_gait_summary_perfect_and_empty() -> None:
    y = np.array([3, 1, 2, 0, 0])
    assert gait_summary(y, y) == {"accuracy": 1.0, "precision": 1.0, "recall": 1.0, "f1": 1.0, "frames": 5}
    assert gait_summary(np.zeros(0), np.zeros(0))["frames"] == 0
    with pytest.raises(ValueError, match="predictions"):
        gait_summary(np.zeros(2), np.zeros(3))
