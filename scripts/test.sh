#!/usr/bin/env bash
# The whole test suite: installs missing system packages, lints the workspace (clippy, every
# warning an error), then runs every test of the workspace (optimised build: the physics and
# rendering tests step MuJoCo for simulated seconds), then the Slurm test (scripts/slurm/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ensure-deps.sh
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --release --locked --no-fail-fast "$@"
# Sharded studies on a real one-node Slurm cluster (installs slurm-wlm and munge if missing),
# with the vfbench binary the tests above built (`cargo build -p vfbench` alone would resolve
# other features and rebuild the rerun SDK).
bash scripts/slurm/test-local.sh
