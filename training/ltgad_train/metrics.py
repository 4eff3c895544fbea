"""Tracking and gait metrics (method.md, Metrics).

Tracking: per-leg Euclidean distance between decoded and annotated centres,
in cm (mean, median, p95, max) and the rate of left/right identity swaps.
Gait: accuracy and class-frequency-weighted precision, recall and F1, as
fractions in [0, 1].
"""

from __future__ import annotations

import numpy as np


def leg_errors(pred: np.ndarray, true: np.ndarray) -> np.ndarray:
    """(F, 2) distance in metres of each leg (right, left): pred/true are (F, 4) = (xr, yr, xl, yl)."""
    p = np.asarray(pred, np.float64).reshape(-1, 2, 2)
    t = np.asarray(true, np.float64).reshape(-1, 2, 2)
    return np.linalg.norm(p - t, axis=-1)


def swapped(pred: np.ndarray, true: np.ndarray) -> np.ndarray:
    """(F,) bool: both predicted legs are nearer the other leg's true centre than their own."""
    p = np.asarray(pred, np.float64).reshape(-1, 2, 2)
    t = np.asarray(true, np.float64).reshape(-1, 2, 2)
    own = np.linalg.norm(p - t, axis=-1)  # (F, 2)
    other = np.linalg.norm(p - t[:, ::-1], axis=-1)  # (F, 2)
    return (other < own).all(axis=1)


def tracking_summary(errors_m: np.ndarray, swaps: np.ndarray) -> dict[str, float | int]:
    """Summary of per-leg errors (any shape, metres) and per-frame swap flags."""
    e = np.asarray(errors_m, np.float64).ravel() * 100.0
    s = np.asarray(swaps, bool).ravel()
    if e.size == 0:
        nan = float("nan")
        return {"mean_cm": nan, "median_cm": nan, "p95_cm": nan, "max_cm": nan, "swap_rate": nan, "frames": 0}
    return {
        "mean_cm": float(e.mean()),
        "median_cm": float(np.median(e)),
        "p95_cm": float(np.percentile(e, 95)),
        "max_cm": float(e.max()),
        "swap_rate": float(s.mean()) if s.size else float("nan"),
        "frames": int(s.size),
    }


def confusion(pred: np.ndarray, true: np.ndarray, classes: int = 4) -> np.ndarray:
    """(classes, classes) counts, rows = true class, columns = predicted class."""
    m = np.zeros((classes, classes), np.int64)
    np.add.at(m, (np.asarray(true, np.int64), np.asarray(pred, np.int64)), 1)
    return m


def gait_summary(pred: np.ndarray, true: np.ndarray, classes: int = 4) -> dict[str, float | int]:
    """Accuracy and support-weighted precision / recall / F1 of class predictions (indices 0..classes-1)."""
    pred = np.asarray(pred, np.int64).ravel()
    true = np.asarray(true, np.int64).ravel()
    if pred.shape != true.shape:
        raise ValueError(f"gait_summary: {pred.shape} predictions for {true.shape} labels")
    if true.size == 0:
        nan = float("nan")
        return {"accuracy": nan, "precision": nan, "recall": nan, "f1": nan, "frames": 0}
    m = confusion(pred, true, classes).astype(np.float64)
    tp = np.diag(m)
    support = m.sum(axis=1)
    predicted = m.sum(axis=0)
    precision = np.divide(tp, predicted, out=np.zeros(classes), where=predicted > 0)
    recall = np.divide(tp, support, out=np.zeros(classes), where=support > 0)
    denom = precision + recall
    f1 = np.divide(2 * precision * recall, denom, out=np.zeros(classes), where=denom > 0)
    w = support / support.sum()
    return {
        "accuracy": float(tp.sum() / true.size),
        "precision": float((w * precision).sum()),
        "recall": float((w * recall).sum()),
        "f1": float((w * f1).sum()),
        "frames": int(true.size),
    }
