# The shipped recipe, shared by train_shipped.sh, loso.sh, loo.sh and the gait ablations (sourced, not run).
# Defined by steps and seeds (torch/numpy seed 0, simulator seeds from data.seed 0), not by minutes.
#
# The training package's defaults (training/ltgad_train/config.py) are the recipe's staged run: per-cell
# convolutional detector head, residual tracker, gait from the legs' relative position; shifts over the whole
# box, +-5 deg rotations, +-10 % scale, point dropout up to 20 %, the authors' crop on 30 % of the frames, 1 cm
# quantisation of simulated x, label offset 0.025 m, the legs moved apart along the walk by up to 0.2 m on 30 % of
# the CNN frames (not in the pretraining); gait windows with the legs' separation scaled about
# their midpoint by 0.4-1.3 across (narrow bases) and 0.5-1.4 along the walk (short steps; gait_width,
# gait_length), and tracked windows both from the tracker and from the CNN alone (gait_tracked_cnn); each window's
# phases read 4 graph steps (100 ms) late, with that much of the walk after them in view (gait.delay=4); each leg's
# velocity also divided by the walk's mean leg speed over 2 s (gait.speed_window=80); the gait stage's simulated
# windows from 20 walks of its own (not the CNN's), double supports of 10-56 % at 45-120 steps/min, each ending where
# the annotators end it (gait_synthetic_*, gait_support_swing_speed=1/3, gait_cnn_walks=false), 35 % of its windows
# (gait_mix); a CNN stage of
# 3900 steps, and the CNN and tracker stages keep their last step (select_cnn=last, select=last).
# So RECIPE and STAGED add nothing; they stay as the place for a variant.
# A script's first command, `source "$(dirname "$0")/recipe.sh"`, also sets strict mode and moves to the
# repository root, where the scripts' paths start.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

RECIPE=()
# 1. synthetic-only CNN pretraining (sees no real recording, so every fold can start from it)
PRETRAIN=(--preset pretrain)
# 2. real recordings + synthetic walks, cnn -> tracker -> gait (add data.real=... init_cnn=...)
STAGED=()

# The real recordings (a script's DATA_DIR or DATA when not given), the interpreter and the folder of the runs
# (PY and RUNS from the environment).
DEFAULT_DATA=../shared/data/ltgad-real
PY=${PY:-.venv/bin/python}
RUNS=${RUNS:-runs}

# Stage 1 into $RUNS/pretrain (resumes; done once, shared by train_shipped.sh, loso.sh and loo.sh).
pretrain() {
  $PY -m ltgad_train train --resume --out "$RUNS/pretrain" --set "${RECIPE[@]}" "${PRETRAIN[@]}"
}
