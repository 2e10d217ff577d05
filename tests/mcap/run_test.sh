#!/usr/bin/env bash
# The MCAP reader test (docs/replay.md, "Tests"): flies scenarios/circle.yaml with se3 and
# --mcap (twice: the files must be byte-identical) and with --mcap-zstd, a rotor-loss flight
# (its /events), exports the circle's file again from its run files (`y6sim export mcap`), runs
# a compare with --mcap under --jobs 1 and 2 (identical, and its se3 file the same as run's),
# installs the exact versions of tests/mcap/package.json into WORK (never the source tree; no
# lockfile) and reads every file with read_mcap.js. Exits 77 (ctest SKIP_RETURN_CODE) only when npm's registry cannot be
# reached; a missing node or npm is a failure (scripts/install_deps.sh installs them).
#
# Usage: run_test.sh Y6SIM SOURCE_DIR WORK_DIR
set -euo pipefail
y6sim=$1
src=$2
work=$3
here="$src/tests/mcap"
command -v node > /dev/null || { echo "FAIL: node not found (scripts/install_deps.sh installs nodejs)"; exit 1; }
command -v npm > /dev/null || { echo "FAIL: npm not found (scripts/install_deps.sh installs npm)"; exit 1; }
major=$(node -p 'process.versions.node.split(".")[0]')
[ "$major" -ge 18 ] || { echo "FAIL: node $(node --version) is older than 18, which @mcap/core 2 needs"; exit 1; }

rm -rf "$work/out" "$work/out2" "$work/faults" "$work"/*.mcap "$work/wrong.err"
mkdir -p "$work/reader"
"$y6sim" run "$src/scenarios/circle.yaml" --controller se3 --seed 1 --out "$work/out" --mcap "$work/circle.mcap"
"$y6sim" run "$src/scenarios/circle.yaml" --controller se3 --seed 1 --out "$work/out2" --mcap "$work/circle_again.mcap"
cmp "$work/circle.mcap" "$work/circle_again.mcap" || { echo "FAIL: the same run gave different MCAP files"; exit 1; }
"$y6sim" run "$src/scenarios/circle.yaml" --controller se3 --seed 1 --out "$work/out2" --mcap "$work/circle_zstd.mcap" --mcap-zstd > /dev/null
"$y6sim" run "$src/scenarios/faults/y6_rotor_loss_circle.yaml" --controller se3 --seed 1 --out "$work/faults" \
  --mcap "$work/rotor_loss.mcap" > /dev/null
csv=$(ls "$work"/out/*/se3_seed1.csv)
json=${csv%.csv}.json
"$y6sim" export mcap "$json" --out "$work/circle_exported.mcap" > /dev/null
# Another scenario than the run's is refused (config hash), and nothing is written.
if "$y6sim" export mcap "$json" --scenario "$src/scenarios/zigzag_line.yaml" --out "$work/wrong.mcap" 2> "$work/wrong.err"; then
  echo "FAIL: export mcap accepted another scenario than the run's"; exit 1
fi
grep -q "not the scenario the run flew" "$work/wrong.err" || { echo "FAIL: export mcap: $(cat "$work/wrong.err")"; exit 1; }
[ ! -e "$work/wrong.mcap" ] || { echo "FAIL: export mcap wrote a file for another scenario"; exit 1; }
fcsv=$(ls "$work"/faults/*/se3_seed1.csv)
# compare --mcap: one file per run of --mcap-seeds, beside its JSON, the same whatever --jobs, and
# the same bytes as `run` gives for that flight.
for jobs in 1 2; do
  rm -rf "$work/compare$jobs"
  "$y6sim" compare "$src/scenarios/circle.yaml" --controllers se3,pid_pos --seeds 1-2 --mcap --mcap-seeds 1 \
    --jobs $jobs --out "$work/compare$jobs" > /dev/null
done
diff -r "$work/compare1/runs" "$work/compare2/runs" || { echo "FAIL: compare --mcap differs between --jobs 1 and 2"; exit 1; }
[ "$(cd "$work/compare1/runs" && find . -name '*.mcap' | sort | tr '\n' ' ')" = "./circle/pid_pos_seed1.mcap ./circle/se3_seed1.mcap " ] ||
  { echo "FAIL: compare --mcap --mcap-seeds 1 wrote other files than one per seed-1 run"; exit 1; }
cmp "$work/compare1/runs/circle/se3_seed1.mcap" "$work/circle.mcap" || { echo "FAIL: compare's MCAP differs from run's"; exit 1; }

cp "$here/package.json" "$here/read_mcap.js" "$work/reader/"
if ! timeout 60 npm ping > /dev/null 2>&1; then
  echo "SKIP: npm's registry cannot be reached"
  exit 77
fi
(cd "$work/reader" && timeout 300 npm install --no-package-lock --no-audit --no-fund --loglevel=error)
Y6SIM_LAYOUT="$src/docs/foxglove_layout.json" node "$work/reader/read_mcap.js" "$work/circle.mcap" "$csv" "$json"
node "$work/reader/read_mcap.js" "$work/circle_zstd.mcap" "$csv" "$json" "$work/circle.mcap"
node "$work/reader/read_mcap.js" "$work/circle_exported.mcap" "$csv" "$json" "$work/circle.mcap"
node "$work/reader/read_mcap.js" "$work/rotor_loss.mcap" "$fcsv" "${fcsv%.csv}.json"
