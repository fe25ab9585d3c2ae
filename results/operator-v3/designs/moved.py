#!/usr/bin/env python3
"""What moved between two `vfbench designs` folders (default: operator v2's results/designs and
operator v3's results/operator-v3/designs): per design, inserted of 45, mean manipulation time of
the inserted trials, mean effort, jams per trial, median peak contact, and switches followed
(inserted at the new target) over the flexibility experiment. Every number is read from the
folders' designs.json; run from the repository root."""
import json
import sys

old_dir, new_dir = (sys.argv[1:3] if len(sys.argv) == 3 else ("results/designs", "results/operator-v3/designs"))


def rows(folder):
    d = json.load(open(f"{folder}/designs.json"))["comparison"]
    out = {}
    for s in d["study"]["summary"]:
        out[s["condition"]] = {
            "inserted": f'{s["inserted"]}/{s["trials"]}',
            "time": s["time_mean_s"],
            "effort": s["effort_mean_n_s"],
            "jams": s["jams_per_trial"],
            "peak": s["peak_contact_median_n"],
        }
    for f in d["flexibility"]:
        if f["variant"] == "study":
            out.setdefault(f["condition"], {})["switches"] = f'{f["inserted"]}/{f["trials"]}'
    return out


def num(v, digits):
    return "–" if v is None or v != v else f"{v:.{digits}f}"


old, new = rows(old_dir), rows(new_dir)
print(f"| design | inserted ({old_dir} → {new_dir}) | time s | effort N·s | jams / trial | peak contact N | switches followed |")
print("|---|---:|---:|---:|---:|---:|---:|")
for name in new:
    a, b = old.get(name, {}), new[name]
    cell = lambda k, d=1: f'{num(a.get(k), d)} → {num(b.get(k), d)}'
    print(f'| {name} | {a.get("inserted", "–")} → {b.get("inserted", "–")} | {cell("time")} | {cell("effort")} | {cell("jams", 2)} | {cell("peak")} | {a.get("switches", "–")} → {b.get("switches", "–")} |')
