#!/usr/bin/env bash
# Warm start on Alt's nine-point problem (docs/warm-start.md):
#  1. cold: tasks/alt-nine-points.yaml, certified (the default of synth fourbar), with the
#     solution cache in a fresh temporary directory, which the certified set fills;
#  2. warm: tasks/alt-nine-points-second.yaml (nine points of another made-up crank-rocker)
#     with that cache: one parameter homotopy instead of monodromy, then the trace test;
#  3. reference: the second task cold, --no-cache --no-certify.
# Prints the wall times, warm/cold (target: below 0.15) and warm/reference, and checks that the
# warm run's real candidates (linkages.csv) are the reference's: every row matches exactly one
# row of the other file, joints within 1e-8 relative to 40 mm (the size of the tasks), up to the
# relabelling of a four-bar (dyads AC and BD swapped).
#
#   bench/warm_start_alt.sh [seed] [threads]     (from the repository root, after building)
#
# Environment: SYNTH (default build/synth); WARM_FLAGS, extra flags of steps 1 and 2 (for
# example --trace-direction ...; --no-certify only with REUSE_CACHE, since only certified sets
# are cached); REUSE_CACHE=DIR skips step 1 and uses the cache in DIR (filled by an earlier
# certified run; the cold time is then not measured).
set -euo pipefail
seed=${1:-1}
threads=${2:-2}
synth=${SYNTH:-build/synth}
warm_flags=${WARM_FLAGS:-}
work=$(mktemp -d)
common="--seed $seed --threads $threads --quiet"

now() { date +%s.%N; }
field() {  # field FILE KEY: the first number after "KEY": in a JSON file
  grep -o "\"$2\": [-0-9.e+]*" "$1" | head -1 | sed 's/.*: //'
}
flag() {  # flag FILE OBJECT KEY: true/false of OBJECT.KEY in summary.json
  tr -d '\n ' < "$1" | grep -o "\"$2\":{[^}]*}" | grep -o "\"$3\":[a-z]*" | sed 's/.*://'
}

cold_wall=""
if [ -z "${REUSE_CACHE:-}" ]; then
  cache="$work/cache"
  echo "cold: tasks/alt-nine-points.yaml (cache $cache)"
  t0=$(now)
  # shellcheck disable=SC2086
  "$synth" fourbar tasks/alt-nine-points.yaml $common $warm_flags --cache "$cache" \
    --out "$work/cold" || { echo "cold run failed"; exit 1; }
  cold_wall=$(echo "$(now) - $t0" | bc -l)
  echo "  monodromy $(field "$work/cold/summary.json" wall_seconds) s," \
       "cache written: $(flag "$work/cold/summary.json" cache_store written)"
else
  cache=$REUSE_CACHE
  echo "cold: skipped, cache $cache"
fi

echo "warm: tasks/alt-nine-points-second.yaml"
t0=$(now)
# shellcheck disable=SC2086
"$synth" fourbar tasks/alt-nine-points-second.yaml $common $warm_flags --cache "$cache" \
  --out "$work/warm" || { echo "warm run failed"; exit 1; }
warm_wall=$(echo "$(now) - $t0" | bc -l)
used=$(flag "$work/warm/summary.json" warm_start used)
echo "  warm start used: $used, solutions $(field "$work/warm/summary.json" solutions)," \
     "trace test passed: $(flag "$work/warm/summary.json" trace_test passed)"

echo "reference: tasks/alt-nine-points-second.yaml, --no-cache --no-certify"
t0=$(now)
# shellcheck disable=SC2086
"$synth" fourbar tasks/alt-nine-points-second.yaml $common --no-cache --no-certify \
  --out "$work/reference" || { echo "reference run failed"; exit 1; }
reference_wall=$(echo "$(now) - $t0" | bc -l)

printf 'warm wall %.2f s\n' "$warm_wall"
if [ -n "$cold_wall" ]; then
  printf 'cold wall %.2f s, warm/cold %.3f (target < 0.15)\n' "$cold_wall" \
    "$(echo "$warm_wall / $cold_wall" | bc -l)"
fi
printf 'reference wall %.2f s (monodromy only), warm/reference %.3f\n' "$reference_wall" \
  "$(echo "$warm_wall / $reference_wall" | bc -l)"

# Every row of each linkages.csv matches exactly one row of the other.
awk -F, '
  FNR == 1 { file++; for (k = 1; k <= NF; ++k) col[file, $k] = k; next }
  {
    n[file]++
    split("A_x A_y B_x B_y C_x C_y D_x D_y", names, " ")
    for (k = 1; k <= 8; ++k) v[file, n[file], k] = $(col[file, names[k]])
  }
  function dist(f, i, g, j, swap,   k, d, worst, m) {
    worst = 0
    for (k = 1; k <= 8; k += 2) {
      m = k
      if (swap) m = k == 1 ? 3 : k == 3 ? 1 : k == 5 ? 7 : 5
      d = (v[f, i, k] - v[g, j, m]) ^ 2 + (v[f, i, k + 1] - v[g, j, m + 1]) ^ 2
      if (d > worst) worst = d
    }
    return sqrt(worst) / 40
  }
  END {
    bad = 0
    for (f = 1; f <= 2; ++f) {
      g = 3 - f
      for (i = 1; i <= n[f]; ++i) {
        hits = 0
        for (j = 1; j <= n[g]; ++j) {
          if (dist(f, i, g, j, 0) < 1e-8 || dist(f, i, g, j, 1) < 1e-8) hits++
        }
        if (hits != 1) bad++
      }
    }
    printf "linkages.csv: %d warm rows, %d reference rows, %d without exactly one match\n",
           n[1], n[2], bad
    exit bad != 0 || n[1] != n[2]
  }' "$work/warm/linkages.csv" "$work/reference/linkages.csv"
echo "output in $work"
[ "$used" = true ]
