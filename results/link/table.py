#!/usr/bin/env python3
"""The README's tables from each study's summary.csv, every figure a quoted link (checked by
`vfbench verify`; results/README.md): `python3 table.py` (from any folder)."""
import csv
import os

here = os.path.dirname(os.path.abspath(__file__))
LOSSY = "0.6 s, jitter 20 ms, 5 % loss in bursts of 10"
POINTS = [
    ("undelayed", "no link", "–"),
    ("rtt-0.1-plain", "0.1 s", "plain"),
    ("rtt-0.1-tdpa", "0.1 s", "TDPA"),
    ("rtt-0.1-wave", "0.1 s", "wave"),
    ("rtt-0.3-tdpa", "0.3 s", "TDPA"),
    ("rtt-0.3-wave", "0.3 s", "wave"),
    ("geo-relay-plain", "0.6 s (geo-relay)", "plain"),
    ("geo-relay-tdpa", "0.6 s (geo-relay)", "TDPA"),
    ("geo-relay-wave", "0.6 s (geo-relay)", "wave"),
    ("geo-relay-lossy-tdpa", LOSSY, "TDPA"),
    ("geo-relay-lossy-wave", LOSSY, "wave"),
    ("geo-relay-lossy-wave-zero", LOSSY, "wave, a missing wave zero"),
    ("tdrss-tdpa", "1.0 s (TDRSS)", "TDPA"),
    ("tdrss-wave", "1.0 s (TDRSS)", "wave"),
    ("rotex-tdpa", "7.0 s (ROTEX)", "TDPA"),
    ("rotex-wave", "7.0 s (ROTEX)", "wave"),
    ("rotex-tdpa-predictive", "7.0 s (ROTEX), predictive display", "TDPA"),
    ("rotex-wave-predictive", "7.0 s (ROTEX), predictive display", "wave"),
    ("rotex-tdpa-predictive-contact", "7.0 s (ROTEX), predictive display knowing contact", "TDPA"),
    ("rotex-wave-predictive-contact", "7.0 s (ROTEX), predictive display knowing contact", "wave"),
]
CONDITIONS = ["prob-multi-modal", "prob-visual-servoing", "multi-modal"]
_cache = {}


def rows(point):
    if point not in _cache:
        with open(os.path.join(here, point, "summary.csv")) as f:
            _cache[point] = {r["condition"]: r for r in csv.DictReader(f)}
    return _cache[point]


def link(value, source, key, column, decimals, scale=None):
    """A cell's value as a quoted figure: rounded to `decimals`, linked to `source` with the
    selector KEY/COLUMN (times `scale`); – for an empty cell."""
    if value == "":
        return "–"
    v = float(value) * (scale or 1)
    text = f"{v:.{decimals}f}"
    if float(text) == 0.0:
        text = f"{0.0:.{decimals}f}"
    selector = f"{key}/{column}" + (f" * {scale}" if scale else "")
    return f'[{text}]({source} "= {selector}")'


def q(point, condition, column, decimals, scale=None):
    return link(rows(point)[condition][column], f"{point}/summary.csv", condition, column, decimals, scale)


def inserted(point, condition):
    r = rows(point)[condition]
    return f'[{r["inserted"]}]({point}/summary.csv "= {condition}/inserted")/{r["trials"]}'


def table(title, cell):
    print(f"| link | coupling | {' | '.join(CONDITIONS)} |")
    print("|---|---|" + "---:|" * len(CONDITIONS))
    for point, link, coupling in POINTS:
        if not os.path.exists(os.path.join(here, point, "summary.csv")):
            continue
        print(f"| {link} | {coupling} | " + " | ".join(cell(point, c) for c in CONDITIONS) + " |")
    print()


print("Inserted / trials, and the mean manipulation time over the inserted (s):\n")
table("inserted", lambda p, c: f"{inserted(p, c)}, {q(p, c, 'time_mean_s', 1)}")
print("The channel's least energy over the condition's trials (J; below zero it gave out energy it had not taken in), and the peak contact force's median (N):\n")
table(
    "energy",
    lambda p, c: ("–" if p == "undelayed" else q(p, c, "link_min_network_energy_j", 1)) + f", {q(p, c, 'peak_contact_median_n', 0)}",
)
print("The drift between the commanded and the remote pose (mm: the trials' means averaged, the largest at a trial's end) and the passivity controllers' activations per trial (none with the plain coupling or wave variables):\n")
table(
    "drift",
    lambda p, c: "–"
    if p == "undelayed"
    else f"{q(p, c, 'link_drift_mean_m', 1, 1000)}, {q(p, c, 'link_drift_final_max_m', 1, 1000)}; {q(p, c, 'link_controller_activations_mean', 0)}",
)


# The sweeps (`vfbench link`, sweep/ and sweep-designs/): inserted / trials and mean time per
# point, from FOLDER/points.csv (a row per point and condition; quoted as POINT&CONDITION/COLUMN).
DESIGNS = ["constant-stiffness", "likelihood-library", "hard-switch", "scaled-sum"]


def sweep_table(folder, conditions):
    path = os.path.join(here, folder, "points.csv")
    if not os.path.exists(path):
        return
    with open(path) as f:
        rows = list(csv.DictReader(f))
    source = f"{folder}/points.csv"

    def sq(r, column, decimals, scale=None):
        return link(r[column], source, f"{r['point']}&{r['condition']}", column, decimals, scale)

    by = {(r["point"], r["condition"]): r for r in rows}
    channels = []
    for r in rows:
        if r["channel"] and r["channel"] not in channels:
            channels.append(r["channel"])
    for channel in channels:
        print(f"{folder}, {channel} channel: inserted / trials and the mean time over the inserted (s); the channel's least energy (J) and the mean drift (mm):\n")
        print(f"| coupling | round trip s | {' | '.join(conditions)} | least energy J | drift mm |")
        print("|---|---:|" + "---:|" * (len(conditions) + 2))
        points = []
        for r in rows:
            if r["channel"] == channel and r["point"] not in points:
                points.append(r["point"])
        for p in points:
            first = by[(p, conditions[0])]
            cells = []
            for c in conditions:
                r = by[(p, c)]
                cells.append(f'{sq(r, "inserted", 0)}/{r["trials"]}, {sq(r, "time_s", 1)}')
            energy = "; ".join(sq(by[(p, c)], "min_network_energy_j", 1) for c in conditions)
            drift = "; ".join(sq(by[(p, c)], "drift_m", 1, 1000) for c in conditions)
            print(f'| {first["coupling"]} | {first["round_trip_s"]} | ' + " | ".join(cells) + f" | {energy} | {drift} |")
        print()


sweep_table("sweep", CONDITIONS)
sweep_table("sweep-designs", DESIGNS)


# The fixtures on the operator's side (operator-side/, operator-input/): inserted / trials and the
# mean drift (mm) per point, from each folder's points.csv.
for folder in ["operator-side", "operator-input"]:
    path = os.path.join(here, folder, "points.csv")
    if not os.path.exists(path):
        continue
    with open(path) as f:
        side_rows = list(csv.DictReader(f))
    by = {(r["point"], r["condition"]): r for r in side_rows}
    source = f"{folder}/points.csv"
    print(f"{folder}: inserted / trials, and the mean drift (mm):\n")
    print(f"| coupling | round trip s | {' | '.join(CONDITIONS)} | drift mm |")
    print("|---|---:|" + "---:|" * (len(CONDITIONS) + 1))
    points = []
    for r in side_rows:
        if r["channel"] and r["point"] not in points:
            points.append(r["point"])
    for p in points:
        first = by[(p, CONDITIONS[0])]
        key = lambda c: f"{p}&{c}"
        cells = [f'{link(by[(p, c)]["inserted"], source, key(c), "inserted", 0)}/{by[(p, c)]["trials"]}' for c in CONDITIONS]
        drift = "; ".join(link(by[(p, c)]["drift_m"], source, key(c), "drift_m", 1, 1000) for c in CONDITIONS)
        print(f'| {first["coupling"]} | {first["round_trip_s"]} | ' + " | ".join(cells) + f" | {drift} |")
    print()
