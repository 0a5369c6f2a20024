#!/usr/bin/env python3
"""Instructions and memory traffic per element-step of each function of the DEM step,
from cachegrind: deterministic figures for an optimisation of the DEM core, where the
wall times of this VM swing by up to 1.5x between identical runs (tests/bench/RESULTS.md).

  python3 tests/bench/profile_dem.py [--bench build/tests/bench/bench_dem_lattice]
                                     [--side 224] [--ll-mb 16] [--top 16]
                                     [--more "0 1"]

Runs bench_dem_lattice under cachegrind twice (5 and 25 timed steps after its 5 warm-up
steps, both plane states) and prints the difference per element-step, so that the
set-up drops out:
  Ir     instructions (valgrind runs the AVX2 clones of the vector kernels, not AVX-512)
  LL B   bytes of last-level-cache misses (64 per missed line, reads and writes) of a
         simulated last-level cache of --ll-mb MB: what the step moves from memory.
         Write-backs are not counted.
Not a test: needs valgrind (apt-get install valgrind).
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile


def parse(path):
    events, totals, fn = None, {}, None
    with open(path) as f:
        for line in f:
            if line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("fn="):
                fn = line[3:].strip()
            elif fn and line[:1].isdigit():
                v = [int(x) for x in line.split()[1:]]
                v += [0] * (len(events) - len(v))
                old = totals.get(fn, [0] * len(events))
                totals[fn] = [a + b for a, b in zip(old, v)]
    return events, totals


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench", default="build/tests/bench/bench_dem_lattice")
    ap.add_argument("--side", type=int, default=224, help="lattice side (224: 50,176 elements)")
    ap.add_argument("--more", default="", help="bench_dem_lattice's arguments after the steps "
                    "(periodic_y, sequential)")
    ap.add_argument("--ll-mb", type=int, default=16, help="simulated last-level cache, MB")
    ap.add_argument("--top", type=int, default=16, help="functions to list")
    a = ap.parse_args()
    if shutil.which("valgrind") is None:
        sys.exit("profile_dem.py: valgrind not found (apt-get install valgrind)")
    if not os.access(a.bench, os.X_OK):
        sys.exit(f"profile_dem.py: no benchmark at {a.bench} (build first, or --bench PATH)")
    steps = (5, 25)
    with tempfile.TemporaryDirectory() as tmp:
        procs = []
        for s in steps:
            out = os.path.join(tmp, f"cg_{s}.out")
            cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=yes",
                   f"--LL={a.ll_mb * 1024 * 1024},16,64", f"--cachegrind-out-file={out}",
                   a.bench, str(a.side), str(s)] + a.more.split()
            procs.append(subprocess.Popen(cmd, stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL))
        for p in procs:
            if p.wait() != 0:
                sys.exit(f"profile_dem.py: cachegrind failed ({' '.join(p.args)})")
        ev, t0 = parse(os.path.join(tmp, f"cg_{steps[0]}.out"))
        _, t1 = parse(os.path.join(tmp, f"cg_{steps[1]}.out"))
    i = {e: k for k, e in enumerate(ev)}
    element_steps = (steps[1] - steps[0]) * 2 * a.side * a.side
    rows = []
    for fn, v1 in t1.items():
        v0 = t0.get(fn, [0] * len(ev))
        d = [x - y for x, y in zip(v1, v0)]
        rows.append((d[i["Ir"]] / element_steps,
                     64.0 * (d[i["DLmr"]] + d[i["DLmw"]]) / element_steps, fn))
    ir = sum(r[0] for r in rows)
    ll = sum(r[1] for r in rows)
    print(f"{a.bench}, {a.side}x{a.side} lattice, LL {a.ll_mb} MB: "
          f"{ir:.0f} instructions and {ll:.0f} bytes from memory per element-step")
    print(f"{'Ir':>8} {'LL B':>8}  function")
    for r in sorted(rows, key=lambda r: -(r[0] + r[1]))[:a.top]:
        print(f"{r[0]:8.1f} {r[1]:8.1f}  {r[2][:90]}")


if __name__ == "__main__":
    main()
