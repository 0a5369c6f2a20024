#!/usr/bin/env python3
"""Wall-time comparison of two bench_dem_lattice binaries, run in alternation, with their
state hashes checked: the protocol of tests/bench/RESULTS.md for this VM, where identical
runs swing by up to 1.5x (steal time), so that only alternating rounds and robust
statistics (median, mean of the best three) say anything about a change below ~10 %.

  python3 tests/bench/compare_walls.py OLD NEW [--args "224 200"] [--rounds 6]

Prints, for each plane state, each binary's best, mean of the best three and median
element-steps per second, the ratio NEW / OLD of the medians and of the best-three
means, and whether the state hashes agree (an optimisation that must not change results
keeps them). Not a test: it measures, it asserts nothing.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys

LINE = re.compile(r"^(plane st\w+): .* ([0-9.e+]+) element-steps/s.*state hash ([0-9a-f]+)")


def run(binary, args):
    out = subprocess.run([binary] + args, capture_output=True, text=True, check=True).stdout
    rows = {}
    for line in out.splitlines():
        m = LINE.match(line)
        if m:
            rows[m.group(1)] = (float(m.group(2)), m.group(3))
    if not rows:
        sys.exit(f"compare_walls.py: no 'element-steps/s ... state hash' line from {binary}")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--args", default="224 200", help="bench_dem_lattice's arguments")
    ap.add_argument("--rounds", type=int, default=6, help="alternating rounds (>= 3)")
    a = ap.parse_args()
    if a.rounds < 3:
        sys.exit("compare_walls.py: --rounds must be >= 3 (the best three are averaged)")
    for b in (a.old, a.new):
        if not os.access(b, os.X_OK):
            sys.exit(f"compare_walls.py: {b} is not an executable")
    rates = {a.old: {}, a.new: {}}
    hashes = {a.old: {}, a.new: {}}
    for r in range(a.rounds):
        for b in (a.old, a.new):
            for state, (rate, h) in run(b, a.args.split()).items():
                rates[b].setdefault(state, []).append(rate)
                hashes[b].setdefault(state, set()).add(h)
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    for state in rates[a.old]:
        print(state)
        stats = {}
        for name, b in (("old", a.old), ("new", a.new)):
            v = sorted(rates[b].get(state, []))
            if not v:
                sys.exit(f"compare_walls.py: {b} printed no '{state}' line")
            stats[name] = (v[-1], statistics.mean(v[-3:]), statistics.median(v))
            print(f"  {name}: best {v[-1]:.3g}, best three {stats[name][1]:.3g}, "
                  f"median {stats[name][2]:.3g} element-steps/s ({len(v)} runs)")
        print(f"  new / old: medians x{stats['new'][2] / stats['old'][2]:.3f}, "
              f"best three x{stats['new'][1] / stats['old'][1]:.3f}")
        same = hashes[a.old][state] == hashes[a.new].get(state) and len(hashes[a.old][state]) == 1
        print(f"  state hashes: {'the same' if same else 'DIFFER'} "
              f"({', '.join(sorted(hashes[a.old][state]))} / "
              f"{', '.join(sorted(hashes[a.new].get(state, set())))})")


if __name__ == "__main__":
    main()
