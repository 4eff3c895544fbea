"""Double support read by gait models on clean simulated walks whose true share is known.

The walks of the generalisation check (`ltgad dataset generate --clean --max-heading-deg 0 --cadence 80
--cadence-variation 0 --seed 11 --stance S`), built through the binding; each checkpoint's gait network reads
the walk's true centres (no tracker: this isolates the gait network) and the double-support share is the share
of frames whose most probable phase, with the class weights undone, is LDS or RDS.

    .venv/bin/python training/scripts/ds_simulated.py runs/x/s1/model.pt [more checkpoints...] [--frames 3000]
"""

from __future__ import annotations

import argparse
import json

import ltgad
import numpy as np

from ltgad_train.evaluate import TorchRunner, double_support
from ltgad_train.model import load_checkpoint

STANCES = (0.575, 0.6, 0.65, 0.7, 0.725)  # true double support 2 * stance - 1: 15, 20, 30, 40, 45 %


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoints", nargs="+")
    p.add_argument("--frames", type=int, default=3000)
    p.add_argument("--support-swing-speed", type=float, default=0.0, help="the walks' (ltgad.simulate); labels stay")
    args = p.parse_args()
    walks = {}
    for s in STANCES:
        rec = ltgad.simulate(args.frames, seed=11, clean=True, max_heading_deg=0.0, cadence_spm=80.0,
                             cadence_variation=0.0, stance_fraction=s,
                             support_swing_speed=args.support_swing_speed)  # fmt: skip
        walks[s] = (np.asarray(rec.centers, np.float32), np.asarray(rec.gait, np.uint8))
    rows = {}
    for path in args.checkpoints:
        bundle, _, ckpt = load_checkpoint(path)
        weights = ckpt.get("summary", {}).get("gait", {}).get("class_weights")
        runner = TorchRunner(bundle)
        row = {}
        for s, (centers, codes) in walks.items():
            d = double_support([runner.gait(centers)], [codes], weights)
            row[f"{100 * (2 * s - 1):.0f}"] = {
                "true_pct": round(100 * d["annotated"], 1),
                "predicted_pct": round(100 * d.get("predicted_unweighted", d["predicted"]), 1),
                "weighted_pct": round(100 * d["predicted"], 1),
            }
        rows[path] = row
        errs = [abs(v["predicted_pct"] - v["true_pct"]) for v in row.values()]
        cells = ", ".join(f"{v['true_pct']:.0f}->{v['predicted_pct']:.1f}" for v in row.values())
        print(f"{path}: {cells} (mean abs {np.mean(errs):.1f} pp, max {max(errs):.1f})")
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
