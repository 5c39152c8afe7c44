#!/usr/bin/env bash
# The Schnabel estimate (window 3) of Alt's problem at half, for each seed: at the first loop
# that ran with half of the 1442 classes known (its marked set, `started` >= 721) and at the
# first that ended with half known (`known_after` >= 721), with the Cramér–Rao bound of the
# loops up to there (`synth estimate --population`). docs/performance.md explains the two.
#
#   bench/alt_half.sh [seed ...]       (from the repository root, after building; default 1 2 3)
set -euo pipefail
synth=${SYNTH:-build/synth}
task=tasks/alt-nine-points.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ $# -gt 0 ] || set -- 1 2 3
for seed in "$@"; do
  out="$work/seed$seed"
  "$synth" fourbar "$task" --seed "$seed" --threads 2 --no-certify --no-cache --quiet \
    --out "$out" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
  "$synth" estimate "$out/loops.csv" --population 1442 > "$out/estimates.csv"
  # Row k of estimates.csv is loop k of loops.csv; column 7 of loops.csv is known_after.
  paste -d, "$out/estimates.csv" <(cut -d, -f7 "$out/loops.csv") | awk -F, -v seed="$seed" '
    NR == 1 { next }
    function show(which) {
      printf "seed %s, first loop that %s half known: loop %s, started %s ended %s recaptured %s, Schnabel %.1f [%.1f, %.1f] %+.2f%%, cramer_rao_sd %.1f (%.2f%%)\n",
        seed, which, $1, $2, $3, $4, $11, $12, $13, 100 * ($11 - 1442) / 1442, $14, 100 * $14 / 1442
    }
    !ran && 2 * $2 >= 1442 { show("ran with"); ran = 1 }
    !ended && 2 * $15 >= 1442 { show("ended with"); ended = 1 }'
done
