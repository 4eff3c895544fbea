#!/usr/bin/env bash
# Train, export and evaluate the shipped models (models/ in the repository root) with recipe.sh.
#
#   training/scripts/train_shipped.sh [DATA_DIR]      (default ../shared/data/ltgad-real, from the repo root)
#
# Stages: synthetic-only CNN pretraining (runs/pretrain, shared with loso.sh and loo.sh), the staged run on
# all seven real recordings plus synthetic walks starting from it (runs/final), ONNX export with a parity
# check, evaluation on the real recordings and on a held-out synthetic set. Logs and checkpoints go to runs/
# (git-ignored); rerunning resumes finished or interrupted stages. MODELS=dir exports elsewhere.
source "$(dirname "$0")/recipe.sh"
DATA=${1:-$DEFAULT_DATA}
MODELS=${MODELS:-models}

pretrain
$PY -m ltgad_train train --resume --out "$RUNS/final" \
    --set "${RECIPE[@]}" "${STAGED[@]}" data.real="$DATA" init_cnn="$RUNS/pretrain/cnn.pt"
$PY -m ltgad_train evaluate --torch "$RUNS/final/model.pt" --data "$DATA" --per-recording \
    --output "$RUNS/final/eval_real.json" > /dev/null
$PY -m ltgad_train evaluate --torch "$RUNS/final/model.pt" --synthetic 4000 \
    --output "$RUNS/final/eval_synthetic.json" > /dev/null
$PY -m ltgad_train export --checkpoint "$RUNS/final/model.pt" --out "$MODELS" --parity-data "$DATA" \
    --metrics real_training_data="$RUNS/final/eval_real.json" synthetic_held_out="$RUNS/final/eval_synthetic.json"
$PY -m ltgad_train evaluate --data "$DATA" --models "$MODELS" --json --plots "$RUNS/final/plots"
