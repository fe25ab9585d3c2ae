"""Reference values for vfbench's statistics (report/src/stats.rs), computed with pingouin
(two-way repeated-measures ANOVA, Greenhouse-Geisser) and scipy (Friedman, Wilcoxon).

Run from the repository root:  python3 results/reference/stats_reference.py
Writes results/reference/stats_input.csv and results/reference/stats_reference.json, which
report/tests/stats_reference.rs reads. Versions used are recorded in the JSON.
"""
import json

import numpy as np
import pandas as pd
import pingouin as pg
import scipy
import scipy.stats as st

rng = np.random.default_rng(20241)
rows = []
fixtures = ["prob-multi-modal", "prob-visual-servoing", "multi-modal"]
for s in range(15):
    subject = rng.lognormal(0.0, 0.4)
    for i, fx in enumerate(fixtures):
        # A fixture effect, a practice effect over runs, and an interaction for one fixture, with
        # per-cell noise whose spread differs between fixtures (so that sphericity fails).
        for r in range(3):
            value = 20.0 * subject + [0.0, 2.0, -3.0][i] - 1.5 * r + (2.0 * r if i == 2 else 0.0)
            value += rng.normal(0.0, [2.0, 6.0, 3.0][i])
            rows.append({"subject": s, "fixture": fx, "run": r + 1, "y": round(value, 6)})
df = pd.DataFrame(rows)
df.to_csv("results/reference/stats_input.csv", index=False)

aov = pg.rm_anova(data=df, dv="y", within=["fixture", "run"], subject="subject", effsize="np2", detailed=True)
anova = []
for _, a in aov.iterrows():
    anova.append({
        "source": a["Source"], "ss": a["SS"], "df1": float(a["ddof1"]), "df2": float(a["ddof2"]),
        "f": a["F"], "p_unc": a["p_unc"], "p_gg": a["p_GG_corr"], "eps": a["eps"], "np2": a["np2"],
    })

wide = df.groupby(["subject", "fixture"])["y"].mean().unstack()[fixtures]
fr = st.friedmanchisquare(*[wide[f].to_numpy() for f in fixtures])
pairs = []
for i in range(3):
    for j in range(i + 1, 3):
        w = st.wilcoxon(wide[fixtures[i]], wide[fixtures[j]])
        pairs.append({"a": fixtures[i], "b": fixtures[j], "t": float(w.statistic), "p": float(w.pvalue)})
# Ties (values rounded to whole seconds) take scipy's normal approximation.
rounded = wide.round(0)
fr_ties = st.friedmanchisquare(*[rounded[f].to_numpy() for f in fixtures])
w_ties = st.wilcoxon(rounded[fixtures[0]], rounded[fixtures[1]])

out = {
    "versions": {"pingouin": pg.__version__, "scipy": scipy.__version__, "numpy": np.__version__},
    "anova": anova,
    "friedman": {"chi2": float(fr.statistic), "p": float(fr.pvalue)},
    "wilcoxon": pairs,
    "rounded": {
        "friedman": {"chi2": float(fr_ties.statistic), "p": float(fr_ties.pvalue)},
        "wilcoxon_0_1": {"t": float(w_ties.statistic), "p": float(w_ties.pvalue)},
    },
}
with open("results/reference/stats_reference.json", "w") as f:
    json.dump(out, f, indent=2)
print(json.dumps(out, indent=2))
