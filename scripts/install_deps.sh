#!/usr/bin/env bash
# Installs the Debian packages y6sim needs (pybind11-dev, python3-dev, python3-numpy: the Python module,
# python/; nodejs and npm: the MCAP reader test, tests/mcap/;
# clang-14 and libfuzzer-14-dev: the fuzz build;
# slurm-wlm and munge: the Slurm self-test, scripts/slurm/selftest.sh), if any are missing
# (apt-get; sudo when not root). Package post-install scripts are kept from starting services
# (munged, slurmctld, slurmd) by a temporary /usr/sbin/policy-rc.d that answers 101 ("action
# forbidden"), removed afterwards unless one was there before.
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libsundials-dev libyaml-cpp-dev libcli11-dev libboost-dev nlohmann-json3-dev libisal-dev zlib1g-dev libzstd-dev
          libgtest-dev libbenchmark-dev python3-matplotlib pybind11-dev python3-dev python3-numpy nodejs npm clang-14 libfuzzer-14-dev slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
  # npm: a nodejs build that ships its own npm (and provides it) counts as having it.
  if [ "$p" = npm ] && command -v npm > /dev/null; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
policy=/usr/sbin/policy-rc.d
own_policy=0
if [ ! -e "$policy" ]; then
  printf '#!/bin/sh\nexit 101\n' | "${sudo_cmd[@]}" tee "$policy" > /dev/null
  "${sudo_cmd[@]}" chmod 755 "$policy"
  own_policy=1
fi
cleanup() { if [ "$own_policy" -eq 1 ]; then "${sudo_cmd[@]}" rm -f "$policy"; fi; }
trap cleanup EXIT
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}"
