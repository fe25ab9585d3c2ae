#!/usr/bin/env python3
"""The perception variants beside the paper's rule, from the studies' summary.csv and the
robustness sweeps' points.csv: `python3 table.py [inserted|time|impulse|designs ...]` (from any folder)
prints the README's tables (all four by default).

Every count and time is written as a figure quoted from its file (a link that `vfbench verify`
checks, results/README.md); the row sums over the tracked designs are plain sums of the quoted
cells of their row, quoted from the trial records of the row's study (every tracked design's
insertions counted). A study that is not there (yet) is a dash."""
import csv
import functools
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DESIGNS = ["prob-multi-modal", "prob-visual-servoing", "constant-stiffness", "hard-switch", "scaled-sum", "multi-modal"]
NAMES = {
    "prob-multi-modal": "P = 2",
    "prob-visual-servoing": "P = 1",
    "constant-stiffness": "constant stiffness",
    "hard-switch": "ref. [7] hard switch",
    "scaled-sum": "ref. [15] scaled sum",
    "multi-modal": "ref. [3]",
}
# The designs that use the tracker (ref. [3] follows one programmed target, none of the
# variants changes it).
TRACKED = DESIGNS[:5]
# (name, the sweep folder and point of the paper's rule, the study folders' prefix)
CONDITIONS = [
    ("nothing wrong", "false_positives", "trial.corruption.false_positive_rate=0", "nominal"),
    ("phantoms 0.1", "false_positives", "trial.corruption.false_positive_rate=0.1", "false_positives"),
    ("missed frames 0.9", "missed_frames", "trial.corruption.missed_frame_rate=0.9", "missed_frames"),
    ("dim light", "lighting", "trial.lighting=dim", "dim"),
    ("board 5 mm off", "board_height", "trial.camera_calibration_error.board_height_m=0.005", "board_height"),
    ("camera 1° off", "camera_rotation", "trial.camera_calibration_error.camera_rotation_deg=[1,0,0]", "camera_rotation"),
]
# (name, the study folders' suffix; None: the committed sweeps under the paper's rule)
VARIANTS = [
    ("paper's rule", None),
    ("gate", "gated"),
    ("3 of 5", "3of5"),
    ("2 of 3 + gate", "2of3-gated"),
    ("3 of 5 + gate", "3of5-gated"),
    ("score + gate", "score-gated"),
    ("unseen target", "unseen"),
    ("3 of 5 + gate + unseen target", "3of5-gated-unseen"),
]


@functools.lru_cache(maxsize=None)
def rows(path, keys):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return {tuple(r[k] for k in keys): r for r in csv.DictReader(f)}


def cell(condition, variant, design, what):
    """(the quoted figure as Markdown, its value) or ("–", None)."""
    _, sweep, point, prefix = condition
    if variant[1] is None:
        source = f"../sweeps/{sweep}/points.csv"
        table = rows(os.path.join(HERE, source), ("point", "condition"))
        row = table and table.get((point, design))
        if row is None:
            return "–", None
        if what == "inserted":
            n = int(row["trials"])
            k = round(float(row["success"]) * n)
            return f'[{k}]({source} "= {point}&{design}/success * {n}")', k
        return f'[{float(row["time_s"]):.1f}]({source} "= {point}&{design}/time_s")', float(row["time_s"])
    source = f"{prefix}-{variant[1]}/summary.csv"
    table = rows(os.path.join(HERE, source), ("condition",))
    row = table and table.get((design,))
    if row is None:
        return "–", None
    if what == "inserted":
        k = int(row["inserted"])
        return f'[{k}]({source} "= {design}/inserted")', k
    if row["time_mean_s"] == "":
        return "–", None
    return f'[{float(row["time_mean_s"]):.1f}]({source} "= {design}/time_mean_s")', float(row["time_mean_s"])


def impulse(condition, variant, design):
    _, _, _, prefix = condition
    if variant[1] is None:
        return "–"
    source = f"{prefix}-{variant[1]}/summary.csv"
    table = rows(os.path.join(HERE, source), ("condition",))
    row = table and table.get((design,))
    if row is None or not row.get("false_fixture_impulse_mean_n_s"):
        return "–"
    return f'[{float(row["false_fixture_impulse_mean_n_s"]):.1f}]({source} "= {design}/false_fixture_impulse_mean_n_s")'


def records(condition, variant):
    """The trial records file of a row's study, relative to this folder."""
    _, sweep, point, prefix = condition
    if variant[1] is None:
        key, value = point.split("=", 1)
        value = value.replace("[", "_").replace("]", "_").replace(",", "_")
        return f"../sweeps/{sweep}/{key.rsplit('.', 1)[-1]}={value}/trials.jsonl"
    return f"{prefix}-{variant[1]}/trials.jsonl"


def inserted_table():
    print("| condition | rule | " + " | ".join(NAMES[d] for d in DESIGNS) + " | tracked designs, of 25 |")
    print("|---|---|" + "---:|" * (len(DESIGNS) + 1))
    for c in CONDITIONS:
        for v in VARIANTS:
            cells = [cell(c, v, d, "inserted") for d in DESIGNS]
            if all(value is None for _, value in cells):
                continue
            tracked = [value for (_, value), d in zip(cells, DESIGNS) if d in TRACKED]
            kept = ",".join(f"condition!={d}" for d in DESIGNS if d not in TRACKED)
            total = (
                "–"
                if any(t is None for t in tracked)
                else f'[{sum(tracked)}]({records(c, v)} "= {kept},metrics.success=true \\| count")'
            )
            print(f"| {c[0]} | {v[0]} | " + " | ".join(text for text, _ in cells) + f" | {total} |")


def time_table():
    print("| rule | " + " | ".join(NAMES[d] for d in DESIGNS) + " |")
    print("|---|" + "---:|" * len(DESIGNS))
    for v in VARIANTS:
        cells = [cell(CONDITIONS[0], v, d, "time") for d in DESIGNS]
        if all(value is None for _, value in cells):
            continue
        print(f"| {v[0]} | " + " | ".join(text for text, _ in cells) + " |")


def impulse_table():
    print("| condition | rule | " + " | ".join(NAMES[d] for d in DESIGNS) + " |")
    print("|---|---|" + "---:|" * len(DESIGNS))
    for c in CONDITIONS:
        for v in VARIANTS:
            cells = [impulse(c, v, d) for d in DESIGNS]
            if all(x == "–" for x in cells):
                continue
            print(f"| {c[0]} | {v[0]} | " + " | ".join(cells) + " |")


def designs_table():
    """The designs study (45 trials a design) under the paper's rule and with the variants together."""
    paper, robust = "../designs/study/summary.csv", "../designs/robust/summary.csv"
    a = rows(os.path.join(HERE, paper), ("condition",)) or {}
    b = rows(os.path.join(HERE, robust), ("condition",)) or {}
    columns = [("inserted", "inserted", 0), ("time_mean_s", "time mean s", 1), ("effort_mean_n_s", "effort mean N·s", 1), ("jams_per_trial", "jams / trial", 2)]
    print("| design | " + " | ".join(f"{name}: paper's rule → variants" for _, name, _ in columns) + " | false-fixture impulse N·s (variants) |")
    print("|---|" + "---:|" * (len(columns) + 1))
    for d in TRACKED:
        ra, rb = a.get((d,)), b.get((d,))
        def q(source, row, column, digits):
            if row is None or row[column] == "":
                return "–"
            v = float(row[column])
            text = f"{v:.{digits}f}"
            return f'[{text}]({source} "= {d}/{column}")' + (f"/{row['trials']}" if column == "inserted" else "")
        cells = [f"{q(paper, ra, c, k)} → {q(robust, rb, c, k)}" for c, _, k in columns]
        cells.append(q(robust, rb, "false_fixture_impulse_mean_n_s", 1))
        print(f"| {NAMES[d]} | " + " | ".join(cells) + " |")


TABLES = {"inserted": inserted_table, "time": time_table, "impulse": impulse_table, "designs": designs_table}
for name in sys.argv[1:] or list(TABLES):
    TABLES[name]()
    print()
