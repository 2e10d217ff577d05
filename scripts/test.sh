#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs every test (ctest); then builds
# the libFuzzer targets with clang-14 in a second folder and runs `ctest -L fuzz` (the kept crash
# inputs, then 2 minutes of fuzzing each: the scenario loader and the run-file reader).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)" --timeout 600
fuzz_dir="${FUZZ_BUILD_DIR:-build-fuzz}"
mkdir -p "$fuzz_dir"
cmake -S . -B "$fuzz_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DY6SIM_FUZZ=ON \
      -DY6SIM_BUILD_TESTS=OFF -DY6SIM_BUILD_BENCH=OFF > "$fuzz_dir/configure.log" 2>&1 || { cat "$fuzz_dir/configure.log"; exit 1; }
cmake --build "$fuzz_dir" -j"$(nproc)" --target y6sim_fuzz_scenario y6sim_fuzz_run_file
ctest --test-dir "$fuzz_dir" -L fuzz --output-on-failure
