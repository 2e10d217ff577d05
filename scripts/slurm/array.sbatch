#!/usr/bin/env bash
# One shard of a y6sim batch per Slurm array task (README, "Running a study on a cluster").
#
#   sbatch --array=0-15 scripts/slurm/array.sbatch STUDY_DIR compare scenarios/circle.yaml --seeds 1-500
#   sbatch --dependency=afterok:JOBID scripts/slurm/merge.sh STUDY_DIR
#
# Each task writes STUDY_DIR/task_<SLURM_ARRAY_TASK_ID>/; y6sim reads its shard K/N from
# SLURM_ARRAY_TASK_ID, _MIN, _STEP and _COUNT, and --resume makes a requeued task skip the runs
# it already finished. Set Y6SIM to the binary when it is not on PATH (e.g. build/y6sim).
#SBATCH --job-name=y6sim
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 STUDY_DIR compare|sweep ARGS..." >&2
  exit 2
fi
study=$1
shift
: "${SLURM_ARRAY_TASK_ID:?run this script with sbatch --array}"
exec "${Y6SIM:-y6sim}" "$@" --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume --out "$study/task_$SLURM_ARRAY_TASK_ID"
