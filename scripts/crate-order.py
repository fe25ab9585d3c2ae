#!/usr/bin/env python3
"""The workspace's crates in their documented order (README.md, Layout): each may depend only on
crates listed before it. Cargo refuses a cycle between crates; this also refuses an arrow that
points up the order (say the trial crate naming the study crate) before it becomes a habit.

usage: crate-order.py   (reads `cargo metadata`; exit status 1 on an arrow up the order)
"""
import json
import subprocess
import sys

ORDER = [
    "mujoco-sys",
    "vfbench-sim",
    "vfbench-controller",
    "vfbench-detector",
    "vfbench-trial",
    "vfbench-study",
    "vfbench-report",
    "vfbench-experiments",
    "vfbench-play",
    "vfbench",
    "vfbench-python",
]


def main() -> int:
    meta = json.loads(subprocess.run(["cargo", "metadata", "--no-deps", "--format-version", "1", "--locked"],
                                     check=True, capture_output=True, text=True).stdout)
    members = {p["name"]: p for p in meta["packages"]}
    missing = sorted(set(members) ^ set(ORDER))
    if missing:
        print(f"crate-order.py's ORDER and the workspace differ: {missing}")
        return 1
    bad = []
    for name, package in members.items():
        rank = ORDER.index(name)
        for dep in package["dependencies"]:
            if dep["kind"] is not None or dep["name"] not in members:
                continue  # dev- and build-dependencies, and crates outside the workspace
            if ORDER.index(dep["name"]) >= rank:
                bad.append(f"{name} → {dep['name']}")
    for arrow in bad:
        print(f"up the order: {arrow}")
    print(f"crates: {len(members)} in order, {'no' if not bad else len(bad)} arrow(s) up the order")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
