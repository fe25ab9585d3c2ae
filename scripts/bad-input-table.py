#!/usr/bin/env python3
"""Checks README.md's bad-input table: its rows are numbered 1..N with N the count its heading
states, and every row names at least one test as `path::function`, each a function of that file
marked #[test]. The test column is then a list a reviewer can open, not a file name to search.
Whether a test asserts the message its row states is read by people; this checks that the
test it names is there and is a test."""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"


def is_test(path: Path, function: str) -> bool:
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        if re.match(rf"\s*(pub )?fn {re.escape(function)}\(", line):
            # #[test] above it, past doc comments and other attributes.
            j = i - 1
            while j >= 0 and re.match(r"\s*(///|#\[)", lines[j]):
                if re.match(r"\s*#\[test\]", lines[j]):
                    return True
                j -= 1
            return False
    return False


def main() -> int:
    text = README.read_text()
    heading = re.search(r"^### Bad input: (\d+) classes", text, re.M)
    if not heading:
        print("README.md: no '### Bad input: N classes' heading")
        return 1
    section = text[heading.end():].split("\n## ", 1)[0]
    problems = []
    numbers = []
    for row in re.findall(r"^\| (\d+) \|.*$", section, re.M):
        numbers.append(int(row))
    for line in re.findall(r"^\| \d+ \|.*$", section, re.M):
        number = int(line.split("|")[1])
        cells = [c.strip() for c in line.strip().strip("|").split(" | ")]
        named = re.findall(r"`([^`]+)::([A-Za-z0-9_]+)`", cells[-1])
        if not named:
            problems.append(f"row {number}: names no test as `path::function`")
        for path, function in named:
            file = ROOT / path
            if not file.is_file():
                problems.append(f"row {number}: {path} is not a file")
            elif not is_test(file, function):
                problems.append(f"row {number}: {path} has no #[test] fn {function}")
    stated = int(heading.group(1))
    if numbers != list(range(1, stated + 1)):
        problems.append(f"the rows are numbered {numbers}, the heading states {stated} classes")
    for p in problems:
        print(f"README.md bad-input table: {p}")
    if not problems:
        print(f"README.md bad-input table: {stated} rows, every named test is a #[test] of its file")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
