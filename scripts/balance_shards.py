#!/usr/bin/env python3
"""Splits the GoogleTest suite into N shards of about equal time, for
scripts/sanitize: gtest's own sharding deals tests out by index, which left
one ASan shard at 809 s and the other at 451 s.

  balance_shards.py COSTS N < (fleetmap_tests --gtest_list_tests output)

prints N lines, each a --gtest_filter value. COSTS holds "ms name" lines,
from a run without --gtest_brief (tests it does not name count 2 s). The
tests of a suite whose fixture is made once per process (SHARED) go to one
shard together, so that the fixture is made once.
"""
import sys

SHARED = ("MosaicRun.",)
DEFAULT_MS = 2000


def listed_tests(lines):
    suite = None
    for line in lines:
        line = line.rstrip("\n")
        if not line or line.startswith("Running main()"):
            continue
        if not line.startswith(" "):
            suite = line.split("#")[0].strip()
        else:
            yield suite + line.split("#")[0].strip()


def main():
    costs_path, shards = sys.argv[1], int(sys.argv[2])
    costs = {}
    with open(costs_path) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                ms, name = line.split(None, 1)
                costs[name.strip()] = int(ms)
    units = {}
    for test in listed_tests(sys.stdin):
        key = next((s for s in SHARED if test.startswith(s)), test)
        names, ms = units.get(key, ([], 0))
        units[key] = (names + [test], ms + costs.get(test, DEFAULT_MS))
    bins = [([], 0) for _ in range(shards)]
    for names, ms in sorted(units.values(), key=lambda u: -u[1]):
        i = min(range(shards), key=lambda k: bins[k][1])
        bins[i] = (bins[i][0] + names, bins[i][1] + ms)
    for names, _ in bins:
        print(":".join(names) if names else "-*")


main()
