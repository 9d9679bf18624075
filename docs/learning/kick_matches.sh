#!/usr/bin/env bash
# The learned kick in matches (docs/LEARNING.md, "The learned kick in matches"): the
# default team with the learned kick (mrb-learned) against the same team with the
# hand-coded one (mrb) head to head, and each of them against simple and chaser, on the
# same held-out full matches (2 x 300 s, both sides of every seed).
#
#   docs/learning/kick_matches.sh TEAMTUNE DIR [MATCHES]   # MATCHES per validation, default 200
#   python3 docs/learning/kick_matches.py DIR/kick-matches.db
#
# About 1 000 full matches at the default 200: some 15 minutes on two cores. Resumable:
# the validations already stored are skipped.
set -euo pipefail
T=$1
DIR=$2
MATCHES=${3:-200}
DB=$DIR/kick-matches.db
mkdir -p "$DIR"

validated() {  # RUN LABEL
  sqlite3 "$DB" "SELECT 1 FROM validations v JOIN runs r USING (run_id)
                 WHERE r.name = '$1' AND v.label = '$2'" 2>/dev/null | grep -q 1
}

for opponent in mrb simple chaser; do
  # a run only to hold the held-out matches' settings (opponent, full-length match
  # config): one trial of two matches
  if ! sqlite3 "$DB" "SELECT 1 FROM runs WHERE name = 'vs-$opponent'" 2>/dev/null | grep -q 1; then
    "$T" tune --db "$DB" --run "vs-$opponent" --max-evals 1 --matches 2 --opponents "$opponent" \
      --validation-matches 0 --quiet
  fi
  labels="mrb mrb-learned"
  [ "$opponent" = mrb ] && labels="mrb-learned"  # head to head: mrb-learned against mrb
  for label in $labels; do
    validated "vs-$opponent" "$label" && continue
    "$T" validate --db "$DB" --run "vs-$opponent" --weights "$label" --matches "$MATCHES" --label "$label"
  done
done
