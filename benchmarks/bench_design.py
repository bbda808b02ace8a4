"""Design-engine benchmark: time per instance, the growth with n, cold-start CLI time.

Run: .venv/bin/python benchmarks/bench_design.py [--repeat R] [--sizes 8 16 32 64]

Targets (issue 5, on the reference machine): median ≤ 50 ms per bundled instance with
n ≤ 10, ≤ 1 s for n = 32, `jawopt solve` from a cold start ≤ 1.5 s for a 10-gon; the
fitted exponent of time vs n is compared with the paper's O(n³ log n).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.generate import random_instance

try:  # an engine before AnalysisMemo kept the analysis's answers in the process
    from jawopt.mechanics.feasible import clear_memo
except ImportError:  # each design_jaws call starts with a fresh memo

    def clear_memo() -> None:
        pass


ROOT = Path(__file__).resolve().parent.parent


def timed(inst, repeat: int) -> tuple[float, int]:
    """The median time of ``repeat`` designs of ``inst``, each a first design of the part
    (the analysis's memo of pushing and fall answers cleared before each), and the number
    of designs found."""
    times, found = [], 0
    for _ in range(repeat):
        clear_memo()
        t0 = time.perf_counter()
        r = design_jaws(inst)
        times.append(time.perf_counter() - t0)
        found = len(r.designs)
    return statistics.median(times), found


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 12, 16, 24, 32, 48, 64])
    ap.add_argument("--seeds", type=int, default=3, help="generated n-gons per size")
    args = ap.parse_args()
    small = []
    print("bundled instances with n <= 10:")
    for path in sorted((ROOT / "instances").glob("*.json")):
        inst = load_instance(path)
        if inst.part.n > 10:
            continue
        t, found = timed(inst, args.repeat)
        small.append(t)
        print(f"  {path.stem:<24} n = {inst.part.n:>2}  {t * 1e3:>8.0f} ms  {found} designs")
    print(
        f"  median over {len(small)} instances: {statistics.median(small) * 1e3:.0f} ms "
        "(target 50 ms)"
    )
    print(f"\ngenerated n-gons ({args.seeds} seeds per size, median time):")
    ns, ts = [], []
    for n in args.sizes:
        runs = [timed(random_instance(n, seed=1000 * n + k), 1) for k in range(args.seeds)]
        t = statistics.median(r[0] for r in runs)
        ns.append(n)
        ts.append(t)
        print(f"  n = {n:>3}  {t:>8.2f} s  designs per seed {[r[1] for r in runs]}")
    slope = np.polyfit(np.log(ns), np.log(ts), 1)[0]
    print(f"  fitted exponent of time vs n: {slope:.2f} (the paper: 3 plus a log factor)")
    ten = ROOT / "instances" / "decagon-irregular.json"
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "jawopt", "solve", str(ten)], check=True, capture_output=True
    )
    print(
        f"\n`jawopt solve` cold start on a 10-gon: {time.perf_counter() - t0:.2f} s (target 1.5 s)"
    )


if __name__ == "__main__":
    main()
