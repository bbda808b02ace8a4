"""Random configurations for checking the closed forms against the LP reference.

Used by the property tests and by ``benchmarks/bench_mechanics.py``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jawopt.generate import random_convex_polygon
from jawopt.mechanics.contacts import edge_at, left_chain, right_chain, theta_t
from jawopt.mechanics.functions import TipPair, pinch_set, rolling_set, wedge_set
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.modes import possible_modes, pushing_modes, rest_possible
from jawopt.mechanics.phases import pushing_safe_set, rest_possible_fast
from jawopt.part import Part
from jawopt.poses import place_on_edge, stable_poses

__all__ = ["AgreementStats", "Configuration", "check_configuration", "random_configuration"]


@dataclass(frozen=True)
class Configuration:
    """A random toppling configuration: placed part, tip edges, θ, z_A′, friction."""

    pair: TipPair
    theta: float
    z_ap: float
    z_a: tuple[float, ...]


def random_configuration(rng: np.random.Generator) -> Configuration:
    """A random convex part (3–8 sides) on its most stable edge with random tips and friction.

    θ is drawn mostly below θ_t (sometimes up to 1.2 θ_t); z_A′ sometimes sits at the lowest
    point of e_i (A′ at P when e_i ends at P, where A′ sticks); μ is zero a third of the
    time on each contact.  Covers x_A′ < 0 and > 0, P sliding either way and slip
    transitions along e_j.
    """
    while True:
        n = int(rng.integers(3, 9))
        part = Part.from_vertices(random_convex_polygon(n, rng=rng))
        pose = max(stable_poses(part), key=lambda p: p.margin)
        placed = place_on_edge(part, pose.edge)
        tt = theta_t(placed)
        th = float(
            rng.uniform(0, max(tt, 0.05)) if rng.random() < 0.8 else rng.uniform(0, 1.2 * tt)
        )
        lefts, rights = left_chain(placed, th), right_chain(placed, th)
        if not lefts or not rights:
            continue
        i, j = int(rng.choice(lefts)), int(rng.choice(rights))
        ei, ej = edge_at(placed, i, th), edge_at(placed, j, th)
        lo, hi = sorted((ei.a[1], ei.b[1]))
        zlo, zhi = sorted((ej.a[1], ej.b[1]))
        if hi - max(lo, 0.0) < 1e-6 or zhi - zlo < 1e-6:
            continue
        base = max(lo, 0.0)
        z_ap = float(base + (hi - base) * rng.random()) if rng.random() < 0.85 else float(base)
        mu_s = float(rng.choice([0.0, rng.uniform(0, 0.6), rng.uniform(0, 0.6)]))
        mu_t = float(rng.choice([0.0, rng.uniform(0, 0.6), rng.uniform(0, 0.6)]))
        z_a = tuple(float(z) for z in rng.uniform(zlo, zhi, 4))
        return Configuration(TipPair(placed, i, j, mu_s, mu_t), th, z_ap, z_a)


@dataclass
class AgreementStats:
    """Counts of checks and disagreements per mode, and the closest call."""

    checks: dict[str, int]
    disagreements: dict[str, list[tuple]]
    skipped_near_boundary: int = 0

    @classmethod
    def empty(cls) -> AgreementStats:
        names = ("rolling", "wedge", "pinch", "pushing", "rest")
        return cls({k: 0 for k in names}, {k: [] for k in names})


def _near(z: float, sets: list[Intervals], band: float) -> bool:
    return any(min(abs(z - a), abs(z - b)) < band for s in sets for a, b in s)


def check_configuration(cfg: Configuration, stats: AgreementStats, band: float = 1e-6) -> None:
    """Compare the closed forms with the LPs at the configuration's heights."""
    pair, th, z_ap = cfg.pair, cfg.theta, cfg.z_ap
    sets = {
        "rolling": rolling_set(pair, th, z_ap),
        "wedge": wedge_set(pair, th, z_ap),
        "pinch": pinch_set(pair, th, z_ap),
    }
    scale = pair.scale
    for z in cfg.z_a:
        if _near(z, list(sets.values()), band * scale):
            stats.skipped_near_boundary += 1
            continue
        lp = possible_modes(pair, th, z_ap, z)
        for name, s in sets.items():
            stats.checks[name] += 1
            if s.contains(z) != lp[name].possible:
                stats.disagreements[name].append((cfg, z, s.contains(z)))
    # pushing at θ = 0 (when e_i faces the left jaw there)
    ei0 = edge_at(pair.part, pair.i, 0.0)
    if ei0.normal[0] > 1e-9 and abs(ei0.b[1] - ei0.a[1]) > 1e-9:
        safe, fails = pushing_safe_set(pair)
        lo, hi = sorted((ei0.a[1], ei0.b[1]))
        for z in np.linspace(max(lo, 0.0), hi, 5)[1:-1]:
            if _near(float(z), [safe, *fails.values()], band * scale):
                stats.skipped_near_boundary += 1
                continue
            m = pushing_modes(pair, float(z))
            lp_safe = (
                m["sliding"].possible
                and not m["premature rolling"].possible
                and not (m["jamming"].possible)
            )
            stats.checks["pushing"] += 1
            if safe.contains(float(z)) != lp_safe:
                stats.disagreements["pushing"].append((cfg, float(z), safe.contains(float(z))))
    # rest on {P, A′} at this θ
    fast = bool(rest_possible_fast(pair, np.array([th]), z_ap)[0])
    if fast == bool(rest_possible_fast(pair, np.array([th * (1 + 1e-9) + 1e-12]), z_ap)[0]):
        stats.checks["rest"] += 1
        if fast != rest_possible(pair, th, z_ap).possible:
            stats.disagreements["rest"].append((cfg, th, fast))
