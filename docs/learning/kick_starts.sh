#!/usr/bin/env bash
# The kick task's starts (docs/LEARNING.md, "The kick task"): 30 full matches of the
# default mrb team — 10 each against mrb, simple and chaser (seeds 101-110; against
# chaser mrb plays on the right) — recorded, and every start of a kick measured in them.
#
#   docs/learning/kick_starts.sh TEAMTUNE DIR      # about a minute on two cores
#
# writes DIR/*.json (the records) and learning/data/kick_starts.json.
set -euo pipefail
T=$1
DIR=$2
mkdir -p "$DIR"
for seed in $(seq 101 110); do
  "$T" match --seed "$seed" --left mrb --right mrb --record "$DIR/mrb-mrb-$seed.json" > /dev/null &
  "$T" match --seed "$seed" --left mrb --right simple --record "$DIR/mrb-simple-$seed.json" > /dev/null
  "$T" match --seed "$seed" --left chaser --right mrb --record "$DIR/chaser-mrb-$seed.json" > /dev/null
  wait
done
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
python3 docs/learning/kick_starts.py --write learning/data/kick_starts.json "$DIR"/*.json
