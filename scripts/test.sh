#!/usr/bin/env bash
# The whole test suite: installs missing system packages, then runs every test of the workspace
# (optimised build: the physics and rendering tests step MuJoCo for simulated seconds).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ensure-deps.sh
cargo test --workspace --release --locked --no-fail-fast "$@"
