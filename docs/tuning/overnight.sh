#!/usr/bin/env bash
# The overnight experiment of docs/TUNING.md ("The overnight experiment"): COBYLA, CMA-ES
# and CMA-ES with racing on one budget, tuning the 27 weights of ours_defence,
# ours_midfield and ours_attack against mrb and simple; then each run's best and the
# default weights validated on the same held-out matches against mrb, simple and chaser
# (both sides), and the best weights written to DIR/best-RUN.json.
#
#   docs/tuning/overnight.sh TEAMTUNE DIR        # about 1.6 hours on two cores
#   python3 docs/tuning/overnight.py DIR/overnight.db
#
# Every step is resumable: run the same command again after an interruption and the
# tuning runs resume by replay, the validations already stored are skipped.
set -euo pipefail
T=$1
DIR=$2
DB=$DIR/overnight.db
mkdir -p "$DIR"

# the one budget and the settings every run shares
COMMON=(--db "$DB" --half-seconds 120 --matches 16 --opponents mrb,simple
        --situations ours_defence,ours_midfield,ours_attack
        --objective goals=1,xg=1,territory=1
        --max-matches 4000 --validation-matches 0 --quiet)
# held-out matches per opponent, each of 120 seeds on both sides
held_out() { echo 240; }

"$T" tune --run cobyla --algorithm LN_COBYLA "${COMMON[@]}"
"$T" tune --run cmaes --algorithm CMAES "${COMMON[@]}"
"$T" tune --run cmaes-race --algorithm CMAES --race 0.05 "${COMMON[@]}"

validated() {  # RUN LABEL
  sqlite3 "$DB" "SELECT 1 FROM validations v JOIN runs r USING (run_id)
                 WHERE r.name = '$1' AND v.label = '$2'" | grep -q 1
}

for run in cobyla cmaes cmaes-race; do
  "$T" best --db "$DB" --run "$run" -o "$DIR/best-$run.json"
done
for opponent in mrb simple chaser; do
  # a run only to hold the held-out matches' settings: one trial of two matches
  "$T" tune --db "$DB" --run "vs-$opponent" --max-evals 1 --matches 2 --half-seconds 120 \
    --opponents "$opponent" --validation-matches 0 --quiet
  for label in default cobyla cmaes cmaes-race; do
    validated "vs-$opponent" "$label" && continue
    weights=$DIR/best-$label.json
    [ "$label" = default ] && weights=mrb
    "$T" validate --db "$DB" --run "vs-$opponent" --weights "$weights" --matches "$(held_out "$opponent")" \
      --label "$label"
  done
done
