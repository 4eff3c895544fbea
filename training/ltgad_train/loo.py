"""Leave-one-out over the real recordings: by recording (LOO) or by subject (LOSO).

A fold trains on every real recording outside it (plus synthetic walks) and
tests on the fold's recordings: one recording (``by="recording"``), or every
recording of one subject (``by="subject"``; the subject is the number in
``p<subject>_<n>.a``), so the tested patient is in no training frame.
Writes ``<out>/<fold>/`` (the fold's run and its ``result.json``, with
per-recording rows), ``<out>/loo.json`` and ``<out>/loo.md`` (the per-fold
table). Folds run one after another (one training at a time on 2 cores);
``--resume`` skips finished folds and resumes an interrupted one.
"""

from __future__ import annotations

import copy
import json
import math
import re
import sys
import time
from pathlib import Path

import ltgad
import numpy as np

from .config import RunConfig, UsageError, resolve_data
from .evaluate import TorchRunner, evaluate, load_recordings
from .model import load_checkpoint
from .train import run

TRACK_KEYS = ("mean_cm", "median_cm", "p95_cm", "max_cm", "swap_rate")
GAIT_KEYS = ("accuracy", "precision", "recall", "f1")
# gait from annotated centres: over every gait-labelled frame, and over the frames inside tracking segments only
ANNOTATED = ("gait_from_annotations", "gait_from_annotations_tracked")


def _mean(values: list[float]) -> float:
    v = [x for x in values if x is not None and math.isfinite(x)]
    return float(np.mean(v)) if v else float("nan")


def summarise(results: dict[str, dict]) -> dict:
    """Mean over folds of every metric (folds without gait labels are left out of the gait means)."""
    mean: dict[str, dict[str, float]] = {}
    for section, keys in (("tracking", TRACK_KEYS), ("gait", GAIT_KEYS), *((s, GAIT_KEYS) for s in ANNOTATED)):
        if not all(section in r for r in results.values()):
            continue  # a fold written before the section existed (`--resume`): no mean rather than a partial one
        mean[section] = {k: _mean([r[section][k] for r in results.values() if r[section]["frames"]]) for k in keys}
        mean[section]["frames"] = int(sum(r[section]["frames"] for r in results.values()))
    return mean


def markdown(results: dict[str, dict], mean: dict) -> str:
    """The per-recording table (cm, %) with the fold mean."""
    names = list(results)

    def row(label: str, section: str, key: str, scale: float, fmt: str) -> str:
        if section not in mean:
            return ""
        cells = []
        for n in names:
            r = results[n][section]
            cells.append(format(r[key] * scale, fmt) if r["frames"] else "-")
        m = mean[section][key]
        return f"| {label} | " + " | ".join(cells) + f" | {format(m * scale, fmt) if math.isfinite(m) else '-'} |"

    lines = ["| metric | " + " | ".join(names) + " | mean |", "|---" * (len(names) + 2) + "|"]
    lines += [
        row("tracking mean (cm)", "tracking", "mean_cm", 1, ".2f"),
        row("tracking median (cm)", "tracking", "median_cm", 1, ".2f"),
        row("tracking p95 (cm)", "tracking", "p95_cm", 1, ".2f"),
        row("tracking max (cm)", "tracking", "max_cm", 1, ".2f"),
        row("swap rate (%)", "tracking", "swap_rate", 100, ".2f"),
        row("gait accuracy (%)", "gait", "accuracy", 100, ".1f"),
        row("gait precision (%)", "gait", "precision", 100, ".1f"),
        row("gait recall (%)", "gait", "recall", 100, ".1f"),
        row("gait F1 (%)", "gait", "f1", 100, ".1f"),
        row("gait from annotations acc. (%)", "gait_from_annotations", "accuracy", 100, ".1f"),
        row("gait from annotations F1 (%)", "gait_from_annotations", "f1", 100, ".1f"),
        row("gait from annotations, tracked frames acc. (%)", "gait_from_annotations_tracked", "accuracy", 100, ".1f"),
        row("gait from annotations, tracked frames F1 (%)", "gait_from_annotations_tracked", "f1", 100, ".1f"),
    ]
    return "\n".join(line for line in lines if line) + "\n"


DS_TARGET_PP = 3.0  # double support within 3 percentage points of the annotated share


def double_support_rows(results: dict[str, dict]) -> list[dict]:
    """Per held-out recording with gait labels: annotated and predicted double-support shares (%), end to end and
    from annotated centres (`evaluate`'s "double_support"; the predicted share with class weights undone
    where the fold recorded them)."""
    rows = []
    for fold, r in results.items():
        per = r.get("per_recording") or ({r["recordings"][0]: r} if r.get("recordings") else {})
        for rec, rr in per.items():
            ds = rr.get("double_support")
            if not ds or not ds["from_annotations"]["frames"]:
                continue
            row = {"fold": fold, "recording": rec}
            for section in ("end_to_end", "from_annotations"):
                d = ds[section]
                pred = d.get("predicted_unweighted", d["predicted"])
                row[section] = {"annotated_pct": 100 * d["annotated"], "predicted_pct": 100 * pred,
                                "weighted_pct": 100 * d["predicted"], "frames": d["frames"]}  # fmt: skip
            rows.append(row)
    return rows


def double_support_markdown(rows: list[dict]) -> str:
    """The double-support table: annotated -> predicted (%) per recording, and how many are within target."""
    if not rows:
        return ""
    lines = ["| fold | recording | DS annotated (%) | end to end: predicted, unweighted (weighted) | err (pp) "
             "| from annotated centres: predicted, unweighted (weighted) | err (pp) |", "|---" * 7 + "|"]  # fmt: skip
    errs: dict[str, list[float]] = {"end_to_end": [], "from_annotations": []}
    for r in rows:
        cells = [r["fold"], r["recording"], f"{r['from_annotations']['annotated_pct']:.1f}"]
        for section in ("end_to_end", "from_annotations"):
            d = r[section]
            err = d["predicted_pct"] - d["annotated_pct"]
            errs[section].append(err)
            cells += [f"{d['predicted_pct']:.1f} ({d['weighted_pct']:.1f})", f"{err:+.1f}"]
        lines.append("| " + " | ".join(cells) + " |")
    for section, e in errs.items():
        a = np.abs(e)
        lines.append(f"\n{section.replace('_', ' ')}: mean abs error {a.mean():.1f} pp, within {DS_TARGET_PP:g} pp on "
                     f"{int((a <= DS_TARGET_PP).sum())} of {len(a)} recordings")  # fmt: skip
    return "\n".join(lines) + "\n"


def subject_of(recording: str) -> str:
    """The subject of a recording named ``p<subject>_<n>...`` as ``s<subject>`` (``p11_3.a`` -> ``s11``)."""
    m = re.fullmatch(r"p(\d+)_\d+.*", recording)
    if not m:
        raise ValueError(f"recording {recording!r}: name is not p<subject>_<n>..., cannot group by subject")
    return f"s{int(m.group(1))}"


def fold_groups(recordings: list[str], by: str) -> dict[str, list[str]]:
    """Fold name -> the recordings it tests: one per recording, or one per subject (``by="subject"``)."""
    if by == "recording":
        return {r: [r] for r in recordings}
    if by != "subject":
        raise UsageError(f"--by must be recording or subject, got {by!r}")
    groups: dict[str, list[str]] = {}
    for r in recordings:
        groups.setdefault(subject_of(r), []).append(r)
    return dict(sorted(groups.items(), key=lambda kv: int(kv[0][1:])))


def run_loo(cfg: RunConfig, folds: list[str], resume: bool = False, by: str = "recording") -> dict:
    """Run (or resume) the folds; returns {"folds": {name: report}, "mean": ..., "minutes": ..., "by": by}.

    `folds` names the folds to run (recordings, or subjects ``s11`` with ``by="subject"``); empty = all.
    """
    out = Path(cfg.out)
    recordings = ltgad.find_recordings(resolve_data(cfg.data.real))
    paths = {p.name: p for p in recordings}
    groups = fold_groups(sorted(paths), by)
    names = folds or list(groups)
    unknown = [n for n in names if n not in groups]
    if unknown:
        raise UsageError(f"unknown folds {unknown}; folds: {list(groups)}")
    results: dict[str, dict] = {}
    t0 = time.monotonic()
    for name in names:
        result_path = out / name / "result.json"
        if resume and result_path.is_file():
            results[name] = json.loads(result_path.read_text())
            continue
        t = time.monotonic()
        fold = copy.deepcopy(cfg)
        fold.data.exclude = ",".join(e for e in [cfg.data.exclude, *groups[name]] if e)
        fold.out = str(out / name)
        bundle, _, ckpt = load_checkpoint(run(fold, resume=resume))
        weights = ckpt.get("summary", {}).get("gait", {}).get("class_weights")
        tested = load_recordings([str(paths[r]) for r in groups[name]])
        report, _ = evaluate(TorchRunner(bundle), tested, per_recording=len(tested) > 1, class_weights=weights)
        report["recordings"] = groups[name]
        report["minutes"] = round((time.monotonic() - t) / 60, 2)
        result_path.write_text(json.dumps(report, indent=2))
        results[name] = report
        print(f"[loo] {name}: {json.dumps(report['tracking'])} gait {json.dumps(report['gait'])}", file=sys.stderr)
    mean = summarise(results)
    ds = double_support_rows(results)
    report = {"by": by, "folds": results, "mean": mean, "double_support": ds,
              "minutes": round((time.monotonic() - t0) / 60, 2)}  # fmt: skip
    (out / "loo.json").write_text(json.dumps(report, indent=2))
    (out / "loo.md").write_text(markdown(results, mean) + "\n" + double_support_markdown(ds))
    return report
