#!/usr/bin/env bash
# The MCAP reader test (docs/replay.md, "Tests"): flies scenarios/circle.yaml with se3 and
# --mcap (twice: the files must be byte-identical), installs the exact versions of
# tests/mcap_reader/package.json into WORK (never the source tree; no lockfile) and reads the
# file with read_mcap.js. Exits 77 (ctest SKIP_RETURN_CODE) only when npm's registry cannot be
# reached; a missing node or npm is a failure (scripts/install_deps.sh installs them).
#
# Usage: run_test.sh Y6SIM SOURCE_DIR WORK_DIR
set -euo pipefail
y6sim=$1
src=$2
work=$3
here="$src/tests/mcap_reader"
command -v node > /dev/null || { echo "FAIL: node not found (scripts/install_deps.sh installs nodejs)"; exit 1; }
command -v npm > /dev/null || { echo "FAIL: npm not found (scripts/install_deps.sh installs npm)"; exit 1; }
major=$(node -p 'process.versions.node.split(".")[0]')
[ "$major" -ge 18 ] || { echo "FAIL: node $(node --version) is older than 18, which @mcap/core 2 needs"; exit 1; }

rm -rf "$work/out" "$work/out2" "$work"/*.mcap
mkdir -p "$work/reader"
"$y6sim" run "$src/scenarios/circle.yaml" --controller se3 --seed 1 --out "$work/out" --mcap "$work/circle.mcap"
"$y6sim" run "$src/scenarios/circle.yaml" --controller se3 --seed 1 --out "$work/out2" --mcap "$work/circle_again.mcap"
cmp "$work/circle.mcap" "$work/circle_again.mcap" || { echo "FAIL: the same run gave different MCAP files"; exit 1; }
csv=$(ls "$work"/out/*/se3_seed1.csv)

cp "$here/package.json" "$here/read_mcap.js" "$work/reader/"
if ! timeout 60 npm ping > /dev/null 2>&1; then
  echo "SKIP: npm's registry cannot be reached"
  exit 77
fi
(cd "$work/reader" && timeout 300 npm install --no-package-lock --no-audit --no-fund --loglevel=error)
node "$work/reader/read_mcap.js" "$work/circle.mcap" "$csv"
