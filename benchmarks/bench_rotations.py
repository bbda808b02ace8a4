"""Rotation-map benchmark: the whole map of a part beside 50 independent design_jaws calls.

Run: .venv/bin/python benchmarks/bench_rotations.py [--instance instances/decagon-irregular.json]
     [--repeat 3] [--calls 50] [--profile] [--against OLD_ROTATIONS.py]

Target (issue 20, on the reference machine): the whole map (``jawopt.feasible_rotations``,
default sampling) of the bundled 10-gon ≤ 1 s.  Measured in the same run, alternating:
the map (one AnalysisMemo across its θ_d, as it runs), and ``--calls`` independent
``design_jaws`` calls at θ_d spread evenly over (0, θ_max] (a fresh memo each, default
``top``) — what a user probing angle after angle pays.  The compiled kernels are switched
on before the rounds (their loading, ~0.5 s once per process, is not timed; an engine
without them has nothing to switch on).  ``--profile`` prints where the
map's time goes (cProfile, cumulative, the top entries).

``--against FILE`` times another version of ``src/jawopt/rotations.py`` side by side (its
``feasible_rotations``, loaded from FILE, taking turns with the current one in every round;
the machine's speed drifts by ±30 %, so only figures of one run compare), for example the
committed one: ``git show HEAD:src/jawopt/rotations.py > /tmp/rotations_head.py``.
"""

from __future__ import annotations

import argparse
import cProfile
import importlib.util
import math
import pstats
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import jawopt
from jawopt.rotations import at_rotation

ROOT = Path(__file__).resolve().parent.parent


def load_rotations(path: Path) -> Any:
    """The module of another rotations.py (it imports the engine from ``jawopt``)."""
    spec = importlib.util.spec_from_file_location("jawopt_rotations_against", path)
    if spec is None or spec.loader is None:
        raise SystemExit(f"--against: cannot load {path}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instance", type=Path, default=ROOT / "instances" / "decagon-irregular.json")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--calls", type=int, default=50)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--against", type=Path, default=None, help="another rotations.py to time")
    args = ap.parse_args()
    other = load_rotations(args.against) if args.against is not None else None
    inst = jawopt.load_instance(args.instance)
    jawopt.design_jaws(inst)  # imports and first-use caches out of the way
    try:  # and the compiled kernels (an engine without them has nothing to switch on)
        from jawopt.mechanics.kernels import warm as warm_kernels
    except ImportError:
        pass
    else:
        c0 = time.process_time()
        warm_kernels()
        print(f"compiled kernels switched on ({time.process_time() - c0:.2f} s CPU, not timed)")
    theta_max = inst.canonical.exterior_angle(0)
    thetas = [theta_max * (k + 1) / args.calls for k in range(args.calls)]
    maps, calls, cpu_maps, cpu_calls, cpu_other = [], [], [], [], []
    m = m_other = None
    for _ in range(args.repeat):
        if other is not None:
            c0 = time.process_time()
            m_other = other.feasible_rotations(inst)
            cpu_other.append(time.process_time() - c0)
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
    if m_other is not None:
        ranges = ", ".join(
            f"{math.degrees(i.lo):.1f}–{math.degrees(i.hi):.1f}°" for i in m_other.intervals
        )
        print(
            f"  --against {args.against}: map CPU median {statistics.median(cpu_other):.3f} s "
            f"(runs: {', '.join(f'{t:.3f}' for t in cpu_other)}; {len(m_other.samples)} θ_d; "
            f"intervals: {ranges or 'none'}) vs this tree's {statistics.median(cpu_maps):.3f} s "
            f"(runs: {', '.join(f'{t:.3f}' for t in cpu_maps)}), taking turns"
        )
    per, single = statistics.median(maps) / len(m.samples), statistics.median(calls) / args.calls
    print(f"  per θ_d: map {1e3 * per:.1f} ms, single call {1e3 * single:.1f} ms")
    verdict = {True: "met", False: "NOT met"}
    print(
        f"  target ≤ 1 s for the map: {verdict[statistics.median(cpu_maps) <= 1.0]} in CPU time, "
        f"{verdict[statistics.median(maps) <= 1.0]} in wall time"
    )
    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        jawopt.feasible_rotations(inst)
        prof.disable()
        pstats.Stats(prof).sort_stats("cumulative").print_stats(25)


if __name__ == "__main__":
    main()
