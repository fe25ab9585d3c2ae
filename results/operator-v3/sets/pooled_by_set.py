"""Every study seed of this folder pooled per trajectory fixture set: inserted / trials and mean
manipulation time (s) over the inserted, per condition, as a markdown table.

Run from the repository root: python3 results/operator-v3/sets/pooled_by_set.py
Reads study.json (for the number of sets) and trials.jsonl of every complete study folder here
and of results/study (study seed 1, the default study, which was sets/study until it became the
default);
participant p uses set ((p - 1) mod N) + 1 (trial/src/fixture_sets.rs).
"""
import glob
import json
import os
import statistics

HERE = os.path.dirname(os.path.abspath(__file__))
CONDITIONS = ["prob-multi-modal", "multi-modal", "prob-visual-servoing", "no-fixture"]
USES_FIXTURE = {"prob-multi-modal": "towards E", "multi-modal": "towards F"}


def complete_studies():
    for folder in [os.path.join(HERE, "..", "..", "study")] + sorted(glob.glob(os.path.join(HERE, "*"))):
        manifest = os.path.join(folder, "study.json")
        if not os.path.exists(manifest):
            continue
        with open(manifest) as f:
            study = json.load(f)
        with open(os.path.join(folder, "trials.jsonl")) as f:
            records = [json.loads(line) for line in f if line.strip()]
        if len(records) == len(study["plan"]):
            yield study, records


def main():
    studies = sorted(complete_studies(), key=lambda s: s[0]["config"]["seed"])
    sets = {s["config"]["trajectory_fixture_sets"] for s, _ in studies}
    assert len(sets) == 1, f"studies with different numbers of sets: {sets}"
    n = sets.pop()
    seeds = ", ".join(str(s["config"]["seed"]) for s, _ in studies)
    print(f"{len(studies)} study seeds ({seeds}), {n} sets\n")
    print("| condition | trajectory fixture | " + " | ".join(f"set {k}" for k in range(1, n + 1)) + " |")
    print("|---|---|" + "---:|" * n)
    for c in CONDITIONS:
        cells = []
        for k in range(1, n + 1):
            trials = [r for _, rs in studies for r in rs if r["condition"] == c and (r["participant"] - 1) % n + 1 == k]
            times = [r["metrics"]["manipulation_time_s"] for r in trials if r["metrics"] and r["metrics"]["success"]]
            mean = f"{statistics.mean(times):.1f}" if times else "–"
            cells.append(f"{len(times)}/{len(trials)}, {mean}")
        print(f"| {c} | {USES_FIXTURE.get(c, '–')} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
