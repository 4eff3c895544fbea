#!/usr/bin/env bash
# Leave-one-recording-out (7 folds; the thesis's protocol, optimistic: a fold's subject is usually in its
# training data) with the shipped recipe and budget (recipe.sh). Writes runs/loo/loo.json and
# runs/loo/loo.md; rerunning resumes. `--folds p1_2.a,p11_2.a` runs some folds only.
#
#   training/scripts/loo.sh [DATA_DIR] [--folds ...] [--set overrides...]   (default ../shared/data/ltgad-real)
set -euo pipefail
cd "$(dirname "$0")/../.."
source training/scripts/recipe.sh
DATA=${1:-../shared/data/ltgad-real}
shift || true
PY=${PY:-.venv/bin/python}
RUNS=${RUNS:-runs}
$PY -m ltgad_train train --resume --out "$RUNS/pretrain" --set "${RECIPE[@]}" "${PRETRAIN[@]}"
$PY -m ltgad_train loo --by recording --resume --out "$RUNS/loo" "$@" \
    --set "${RECIPE[@]}" "${STAGED[@]}" data.real="$DATA" init_cnn="$RUNS/pretrain/cnn.pt"
