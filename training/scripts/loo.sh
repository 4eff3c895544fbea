#!/usr/bin/env bash
# Leave-one-recording-out (7 folds; the thesis's protocol, optimistic: a fold's subject is usually in its
# training data) with the shipped recipe and budget (recipe.sh). Writes runs/loo/loo.json and
# runs/loo/loo.md; rerunning resumes. `--folds p1_2.a,p11_2.a` runs some folds only.
#
#   training/scripts/loo.sh [DATA_DIR] [--folds ...] [--set overrides...]   (default ../shared/data/ltgad-real)
source "$(dirname "$0")/recipe.sh"
DATA=${1:-$DEFAULT_DATA}
shift || true
pretrain
$PY -m ltgad_train loo --by recording --resume --out "$RUNS/loo" "$@" \
    --set "${RECIPE[@]}" "${STAGED[@]}" data.real="$DATA" init_cnn="$RUNS/pretrain/cnn.pt"
