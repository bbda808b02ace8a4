"""Rotation-map benchmark: the whole map of a part beside 50 independent design_jaws calls.

Run: .venv/bin/python benchmarks/bench_rotations.py [--instance instances/decagon-irregular.json]
     [--repeat 3] [--calls 50] [--profile]

Target (issue 20, on the reference machine): the whole map (``jawopt.feasible_rotations``,
default sampling) of the bundled 10-gon ≤ 1 s.  Measured in the same run, alternating:
the map (one AnalysisMemo across its θ_d, as it runs), and ``--calls`` independent
``design_jaws`` calls at θ_d spread evenly over (0, θ_max] (a fresh memo each, default
``top``) — what a user probing angle after angle pays.  ``--profile`` prints where the
map's time goes (cProfile, cumulative, the top entries).
"""

from __future__ import annotations

import argparse
import cProfile
import math
import pstats
import statistics
import time
from pathlib import Path

import jawopt
from jawopt.rotations import at_rotation

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instance", type=Path, default=ROOT / "instances" / "decagon-irregular.json")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--calls", type=int, default=50)
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args()
    inst = jawopt.load_instance(args.instance)
    jawopt.design_jaws(inst)  # imports and first-use caches out of the way
    theta_max = inst.canonical.exterior_angle(0)
    thetas = [theta_max * (k + 1) / args.calls for k in range(args.calls)]
    maps, calls, cpu_maps, cpu_calls = [], [], [], []
    m = None
    for _ in range(args.repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        m = jawopt.feasible_rotations(inst)
        maps.append(time.perf_counter() - t0)
        cpu_maps.append(time.process_time() - c0)
        t0, c0 = time.perf_counter(), time.process_time()
        found = sum(jawopt.design_jaws(at_rotation(inst, t)).found for t in thetas)
        calls.append(time.perf_counter() - t0)
        cpu_calls.append(time.process_time() - c0)
    assert m is not None
    name = inst.name or args.instance.stem
    ranges = ", ".join(f"{math.degrees(i.lo):.1f}–{math.degrees(i.hi):.1f}°" for i in m.intervals)
    print(f"{name} (n = {inst.part.n}), θ_max = {math.degrees(theta_max):.2f}°")
    print(
        f"  whole map          median {statistics.median(maps):6.3f} s  (runs: "
        f"{', '.join(f'{t:.3f}' for t in maps)}; {len(m.samples)} θ_d, "
        f"{sum(s.found for s in m.samples)} with a design; intervals: {ranges or 'none'})"
    )
    print(
        f"  {args.calls} design_jaws calls median {statistics.median(calls):6.3f} s  (runs: "
        f"{', '.join(f'{t:.3f}' for t in calls)}; {found} with a design)"
    )
    print(
        f"  CPU time (this process): map {statistics.median(cpu_maps):.3f} s, {args.calls} calls "
        f"{statistics.median(cpu_calls):.3f} s (wall above; the two differ when the machine is "
        "shared)"
    )
    per, single = statistics.median(maps) / len(m.samples), statistics.median(calls) / args.calls
    print(f"  per θ_d: map {1e3 * per:.1f} ms, single call {1e3 * single:.1f} ms")
    print(f"  target ≤ 1 s for the map: {'met' if statistics.median(maps) <= 1.0 else 'NOT met'}")
    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        jawopt.feasible_rotations(inst)
        prof.disable()
        pstats.Stats(prof).sort_stats("cumulative").print_stats(25)


if __name__ == "__main__":
    main()
