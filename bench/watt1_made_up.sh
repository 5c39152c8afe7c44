#!/usr/bin/env bash
# Watt I, six poses with both ground pivots given, at the real task of a made-up six-bar
# (tasks/watt1-six-poses.yaml): runs `synth watt1`, then checks the count (5754; Plecnik,
# McCarthy & Wampler 2014) and that the made-up six-bar is a row of linkages.csv with joints
# within 1e-8 relative. Prints wall and CPU time of the solve (--no-certify: the certified run
# is measured in docs/certificates.md).
#
#   bench/watt1_made_up.sh [seed] [threads]     (from the repository root, after building)
set -euo pipefail
seed=${1:-1}
threads=${2:-2}
out=$(mktemp -d)/watt1-six
/usr/bin/time -f "wall %e s, cpu %U s user + %S s system" \
  build/synth watt1 tasks/watt1-six-poses.yaml --seed "$seed" --threads "$threads" --no-certify \
    --out "$out"
solutions=$(grep -o '"solutions": [0-9]*' "$out/summary.json" | grep -o '[0-9]*$')
echo "solutions: $solutions (expected 5754)"
# The made-up six-bar (see the task file): A B C D E F G at pose 1.
awk -F, -v truth="0 0 40 2 6 8 34 24 -5 11 22 33 4 36" '
  NR == 1 { for (k = 1; k <= NF; ++k) col[$k] = k; n = split(truth, t, " "); next }
  {
    worst = 0
    split("A_x A_y B_x B_y C_x C_y D_x D_y E_x E_y F_x F_y G_x G_y", names, " ")
    for (k = 1; k <= n; ++k) {
      d = $(col[names[k]]) - t[k]; if (d < 0) d = -d
      s = t[k] < 0 ? -t[k] : t[k]; if (s < 1) s = 1
      if (d / s > worst) worst = d / s
    }
    if (worst < best || NR == 2) { best = worst; row = $1 }
  }
  END { printf "closest linkages.csv row: candidate %s, max relative joint error %.2e\n", row, best
        exit !(best < 1e-8) }' "$out/linkages.csv"
echo "output in $out"
[ "$solutions" = 5754 ]
