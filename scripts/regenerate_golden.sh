#!/usr/bin/env bash
# Regenerates tests/golden/paper_metrics.csv and tests/golden/check_baseline/ on purpose (after a deliberate model or controller
# change): the paper scenarios, every controller of the registry that flies a reference
# (`y6sim controllers --names`), seeds 1-2, selected metrics per segment, each
# with its tolerance band (0.1 % of the value plus 0.0005 in the metric's unit): wide enough for
# last-bit differences between compilers and libm versions, narrow enough to catch a model change.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${BUILD_DIR:-build}/y6sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Read from the registry, so regenerating after a controller was added also adds its rows (the
# golden test, tests/test_determinism.cpp, flies every (scenario, controller, seed) of the file).
controllers=$("$bin" controllers --names | paste -sd, -)
# Every truth metric of the metric registry (`y6sim metrics --names`; the est_ ones are left out).
metrics=$("$bin" metrics --names | paste -sd, -)
[ -n "$metrics" ] || { echo "error: '$bin metrics --names' printed nothing" >&2; exit 1; }
[ -n "$controllers" ] || { echo "error: '$bin controllers --names' printed nothing" >&2; exit 1; }
"$bin" compare scenarios/zigzag_line.yaml scenarios/zigzag.yaml scenarios/circle.yaml \
  --controllers "$controllers" --seeds 1-2 --out "$tmp/paper" > /dev/null
"$bin" compare scenarios/circle_5m.yaml --controllers "$controllers" --seeds 1-2 \
  --out "$tmp/c5" > /dev/null
{
  echo "scenario,controller,seed,segment,metric,value,band"
  for f in "$tmp/paper/compare.csv" "$tmp/c5/compare.csv"; do
    awk -F, -v metrics="$metrics" 'BEGIN { n = split(metrics, a, ","); for (i = 1; i <= n; ++i) keep[a[i]] = 1 }
      NR > 1 && ($6 in keep) && $7 != "nan" {
      v = $7 + 0; a = v < 0 ? -v : v;
      printf "%s,%s,%s,%s,%s,%s,%.6g\n", $1, $2, $3, $5, $6, $7, 0.001 * a + 0.0005 }' "$f"
  done
} > tests/golden/paper_metrics.csv.tmp
mv tests/golden/paper_metrics.csv.tmp tests/golden/paper_metrics.csv
echo "wrote tests/golden/paper_metrics.csv ($(($(wc -l < tests/golden/paper_metrics.csv) - 1)) rows)"
# The baseline of the golden regression gate (tests/test_check.cpp, Golden.CheckGate...): the
# shortest paper scenario, 12 seeds, its per-run JSONs and CSV.
"$bin" compare scenarios/zigzag_line.yaml --controllers "$controllers" --seeds 1-12 --out "$tmp/check" > /dev/null
rm -rf tests/golden/check_baseline
"$bin" check --baseline tests/golden/check_baseline --current "$tmp/check" --update > /dev/null
echo "wrote tests/golden/check_baseline ($(find tests/golden/check_baseline/runs -name '*.json' | wc -l) runs)"
