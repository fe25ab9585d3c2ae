#!/usr/bin/env python3
"""How the failed trials of a study folder ended, per condition: the count, the end reasons, the
final distances from the target's axis (mm) and the jams, sorted. `python3 failures.py [FOLDER]`
(default: this script's folder's study/), run from anywhere. Each distance and jam count is
written as a link quoting its trial's cell of the folder's trials.csv (checked by `vfbench
verify`; results/README.md), the path relative to this script's folder, where the README is."""
import collections
import json
import os
import sys

folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "study")
by = collections.defaultdict(list)
for line in open(os.path.join(folder, "trials.jsonl")):
    r = json.loads(line)
    by[r["condition"]].append(r)
print("| condition | failed | reasons | final distance from the axis mm | jams |")
print("|---|---:|---|---|---|")
here = os.path.dirname(os.path.abspath(__file__))
source = os.path.relpath(os.path.join(folder, "trials.csv"), here)


def cells(failed, column, digits):
    """The failed trials' cells of `column`, sorted by value, each a quoted figure."""
    values = sorted((r["metrics"][column], r["id"]) for r in failed if r["metrics"])
    text = lambda v: f"{v:.{digits}f}" if digits is not None else str(v)
    return ", ".join(f'[{text(v)}]({source} "= {i}/{column}")' for v, i in values) or "–"


for condition, records in by.items():
    failed = [r for r in records if not (r["metrics"] or {}).get("success")]
    reasons = collections.Counter((r["metrics"] or {}).get("reason", r.get("failure")) for r in failed)
    print(
        f"| {condition} | {len(failed)}/{len(records)} | {', '.join(f'{k} × {v}' for k, v in reasons.items()) or '–'} | "
        f"{cells(failed, 'final_position_error_mm', 1)} | {cells(failed, 'jams', None)} |"
    )
