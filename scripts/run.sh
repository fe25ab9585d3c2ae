#!/usr/bin/env bash
# The main job: the simulated pilot study with the paper's design (15 participants × the three
# conditions of Table I × 3 trials, counterbalanced) into results/study/ — report.md holds
# Table I and Table II beside the paper's. Extra arguments go to `vfbench study`, e.g.
#   bash scripts/run.sh --quick --out results/smoke     # a 9-trial smoke run
# An interrupted run resumes where it stopped when started again with the same arguments.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ensure-deps.sh
cargo build --release --locked -p vfbench
./target/release/vfbench study "$@"
