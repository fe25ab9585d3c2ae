#!/usr/bin/env python3
"""The README's table from flexibility.json, every figure a quoted link (checked by `vfbench
verify`; results/README.md): `python3 results/flexibility/table.py` prints it."""
import json
import os

here = os.path.dirname(os.path.abspath(__file__))


def quote(value, pointer, decimals):
    if value is None:
        return "–"
    return f'[{value:.{decimals}f}](flexibility.json "= {pointer}")'


def main():
    with open(os.path.join(here, "flexibility.json")) as f:
        rows = json.load(f)["rows"]
    print("| settings | condition | inserted | success 95 % CI | time after switch mean s | 95 % CI | median s | jams / trial | by target | how the others ended |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---|---|")
    for i, r in enumerate(rows):
        p = f"/rows/{i}"
        by = ", ".join(
            f'{t} {quote(n, f"{p}/inserted_by_target/{k}/1", 0)}/{quote(m, f"{p}/inserted_by_target/{k}/2", 0)}'
            for k, (t, n, m) in enumerate(r["inserted_by_target"])
        )
        others = ", ".join(f'{how} × {quote(n, f"{p}/failures/{k}/1", 0)}' for k, (how, n) in enumerate(r["failures"])) or "–"
        cells = [
            f'{quote(r["inserted"], p + "/inserted", 0)}/{quote(r["trials"], p + "/trials", 0)}',
            f'[{quote(r["success_ci"][0], p + "/success_ci/0", 2)}, {quote(r["success_ci"][1], p + "/success_ci/1", 2)}]',
            quote(r["time_after_switch_mean_s"], p + "/time_after_switch_mean_s", 1),
            f'[{quote(r["time_after_switch_ci_s"][0], p + "/time_after_switch_ci_s/0", 1)}, {quote(r["time_after_switch_ci_s"][1], p + "/time_after_switch_ci_s/1", 1)}]',
            quote(r["time_after_switch_median_s"], p + "/time_after_switch_median_s", 1),
            quote(r["jams_per_trial"], p + "/jams_per_trial", 2),
            by,
            others,
        ]
        print(f'| {r["variant"]} | {r["condition"]} | ' + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
