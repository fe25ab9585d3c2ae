#!/usr/bin/env python3
"""The README's held-out table from tune.json and the held-out studies' trials.jsonl, every
figure a quoted link (checked by `vfbench verify`; results/README.md):
`python3 results/tuning/table.py` prints it."""
import json
import os

here = os.path.dirname(os.path.abspath(__file__))
MEASURES = [("success", "inserted", 2, 3), ("time", "time s", 1, 2), ("effort", "effort N·s", 1, 2), ("jams", "jams / trial", 2, 3)]


def q(value, pointer, decimals, sign=False):
    text = f"{value:+.{decimals}f}" if sign else f"{value:.{decimals}f}"
    return f'[{text}](tune.json "= {pointer}")'


def inserted(folder):
    with open(os.path.join(here, "held_out", folder, "trials.jsonl")) as f:
        records = [json.loads(line) for line in f if line.strip()]
    kept = [r for r in records if r["condition"] == "prob-multi-modal"]
    n_in = sum(1 for r in kept if r["metrics"]["success"])
    src = f"held_out/{folder}/trials.jsonl"
    return f'[{n_in}]({src} "= condition=prob-multi-modal,metrics.success=true \\| count")/[{len(kept)}]({src} "= condition=prob-multi-modal \\| count")'


def main():
    with open(os.path.join(here, "tune.json")) as f:
        held_out = json.load(f)["held_out"]
    print("| P = 2, held out (45 trials) | hand-set | tuned | tuned − hand-set |")
    print("|---|---|---|---|")
    for name, label, decimals, mc_decimals in MEASURES:
        i, row = next((i, r) for i, r in enumerate(held_out) if r["measure"] == name)
        p = f"/held_out/{i}"
        cells = []
        for k, column in enumerate(["hand_set", "tuned", "difference"]):
            v = row[column]
            sign = column == "difference"
            cell = f'{q(v[0], f"{p}/{column}/0", decimals, sign)} [{q(v[1], f"{p}/{column}/1", decimals)}, {q(v[2], f"{p}/{column}/2", decimals)}] ± {q(row["mc_error"][k], f"{p}/mc_error/{k}", mc_decimals)}'
            if name == "success" and column != "difference":
                cell = inserted("hand_set" if column == "hand_set" else "tuned") + ", " + cell
            cells.append(cell)
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
