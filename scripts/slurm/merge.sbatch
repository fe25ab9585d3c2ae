#!/usr/bin/env bash
# Merges the shards of RUN into RUN (records, report, figures) once every array task is done.
#   sbatch --dependency=afterok:ARRAY_JOB merge.sbatch RUN
#SBATCH --job-name=vfbench-merge
#SBATCH --output=vfbench-merge-%j.out
set -euo pipefail
run=$1
vfbench=${VFBENCH:-./target/release/vfbench}
exec "$vfbench" merge --out "$run" "$run"/shards/*
