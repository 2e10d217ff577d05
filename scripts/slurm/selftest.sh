#!/usr/bin/env bash
# Slurm self-test (ctest SlurmSelfTest, label slurm): brings up a single-node Slurm on this
# machine from Debian's slurm-wlm and munge, as plain processes (no systemd): munged on a private
# socket, slurmctld -i and slurmd with a slurm.conf whose ports are free ones picked now and whose
# state, spool, pid and log paths are in a temporary folder. It then submits a 4-task array of a
# small compare through scripts/slurm/submit.sh with task 2 failing once, checks that the merge job
# (afterany) lists shard 2 and prints the sbatch line that re-flies it, runs that line, merges
# again, checks that the merged folder is byte-identical to the same compare flown locally, and
# stops the daemons it started.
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
# The node's memory (MB, 90 % of MemTotal): the jobs' --mem must fit in it.
mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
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
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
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

# A small compare: 2 controllers x 4 seeds of a 5 s flight, in 4 shards, through
# scripts/slurm/submit.sh. Task 2 fails on its first attempt (a wrapper of the binary, as a node
# lost or a time limit would); the merge job (afterany) must then list shard 2 and print the line
# that flies it again; that line, run as printed, and a second merge give the local batch.
scenario=$root/tests/data/scenarios/ok_base.yaml
args=(compare "$scenario" --controllers pid_pos,ann_pd --seeds 1-4)
study=$tmp/study
cd "$study"
cat > "$tmp/flaky_y6sim" <<WRAPPER
#!/bin/sh
if [ "\${SLURM_ARRAY_TASK_ID:-}" = 2 ] && [ ! -e "$tmp/task2_may_pass" ]; then
  echo "injected failure of task 2" >&2
  exit 3
fi
exec "$y6sim" "\$@"
WRAPPER
chmod 755 "$tmp/flaky_y6sim"
export Y6SIM=$tmp/flaky_y6sim
job_done() { [ -z "$(squeue -h -j "$1" 2> /dev/null)" ]; }
submitted=$("$here/submit.sh" "$study" 4 "${args[@]}")
echo "$submitted"
array_id=$(sed -n 's/^array job: //p' <<< "$submitted")
merge_id=$(sed -n 's/^merge job: //p' <<< "$submitted")
[ -n "$array_id" ] && [ -n "$merge_id" ] || { echo "error: submit.sh printed no job ids" >&2; exit 1; }
grep -q '^#SBATCH --time=' "$study/array.sbatch" && grep -q '^#SBATCH --mem=' "$study/array.sbatch" ||
  { echo "error: array.sbatch has no --time or --mem line" >&2; exit 1; }
wait_for 120 "the merge job $merge_id after the array $array_id" job_done "$merge_id"
grep -q '^missing shards: 2 ' "$study/merge.out" || { echo "error: the merge did not list shard 2 as missing" >&2; cat "$study/merge.out" >&2; exit 1; }
refly=$(grep '^  sbatch --array=' "$study/merge.out" | head -n 1)
[ "$refly" = "  sbatch --array=2 $study/array.sbatch" ] || { echo "error: unexpected re-fly line: '$refly'" >&2; exit 1; }
for k in 1 3 4; do
  [ -f "$study/task_$k/compare.csv" ] || { echo "error: task $k wrote no compare.csv" >&2; exit 1; }
done
# Resubmitting index 2 alone flies shard 2/4 and nothing else.
touch "$tmp/task2_may_pass"
rm -f "$study/merge.out"
refly_id=$(eval "${refly/sbatch/sbatch --parsable}")
refly_id=${refly_id%%;*}
wait_for 120 "the re-flown task $refly_id" job_done "$refly_id"
[ "$(find "$study/task_2/runs" -name '*.json' | wc -l)" -eq 2 ] || { echo "error: task 2 did not fly exactly its 2 runs" >&2; exit 1; }
sbatch --wait --quiet --dependency=afterany:"$refly_id" "$study/merge.sbatch"
"$y6sim" "${args[@]}" --jobs 2 --out "$study/local" > /dev/null
# Byte-identical but for each process's own command line in the manifest (`invocation`).
for f in local merged; do grep -v '^  "invocation": ' "$study/$f/manifest.json" > "$study/$f.manifest"; done
if ! diff -r -x manifest.json "$study/local" "$study/merged" || ! diff "$study/local.manifest" "$study/merged.manifest"; then
  echo "error: the merged shards differ from the local run" >&2
  exit 1
fi
runs=$(find "$study/merged/runs" -name '*.json' | wc -l)
echo "passed: 4 Slurm array tasks (task 2 failed, resubmitted alone), merged $runs runs byte-identical to the local compare"
