#!/usr/bin/env bash
# Peer benchmark on Alt's nine-point problem: Macaulay2's MonodromySolver (Debian package
# macaulay2) and synth on the same system (docs/formulations.md#four-bar-equations) at a random complex instance,
# one after the other on this machine. Prints each run's solutions, paths, wall and CPU time,
# and the ratios synth/Macaulay2.
#
#   bench/peer/alt.sh [seed] [threads]       (from the repository root, after building)
#
# Macaulay2 runs with its defaults (monodromySolve: complete graph of its default size, stop
# after 10 rounds with nothing new) on all 8652 solutions, on one core. synth runs
# build/bench/mechanism_monodromy alt, which tracks one representative per orbit of the
# six-element relabelling-and-cognate group (1442 classes), with its default stopping rule
# (5 loops with nothing new), on `threads` threads and, for the CPU comparison, on one.
set -euo pipefail
seed=${1:-1}
threads=${2:-2}
here=$(cd "$(dirname "$0")" && pwd)
synth_bench=${SYNTH_BENCH:-build/bench/mechanism_monodromy}
if ! command -v M2 > /dev/null; then
  echo "bench/peer/alt.sh: Macaulay2 is not installed (apt install macaulay2)" >&2
  exit 2
fi
if [ ! -x "$synth_bench" ]; then
  echo "bench/peer/alt.sh: $synth_bench not found (cmake --build build --target mechanism_monodromy)" >&2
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
SYNTH_PEER_SEED=$seed timed macaulay2 M2 --script "$here/alt_nine_points.m2"
m2_timing=$timing
timed "synth ($threads threads)" "$synth_bench" alt "$seed" "$threads"
synth_timing=$timing
timed "synth (1 thread)" "$synth_bench" alt "$seed" 1
synth1_timing=$timing
awk -v m="$m2_timing" -v s="$synth_timing" -v s1="$synth1_timing" -v t="$threads" 'BEGIN {
  split(m, M, " "); split(s, S, " "); split(s1, S1, " ");
  printf "synth/macaulay2: wall %.4f (%d threads), wall %.4f (1 thread), cpu %.4f (1 thread)\n",
         S[1] / M[1], t, S1[1] / M[1], S1[2] / M[2];
}'
