#!/usr/bin/env python3
"""Compares the metrics of two studies' trials.jsonl, trial by trial (wall-clock costs aside).

    python3 scripts/compare_trials.py OLD/trials.jsonl NEW/trials.jsonl

Reads both record layouts: format 1 (metrics at the top level of each record) and format 2
(metrics under "metrics"). Prints every metric that differs and exits 1 if any does; metrics
present in only one file (added later) are listed once, not counted as differences.
"""
import json
import sys

PLAN = {"id", "participant", "condition", "block", "run", "participant_seed", "seed"}
NOT_METRICS = {"costs", "wall_time_s", "failure"}


def metrics(record):
    if "metrics" in record:
        m = dict(record["metrics"] or {})
        if record.get("failure"):
            m["failure"] = record["failure"]
        return m
    return {k: v for k, v in record.items() if k not in PLAN | NOT_METRICS}


def load(path):
    with open(path) as f:
        records = [json.loads(line) for line in f if line.strip()]
    return {r["id"]: (r, metrics(r)) for r in records}


def main(old_path, new_path):
    old, new = load(old_path), load(new_path)
    differences, only = 0, set()
    for tid in sorted(set(old) | set(new)):
        if tid not in old or tid not in new:
            print(f"{tid}: only in {'new' if tid in new else 'old'}")
            differences += 1
            continue
        (ro, mo), (rn, mn) = old[tid], new[tid]
        for key in ("participant_seed", "seed", "condition", "block", "run"):
            if ro[key] != rn[key]:
                print(f"{tid}: plan {key} {ro[key]} != {rn[key]}")
                differences += 1
        for key in sorted(set(mo) | set(mn)):
            if key not in mo or key not in mn:
                only.add((key, "new" if key in mn else "old"))
            elif mo[key] != mn[key]:
                print(f"{tid}: {key} {mo[key]!r} != {mn[key]!r}")
                differences += 1
    for key, side in sorted(only):
        print(f"metric {key}: only in the {side} file")
    print(f"{len(set(old) & set(new))} trials compared, {differences} differences")
    return 1 if differences else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
