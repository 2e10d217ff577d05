#!/usr/bin/env bash
# The main job: the paper's comparisons, written to results/. Grows with the project: today it
# checks the vehicle and records the core benchmark; the closed-loop comparisons (Tables I-III)
# are added as their commands land (see README, "Status").
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD_DIR:-build}
mkdir -p results
"$bin/y6sim" vehicle-info scenarios/vehicles/y6_default.yaml | tee results/vehicle.txt
if [ -x "$bin/y6sim_bench" ]; then
  "$bin/y6sim_bench" --benchmark_out=results/bench.json.tmp --benchmark_out_format=json \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
  mv results/bench.json.tmp results/bench.json
fi
