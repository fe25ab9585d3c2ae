#!/usr/bin/env python3
"""The slowest tests and the time per test binary, from cargo-nextest's JUnit report.

usage: slowest-tests.py JUNIT.xml [N]   (scripts/test.sh: target/nextest/ci/junit.xml, N = 20)
Each test runs in its own process, so a binary's time is the sum of its tests' (CPU-seconds of
one core each; two run at a time on this 2-core machine).
"""
import collections
import sys
import xml.etree.ElementTree as ET


def main() -> int:
    path = sys.argv[1]
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    root = ET.parse(path).getroot()
    tests = []
    for suite in root.iter("testsuite"):
        for case in suite.iter("testcase"):
            tests.append((float(case.get("time", "0")), suite.get("name", "?"), case.get("name", "?")))
    per_binary = collections.Counter()
    for seconds, binary, _ in tests:
        per_binary[binary] += seconds
    total = sum(t for t, _, _ in tests)
    print(f"{len(tests)} tests, {total:.0f} s of test time in all")
    print(f"slowest {count} tests:")
    for seconds, binary, name in sorted(tests, reverse=True)[:count]:
        print(f"  {seconds:7.1f} s  {binary} {name}")
    print("per binary:")
    for binary, seconds in per_binary.most_common():
        print(f"  {seconds:7.1f} s  {binary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
