#!/usr/bin/env bash
# Fails when `cargo build -p vfbench` (scripts/run.sh) and `cargo test --workspace`
# (scripts/test.sh) would compile a shared dependency with different features: cargo would then
# build it, and everything above it (the rerun SDK), twice. The fix is a feature in
# experiments/Cargo.toml's feature-unification block. Runs in seconds (cargo tree only).
set -euo pipefail
cd "$(dirname "$0")/.."
tree() { cargo tree --locked --prefix none -f '{p} {f}' "$@" | sed 's/ (\*)$//' | sort -u; }
build=$(tree -p vfbench -e no-dev)
test=$(tree --workspace -e normal,build,dev)
# A package present in both with other features: its line is in one list and not the other.
drift=$(comm -3 <(echo "$build") <(echo "$test") | sed 's/^\t//' | awk '{print $1" "$2}' | sort | uniq -d)
if [ -n "$drift" ]; then
  echo "feature drift between the build of vfbench and the test build, in:" >&2
  echo "$drift" >&2
  comm -3 <(echo "$build") <(echo "$test") | grep -F -f <(echo "$drift" | awk '{print $1" "$2" "}') >&2 || true
  exit 1
fi
echo "features: the vfbench build and the test build share every dependency"
