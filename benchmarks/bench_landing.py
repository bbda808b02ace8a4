"""The landing on the next face (θ_d = θ_max, docs/model.md §3.5) on generated triangles.

Triangles on a base of 50 with the apex uniform in x ∈ [−0.4, 1.4] × base, z ∈ [0.3, 1.6]
× base (seeded), kept when they rest stably on the base and on the next face toppled over
to (the left edge); each asks for its next face (``target_edge``) with the landing mode and
the table as a fixture (a triangle on its face is never in form closure by the jaws alone:
tests/design/test_landing.py).  It reports the share that get a design and simulates the
best design of each at every friction corner of its certified range, with the failures.

    python benchmarks/bench_landing.py --parts 60 --workers 2 [--friction 10] [--perturb]
        [--json OUT]
"""

from __future__ import annotations

import argparse
import collections
import json
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor

BASE = 50.0


def triangles(count: int, seed: int) -> list[tuple[float, float]]:
    """Apexes (x, z) of ``count`` triangles stable on the base and on the left edge."""
    import numpy as np

    from jawopt.part import Part
    from jawopt.poses import is_stable_edge

    rng = np.random.default_rng(seed)
    out: list[tuple[float, float]] = []
    while len(out) < count:
        x = round(float(rng.uniform(-0.4, 1.4)) * BASE, 6)
        z = round(float(rng.uniform(0.3, 1.6)) * BASE, 6)
        part = Part.from_vertices([(0.0, 0.0), (BASE, 0.0), (x, z)])
        if is_stable_edge(part, 0) and is_stable_edge(part, 2):
            out.append((x, z))
    return out


def _one(job: tuple[int, float, float, float, bool, bool]) -> dict[str, object]:
    k, x, z, friction_deg, simulate, perturb = job
    from jawopt.design import DesignOptions, design_jaws
    from jawopt.instance import Friction, Instance
    from jawopt.mechanics.heights import FeasibilityOptions

    f = friction_deg
    inst = Instance(
        vertices=((0.0, 0.0), (BASE, 0.0), (x, z)),
        initial_edge=0,
        target_edge=2,
        friction=Friction(table_max=f, jaw_min=f, jaw_max=f),
        name=f"triangle-{k}",
    )
    opts = DesignOptions(table_fixture=True, feasibility=FeasibilityOptions(landing=True))
    t0 = time.process_time()
    result = design_jaws(inst, options=opts, top=1)
    out: dict[str, object] = {
        "k": k,
        "apex": [x, z],
        "found": result.found,
        "cpu": time.process_time() - t0,
    }
    if not result.found:
        out["diagnosis"] = result.diagnosis().splitlines()[0] if result.diagnosis() else ""
        return out
    d = result.designs[0]
    out["certified"] = d.certified
    if simulate:
        from jawopt.simulate import simulate_corners

        runs = simulate_corners(result, inst, 0)
        out["runs"] = [
            {
                "corner": r.corner,
                "passed": r.passed,
                "reason": r.reason,
                "final_deg": r.final_angle_deg,
                "rebound_deg": r.rebound_deg,
            }
            for r in runs
        ]
        out["passed"] = all(r.passed for r in runs)
        if perturb:
            from jawopt.simulate import simulate_perturbed

            failed = [
                f"{err.label}: {r.corner}: {r.reason}"
                for err, got in simulate_perturbed(result, inst, 0)
                for r in got
                if not r.passed
            ]
            out["perturbed_failures"] = failed
    return out


def _kind(reason: str) -> str:
    """A failure's reason without its figures, to count them by kind."""
    return re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", reason)[:90]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=60)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--friction", type=float, default=10.0, help="all cones, degrees")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-simulate", action="store_true")
    ap.add_argument("--perturb", action="store_true", help="also under the making errors")
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args(argv)
    apexes = triangles(args.parts, args.seed)
    jobs = [
        (k, x, z, args.friction, not args.no_simulate, args.perturb)
        for k, (x, z) in enumerate(apexes)
    ]
    t0 = time.time()
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(_one, jobs))
    found = [r for r in rows if r["found"]]
    print(f"{len(rows)} triangles at {args.friction:g}°, landing onto the next face (fixture)")
    print(f"  designs: {len(found)} of {len(rows)} ({len(found) / len(rows):.0%})")
    if not args.no_simulate and found:
        passed = [r for r in found if r["passed"]]
        print(f"  pass every corner: {len(passed)} of {len(found)}")
        rebounds = [run["rebound_deg"] for r in found for run in r["runs"]]  # type: ignore[attr-defined]
        big = sum(b > 2.0 for b in rebounds)
        print(
            f"  runs rebounding > 2° in the tumble onto the face: {big} of {len(rebounds)}"
            f" (largest {max(rebounds):.1f}°)"
        )
        kinds: collections.Counter[str] = collections.Counter()
        for r in found:
            for run in r["runs"]:  # type: ignore[attr-defined]
                if not run["passed"]:
                    kinds[_kind(run["reason"])] += 1
        for what, n in kinds.most_common():
            print(f"    {n:3d}  {what}")
        if args.perturb:
            robust = [r for r in passed if not r["perturbed_failures"]]
            print(f"  pass every corner under every error too: {len(robust)} of {len(found)}")
            errs: collections.Counter[str] = collections.Counter()
            for r in found:
                for f in r.get("perturbed_failures", []):  # type: ignore[attr-defined]
                    errs[_kind(f)] += 1
            for what, n in errs.most_common(8):
                print(f"    {n:3d}  {what}")
    reasons = collections.Counter(
        _kind(str(r.get("diagnosis", ""))) for r in rows if not r["found"]
    )
    for what, n in reasons.most_common(6):
        print(f"  no design {n:3d}: {what}")
    print(f"  wall {time.time() - t0:.0f} s")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
