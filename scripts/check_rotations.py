"""The rotation map agrees with single design_jaws calls (docs/rotations.md).

For each instance: the map (``jawopt.feasible_rotations``, default sampling), then
``--per`` random θ_d in (0, θ_max] (seeded), each solved by an independent
``jawopt.design_jaws`` call (a fresh memo, the default ``top``); a θ_d within ``--band``
degrees of an interval's end is skipped, every other must agree — a design inside the
intervals, none outside.  The instances: the bundled ones (instances/) and ``--generated``
random ones, ``random_instance(3 + k % 8, seed=1000 + k)``.

    .venv/bin/python scripts/check_rotations.py [--per 50] [--generated 30] [--json OUT]
        [--only NAME ...] [--no-bundled] [--jobs 2]

Prints one line per instance and every disagreement; exit status 1 when there is one.
``--jobs N`` checks N instances at a time in worker processes (the lines still come in
the instances' order; the times are each worker's own, wall clock).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import json
import math
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import jawopt
from jawopt.generate import random_instance
from jawopt.rotations import at_rotation

ROOT = Path(__file__).resolve().parents[1]


def instances(generated: int, bundled: bool = True) -> list[tuple[str, jawopt.Instance]]:
    return [(name, make(source)) for name, source in sources(generated, bundled)]


def sources(generated: int, bundled: bool = True) -> list[tuple[str, Path | int]]:
    """(name, where it comes from: a bundled file, or k of the k-th generated instance)."""
    paths = sorted((ROOT / "instances").glob("*.json")) if bundled else []
    out: list[tuple[str, Path | int]] = [(p.stem, p) for p in paths]
    out += [(make(k).name, k) for k in range(generated)]
    return out


def make(source: Path | int) -> jawopt.Instance:
    if isinstance(source, Path):
        return jawopt.load_instance(source)
    return random_instance(3 + source % 8, seed=1000 + source)


def check(name: str, inst: jawopt.Instance, per: int, band_deg: float, seed: int) -> dict:
    t0 = time.perf_counter()
    m = jawopt.feasible_rotations(inst)
    t_map = time.perf_counter() - t0
    rng = np.random.default_rng([seed, len(name), *name.encode()])
    band = math.radians(band_deg)
    ends = [e for i in m.intervals for e in (i.lo, i.hi)]
    checked, skipped, wrong = 0, 0, []
    t0 = time.perf_counter()
    for theta in np.sort(rng.uniform(0.0, m.theta_max, per)):
        theta = float(theta)
        if theta <= 1e-6 or any(abs(theta - e) < band for e in ends):
            skipped += 1
            continue
        found = jawopt.design_jaws(at_rotation(inst, theta)).found
        checked += 1
        if found != m.feasible(theta):
            wrong.append((round(math.degrees(theta), 3), found))
    return {
        "instance": name,
        "map_s": round(t_map, 2),
        "calls_s": round(time.perf_counter() - t0, 2),
        "samples": len(m.samples),
        "intervals": [
            [round(math.degrees(i.lo), 2), round(math.degrees(i.hi), 2)] for i in m.intervals
        ],
        "checked": checked,
        "skipped": skipped,
        "disagreements": [{"theta_deg": t, "design_jaws_found": f} for t, f in wrong],
    }


def _check_one(job: tuple[str, Path | int, int, float, int]) -> dict:
    name, source, per, band, seed = job
    warnings.simplefilter("ignore", RuntimeWarning)
    return check(name, make(source), per, band, seed)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--per", type=int, default=50, help="random θ_d per instance (default 50)")
    ap.add_argument("--generated", type=int, default=30, help="generated instances (default 30)")
    ap.add_argument("--band", type=float, default=0.2, help="degrees skipped at the ends")
    ap.add_argument("--seed", type=int, default=20)
    ap.add_argument("--only", nargs="*", default=None, help="instance names to check")
    ap.add_argument("--json", type=Path, default=None, help="write the results here")
    ap.add_argument("--no-bundled", action="store_true", help="the generated instances only")
    ap.add_argument("--jobs", type=int, default=1, help="instances checked at a time (default 1)")
    args = ap.parse_args()
    warnings.simplefilter("ignore", RuntimeWarning)
    rows, bad = [], 0
    jobs = [
        (name, source, args.per, args.band, args.seed)
        for name, source in sources(args.generated, bundled=not args.no_bundled)
        if not args.only or name in args.only
    ]
    if args.jobs > 1:
        pool = concurrent.futures.ProcessPoolExecutor(args.jobs)
        results = pool.map(_check_one, jobs)
    else:
        pool, results = None, map(_check_one, jobs)
    for row in results:
        rows.append(row)
        name = row["instance"]
        bad += len(row["disagreements"])
        print(
            f"{name:34s} map {row['map_s']:6.2f} s ({row['samples']:3d} θ_d)  "
            f"{args.per} calls {row['calls_s']:6.2f} s  checked {row['checked']:2d}  "
            f"intervals {row['intervals']}  disagree {row['disagreements']}",
            flush=True,
        )
        if args.json is not None:
            args.json.write_text(json.dumps(rows, indent=1), encoding="utf-8")
    if pool is not None:
        pool.shutdown()
    total = sum(r["checked"] for r in rows)
    print(f"\n{len(rows)} instances, {total} θ_d checked, {bad} disagreements")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
