#!/usr/bin/env bash
# Real-run calibration of the solution-count intervals (docs/estimator-calibration.md).
#
#   bench/estimator_calibration_runs.sh [SEEDS [DIR [PARALLEL [WATT_SEEDS]]]]
#
# Runs monodromy SEEDS times (default 50, seeds 1..SEEDS) on each problem below, whose class
# count is known (the Watt I six-bar, at about 150 CPU seconds a run, WATT_SEEDS times,
# default 10; 0 leaves it out), with --no-cache --no-certify and one thread per run, PARALLEL runs at a time
# (default 2). Each run's loops.csv is kept as DIR/<problem>/<seed>.csv (default DIR:
# /tmp/estimator-calibration-runs); a seed whose file is already there is not run again, so the
# loop logs are recorded once and the table can be recomputed from them. Then
# build/bench/estimator_calibration_runs prints the coverage table of every estimator by the
# loop's recaptures R, leaving out loops that started with every class known.
#
# Problems (classes): five-point four-bar, pivots given (36); seven-point four-bar, A given
# (243); cyclic-6 with generic coefficients (156); three dense quartics in three unknowns with
# generic coefficients (the Bezout number 4^3 = 64); Watt I six-bar, six poses, both pivots
# given (5754), stopped once all are known (the loops after that are left out anyway).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-50}
dir=${2:-/tmp/estimator-calibration-runs}
parallel=${3:-2}
watt_seeds=${4:-10}
synth=${SYNTH:-build/synth}  # SYNTH=path runs another binary (one that a rebuild will not replace mid-run)
table=build/bench/estimator_calibration_runs
for binary in "$synth" "$table"; do
  [[ -x $binary ]] || { echo "missing $binary: build the synth and estimator_calibration_runs targets" >&2; exit 2; }
done

# name|classes|command
problems=(
  "fourbar-five-points|36|fourbar tasks/fourbar-five-points.yaml --no-cache --no-certify"
  "fourbar-seven-points|243|fourbar tasks/fourbar-seven-points.yaml --no-cache --no-certify"
  "cyclic6|156|solve tasks/cyclic6.yaml"
  "dense-3-quartics|64|solve tasks/dense-3-quartics.yaml"
)
if ((watt_seeds > 0)); then
  problems+=("watt1-six-poses|5754|watt1 tasks/watt1-six-poses.yaml --no-cache --no-certify --target-count 5754")
fi

# One run: problem name, command, seed. Keeps only loops.csv.
run_one() {
  local name=$1 command=$2 seed=$3
  local out="$dir/$name/$seed.csv"
  [[ -s $out ]] && return 0
  local work
  work=$(mktemp -d)
  local start=$SECONDS
  # shellcheck disable=SC2086  # the command is a word list on purpose
  if nice "$synth" $command --out "$work/run" --force --seed "$seed" --threads 1 --quiet \
      >"$work/log" 2>&1 || [[ $? -eq 3 ]]; then
    cp "$work/run/loops.csv" "$out"
    echo "$name seed $seed: $((SECONDS - start)) s" >&2
  else
    echo "$name seed $seed failed:" >&2
    tail -5 "$work/log" >&2
  fi
  rm -rf "$work"
}
export -f run_one
export dir synth

for problem in "${problems[@]}"; do
  IFS='|' read -r name classes command <<<"$problem"
  mkdir -p "$dir/$name"
  runs=$seeds
  [[ $name == watt1-* ]] && runs=$watt_seeds
  for ((seed = 1; seed <= runs; ++seed)); do
    printf '%s\0%s\0%s\0' "$name" "$command" "$seed"
  done
done | xargs -0 -n 3 -P "$parallel" bash -c 'run_one "$@"' _

specs=()
for problem in "${problems[@]}"; do
  IFS='|' read -r name classes command <<<"$problem"
  specs+=("$name" "$classes" "$dir/$name")
done
"$table" "${specs[@]}"
