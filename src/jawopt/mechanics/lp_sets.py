"""The height sets of :mod:`jawopt.mechanics.functions`, computed from the LPs instead.

The reference path: each set is found by testing the contact-mode LP of
:mod:`jawopt.mechanics.modes` at ``samples`` heights along the edge and bisecting every
change between neighbours.  It resolves set ends to ``resolution`` (relative to the part's
scale) and misses features narrower than one sample step — adequate as a reference and
far slower than the closed forms, which is what ``benchmarks/bench_mechanics.py``
measures.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.mechanics.contacts import edge_at
from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.modes import (
    com_at,
    pinch_mode,
    possible_modes,
    pushing_modes,
    rest_possible,
    tip_contacts,
    wedge_mode,
)

__all__ = [
    "lp_pinch_set",
    "lp_pushing_safe_set",
    "lp_rest_possible",
    "lp_rolling_set",
    "lp_wedge_set",
]


def _scan(
    test: Callable[[float], bool], lo: float, hi: float, samples: int, resolution: float
) -> Intervals:
    if hi <= lo:
        return Intervals()
    zs = np.linspace(lo, hi, samples)
    ok = [test(float(z)) for z in zs]
    ends: list[tuple[float, float]] = []
    start: float | None = zs[0] if ok[0] else None
    for k in range(1, samples):
        if ok[k] == ok[k - 1]:
            continue
        a, b = float(zs[k - 1]), float(zs[k])
        fa = ok[k - 1]
        while b - a > resolution:
            m = 0.5 * (a + b)
            if test(m) == fa:
                a = m
            else:
                b = m
        edge = 0.5 * (a + b)
        if ok[k]:
            start = edge
        else:
            ends.append((cast(float, start), edge))  # ok[k - 1]: a span is open
            start = None
    if start is not None:
        ends.append((start, float(zs[-1])))
    return Intervals.from_spans(ends)


def _lp_set(
    pair: TipPair,
    theta: float,
    z_ap: float,
    test: Callable[[float], bool],
    samples: int,
    resolution: float,
) -> Intervals:
    """The heights of e_j (at θ) where ``test(z)`` holds, by scanning and bisection."""
    if not _on_edge_i(pair, theta, z_ap):
        return Intervals()
    ej = edge_at(pair.part, pair.j, theta)
    lo, hi = sorted((float(ej.a[1]), float(ej.b[1])))
    return _scan(test, lo, hi, samples, resolution * pair.scale)


def lp_rolling_set(
    pair: TipPair, theta: float, z_ap: float, samples: int = 24, resolution: float = 1e-7
) -> Intervals:
    """Heights at which the rolling-mode LP (slip states enumerated) is feasible."""
    return _lp_set(
        pair,
        theta,
        z_ap,
        lambda z: possible_modes(pair, theta, z_ap, z)["rolling"].possible,
        samples,
        resolution,
    )


def lp_wedge_set(
    pair: TipPair, theta: float, z_ap: float, samples: int = 24, resolution: float = 1e-7
) -> Intervals:
    """Heights at which the wedge LP (full cones, no gravity, N_A >= 1) is feasible."""

    def test(z: float) -> bool:
        return wedge_mode(tip_contacts(pair, theta, z_ap, z), pair.scale).possible

    return _lp_set(pair, theta, z_ap, test, samples, resolution)


def lp_pinch_set(
    pair: TipPair, theta: float, z_ap: float, samples: int = 24, resolution: float = 1e-7
) -> Intervals:
    """Heights at which the pinch LP (tips alone hold the part) is feasible."""

    def test(z: float) -> bool:
        contacts = tip_contacts(pair, theta, z_ap, z)
        return pinch_mode(contacts, com_at(pair, theta), pair.scale).possible

    return _lp_set(pair, theta, z_ap, test, samples, resolution)


def lp_pushing_safe_set(
    pair: TipPair, samples: int = 24, resolution: float = 1e-7
) -> tuple[Intervals, dict[str, Intervals]]:
    """Pushing-safe heights of A′ on e_i from the pushing-phase LPs."""
    ei = edge_at(pair.part, pair.i, 0.0)
    lo, hi = sorted((float(ei.a[1]), float(ei.b[1])))
    lo = max(lo, 0.0)
    res = resolution * pair.scale

    def safe(z: float) -> bool:
        m = pushing_modes(pair, z)
        return (
            m["sliding"].possible
            and not m["premature rolling"].possible
            and not (m["jamming"].possible)
        )

    s = _scan(safe, lo, hi, samples, res)
    return s, {"unsafe": Intervals.of((lo, hi)).subtract(s)}


def lp_rest_possible(pair: TipPair, thetas: ArrayLike, z_ap: float) -> NDArray[np.bool_]:
    """The rest LP at each θ (vectorised signature of rest_possible_fast)."""
    return np.array(
        [
            _on_edge_i(pair, float(t), z_ap) and rest_possible(pair, float(t), z_ap).possible
            for t in np.atleast_1d(thetas)
        ],
        dtype=bool,
    )


def _on_edge_i(pair: TipPair, theta: float, z_ap: float) -> bool:
    ei = edge_at(pair.part, pair.i, theta)
    lo, hi = sorted((ei.a[1], ei.b[1]))
    return lo - 1e-12 <= z_ap <= hi + 1e-12
