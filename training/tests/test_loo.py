"""The leave-one-out tables: the fold means, and double support per held-out recording."""

from __future__ import annotations

import pytest

from ltgad_train.loo import double_support_markdown, double_support_rows, markdown, summarise


def _ds(annotated: float, predicted: float, unweighted: float, frames: int = 100) -> dict:
    d = {"annotated": annotated, "predicted": predicted, "predicted_unweighted": unweighted, "frames": frames}
    return {"end_to_end": dict(d), "from_annotations": dict(d)}


def test_double_support_rows_cover_single_and_multi_recording_folds() -> None:
    results = {
        "s1": {"recordings": ["p1_2.a"], "double_support": _ds(0.265, 0.35, 0.30)},
        "s11": {
            "recordings": ["p11_2.a", "p11_3.a"],
            "double_support": _ds(0.37, 0.3, 0.26),
            "per_recording": {
                "p11_2.a": {"double_support": _ds(0.37, 0.3, 0.26)},
                "p11_3.a": {"double_support": _ds(float("nan"), float("nan"), float("nan"), frames=0)},
            },
        },
    }
    rows = double_support_rows(results)
    assert [(r["fold"], r["recording"]) for r in rows] == [("s1", "p1_2.a"), ("s11", "p11_2.a")]
    assert rows[0]["from_annotations"]["predicted_pct"] == 30.0  # the unweighted reading
    assert rows[0]["from_annotations"]["weighted_pct"] == 35.0
    text = double_support_markdown(rows)
    assert "| s1 | p1_2.a | 26.5 | 30.0 (35.0) | +3.5 |" in text
    # errors +3.5 and -11.0 pp: neither within 3 pp
    assert "mean abs error 7.2 pp, within 3 pp on 0 of 2 recordings" in text


def _fold(acc: float, tracked_acc: float | None) -> dict:
    track = {"mean_cm": 3.0, "median_cm": 2.5, "p95_cm": 6.0, "max_cm": 9.0, "swap_rate": 0.01, "frames": 10}
    g = {"accuracy": 0.8, "precision": 0.8, "recall": 0.8, "f1": 0.8, "frames": 10}
    out = {"tracking": track, "gait": g, "gait_from_annotations": {**g, "accuracy": acc}}
    if tracked_acc is not None:
        out["gait_from_annotations_tracked"] = {**g, "accuracy": tracked_acc}
    return out


def test_the_table_reads_gait_from_annotated_centres_on_all_and_on_tracked_frames() -> None:
    results = {"s1": _fold(0.70, 0.75), "s11": _fold(0.80, 0.90)}
    mean = summarise(results)
    assert mean["gait_from_annotations"]["accuracy"] == pytest.approx(0.75)
    assert mean["gait_from_annotations_tracked"]["accuracy"] == pytest.approx(0.825)
    text = markdown(results, mean)
    assert "| gait from annotations acc. (%) | 70.0 | 80.0 | 75.0 |" in text
    assert "| gait from annotations, tracked frames acc. (%) | 75.0 | 90.0 | 82.5 |" in text


def test_a_fold_from_before_the_tracked_frames_reading_leaves_its_mean_out() -> None:
    results = {"s1": _fold(0.70, 0.75), "s11": _fold(0.80, None)}  # s11 resumed from an older result.json
    mean = summarise(results)
    assert "gait_from_annotations_tracked" not in mean
    text = markdown(results, mean)
    assert "tracked frames" not in text and "| gait from annotations acc. (%) | 70.0 | 80.0 | 75.0 |" in text
