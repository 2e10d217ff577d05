#!/usr/bin/env bash
# The merge step of scripts/slurm/array.sbatch: joins STUDY_DIR/task_*/ into STUDY_DIR/merged/
# (compare.csv, tables.md, manifest.json and runs/, byte-identical to the batch flown on one
# machine). Runs as a job (sbatch --dependency=afterok:JOBID scripts/slurm/merge.sh STUDY_DIR)
# or by hand. Set Y6SIM to the binary when it is not on PATH.
#SBATCH --job-name=y6sim-merge
#SBATCH --ntasks=1
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: $0 STUDY_DIR" >&2
  exit 2
fi
study=$1
shopt -s nullglob
tasks=("$study"/task_*/)
tasks=("${tasks[@]%/}")
if [ ${#tasks[@]} -eq 0 ]; then
  echo "error: no $study/task_* folders" >&2
  exit 1
fi
exec "${Y6SIM:-y6sim}" merge "${tasks[@]}" --out "$study/merged"
