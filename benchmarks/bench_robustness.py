"""Coverage and simulated robustness of the engine on generated parts.

For ``--parts`` generated convex parts (3–10 sides, the paper's 10° friction) at three
rotations each (θ_d a quarter, half and three quarters of the way from θ_t to θ_max), it
reports the share of (part, θ_d) that get a design, and simulates the best design of each
at every friction corner (`jawopt.simulate.friction_corners`), reporting the share that
pass everywhere and the failures by kind.  Run it for two engines (PYTHONPATH) in the same
period to compare them.

    python benchmarks/bench_robustness.py --parts 40 --workers 2
"""

from __future__ import annotations

import argparse
import collections
import json
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor


def _one(job: tuple[int, int, float, bool]) -> dict[str, object]:
    n, seed, fraction, simulate = job
    from jawopt.design import design_jaws
    from jawopt.generate import random_instance

    inst = random_instance(n, seed=seed, rotation_fraction=fraction)
    t0 = time.process_time()
    result = design_jaws(inst, top=1)
    out: dict[str, object] = {
        "n": n,
        "seed": seed,
        "fraction": fraction,
        "found": result.found,
        "cpu": time.process_time() - t0,
    }
    if result.found:
        d = result.designs[0]
        out["vertex_push"] = d.z_ap <= 1e-9 * result.report.part.scale
        out["certified"] = d.certified
        out["ranged"] = d.table_range is not None
        out["notes"] = list(d.notes)
    if result.found and simulate:
        from jawopt.simulate import simulate_corners

        runs = simulate_corners(result, inst, 0)
        out["passed"] = all(r.passed for r in runs)
        low = [r for r in runs if r.corner.startswith("table low")]
        out["low_mu"] = low[0].mu_s
        out["low_passed"] = all(r.passed for r in low)
        out["lean"] = result.designs[0].lean_friction
        out["failures"] = [
            f"{getattr(r, 'corner', '') or f'μ_s {r.mu_s:.3g}'}: {r.reason}"
            for r in runs
            if not r.passed
        ]
    return out


def _kind(reason: str) -> str:
    """A failure's kind: its words without numbers."""
    words = reason.split(": ", 1)[-1]
    return re.sub(r"[-+]?\d+(\.\d+)?°?( s)?", "#", words).split(" at t = ")[0]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-simulate", action="store_true")
    ap.add_argument("--json", help="write the rows to this file")
    args = ap.parse_args(argv)
    import jawopt

    jobs = [
        (3 + k % 8, 1000 + k, f, not args.no_simulate)
        for k in range(args.parts)
        for f in (0.25, 0.5, 0.75)
    ]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(_one, jobs))
    found = [r for r in rows if r["found"]]
    parts = {(r["n"], r["seed"]) for r in found}
    print(f"engine: {jawopt.__file__}")
    print(
        f"coverage: {len(found)} of {len(rows)} (part, θ_d) get a design "
        f"({100 * len(found) / len(rows):.0f} %); {len(parts)} of {args.parts} parts at some θ_d"
    )
    vertex = sum(bool(r.get("vertex_push")) for r in found)
    print(f"best designs pushing on the pivot vertex (z_A′ = 0): {vertex} of {len(found)}")
    cpu = sorted(float(r["cpu"]) for r in rows)  # type: ignore[arg-type]
    print(f"CPU per design_jaws call: median {1e3 * cpu[len(cpu) // 2]:.0f} ms")
    if not args.no_simulate and found:
        passed = sum(bool(r["passed"]) for r in found)
        print(
            f"simulation: {passed} of {len(found)} best designs pass at every friction corner "
            f"({100 * passed / len(found):.0f} %)"
        )
        kinds = collections.Counter(
            _kind(f)
            for r in found
            for f in r["failures"]  # type: ignore[attr-defined]
        )
        for kind, count in kinds.most_common(8):
            print(f"  {count:4d}  {kind}")
        for label, group in (
            (
                "certified for the instance's whole friction ranges",
                [r for r in found if r["certified"]],
            ),
            (
                "certified for a narrower table range (simulated at its corners)",
                [r for r in found if not r["certified"] and r["ranged"]],
            ),
            (
                "certified for no table friction in the range (simulated at the instance's)",
                [r for r in found if not r["ranged"]],
            ),
        ):
            ok = sum(bool(r["passed"]) for r in group)
            print(f"  {label}: {len(group)} designs, {ok} pass at every corner")
        held = [r for r in found if float(r["lean"]) <= float(r["low_mu"])]  # type: ignore[arg-type]
        slips = [r for r in found if float(r["lean"]) > float(r["low_mu"])]  # type: ignore[arg-type]
        print(
            "the lean after the fall (static ladder condition) at the table's low corner: "
            f"holds for {len(held)} designs, {sum(bool(r['low_passed']) for r in held)} of "
            f"which pass there in simulation; fails for {len(slips)}, "
            f"{sum(not r['low_passed'] for r in slips)} of which fail there in simulation"
        )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
