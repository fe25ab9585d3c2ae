#!/usr/bin/env python3
"""The README's Table I across the populations from sensitivity.json, every figure a quoted link
(checked by `vfbench verify`; results/README.md): `python3 results/sensitivity/table.py`."""
import json
import os

here = os.path.dirname(os.path.abspath(__file__))
CONDITIONS = ["prob-multi-modal", "prob-visual-servoing", "multi-modal", "no-fixture"]


def q(value, pointer, decimals):
    return f'[{value:.{decimals}f}](sensitivity.json "= {pointer}")'


def main():
    with open(os.path.join(here, "sensitivity.json")) as f:
        populations = json.load(f)["populations"]
    print("| condition | " + " | ".join(p["population"] for p in populations) + " |")
    print("|---|" + "---:|" * len(populations))
    for condition in CONDITIONS:
        cells = []
        for i, population in enumerate(populations):
            j, s = next((j, s) for j, s in enumerate(population["summary"]) if s["condition"] == condition)
            p = f"/populations/{i}/summary/{j}"
            cells.append(
                f'{q(s["inserted"], p + "/inserted", 0)}/{q(s["trials"], p + "/trials", 0)}; '
                f'{q(s["time_mean_s"], p + "/time_mean_s", 1)} ({q(s["time_sd_s"], p + "/time_sd_s", 1)}); '
                f'{q(s["effort_mean_n_s"], p + "/effort_mean_n_s", 0)}'
            )
        print(f"| {condition} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
