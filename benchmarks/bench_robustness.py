"""Coverage and simulated robustness of the engine on generated parts.

For ``--parts`` generated convex parts (3–10 sides, the paper's 10° friction) at three
rotations each (θ_d a quarter, half and three quarters of the way from θ_t to θ_max), it
reports the share of (part, θ_d) that get a design, and simulates the best design of each
at every friction corner (`jawopt.simulate.friction_corners`), reporting the share that
pass everywhere and the failures by kind.  Run it for two engines (PYTHONPATH) in the same
period to compare them.

    python benchmarks/bench_robustness.py --parts 40 --workers 2 [--perturb] [--json ROWS.json]
"""

from __future__ import annotations

import argparse
import collections
import json
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor


def _one(job: tuple[int, int, float, bool, bool, str]) -> dict[str, object]:
    n, seed, fraction, simulate, perturb, which = job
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
    if not result.found:
        return out
    d = result.designs[0]
    # accepted: certified for some part of the instance's table range (the best design is
    # a certified one when any is: they rank first)
    out["accepted"] = d.table_range is not None
    out["vertex_push"] = d.z_ap <= 1e-9 * result.report.part.scale
    out["certified"] = d.certified
    out["ranged"] = d.table_range is not None
    out["notes"] = list(d.notes)
    out["lean"] = d.lean_friction
    wanted = {"accepted": out["accepted"], "uncertified": not out["accepted"], "all": True}
    if simulate and wanted[which]:
        from jawopt.simulate import simulate_corners, simulate_perturbed

        runs = [("", r) for r in simulate_corners(result, inst, 0)]
        out["corners_passed"] = all(r.passed for _, r in runs)
        low = [r for _, r in runs if r.corner.startswith("table low")]
        out["low_mu"] = low[0].mu_s if low else None  # none: run at the friction it needs
        out["low_passed"] = all(r.passed for r in low)
        if perturb:
            runs += [(err.label, r) for err, rs in simulate_perturbed(result, inst, 0) for r in rs]
        out["passed"] = all(r.passed for _, r in runs)
        out["failures"] = [
            f"{(label + ', ') if label else ''}{r.corner}: {r.reason}"
            for label, r in runs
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
    ap.add_argument("--first", type=int, default=0, help="the first part's index (seed 1000 + it)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-simulate", action="store_true")
    ap.add_argument(
        "--perturb", action="store_true", help="also simulate under the making and placing errors"
    )
    ap.add_argument(
        "--designs",
        choices=["accepted", "uncertified", "all"],
        default="accepted",
        help="which best designs to simulate: those certified for some of the table range "
        "(default), those certified for none of it (run at the table friction they need), "
        "or both",
    )
    ap.add_argument("--json", help="write the rows to this file")
    args = ap.parse_args(argv)
    import jawopt

    jobs = [
        (3 + k % 8, 1000 + k, f, not args.no_simulate, args.perturb, args.designs)
        for k in range(args.first, args.first + args.parts)
        for f in (0.25, 0.5, 0.75)
    ]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(_one, jobs))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    report(rows, args.parts)
    print(f"engine: {jawopt.__file__}")
    return 0


def report(rows: list[dict[str, object]], parts_count: int) -> None:
    """Print the figures of a run's rows (also for rows read back from --json)."""
    found = [r for r in rows if r["found"]]
    accepted = [r for r in found if r.get("accepted")]
    parts = {(r["n"], r["seed"]) for r in found}
    print(
        f"coverage: {len(found)} of {len(rows)} (part, θ_d) get a design "
        f"({100 * len(found) / len(rows):.0f} %); {len(parts)} of {parts_count} parts at some "
        f"θ_d; certified for some of the table range: {len(accepted)} "
        f"({100 * len(accepted) / len(rows):.0f} %), for all of it: "
        f"{sum(bool(r['certified']) for r in found)}"
    )
    vertex = sum(bool(r.get("vertex_push")) for r in found)
    print(f"best designs pushing on the pivot vertex (z_A′ = 0): {vertex} of {len(found)}")
    cpu = sorted(float(r["cpu"]) for r in rows)  # type: ignore[arg-type]
    print(f"CPU per design_jaws call: median {1e3 * cpu[len(cpu) // 2]:.0f} ms")
    for label, group in (
        ("the accepted designs", accepted),
        (
            "the designs certified for none of the table range (at the friction they need)",
            [r for r in found if not r.get("accepted")],
        ),
    ):
        _report_simulated(label, [r for r in group if "passed" in r])


def _report_simulated(label: str, simulated: list[dict[str, object]]) -> None:
    if simulated:
        corners = sum(bool(r["corners_passed"]) for r in simulated)
        passed = sum(bool(r["passed"]) for r in simulated)
        print(
            f"simulation of {label}: {corners} of {len(simulated)} pass at every "
            f"corner of their certified ranges ({100 * corners / len(simulated):.0f} %); "
            f"{passed} ({100 * passed / len(simulated):.0f} %) with the errors too, if run"
        )
        kinds = collections.Counter(
            _kind(f)
            for r in simulated
            for f in r["failures"]  # type: ignore[attr-defined]
        )
        for kind, count in kinds.most_common(10):
            print(f"  {count:4d}  {kind}")
        for r in simulated:
            if not r["passed"]:
                print(f"  n={r['n']} seed={r['seed']} fraction={r['fraction']}:")
                for f in r["failures"]:  # type: ignore[attr-defined]
                    print(f"      {f}")


if __name__ == "__main__":
    sys.exit(main())
