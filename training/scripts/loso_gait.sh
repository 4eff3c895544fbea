#!/usr/bin/env bash
# Gait-only LOSO ablation: every fold of a finished LOSO run (runs/loso) keeps its CNN and tracker, and
# only the gait stage is trained again with the given overrides, then tested on the held-out subject
# exactly as loso.sh does. Writes OUT/loo.json and OUT/loo.md; rerunning resumes.
#
#   training/scripts/loso_gait.sh OUT [overrides...]      e.g. runs/gait-tempo gait_tempo=0.25
#   (the recipe's own settings apply first: gait_geometry=0 gives the recipe without step-geometry scaling)
#
# DATA (default ../shared/data/ltgad-real) and LOSO (default runs/loso) come from the environment.
source "$(dirname "$0")/recipe.sh"
OUT=${1:?usage: loso_gait.sh OUT [overrides...]}
shift
DATA=${DATA:-$DEFAULT_DATA}
LOSO=${LOSO:-runs/loso}
for fold in "$LOSO"/s*/; do
  name=$(basename "$fold")
  [ -f "$fold/tracker.pt" ] || { echo "$fold has no finished tracker: run loso.sh first" >&2; exit 1; }
  mkdir -p "$OUT/$name"
  for part in cnn tracker; do
    [ -f "$OUT/$name/$part.pt" ] || cp "$fold/$part.pt" "$OUT/$name/$part.pt"
  done
done
$PY -m ltgad_train loo --by subject --resume --out "$OUT" \
    --set "${RECIPE[@]}" "${STAGED[@]}" data.real="$DATA" init_cnn="$RUNS/pretrain/cnn.pt" "$@"
