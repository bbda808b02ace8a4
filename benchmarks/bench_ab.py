"""Engine CPU per design, for A/B runs of two engines taking turns (benchmarks/RESULTS.md).

Run it once per tree, alternating, with that tree's sources first on the path:

    PYTHONPATH=/tmp/jawopt-before/src .venv/bin/python benchmarks/bench_ab.py
    PYTHONPATH=/tmp/jawopt-after/src .venv/bin/python benchmarks/bench_ab.py

It times ``design_jaws`` with ``time.process_time`` (a busy neighbour does not count) on
every bundled instance with n ≤ 10 and on 16 generated 10-gons
(``random_instance(10, seed=0…15)``), one call each, and prints which tree ran, the
medians and the totals.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    import jawopt
    from jawopt.design import design_jaws
    from jawopt.generate import random_instance

    insts = [
        inst
        for inst in map(jawopt.load_instance, sorted((ROOT / "instances").glob("*.json")))
        if inst.part.n <= 10
    ]
    generated = [random_instance(10, seed=s) for s in range(16)]

    def cpu(xs: list) -> list[float]:
        out = []
        for inst in xs:
            t0 = time.process_time()
            design_jaws(inst)
            out.append(time.process_time() - t0)
        return out

    b, g = cpu(insts), cpu(generated)
    print(f"engine: {jawopt.__file__}")
    print(
        f"bundled n <= 10: median {statistics.median(b) * 1e3:.1f} ms, total {sum(b):.2f} s; "
        f"generated 10-gons: median {statistics.median(g) * 1e3:.1f} ms, total {sum(g):.2f} s"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
