#!/usr/bin/env bash
# Leave-one-recording-out over the real recordings (train on six + synthetic, test on the seventh),
# every fold starting from the synthetic pretraining of train_shipped.sh (runs/pretrain2/cnn.pt, which
# has seen no real recording). Writes runs/loo/loo.json and runs/loo/loo.md; rerunning resumes.
#
#   training/scripts/loo.sh [DATA_DIR] [CNN_MINUTES] [TRACKER_MINUTES] [GAIT_MINUTES]
set -euo pipefail
cd "$(dirname "$0")/../.."
DATA=${1:-/work/shared/data/ltgad-real}
PY=${PY:-.venv/bin/python}
RUNS=${RUNS:-runs}
$PY -m ltgad_train loo --resume --out "$RUNS/loo" \
    --set data.real="$DATA" init_cnn="$RUNS/pretrain2/cnn.pt" train_cnn.lr=5e-4 \
    cnn.out_activation=none tracker.residual=true \
    train_cnn.budget_minutes="${2:-2.5}" train_tracker.budget_minutes="${3:-1}" train_gait.budget_minutes="${4:-0.5}" \
    train_cnn.eval_every=150 tracker_variants=2 tracker_synthetic_frames=6000 data.synthetic_val_frames=1000
