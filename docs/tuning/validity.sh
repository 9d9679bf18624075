#!/usr/bin/env bash
# The predictive-validity study of docs/TUNING.md ("Which objective"): 30 weight vectors
# around the default, each played 232 times (2 x 120 s) against mrb, simple and chaser on
# both sides; the first 16 or 32 matches are a trial's training matches, the next 200 its
# held-out ones. About 21 000 short matches: some hours on two cores.
#
#   docs/tuning/validity.sh TEAMTUNE STUDY_DIR
#   python3 docs/tuning/validity.py table STUDY_DIR/study.db
set -euo pipefail
T=$1
DIR=$2
mkdir -p "$DIR"
python3 "$(dirname "$0")/validity.py" vectors "$DIR/vectors" --count 30 --seed 1
for opponent in mrb simple chaser; do
  # a run only to hold the study's settings: one trial of two matches, no validation
  "$T" tune --db "$DIR/study.db" --run "vs-$opponent" --max-evals 1 --matches 2 --half-seconds 120 \
    --opponents "$opponent" --validation-matches 0 --quiet
  for vector in "$DIR"/vectors/w*.json; do
    label=$(basename "$vector" .json)
    if sqlite3 "$DIR/study.db" "SELECT 1 FROM validations v JOIN runs r USING (run_id)
                                 WHERE r.name = 'vs-$opponent' AND v.label = '$label'" | grep -q 1; then
      continue  # done in an earlier session
    fi
    "$T" validate --db "$DIR/study.db" --run "vs-$opponent" --weights "$vector" --matches 232 --label "$label"
  done
done
