#!/usr/bin/env bash
# The main command: installs what is missing, builds, and runs the main job into results/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh
scripts/build.sh
scripts/run_paper.sh
