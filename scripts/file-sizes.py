#!/usr/bin/env python3
"""No Rust source file of the workspace over 600 lines (issue 33; one concept per file), the
generated MuJoCo bindings aside. Functions over 80 lines are clippy's `too_many_lines`, denied in
Cargo.toml (clippy.toml sets the threshold).

usage: file-sizes.py   (exit status 1 naming every file over the limit)
"""
import pathlib
import sys

MAX_LINES = 600
GENERATED = {pathlib.Path("sim/mujoco-sys/src/bindings.rs")}

root = pathlib.Path(__file__).resolve().parent.parent
over = []
for path in sorted(root.rglob("*.rs")):
    rel = path.relative_to(root)
    if rel.parts[0] == "target" or rel in GENERATED:
        continue
    lines = len(path.read_text().splitlines())
    if lines > MAX_LINES:
        over.append((rel, lines))
for rel, lines in over:
    print(f"{rel}: {lines} lines (at most {MAX_LINES})")
print(f"{'no' if not over else len(over)} Rust file(s) over {MAX_LINES} lines")
sys.exit(1 if over else 0)
