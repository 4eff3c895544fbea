#!/usr/bin/env bash
# Train, export and evaluate the shipped models (models/ in the repository root).
#
#   training/scripts/train_shipped.sh [DATA_DIR]      (default /work/shared/data/ltgad-real)
#
# Stages: synthetic-only CNN pretraining (runs/pretrain), the staged run on all seven real recordings
# plus synthetic walks starting from it (runs/final), ONNX export with a parity check, evaluation on the
# real recordings and on a held-out synthetic set. Logs and checkpoints go to runs/ (git-ignored);
# rerunning resumes finished or interrupted stages.
set -euo pipefail
cd "$(dirname "$0")/../.."
DATA=${1:-/work/shared/data/ltgad-real}
PY=${PY:-.venv/bin/python}
RUNS=${RUNS:-runs}
MODELS=${MODELS:-models}

# 1. synthetic-only CNN pretraining (thesis ReLU output), 2. continued with a linear output layer: with the
#    ReLU the confidences died (zero in every cell) and the CNN regressed positions through cell 0's offsets
$PY -m ltgad_train train --resume --out "$RUNS/pretrain" \
    --set stages=cnn data.real= train_cnn.budget_minutes=6 train_cnn.eval_every=250 data.synthetic_val_frames=1000
$PY -m ltgad_train train --resume --out "$RUNS/pretrain2" \
    --set stages=cnn data.real= init_cnn="$RUNS/pretrain/cnn.pt" cnn.out_activation=none train_cnn.lr=5e-4 \
    train_cnn.budget_minutes=3 train_cnn.eval_every=150 data.synthetic_val_frames=1000
# 3. all seven real recordings + synthetic walks: cnn -> tracker (residual) -> gait
$PY -m ltgad_train train --resume --out "$RUNS/final" \
    --set data.real="$DATA" init_cnn="$RUNS/pretrain2/cnn.pt" cnn.out_activation=none tracker.residual=true select_cnn=real \
    train_cnn.budget_minutes=8 train_cnn.lr=5e-4 train_tracker.budget_minutes=3 train_gait.budget_minutes=1.5 \
    data.synthetic_val_frames=1000
$PY -m ltgad_train evaluate --torch "$RUNS/final/model.pt" --data "$DATA" --per-recording \
    --output "$RUNS/final/eval_real.json" > /dev/null
$PY -m ltgad_train evaluate --torch "$RUNS/final/model.pt" --synthetic 4000 \
    --output "$RUNS/final/eval_synthetic.json" > /dev/null
$PY -m ltgad_train export --checkpoint "$RUNS/final/model.pt" --out "$MODELS" --parity-data "$DATA" \
    --metrics real_training_data="$RUNS/final/eval_real.json" synthetic_held_out="$RUNS/final/eval_synthetic.json"
$PY -m ltgad_train evaluate --data "$DATA" --models "$MODELS" --json --plots "$RUNS/final/plots"
