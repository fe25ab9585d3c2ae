#!/usr/bin/env bash
# The whole test suite: installs missing system packages, lints the workspace (clippy, every
# warning an error), then runs every test of the workspace (optimised build: the physics and
# rendering tests step MuJoCo for simulated seconds).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/ensure-deps.sh
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --release --locked --no-fail-fast "$@"
