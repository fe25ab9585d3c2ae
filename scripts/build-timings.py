#!/usr/bin/env python3
"""Where a build's time went, from the HTML report of `cargo build --timings`.

usage: build-timings.py REPORT.html [N]
Prints the wall time, the CPU time of all units (one core each) and their ratio (how busy the
two cores were), the N units that took longest, the time per family of crates, and the
critical path: from the last unit to finish back through, at each step, the unit whose end
released it (cargo's `unblocked_units`), i.e. the chain that set the wall time as scheduled.
"""
import collections
import json
import re
import sys


def family(unit: dict) -> str:
    name = unit["name"]
    if "build-script" in unit.get("target", ""):
        return "build scripts (compile and run)"
    if name.startswith("re_") or name == "rerun":
        return "rerun SDK (re_*)"
    if name.startswith("arrow"):
        return "arrow"
    if name in ("mujoco-sys", "vfbench-sim", "vfbench-controller", "vfbench-detector", "vfbench"):
        return "vfbench workspace"
    return "other"


def main() -> int:
    html = open(sys.argv[1], encoding="utf-8").read()
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 15
    units = json.loads(re.search(r"const UNIT_DATA = (\[.*?\]);\n", html, re.S).group(1))
    wall = max(u["start"] + u["duration"] for u in units)
    cpu = sum(u["duration"] for u in units)
    print(f"{len(units)} units; wall {wall:.0f} s; CPU {cpu:.0f} s; CPU / wall {cpu / wall:.2f}")
    print(f"longest {count} units (s):")
    for u in sorted(units, key=lambda u: -u["duration"])[:count]:
        target = u.get("target", "").strip() or "lib"
        print(f"  {u['duration']:6.1f}  {u['name']} {u['version']} ({target})")
    families = collections.Counter()
    for u in units:
        families[family(u)] += u["duration"]
    print("CPU time per family (s, share):")
    for name, seconds in families.most_common():
        print(f"  {seconds:6.0f}  {100 * seconds / cpu:4.1f} %  {name}")
    by_index = {u["i"]: u for u in units}
    released_by = {}
    for u in units:
        for v in u.get("unblocked_units", []) + u.get("unblocked_rmeta_units", []):
            released_by.setdefault(v, u["i"])
    chain = []
    unit = max(units, key=lambda u: u["start"] + u["duration"])
    while unit is not None:
        chain.append(unit)
        parent = released_by.get(unit["i"])
        unit = by_index.get(parent) if parent is not None else None
    on_path = sum(u["duration"] for u in chain)
    print(f"critical path ({len(chain)} units, {on_path:.0f} s of the {wall:.0f} s wall time):")
    for u in reversed(chain):
        target = u.get("target", "").strip() or "lib"
        print(f"  start {u['start']:6.1f}  {u['duration']:6.1f} s  {u['name']} ({target})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
