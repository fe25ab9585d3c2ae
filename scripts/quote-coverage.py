#!/usr/bin/env python3
"""How many figures of each hand-written page in results/ are quoted (a link whose title starts
with `= `, checked by `vfbench verify`) and how many numbers are left as plain text.

    python3 scripts/quote-coverage.py            # one row per README, most plain numbers first

A plain number is any run of digits outside a quote, a code span, a fenced block and a link's
target: a run's figure not yet quoted, but also a setting, an equation or section number, a
paper's figure, a date or a seed. The count is an upper bound on what is left to quote, not a
list of it; results/README.md ("Figures quoted in the READMEs") says which kinds stay plain.
"""
import glob
import os
import re
import sys

QUOTE = re.compile(r'\[[^\]]*\]\([^"\n]*"= [^\n]*?"\)')
NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?")


def counts(text):
    quoted = len(QUOTE.findall(text))
    prose = QUOTE.sub("Q", text)
    prose = re.sub(r"```.*?```", "", prose, flags=re.S)
    prose = re.sub(r"`[^`\n]*`", "", prose)
    prose = re.sub(r"\]\([^)\s]*\)", "]", prose)
    return quoted, len(NUMBER.findall(prose))


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    pages = sorted(glob.glob(os.path.join(root, "results", "**", "README.md"), recursive=True))
    rows = []
    for page in pages:
        with open(page, encoding="utf-8") as f:
            quoted, plain = counts(f.read())
        rows.append((plain, quoted, os.path.relpath(page, root)))
    rows.sort(key=lambda r: (-r[0], r[2]))
    print("| page | quoted | plain numbers |")
    print("|---|---:|---:|")
    for plain, quoted, page in rows:
        print(f"| {page} | {quoted} | {plain} |")
    print(f"| all {len(rows)} | {sum(r[1] for r in rows)} | {sum(r[0] for r in rows)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
