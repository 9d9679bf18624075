#!/usr/bin/env bash
# The cost of a change to the match loop, as the ratio of two builds' wall time on the
# same full matches: BEFORE and AFTER binaries play mrb vs mrb on seeds 1..PAIRS, one
# after the other per seed (so a slow spell of a shared machine hits both), and the
# script prints the median of AFTER / BEFORE with its quartiles, and whether every
# match's state hash agreed (a change that only observes must not alter a match).
#
#   bench/match_cost.sh BEFORE/teamtune AFTER/teamtune [PAIRS=20]
set -euo pipefail
before=$1
after=$2
pairs=${3:-20}
for seed in $(seq 1 "$pairs"); do
  for binary in "$before" "$after"; do
    "$binary" match --left mrb --right mrb --seed "$seed" --json |
      python3 -c "import json, sys; d = json.load(sys.stdin); print(d['wall_seconds'], d['hash'])"
  done
  echo "pair $seed of $pairs" >&2
done | python3 -c '
import statistics, sys
lines = [line.split() for line in sys.stdin]
before, after = lines[0::2], lines[1::2]
ratios = [float(a[0]) / float(b[0]) for a, b in zip(before, after)]
q = statistics.quantiles(ratios, n=4)
print(f"{len(ratios)} pairs: median match {statistics.median(float(b[0]) for b in before):.3f} s before, "
      f"{statistics.median(float(a[0]) for a in after):.3f} s after; median after/before {statistics.median(ratios):.3f} "
      f"(quartiles {q[0]:.3f} … {q[2]:.3f}); state hashes {\"all equal\" if all(a[1] == b[1] for a, b in zip(before, after)) else \"DIFFER\"}")
'
