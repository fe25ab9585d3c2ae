#!/usr/bin/env bash
# The main job: the simulated pilot study with the paper's design (15 participants × the three
# conditions of Table I × 3 trials, counterbalanced), computed afresh into results/latest/ and
# compared trial by trial with the committed reference results/study/: it ends with "every metric
# matches the committed reference" or lists each trial and metric that differs, and by how much.
#   bash scripts/run.sh                  # fresh study into results/latest/, then the comparison
#   bash scripts/run.sh --resume         # continue an interrupted results/latest/
#   bash scripts/run.sh --out DIR ARGS   # any other study (`vfbench study --help`), no comparison
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ensure-deps.sh
cargo build --release --locked -p vfbench
if [ "$#" -eq 0 ] || [ "$*" = "--resume" ]; then
  if [ "$#" -eq 0 ]; then rm -rf results/latest; fi
  ./target/release/vfbench study --out results/latest
  ./target/release/vfbench compare results/study results/latest
else
  ./target/release/vfbench study "$@"
fi
