"""Form-closure latency per backend for m = 4, 8, 16, 40 contacts (prints a table).

Run: .venv/bin/python benchmarks/bench_closure.py [--n 300]

Targets on the reference machine (2 cores): hull <= 60 µs per check at m <= 16;
clarabel-direct LP within 4x of the hull; the cvxpy path is the readable reference.
Each figure is the median (and p90) over n random boundary contact sets of the given size,
every call going through the public front end (input checks and flatness tests included).
"""

from __future__ import annotations

import argparse

from jawopt.closure.compare import compare_backends, make_contact_sets


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    print(f"{'m':>3} {'backend':<12} {'median µs':>10} {'p90 µs':>10} {'× hull':>7}  closed")
    for m in (4, 8, 16, 40):
        report = compare_backends(make_contact_sets(args.n, m, rng=args.seed))
        hull = report.latency("hull", 0.5)
        for method in report.methods:
            med = report.latency(method, 0.5)
            closed = sum(o.results[method].is_closed for o in report.outcomes)
            print(
                f"{m:>3} {method:<12} {med * 1e6:>10.1f} {report.latency(method, 0.9) * 1e6:>10.1f}"
                f" {med / hull:>7.2f}  {closed}/{args.n}"
            )
        assert report.agreement() == 1.0 or print(f"    agreement {report.agreement():.3%}")


if __name__ == "__main__":
    main()
