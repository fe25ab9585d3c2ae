#!/usr/bin/env bash
# One shard of a vfbench study as one task of a Slurm job array (submit.sh submits it).
#   sbatch --array=1-N --cpus-per-task=C study.sbatch RUN N [vfbench study options...]
# Task K runs shard K/N into RUN/shards/K. A task that is resubmitted resumes its shard.
#SBATCH --job-name=vfbench-shard
#SBATCH --output=vfbench-shard-%A_%a.out
set -euo pipefail
run=$1
shards=$2
shift 2
k=${SLURM_ARRAY_TASK_ID:?run as a job array task (sbatch --array=...)}
vfbench=${VFBENCH:-./target/release/vfbench}
exec "$vfbench" study --shard "$k/$shards" --out "$run/shards/$k" --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
