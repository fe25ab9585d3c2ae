#!/usr/bin/env python3
"""The README's results table from flexibility.json, every count and time a quoted link (checked by
`vfbench verify`; results/README.md): `python3 table.py`."""
import json
import os

here = os.path.dirname(os.path.abspath(__file__))
rows = json.load(open(os.path.join(here, "flexibility.json")))["rows"]


def q(text, pointer):
    return f'[{text}](flexibility.json "= {pointer}")'


print("| settings | condition | inserted | time after switch mean s | by target | how the others ended |")
print("|---|---|---:|---:|---|---|")
for i, r in enumerate(rows):
    at = f"/rows/{i}"
    t = r["time_after_switch_mean_s"]
    time = "–" if t is None else q(f"{t:.1f}", at + "/time_after_switch_mean_s")
    by = ", ".join(f'{target} {q(k, f"{at}/inserted_by_target/{j}/1")}/{n}' for j, (target, k, n) in enumerate(r["inserted_by_target"]))
    ended = ", ".join(f"{reason} × {q(count, f'{at}/failures/{j}/1')}" for j, (reason, count) in enumerate(r["failures"])) or "–"
    print(f'| {r["variant"]} | {r["condition"]} | {q(r["inserted"], at + "/inserted")}/{r["trials"]} | {time} | {by} | {ended} |')
