#!/usr/bin/env python3
"""Inserted trials per design at every point of each sweep, from the sweeps' points.csv:
`python3 breakdown.py [ROOT]`, ROOT the folder of the sweep folders (default: this script's
folder). A cell lists the inserted trials at each value in the order the header gives (the
nominal value first), in bold where fewer than 90 % of the point's trials inserted. Each count
is a figure quoted from its points.csv (a link `vfbench verify` checks, results/README.md), its
path relative to this script's folder, where the README that holds the tables is."""
import csv
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = sys.argv[1] if len(sys.argv) > 1 else here
SWEEPS = ["lighting", "latency", "false_positives", "missed_frames", "board_height", "camera_rotation"]


def points(folder):
    order, by = [], {}
    with open(os.path.join(folder, "points.csv")) as f:
        for row in csv.DictReader(f):
            if row["point"] not in order:
                order.append(row["point"])
            by[(row["point"], row["condition"])] = row
    return order, by


tables = {s: points(os.path.join(root, s)) for s in SWEEPS if os.path.exists(os.path.join(root, s, "points.csv"))}
designs, trials = [], set()
for order, by in tables.values():
    for (_, c), row in by.items():
        trials.add(row["trials"])
        if c not in designs:
            designs.append(c)
header = [f"{s} ({' · '.join(p.split('=', 1)[1] for p in order)})" for s, (order, _) in tables.items()]
print(f"Inserted of {'/'.join(sorted(trials))} trials per point; **bold**: below 90 %.\n")
print("| design | " + " | ".join(header) + " |")
print("|---|" + "---|" * len(tables))
for d in designs:
    cells = []
    for sweep, (order, by) in tables.items():
        source = os.path.relpath(os.path.join(root, sweep, "points.csv"), here)
        counts = []
        for p in order:
            row = by.get((p, d))
            if row is None:
                counts.append("–")
                continue
            n = int(row["trials"])
            k = round(float(row["success"]) * n)
            link = f'[{k}]({source} "= {p}&{d}/success * {n}")'
            counts.append(f"**{link}**" if k < 0.9 * n else link)
        cells.append(" · ".join(counts))
    print(f"| {d} | " + " | ".join(cells) + " |")
