#!/usr/bin/env bash
# The whole test suite, in stages, each timed (a table of the stages' wall times at the end):
#   deps      the missing system packages installed (scripts/ensure-deps.sh)
#   format    `cargo fmt --check`
#   features  the vfbench build and the test build share every dependency (scripts/check-features.sh)
#   imports   no import cycle between the modules of any crate of the workspace
#             (scripts/import-cycles.py), and every crate depends only on crates below it in
#             README.md's layout (scripts/crate-order.py; cargo itself refuses a cycle), and no
#             Rust file over 600 lines (scripts/file-sizes.py; functions over 80 lines are
#             clippy's too_many_lines, denied in the build), and every row of README.md's
#             bad-input table names tests that exist (scripts/bad-input-table.py)
#   build     every target of the workspace (lib, bins, tests, benches) in release, the
#             workspace's own crates compiled by clippy-driver with every warning an error: the
#             lint and the build in one pass over the dependencies (`cargo clippy` would first
#             check all ~600 of them a second time, in check mode)
#   tests     every test: cargo-nextest where it is installed (one process per test, both cores
#             busy across binaries, each test's time; the slowest 20 are printed), else cargo test
#   doctests  `cargo test --doc`
#   python    the Python package built by pip from python/ and its pytest tests (scripts/python.sh)
#   browser   `vfbench play` in Debian's headless chromium through chromedriver: a scripted person
#             practises, plays and answers the questionnaires (play/tests/browser.py)
#   slurm     sharded studies on a one-node Slurm cluster (scripts/slurm/test-local.sh)
# Arguments go to the test runner (e.g. a filter). Optimised build: the physics and rendering
# tests step MuJoCo for simulated seconds.
set -euo pipefail
cd "$(dirname "$0")/.."

stages=()
stage() {
  local name=$1 start=$SECONDS
  shift
  echo "=== stage $name: $*" >&2
  "$@"
  stages+=("$(printf '%-9s %5d s' "$name" $((SECONDS - start)))")
  echo "=== stage $name done in $((SECONDS - start)) s" >&2
}
report() {
  echo "=== stage times (wall):" >&2
  for s in "${stages[@]}"; do echo "    $s" >&2; done
}
trap report EXIT

stage deps bash scripts/ensure-deps.sh

# The same environment for every cargo call below, so that none rebuilds what another built.
export RUSTC_WORKSPACE_WRAPPER
RUSTC_WORKSPACE_WRAPPER="$(rustc --print sysroot)/bin/clippy-driver"
export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"

stage format cargo fmt --all --check
stage features bash scripts/check-features.sh
stage imports bash -c 'python3 scripts/import-cycles.py && python3 scripts/crate-order.py && python3 scripts/file-sizes.py && python3 scripts/bad-input-table.py'
# The Python binding's crate is built by maturin, in the python stage (a test build of it would
# link libpython, which an extension module must not).
stage build cargo test --workspace --exclude vfbench-python --all-targets --release --locked --no-run

if cargo nextest --version >/dev/null 2>&1; then
  stage tests cargo nextest run --workspace --exclude vfbench-python --release --locked --no-fail-fast --profile ci "$@"
  python3 scripts/slowest-tests.py target/nextest/ci/junit.xml 20 >&2
else
  echo "cargo-nextest not found: cargo test instead (no per-test times)" >&2
  stage tests cargo test --workspace --exclude vfbench-python --release --locked --no-fail-fast "$@"
fi
stage doctests cargo test --workspace --exclude vfbench-python --release --locked --doc
stage python bash scripts/python.sh
stage browser python3 play/tests/browser.py --vfbench target/release/vfbench

# Sharded studies on a real one-node Slurm cluster (installs slurm-wlm and munge if missing),
# with the vfbench binary the build above made.
stage slurm bash scripts/slurm/test-local.sh
