#!/usr/bin/env bash
# Approximate path synthesis through 12 noisy points (tasks/fourbar-twelve-points.yaml: coupler
# points of a made-up crank-rocker with noise σ = 1e-3): runs `synth fourbar` (Alt's nine-point
# problem on the default exact subset, then a least-squares fit through all 12 points from every
# real solution), then checks that a row of linkages.csv is the made-up four-bar with every
# joint within 1e-2 (either labelling of the dyads) and point errors of the noise level
# (fit_max_error < 5e-3). Prints wall and CPU time, the matching row's rank and errors.
#
#   bench/approximate_synthesis.sh [seed] [threads]     (from the repository root, after building)
set -euo pipefail
seed=${1:-1}
threads=${2:-2}
binary=${SYNTH:-build/synth}
out=$(mktemp -d)/fourbar-twelve
/usr/bin/time -f "wall %e s, cpu %U s user + %S s system" \
  "$binary" fourbar tasks/fourbar-twelve-points.yaml --seed "$seed" --threads "$threads" \
  --no-certify --out "$out"
# The made-up four-bar of the task file: A, B, C, D.
awk -F, -v truth="0 0 3.28 0 2.25 0.53 2.32 3.02" '
  function abs(v) { return v < 0 ? -v : v }
  NR == 1 { for (k = 1; k <= NF; ++k) col[$k] = k; split(truth, t, " "); next }
  {
    split("A_x A_y B_x B_y C_x C_y D_x D_y", same, " ")
    split("B_x B_y A_x A_y D_x D_y C_x C_y", swapped, " ")
    worst_same = 0; worst_swapped = 0
    for (k = 1; k <= 8; k += 2) {
      d = sqrt(($(col[same[k]]) - t[k])^2 + ($(col[same[k + 1]]) - t[k + 1])^2)
      if (d > worst_same) worst_same = d
      d = sqrt(($(col[swapped[k]]) - t[k])^2 + ($(col[swapped[k + 1]]) - t[k + 1])^2)
      if (d > worst_swapped) worst_swapped = d
    }
    worst = worst_same < worst_swapped ? worst_same : worst_swapped
    if (NR == 2 || worst < best) {
      best = worst; row = $1
      rms = $(col["fit_rms_error"]); max = $(col["fit_max_error"])
    }
    if (NR == 2) best_rms = $(col["fit_rms_error"])
  }
  END {
    printf "rows: %d; best-ranked fit_rms_error %.2e\n", NR - 1, best_rms
    printf "closest row: candidate %s, max joint error %.2e, fit_rms_error %.2e, fit_max_error %.2e\n",
           row, best, rms, max
    exit !(best < 1e-2 && max < 5e-3)
  }' "$out/linkages.csv"
echo "output in $out"
