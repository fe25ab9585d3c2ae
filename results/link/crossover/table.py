#!/usr/bin/env python3
"""The link README's table of the operators adapting to the delay: for each coupling and round
trip, the inserted count and mean time over the inserted with the participants' own gain
(sweep/points.csv) and with the crossover model's (crossover/points.csv), every figure a quoted
link (checked by `vfbench verify`): `python3 crossover/table.py` prints it."""
import csv
import os

here = os.path.dirname(os.path.abspath(__file__))
link_dir = os.path.dirname(here)
CONDITIONS = [("prob-multi-modal", "P = 2"), ("prob-visual-servoing", "P = 1"), ("multi-modal", "ref. [3]")]
COUPLINGS = [("tdpa", "TDPA"), ("wave", "wave")]
TRIPS = ["0.3", "0.8", "1", "2"]


def points(folder):
    with open(os.path.join(link_dir, folder, "points.csv")) as f:
        return {(r["point"], r["condition"]): r for r in csv.DictReader(f)}


def cell(table, folder, point, condition):
    r = table[(point, condition)]
    src = f"{folder}/points.csv"
    inserted = f'[{r["inserted"]}]({src} "= {point}&{condition}/inserted")/{r["trials"]}'
    if r["time_s"] == "":
        return f"{inserted}, –"
    return f'{inserted}, [{float(r["time_s"]):.1f}]({src} "= {point}&{condition}/time_s")'


def main():
    kept, adapted = points("sweep"), points("crossover")
    head = "| coupling | round trip s | " + " | ".join(f"{name} kept | {name} adapted" for _, name in CONDITIONS) + " |"
    print(head)
    print("|---|---:|" + "---:|" * (2 * len(CONDITIONS)))
    for coupling, cname in COUPLINGS:
        for trip in TRIPS:
            point = f"clean,{coupling},{trip} s"
            cells = []
            for condition, _ in CONDITIONS:
                cells.append(cell(kept, "sweep", point, condition))
                cells.append(cell(adapted, "crossover", point, condition))
            print(f"| {cname} | {trip} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
