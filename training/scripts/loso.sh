#!/usr/bin/env bash
# Leave-one-subject-out (the headline protocol): four folds (subjects 1, 11, 17, 18), each trained on the
# other subjects' recordings + synthetic walks with the shipped recipe and budget (recipe.sh) and tested on
# both recordings of its subject. Every fold starts from the synthetic-only pretraining. Writes
# runs/loso/loo.json and runs/loso/loo.md; rerunning resumes.
#
#   training/scripts/loso.sh [DATA_DIR] [--set overrides...]     (DATA_DIR default ../shared/data/ltgad-real)
source "$(dirname "$0")/recipe.sh"
DATA=${1:-$DEFAULT_DATA}
shift || true
pretrain
$PY -m ltgad_train loo --by subject --resume --out "$RUNS/loso" \
    --set "${RECIPE[@]}" "${STAGED[@]}" data.real="$DATA" init_cnn="$RUNS/pretrain/cnn.pt" "$@"
