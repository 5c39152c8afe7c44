#!/usr/bin/env bash
# Peer benchmark on Alt's nine-point problem: Macaulay2's MonodromySolver (Debian package
# macaulay2) and synth, one after the other on this machine. Prints each run's solutions, wall
# and CPU time, and the CPU ratios synth/Macaulay2.
#
#   bench/peer/alt.sh [seed] [threads]       (from the repository root, after building)
#
# Macaulay2 solves the system of docs/formulations.md#four-bar-equations at a random complex
# instance, from the explicit start pair, on one core, twice: with TargetSolutionCount => 8652
# (it may stop as soon as the set is complete: the fair setting) and with its defaults
# (complete graph of its default size, stop after 10 rounds with nothing new). synth runs its
# default command on the shipped task, `synth fourbar tasks/alt-nine-points.yaml` (monodromy
# modulo the six-element relabelling-and-cognate group, the trace test, Krawczyk certificates,
# refinement, outputs), and the same with --no-certify, on `threads` threads (default 2).
set -euo pipefail
seed=${1:-1}
threads=${2:-2}
here=$(cd "$(dirname "$0")" && pwd)
synth=${SYNTH:-build/synth}
if ! command -v M2 > /dev/null; then
  echo "bench/peer/alt.sh: Macaulay2 is not installed (apt install macaulay2)" >&2
  exit 2
fi
if [ ! -x "$synth" ]; then
  echo "bench/peer/alt.sh: $synth not found (cmake --build build)" >&2
  exit 2
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT

# timed NAME COMMAND...: runs it, prints its last output line, leaves "wall cpu" in $timing.
timed() {
  local name=$1
  shift
  /usr/bin/time -f "%e %U %S" -o "$log.time" "$@" > "$log" 2>&1 || {
    cat "$log" >&2
    echo "bench/peer/alt.sh: $name failed" >&2
    exit 1
  }
  timing=$(awk '{printf "%.1f %.1f", $1, $2 + $3}' "$log.time")
  echo "$name: $(grep -v '^ *$' "$log" | tail -1)"
  echo "$name: wall $(echo "$timing" | cut -d' ' -f1) s, cpu $(echo "$timing" | cut -d' ' -f2) s"
}

echo "Alt's nine points, seed $seed, $(nproc) cores"
SYNTH_PEER_SEED=$seed SYNTH_PEER_TARGET=8652 timed "macaulay2 (TargetSolutionCount 8652)" \
  M2 --script "$here/alt_nine_points.m2"
m2_target=$timing
SYNTH_PEER_SEED=$seed timed "macaulay2 (defaults)" M2 --script "$here/alt_nine_points.m2"
m2_default=$timing
out=$(mktemp -d)
timed "synth fourbar ($threads threads)" "$synth" fourbar tasks/alt-nine-points.yaml \
  --seed "$seed" --threads "$threads" --no-cache --quiet --out "$out/certified"
synth_certified=$timing
timed "synth fourbar --no-certify ($threads threads)" "$synth" fourbar tasks/alt-nine-points.yaml \
  --seed "$seed" --threads "$threads" --no-cache --no-certify --quiet --out "$out/uncertified"
synth_uncertified=$timing
for run in certified uncertified; do
  solutions=$(grep -o '"solutions": [0-9]*' "$out/$run/summary.json" | grep -o '[0-9]*$')
  [ "$solutions" = 8652 ] || { echo "bench/peer/alt.sh: synth ($run) found $solutions"; exit 1; }
done
rm -rf "$out"
awk -v mt="$m2_target" -v md="$m2_default" -v sc="$synth_certified" -v su="$synth_uncertified" 'BEGIN {
  split(mt, MT, " "); split(md, MD, " "); split(sc, SC, " "); split(su, SU, " ");
  printf "cpu synth/macaulay2 (TargetSolutionCount 8652): %.4f certified (1/%.0f), %.4f --no-certify (1/%.0f)\n",
         SC[2] / MT[2], MT[2] / SC[2], SU[2] / MT[2], MT[2] / SU[2];
  printf "cpu synth/macaulay2 (defaults): %.4f certified (1/%.0f), %.4f --no-certify (1/%.0f)\n",
         SC[2] / MD[2], MD[2] / SC[2], SU[2] / MD[2], MD[2] / SU[2];
}'
