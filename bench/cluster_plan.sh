#!/usr/bin/env bash
# The measurements behind the eight-pose cluster plan of docs/cluster-runs.md, on this machine:
#  1. tracking throughput of one thread on the eight-pose Watt I system (bench/tracker_bench:
#     one segment per path, random start pair to random target);
#  2. a real eight-pose run over MPI, 2 ranks of 1 thread, stopped by --time-limit: paths per
#     second per rank in its last whole loop, and each rank's peak resident size;
#  3. rank 0's work per 1000 results at 1.7 million known points (bench/solution_set_memory):
#     lookup of known endpoints, lookup and insertion of new classes, grouping, checkpoint;
#  4. identical results: the seven-point four-bar task threaded, on 2 ranks and on 4
#     oversubscribed ranks (solutions.csv, linkages.csv and loops.csv's counts compared);
# then the number of ranks rank 0 keeps fed, from those figures.
#
#   bench/cluster_plan.sh [seconds] [points]    (from the repository root, after building with MPI)
#
# seconds: time limit of the eight-pose run (default 150); points: size of the solution set
# of step 3 (default 1700000; about 6 GB of memory at the peak).
set -euo pipefail
seconds=${1:-150}
points=${2:-1700000}
build=${BUILD:-build}
synth="$build/synth"
# shellcheck source=bench/mpi_launcher.sh
source "$(dirname "$0")/mpi_launcher.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --build "$build" --target synth tracker_bench solution_set_memory > /dev/null

echo "1. tracker_bench, Watt I eight poses (block solver), 1 thread:"
"$build/bench/tracker_bench" --only watt1 --paths 100 > "$work/tracker.txt"
segment_rate=$(awk -F'|' '$2 ~ /eight poses \(block\)/ && $6 ~ /[0-9]/ { gsub(/ /, "", $6); print $6; exit }' \
  "$work/tracker.txt")
echo "   $segment_rate segments/s"

echo "2. synth watt1 tasks/watt1-eight-poses.yaml, mpirun -np 2, 1 thread each, --time-limit $seconds:"
"$mpirun" -np 2 $mpi_flags /usr/bin/time -f "peak_rss_kb %M" "$synth" watt1 \
  tasks/watt1-eight-poses.yaml --mpi --threads 1 --time-limit "$seconds" --no-certify --no-cache \
  --seed 1 --out "$work/w8" > "$work/w8.log" 2>&1
grep "^monodromy:" "$work/w8.log" | sed 's/^/   /'
# The last complete loop: paths started / seconds.
path_rate=$(awk -F, 'NR > 1 { started = $2; secs = $8 } END { printf "%.1f", started / secs / 2 }' \
  "$work/w8/loops.csv")
segments_per_path=$(grep -o '[0-9]* paths ([0-9]* segments)' "$work/w8.log" | head -1 |
  awk '{ gsub(/\(/, "", $3); printf "%.2f", $3 / $1 }')
rss=$(grep -o 'peak_rss_kb [0-9]*' "$work/w8.log" | awk '{ print $2 }' | sort -n | tr '\n' ' ')
echo "   last whole loop: $path_rate paths/s per rank (1 thread); $segments_per_path segments per path over the run"
echo "   peak resident per rank (KB, smallest first): $rss"

echo "3. bench/solution_set_memory $points:"
"$build/bench/solution_set_memory" "$points" "$work" > "$work/memory.txt"
sed 's/^/   /' "$work/memory.txt"
known_ms=$(grep -o 'lookup of known points [0-9.]* ms' "$work/memory.txt" | awk '{ print $5 }')
new_ms=$(grep -o 'insertion of new classes [0-9.]* ms' "$work/memory.txt" | awk '{ print $5 }')
group_ms=$(grep -o 'grouping by class [0-9.]* ms' "$work/memory.txt" | awk '{ print $4 }')
checkpoint_s=$(grep -o 'file in [0-9.]* s' "$work/memory.txt" | awk '{ print $3 }')

echo "4. identical results, tasks/fourbar-seven-points.yaml --seed 3:"
common="fourbar tasks/fourbar-seven-points.yaml --seed 3 --no-certify --no-cache --quiet"
"$synth" $common --threads 2 --out "$work/threads" > /dev/null 2>&1
for ranks in 2 4; do
  "$mpirun" -np "$ranks" $mpi_flags "$synth" $common --threads 1 --mpi \
    --out "$work/np$ranks" > /dev/null 2>&1
  for file in solutions.csv linkages.csv; do
    cmp -s "$work/threads/$file" "$work/np$ranks/$file" ||
      { echo "   $ranks ranks: $file differs from the threaded run"; exit 1; }
  done
  cut -d, -f1-7 "$work/threads/loops.csv" > "$work/a.csv"
  cut -d, -f1-7 "$work/np$ranks/loops.csv" > "$work/b.csv"
  cmp -s "$work/a.csv" "$work/b.csv" || { echo "   $ranks ranks: loops.csv counts differ"; exit 1; }
  echo "   $ranks ranks: solutions.csv, linkages.csv and the loop counts identical to 2 threads" \
       "($(grep -c . "$work/np$ranks/solutions.csv") lines)"
done

echo "Derived (a loop at $points points has one path per class: $((points / 2)) paths):"
# Rank 0 merges a pass's endpoints while it runs (in start order, as they finish), so it keeps
# up as long as it classifies results faster than R ranks of T paths/s deliver them:
# R* = 1/(T·c) for c per result. Beyond R*, the backlog is merged after the pass, serially.
# Checkpoints of a large state are written during passes (at most about 5% of rank 0's time),
# and the grouping of the end classes is the only serial step left at a loop's end.
# On Alt and Watt I six poses 17% of a run's endpoints are new classes (1442 of 8416 paths,
# 5754 of 33,499), which gives the run's average c.
awk -v k="$known_ms" -v n="$new_ms" -v g="$group_ms" -v c="$checkpoint_s" -v p="$points" \
    -v r="$path_rate" 'BEGIN {
  average = 0.83 * k + 0.17 * n
  printf "   rank 0 per 1000 results: %.2f ms when known (late loops), %.2f ms when new, %.2f ms on average;\n", k, n, average
  printf "   %.2f ms of grouping after each pass; a checkpoint takes %.1f s (written during a pass)\n", g, c
  for (t = 1; t <= 16; t *= 4) {
    printf "   ranks of %2d threads (%.0f paths/s each): rank 0 keeps up with %.0f ranks (known), %.0f (new), %.0f (average)\n",
           t, t * r, 1e6 / (t * r * k), 1e6 / (t * r * n), 1e6 / (t * r * average)
  }
}'
