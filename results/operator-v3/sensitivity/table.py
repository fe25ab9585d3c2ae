#!/usr/bin/env python3
"""Table I per population from sensitivity.json, every figure a quoted link (checked by `vfbench
verify`; results/README.md): `python3 table.py` prints the README's table."""
import json
import os

here = os.path.dirname(os.path.abspath(__file__))
populations = json.load(open(os.path.join(here, "sensitivity.json")))["populations"]


def q(value, pointer, digits):
    return f'[{value:.{digits}f}](sensitivity.json "= {pointer}")'


names = [p["population"] for p in populations]
print("| condition | " + " | ".join(names) + " |")
print("|---|" + "---:|" * len(names))
for j, row in enumerate(populations[0]["summary"]):
    cells = []
    for i, p in enumerate(populations):
        s = p["summary"][j]
        assert s["condition"] == row["condition"]
        at = f"/populations/{i}/summary/{j}"
        cells.append(
            f'{q(s["inserted"], at + "/inserted", 0)}/{s["trials"]}; {q(s["time_mean_s"], at + "/time_mean_s", 1)} '
            f'({q(s["time_sd_s"], at + "/time_sd_s", 1)}); {q(s["effort_mean_n_s"], at + "/effort_mean_n_s", 1)}'
        )
    print(f"| {row['condition']} | " + " | ".join(cells) + " |")
