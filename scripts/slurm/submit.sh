#!/usr/bin/env bash
# Submits a vfbench study to Slurm: a job array with one task per shard and a merge job that
# runs when every task has succeeded. Run from the repository root, after the build
# (`cargo build --release --locked -p vfbench`), on a file system the compute nodes share.
#   bash scripts/slurm/submit.sh --shards N [--cpus C] [--partition P] [--time HH:MM:SS] --out RUN [study options...]
# Prints the two job ids. Resume a partly failed array by resubmitting its failed tasks only:
#   sbatch --array=K1,K2 --cpus-per-task=C scripts/slurm/study.sbatch RUN N [the same study options]
#   sbatch --dependency=afterok:NEW_JOB scripts/slurm/merge.sbatch RUN
set -euo pipefail
shards="" cpus=1 out="" extra=()
while [ "$#" -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    --partition) extra+=(--partition "$2"); shift 2 ;;
    --time) extra+=(--time "$2"); shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) break ;;
  esac
done
if [ -z "$shards" ] || [ -z "$out" ]; then
  echo "usage: submit.sh --shards N [--cpus C] [--partition P] [--time T] --out RUN [study options...]" >&2
  exit 2
fi
here=$(dirname "$0")
mkdir -p "$out/shards"
array=$(sbatch --parsable "${extra[@]}" --array="1-$shards" --cpus-per-task="$cpus" "$here/study.sbatch" "$out" "$shards" "$@")
merge=$(sbatch --parsable "${extra[@]}" --dependency="afterok:$array" "$here/merge.sbatch" "$out")
echo "array job $array ($shards shards), merge job $merge; output in $out"
