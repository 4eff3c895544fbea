#!/usr/bin/env bash
# Gait-only LOSO screen from annotated centres: every fold trains only the gait stage (recipe.sh's budget),
# on the other subjects' annotated centres and simulated walks (no tracked windows, so no CNN or tracker is
# needed and a fold takes minutes), then is tested on the held-out subject. Read its "from annotations"
# columns and the double-support table (its tracking and end-to-end columns come from an untrained tracker
# and mean nothing). Writes OUT/loo.json and OUT/loo.md; rerunning resumes.
#
#   training/scripts/loso_gait_screen.sh OUT [overrides...]     e.g. runs/screen-ds gait_ds_loss=10
#
# DATA (default ../shared/data/ltgad-real) comes from the environment.
source "$(dirname "$0")/recipe.sh"
OUT=${1:?usage: loso_gait_screen.sh OUT [overrides...]}
shift
DATA=${DATA:-$DEFAULT_DATA}
$PY -m ltgad_train loo --by subject --resume --out "$OUT" \
    --set "${RECIPE[@]}" "${STAGED[@]}" data.real="$DATA" stages=gait gait_mix=annotated=0.45,synthetic=0.2 "$@"
