#!/usr/bin/env python3
"""The README's Table I of the designs from designs.json, every figure a quoted link (checked by
`vfbench verify`; results/README.md): `python3 results/designs/table.py` prints it."""
import json
import os

here = os.path.dirname(os.path.abspath(__file__))
NAMES = {
    "prob-multi-modal": "prob-multi-modal (P = 2)",
    "prob-visual-servoing": "prob-visual-servoing (P = 1)",
    "multi-modal": "multi-modal (ref. [3])",
    "likelihood-library": "likelihood-library (ref. [2])",
    "hard-switch": "hard-switch (ref. [7])",
    "scaled-sum": "scaled-sum (ref. [15], our reading)",
}


def quote(value, pointer, decimals):
    return f'[{value:.{decimals}f}](designs.json "= {pointer}")'


def main():
    with open(os.path.join(here, "designs.json")) as f:
        comparison = json.load(f)["comparison"]
    switch = {row["condition"]: (i, row) for i, row in enumerate(comparison["flexibility"]) if row["variant"] == "study"}
    print("| design | inserted | time s | effort N·s | peak contact N | switches followed |")
    print("|---|---:|---:|---:|---:|---:|")
    for i, row in enumerate(comparison["study"]["summary"]):
        c = row["condition"]
        base = f"/comparison/study/summary/{i}"
        j, flex = switch[c]
        cells = [
            quote(row["inserted"], f"{base}/inserted", 0),
            quote(row["time_mean_s"], f"{base}/time_mean_s", 1),
            quote(row["effort_mean_n_s"], f"{base}/effort_mean_n_s", 0),
            quote(row["peak_contact_median_n"], f"{base}/peak_contact_median_n", 1),
            quote(flex["inserted"], f"/comparison/flexibility/{j}/inserted", 0),
        ]
        print(f"| {NAMES.get(c, c)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
