#!/usr/bin/env python3
"""What moved between two `vfbench designs` folders (default: operator v2's results/designs and
operator v3's results/operator-v3/designs): per design, inserted of 45, mean manipulation time of
the inserted trials, mean effort, jams per trial, median peak contact, and switches followed
(inserted at the new target) over the flexibility experiment. Every number is read from the
folders' designs.json; run from the repository root. Each figure is written as a link quoting its
value from its designs.json (a JSON pointer, checked by `vfbench verify`; results/README.md), the
path relative to the new folder, where the README that holds the table is."""
import os
import json
import sys

old_dir, new_dir = (sys.argv[1:3] if len(sys.argv) == 3 else ("results/designs", "results/operator-v3/designs"))


def rows(folder):
    """Per design: each figure as (value, JSON pointer) in the folder's designs.json."""
    d = json.load(open(f"{folder}/designs.json"))["comparison"]
    out = {}
    for i, s in enumerate(d["study"]["summary"]):
        at = f"/comparison/study/summary/{i}"
        out[s["condition"]] = {
            "inserted": (s["inserted"], f"{at}/inserted", s["trials"]),
            "time": (s["time_mean_s"], f"{at}/time_mean_s"),
            "effort": (s["effort_mean_n_s"], f"{at}/effort_mean_n_s"),
            "jams": (s["jams_per_trial"], f"{at}/jams_per_trial"),
            "peak": (s["peak_contact_median_n"], f"{at}/peak_contact_median_n"),
        }
    for i, f in enumerate(d["flexibility"]):
        if f["variant"] == "study":
            out.setdefault(f["condition"], {})["switches"] = (f["inserted"], f"/comparison/flexibility/{i}/inserted", f["trials"])
    return out


def quoted(folder, figure, digits=None):
    """A figure as a link to its source, or a dash."""
    if figure is None or figure[0] is None or figure[0] != figure[0]:
        return "–"
    source = os.path.relpath(os.path.join(folder, "designs.json"), new_dir)
    value, pointer = figure[0], figure[1]
    text = str(value) if digits is None else f"{value:.{digits}f}"
    link = f'[{text}]({source} "= {pointer}")'
    return f"{link}/{figure[2]}" if len(figure) > 2 else link


old, new = rows(old_dir), rows(new_dir)
print(f"| design | inserted ({old_dir} → {new_dir}) | time s | effort N·s | jams / trial | peak contact N | switches followed |")
print("|---|---:|---:|---:|---:|---:|---:|")
for name in new:
    a, b = old.get(name, {}), new[name]
    cell = lambda k, d=1: f"{quoted(old_dir, a.get(k), d)} → {quoted(new_dir, b.get(k), d)}"
    print(f'| {name} | {quoted(old_dir, a.get("inserted"))} → {quoted(new_dir, b.get("inserted"))} | {cell("time")} | {cell("effort")} | {cell("jams", 2)} | {cell("peak")} | {quoted(old_dir, a.get("switches"))} → {quoted(new_dir, b.get("switches"))} |')
