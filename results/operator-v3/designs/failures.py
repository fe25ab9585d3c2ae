#!/usr/bin/env python3
"""How the failed trials of a study folder ended, per condition: the count, the end reasons, the
final distances from the target's axis (mm) and the jams, sorted. `python3 failures.py [FOLDER]`
(default: this script's folder's study/), run from anywhere."""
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
for condition, records in by.items():
    failed = [r for r in records if not (r["metrics"] or {}).get("success")]
    reasons = collections.Counter((r["metrics"] or {}).get("reason", r.get("failure")) for r in failed)
    distances = sorted(round(r["metrics"]["final_position_error_mm"], 1) for r in failed if r["metrics"])
    jams = sorted(r["metrics"]["jams"] for r in failed if r["metrics"])
    print(f"| {condition} | {len(failed)}/{len(records)} | {', '.join(f'{k} × {v}' for k, v in reasons.items()) or '–'} | {', '.join(map(str, distances)) or '–'} | {', '.join(map(str, jams)) or '–'} |")
