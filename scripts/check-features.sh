#!/usr/bin/env bash
# Fails when `cargo build -p vfbench` (scripts/run.sh) and `cargo test --workspace`
# (scripts/test.sh) would compile a shared dependency with different features: cargo would then
# build it, and everything above it (the rerun SDK), twice. The fix is a feature in
# cli/Cargo.toml's feature-unification block. Runs in seconds (cargo tree only).
set -euo pipefail
cd "$(dirname "$0")/.."
tree() { cargo tree --locked --prefix none -f '{p}|{f}' "$@" | sed 's/ (\*)$//' | sort -u; }
tree -p vfbench -e no-dev > "${TMPDIR:-/tmp}/vfbench-features-build.txt"
tree --workspace -e normal,build,dev > "${TMPDIR:-/tmp}/vfbench-features-test.txt"
python3 - "${TMPDIR:-/tmp}/vfbench-features-build.txt" "${TMPDIR:-/tmp}/vfbench-features-test.txt" <<'PY'
import collections, sys
def variants(path):
    out = collections.defaultdict(set)
    for line in open(path):
        package, _, features = line.rstrip("\n").partition("|")
        out[package].add(features)
    return out
build, test = variants(sys.argv[1]), variants(sys.argv[2])
# Every package the build compiles must be compiled in the same feature variants by the test
# build (which may add packages of its own, the dev-dependencies).
drift = {p: (build[p], test.get(p, set())) for p in build if build[p] != test.get(p, set())}
for package, (b, t) in sorted(drift.items()):
    print(f"{package}:\n  vfbench build: {sorted(b)}\n  test build:    {sorted(t)}", file=sys.stderr)
if drift:
    print(f"feature drift in {len(drift)} packages between the vfbench build and the test build", file=sys.stderr)
    sys.exit(1)
print(f"features: the vfbench build's {len(build)} packages are compiled alike by the test build")
PY
