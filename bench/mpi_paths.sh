#!/usr/bin/env bash
# Paths per second of one monodromy run on 1 thread, on 2 threads and on 2 MPI ranks of one
# thread each: synth fourbar on a task (default tasks/alt-nine-points.yaml) with the same seed,
# so that all three do the same work; checks that the three solution sets are identical.
# paths/s = paths_tracked / wall_seconds of summary.json (the monodromy part of the run).
#
#   bench/mpi_paths.sh [seed] [task]       (from the repository root, after building with MPI)
set -euo pipefail
seed=${1:-1}
task=${2:-tasks/alt-nine-points.yaml}
synth=${SYNTH:-build/synth}
# shellcheck source=bench/mpi_launcher.sh
source "$(dirname "$0")/mpi_launcher.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common="fourbar $task --seed $seed --no-certify --no-cache --quiet"

field() { grep -o "\"$2\": [-0-9.e+]*" "$1" | head -1 | sed 's/.*: //'; }
report() {  # report NAME DIR
  local paths wall
  paths=$(field "$2/summary.json" paths_tracked)
  wall=$(field "$2/summary.json" wall_seconds)
  awk -v n="$1" -v p="$paths" -v w="$wall" -v s="$(field "$2/summary.json" solutions)" \
    'BEGIN { printf "%-22s %6d solutions, %7d paths, %7.1f s, %6.1f paths/s\n", n, s, p, w, p / w }'
}

"$synth" $common --threads 1 --out "$work/t1" > "$work/t1.log" 2>&1
report "1 thread" "$work/t1"
"$synth" $common --threads 2 --out "$work/t2" > "$work/t2.log" 2>&1
report "2 threads" "$work/t2"
"$mpirun" -np 2 $mpi_flags "$synth" $common --threads 1 --mpi --out "$work/mpi" \
  > "$work/mpi.log" 2>&1
report "2 MPI ranks x 1 thread" "$work/mpi"
for run in t2 mpi; do
  cmp -s "$work/t1/solutions.csv" "$work/$run/solutions.csv" ||
    { echo "bench/mpi_paths.sh: $run found other solutions than 1 thread" >&2; exit 1; }
done
echo "solutions.csv identical in the three runs"
