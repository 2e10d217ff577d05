#!/usr/bin/env bash
# Slurm self-test (ctest SlurmSelfTest, label slurm): brings up a single-node Slurm on this
# machine from Debian's slurm-wlm and munge, as plain processes (no systemd): munged on a private
# socket, slurmctld -i and slurmd with a slurm.conf whose ports are free ones picked now and whose
# state, spool, pid and log paths are in a temporary folder. It then submits a 4-task array of a
# small compare through scripts/slurm/array.sbatch, merges the shards with scripts/slurm/merge.sh
# (a job depending on the array), checks that the merged folder is byte-identical to the same
# compare flown locally, and stops the daemons it started.
#
#   scripts/slurm/selftest.sh [Y6SIM_BINARY]      (default build/y6sim)
#
# Exit 0: passed; 77 (ctest's skip code): not root; anything else: failed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
y6sim=$(realpath "${1:-$root/build/y6sim}")
if [ "$(id -u)" -ne 0 ]; then
  echo "skipped: the Slurm self-test runs the daemons as root"
  exit 77
fi
for tool in mungekey munged slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$tool" > /dev/null || { echo "error: $tool not found (scripts/install_deps.sh installs slurm-wlm and munge)" >&2; exit 1; }
done

tmp=$(mktemp -d /tmp/y6sim-slurm.XXXXXX)
chmod 700 "$tmp"
pids=()
cleanup() {
  local status=$?
  # Stop only the daemons started here, by their process ids.
  for pid in "${pids[@]}"; do kill "$pid" 2> /dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
  done
  if [ "$status" -ne 0 ]; then
    for log in "$tmp"/*.log "$tmp"/study/*.out; do
      [ -f "$log" ] && { echo "---- $log"; tail -n 30 "$log"; }
    done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local seconds=$1 what=$2
  shift 2
  for _ in $(seq $((seconds * 10))); do
    if "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.1
  done
  echo "error: timed out after ${seconds} s waiting for $what" >&2
  return 1
}

# munge: a fresh key and a private socket.
mkdir -p "$tmp/munge"
chmod 700 "$tmp/munge"
mungekey -c -k "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
       --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/munge.seed"
wait_for 10 "munged's pid file" test -s "$tmp/munge/munged.pid"
pids+=("$(cat "$tmp/munge/munged.pid")")

# Two free TCP ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
socks = [socket.socket() for _ in range(2)]
for s in socks:
    s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in socks])')
host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/study"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=y6simselftest
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=selftest Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf

slurmctld -i -f "$SLURM_CONF"
wait_for 20 "slurmctld's pid file" test -s "$tmp/slurmctld.pid"
pids+=("$(cat "$tmp/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
wait_for 20 "slurmd's pid file" test -s "$tmp/slurmd.pid"
pids+=("$(cat "$tmp/slurmd.pid")")
node_idle() { [ "$(sinfo -h -n "$host" -o %t 2> /dev/null)" = idle ]; }
wait_for 30 "node $host to become idle" node_idle

# A small compare: 2 controllers x 4 seeds of a 5 s flight, in 4 shards.
scenario=$root/tests/data/scenarios/ok_base.yaml
args=(compare "$scenario" --controllers pid_pos,ann_pd --seeds 1-4)
study=$tmp/study
cd "$study"
export Y6SIM=$y6sim
array_id=$(sbatch --parsable --array=0-3 --output="$study/task_%a.out" "$here/array.sbatch" "$study" "${args[@]}")
array_id=${array_id%%;*}
sbatch --wait --quiet --dependency=afterok:"$array_id" --output="$study/merge.out" "$here/merge.sh" "$study"
for k in 0 1 2 3; do
  [ -f "$study/task_$k/compare.csv" ] || { echo "error: task $k wrote no compare.csv" >&2; exit 1; }
done
"$y6sim" "${args[@]}" --jobs 2 --out "$study/local" > /dev/null
if ! diff -r "$study/local" "$study/merged"; then
  echo "error: the merged shards differ from the local run" >&2
  exit 1
fi
runs=$(find "$study/merged/runs" -name '*.json' | wc -l)
echo "passed: 4 Slurm array tasks, merged $runs runs byte-identical to the local compare"
