"""Mechanics benchmark: closed forms vs the LP reference (prints tables).

Run: .venv/bin/python benchmarks/bench_mechanics.py [--agreement N]

1. Agreement of the closed-form height sets (rolling, wedge, pinch), the pushing-safe set
   and the rest test with the contact-mode LPs on N random configurations.
2. Cost of one height-set evaluation, closed form vs LP, median over the configurations.
3. Cost of one feasible-height computation (one tip-edge pair over the whole motion) for
   generated n-gons, n = 6, 10, 32, with both backends under the same sampling, and the
   closed form under the default sampling.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from jawopt.generate import random_instance
from jawopt.mechanics import FeasibilityOptions, feasible_tip_heights, left_chain, right_chain
from jawopt.mechanics.agreement import AgreementStats, check_configuration, random_configuration
from jawopt.mechanics.functions import pinch_set, rolling_set, wedge_set
from jawopt.mechanics.lp_sets import lp_pinch_set, lp_rolling_set, lp_wedge_set


def agreement(n: int, seed: int) -> list:
    rng = np.random.default_rng(seed)
    stats = AgreementStats.empty()
    cfgs = []
    t0 = time.perf_counter()
    for _ in range(n):
        cfg = random_configuration(rng)
        cfgs.append(cfg)
        check_configuration(cfg, stats)
    print(f"agreement on {n} random configurations ({time.perf_counter() - t0:.0f} s):")
    for name, count in stats.checks.items():
        print(f"  {name:<8} {count:>6} checks, {len(stats.disagreements[name])} disagreements")
    print(f"  ({stats.skipped_near_boundary} heights within 1e-6 of a set end were skipped)")
    return cfgs


def set_costs(cfgs: list) -> None:
    print("\ncost of one height-set evaluation (median ms):")
    print(f"  {'set':<8} {'closed form':>12} {'LP':>10} {'ratio':>8}")
    for name, fast, slow in (
        ("rolling", rolling_set, lp_rolling_set),
        ("wedge", wedge_set, lp_wedge_set),
        ("pinch", pinch_set, lp_pinch_set),
    ):
        tf, ts = [], []
        for cfg in cfgs[:20]:
            t = time.perf_counter()
            fast(cfg.pair, cfg.theta, cfg.z_ap)
            tf.append(time.perf_counter() - t)
            t = time.perf_counter()
            slow(cfg.pair, cfg.theta, cfg.z_ap)
            ts.append(time.perf_counter() - t)
        a, b = statistics.median(tf) * 1e3, statistics.median(ts) * 1e3
        print(f"  {name:<8} {a:>12.2f} {b:>10.1f} {b / a:>8.0f}")


def pair_costs() -> None:
    same = FeasibilityOptions(
        theta_step=math.radians(10), z_ap_samples=1, rest_step=math.radians(2), refine=False
    )
    print("\ncost of one feasible-height computation (one pair over the whole motion):")
    print(
        f"  {'n':>3} {'closed form':>12} {'LP':>9} {'ratio':>6}   "
        f"{'closed form, default sampling':>30}"
    )
    for n in (6, 10, 32):
        part, inst, i, j = _working_pair(n)
        f = inst.friction
        kw = dict(
            epsilon=inst.epsilon, mu_s_max=f.mu_s_max, mu_t_min=f.mu_t_min, mu_t_max=f.mu_t_max
        )
        times = {}
        for label, opts in (
            ("fast", same),
            (
                "lp",
                FeasibilityOptions(
                    theta_step=same.theta_step,
                    z_ap_samples=1,
                    rest_step=same.rest_step,
                    refine=False,
                    backend="lp",
                ),
            ),
            ("default", FeasibilityOptions()),
        ):
            t = time.perf_counter()
            r = feasible_tip_heights(part, i, j, inst.theta_d, options=opts, **kw)
            times[label] = time.perf_counter() - t
        print(
            f"  {n:>3} {times['fast'] * 1e3:>10.0f}ms {times['lp']:>8.1f}s "
            f"{times['lp'] / times['fast']:>6.0f}   {times['default'] * 1e3:>28.0f}ms"
            f"   ({inst.name}, e_{i}/e_{j}, {'feasible' if r.feasible else 'infeasible'})"
        )


def _working_pair(n: int):
    """The first generated n-gon (seeds n, n+1, ...) with a pair that reaches the θ loop."""
    for seed in range(n, n + 200):
        inst = random_instance(n, seed=seed, rotation_fraction=0.2)
        part, f = inst.canonical, inst.friction
        for i in left_chain(part, 0.0):
            for j in right_chain(part, 0.0):
                r = feasible_tip_heights(
                    part,
                    i,
                    j,
                    inst.theta_d,
                    epsilon=inst.epsilon,
                    mu_s_max=f.mu_s_max,
                    mu_t_min=f.mu_t_min,
                    mu_t_max=f.mu_t_max,
                    options=FeasibilityOptions(z_ap_samples=1),
                )
                if r.samples and r.feasible:
                    return part, inst, i, j
    raise RuntimeError(f"no feasible pair among generated {n}-gons")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agreement", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()
    cfgs = agreement(args.agreement, args.seed)
    set_costs(cfgs)
    pair_costs()


if __name__ == "__main__":
    main()
