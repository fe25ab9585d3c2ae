#!/usr/bin/env python3
"""The README's per-sweep tables from each sweep's points.csv, every count, time and effort a
quoted link (checked by `vfbench verify`; results/README.md).

`python3 results/sweeps/table.py lighting` prints the lighting section's table; the sweeps are
lighting, false_positives, board_height, camera_rotation and missed_frames."""
import csv
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
NAMES = {
    "prob-multi-modal": "prob-multi-modal (P = 2)",
    "prob-visual-servoing": "prob-visual-servoing (P = 1)",
    "multi-modal": "multi-modal (ref. [3])",
    "constant-stiffness": "constant-stiffness",
    "hard-switch": "hard-switch (ref. [7])",
    "scaled-sum": "scaled-sum (ref. [15])",
}
# Each sweep: its parameter, the swept values as points.csv writes them, and the column headers.
SWEEPS = {
    "lighting": ("trial.lighting", ["nominal", "dim", "harsh"], ["nominal", "dim", "harsh"]),
    "false_positives": ("trial.corruption.false_positive_rate", ["0", "0.1"], ["0", "0.1"]),
    "board_height": ("trial.camera_calibration_error.board_height_m", ["0", "0.005"], ["0", "5 mm"]),
    "camera_rotation": (
        "trial.camera_calibration_error.camera_rotation_deg",
        ["[0,0,0]", "[1,0,0]"],
        ["0°", "1°"],
    ),
    "missed_frames": ("trial.corruption.missed_frame_rate", ["0", "0.9"], None),
}


def rows(sweep):
    with open(os.path.join(here, sweep, "points.csv")) as f:
        return {(r["point"], r["condition"]): r for r in csv.DictReader(f)}


def link(sweep, point, condition, column, text):
    return f'[{text}]({sweep}/points.csv "= {point}&{condition}/{column}")'


def inserted(sweep, table, point, condition):
    count = round(float(table[(point, condition)]["success"]) * 5)
    cell = f'[{count}]({sweep}/points.csv "= {point}&{condition}/success * 5")'
    return cell if count == 5 else f"**{cell}**"


def main():
    sweep = sys.argv[1]
    parameter, values, headers = SWEEPS[sweep]
    table = rows(sweep)
    points = [f"{parameter}={v}" for v in values]
    if headers is None:
        # missed frames: the count, time and effort at the rate swept, the effort's change
        low, high = points
        print(f"| {values[1]} of the frames missed | inserted / 5 | time s | effort N·s ({values[0]} → {values[1]}) |")
        print("|---|---:|---:|---:|")
        for c, name in NAMES.items():
            time = float(table[(high, c)]["time_s"])
            e0 = float(table[(low, c)]["effort_n_s"])
            e1 = float(table[(high, c)]["effort_n_s"])
            cells = [
                inserted(sweep, table, high, c),
                link(sweep, high, c, "time_s", f"{time:.1f}"),
                link(sweep, low, c, "effort_n_s", f"{e0:.0f}") + " → " + link(sweep, high, c, "effort_n_s", f"{e1:.0f}"),
            ]
            print(f"| {name} | " + " | ".join(cells) + " |")
        return
    print("| inserted / 5 | " + " | ".join(headers) + " |")
    print("|---|" + "---:|" * len(headers))
    for c, name in NAMES.items():
        print(f"| {name} | " + " | ".join(inserted(sweep, table, p, c) for p in points) + " |")


if __name__ == "__main__":
    main()
