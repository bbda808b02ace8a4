"""How many failing parts a flat right-jaw face would roll (issue 19's next contact kind).

A measurement for the design of a new toppling contact, not part of the engine: a
vertical face on the right jaw touching the part's rightmost vertex (a part vertex on a
jaw face whose normal is horizontal; as the part turns, the contact moves from vertex to
vertex along the right side, each hand-over an edge lying flat on the face).  For every
generated (part, θ_d) without a design whose pushing-tip heights reach the toppling phase,
and for each such (e_i, z_A′) with its θ_end, the toppling phase's conditions are asked of
the contact-mode LPs (the reference, ``jawopt.mechanics.modes``) with the face contact F
in the place of the tip A, at θ every 2° on [0, θ_end) and just short of θ_end:

* the rolling mode is possible (ω > 0, some slip state of each contact) at every sampled
  jaw friction;
* neither the wedge (full cones, no gravity, N_F ≥ 1) nor the pinch (P lifted, full tip
  cones, gravity) is possible;
* the rightmost vertex stands at least 1 % of the part's size above the table (a face
  there would touch the table) and is not P.

Only the mechanics: no module geometry (the face module must clear the part over the
motion and in the grasp), no final push, no form closure.  The parts are those of
``benchmarks/bench_robustness.py`` (``random_instance(3 + k % 8, seed=1000 + k)`` at
¼, ½, ¾ of (θ_t, θ_max)).

    .venv/bin/python scripts/flat_face_potential.py [--parts 30] [--workers 2] [--json OUT]

Measured (2026-12-22): on parts 0–159 (480 (part, θ_d), 1 min on 2 processes) 190 have a
design; of the 290 without, 266 reach the toppling phase, and the flat face rolls **54**
of them to θ_end; the others fail with the rightmost vertex on the table at θ = 0 (125: a
tip must start the turn and hand over to the face, K2) or with no rolling (87).  On parts
0–29 alone: 12 of 39 (4 parts, at all three θ_d each), 17 and 10.
"""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from typing import Any


def _face_rolls(job: tuple[int, int, float]) -> dict[str, Any]:
    import numpy as np

    import jawopt
    from jawopt.generate import random_instance
    from jawopt.mechanics.face import face_conditions_lp, rightmost_vertex
    from jawopt.mechanics.functions import TipPair
    from jawopt.mechanics.reasons import Phase

    n, seed, fraction = job
    inst = random_instance(n, seed=seed, rotation_fraction=fraction)
    result = jawopt.design_jaws(inst, top=1)
    row: dict[str, Any] = {"n": n, "seed": seed, "fraction": fraction, "found": result.found}
    if result.found:
        return row
    report, friction = result.report, inst.friction
    part, scale = report.part, report.part.scale
    mus = sorted({friction.mu_t_min, friction.mu_t_max})
    heights: dict[tuple[int, float], tuple[float, float]] = {}
    for pair in report.pairs:
        for sample in pair.samples:
            if sample.reason is not None and sample.reason.phase == Phase.TOPPLING:
                heights.setdefault((pair.i, round(sample.z_ap, 9)), (sample.z_ap, sample.theta_end))
    row["heights"], row["why"], row["rolls"] = len(heights), {}, False

    for (i, _), (z_ap, theta_end) in sorted(heights.items()):
        grid = [*np.arange(0.0, theta_end, math.radians(2.0)), theta_end - 1e-6]
        fail = None
        for th in grid:
            _, point = rightmost_vertex(part, [th])
            if point[0, 0] <= 1e-9 * scale or point[0, 1] < 0.01 * scale:
                fail = "vertex on the table"
            for mu_t in [] if fail else mus:
                pair = TipPair(part, i, (i + 1) % part.n, friction.mu_s_max, mu_t)
                rolling, wedge, pinch = face_conditions_lp(pair, float(th), z_ap)
                if not rolling:
                    fail = "no rolling"
                elif mu_t == mus[-1] and wedge:
                    fail = "wedge"
                elif mu_t == mus[-1] and pinch:
                    fail = "pinch"
                if fail:
                    break
            if fail:
                row["why"][f"e{i} z_A′={z_ap:.4g}"] = [fail, round(math.degrees(float(th)), 2)]
                break
        if fail is None:
            row["rolls"] = True
            break
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=30)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", help="write the rows here")
    args = ap.parse_args()
    jobs = [(3 + k % 8, 1000 + k, f) for k in range(args.parts) for f in (0.25, 0.5, 0.75)]
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(_face_rolls, jobs))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    failed = [r for r in rows if not r["found"]]
    reached = [r for r in failed if r.get("heights")]
    rolls = [r for r in reached if r["rolls"]]
    print(
        f"{len(rows)} (part, θ_d): {len(rows) - len(failed)} with a design, {len(failed)} without"
    )
    print(f"  {len(reached)} of those reach the toppling phase at some z_A′")
    print(f"  a flat right-jaw face on the rightmost vertex rolls {len(rolls)} of them to θ_end:")
    for r in rolls:
        print(f"    {r['n']}-gon seed {r['seed']} at {r['fraction']} of (θ_t, θ_max)")
    first = Counter(next(iter(r["why"].values()))[0] for r in reached if not r["rolls"])
    print("  the others' first failure:", dict(first))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
