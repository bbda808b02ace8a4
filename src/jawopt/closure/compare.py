"""Compare the form-closure backends on random and degenerate contact sets.

Used by ``jawopt closure-compare`` and ``benchmarks/bench_closure.py``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from jawopt.closure import METHODS, ClosureResult, ClosureStatus, form_closure_wrench, wrench_matrix
from jawopt.generate import random_convex_polygon
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["CLASSES", "ComparisonReport", "SetOutcome", "compare_backends", "make_contact_sets"]

Contacts = tuple[NDArray[np.float64], NDArray[np.float64]]


def _boundary(rng: np.random.Generator, m: int) -> Contacts:
    """m contacts at random points on a random convex part, inward normals."""
    v = random_convex_polygon(int(rng.integers(3, 11)), rng=rng)
    d = np.roll(v, -1, axis=0) - v
    lengths = np.linalg.norm(d, axis=1)
    edges = rng.choice(len(v), size=m, p=lengths / lengths.sum())
    t = rng.random(m)
    pts = v[edges] + t[:, None] * d[edges]
    nrm = np.column_stack([-d[edges, 1], d[edges, 0]]) / lengths[edges, None]
    return pts, nrm


def _rigid(rng: np.random.Generator, c: Contacts) -> Contacts:
    a = rng.uniform(-np.pi, np.pi)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return c[0] @ r.T + rng.uniform(-10, 10, 2), c[1] @ r.T


def _on_facet(rng: np.random.Generator, m: int) -> Contacts:
    """Box touched once per side with the right contact level with the left: origin on a facet."""
    a = rng.uniform(0.1, 0.9)
    c, e = rng.uniform(0.1, 0.9, 2)
    pts = [(0, a), (1, a), (c, 0), (e, 1)]
    nrm = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    return _rigid(rng, (np.array(pts, float), np.array(nrm, float)))


def _parallel(rng: np.random.Generator, m: int) -> Contacts:
    """Box held on two opposite faces only."""
    k = max(2, m // 2)
    z = rng.uniform(0, 1, 2 * k)
    pts = np.column_stack([np.r_[np.zeros(k), np.ones(k)], z])
    nrm = np.array([(1.0, 0.0)] * k + [(-1.0, 0.0)] * k)
    return _rigid(rng, (pts, nrm))


def _concurrent(rng: np.random.Generator, m: int) -> Contacts:
    """Normals whose lines meet in one point (a disc touched anywhere)."""
    ang = rng.uniform(0, 2 * np.pi, max(m, 4))
    pts = np.column_stack([np.cos(ang), np.sin(ang)])
    return _rigid(rng, (pts, -pts))


def _duplicates(rng: np.random.Generator, m: int) -> Contacts:
    """A random boundary set with every contact given twice."""
    pts, nrm = _boundary(rng, max(2, m // 2))
    return np.vstack([pts, pts]), np.vstack([nrm, nrm])


def _rank1(rng: np.random.Generator, m: int) -> Contacts:
    """One normal direction, all contacts on the line along it: wrenches on one ray."""
    s = rng.uniform(-1, 1, max(m, 4))
    pts = np.column_stack([s, np.zeros_like(s)])
    nrm = np.tile([1.0, 0.0], (len(s), 1))
    return _rigid(rng, (pts, nrm))


def _rank2(rng: np.random.Generator, m: int) -> Contacts:
    """Normals all along ±x at random heights: the wrenches span (f_x, τ) only."""
    k = max(m, 4)
    pts = np.column_stack([rng.choice([0.0, 1.0], k), rng.uniform(0, 1, k)])
    nrm = np.column_stack([np.where(pts[:, 0] == 0, 1.0, -1.0), np.zeros(k)])
    return _rigid(rng, (pts, nrm))


CLASSES: dict[str, Callable[[np.random.Generator, int], Contacts]] = {
    "random": _boundary,
    "on-facet": _on_facet,
    "parallel": _parallel,
    "concurrent": _concurrent,
    "duplicates": _duplicates,
    "rank1": _rank1,
    "rank2": _rank2,
}
DEGENERATE = ("on-facet", "parallel", "concurrent", "duplicates", "rank1", "rank2")


def make_contact_sets(
    n: int, m: int, *, rng: int | np.random.Generator | None = 0, degenerate: bool = False
) -> list[tuple[str, NDArray[np.float64]]]:
    """``n`` random boundary sets of ``m`` contacts (and ``n`` of each degenerate class).

    Returns
    -------
    list of (class name, (3, m_i) wrench matrix)
    """
    gen = np.random.default_rng(rng)
    names = ["random"] + (list(DEGENERATE) if degenerate else [])
    out = []
    for name in names:
        for _ in range(n):
            pts, nrm = CLASSES[name](gen, m)
            out.append((name, wrench_matrix(pts, nrm)))
    return out


@dataclass(frozen=True)
class SetOutcome:
    """One contact set's results, one per backend, with the time each took (seconds)."""

    kind: str
    m: int
    results: dict[str, ClosureResult]
    seconds: dict[str, float]

    @property
    def statuses_agree(self) -> bool:
        return len({r.status for r in self.results.values()}) == 1

    @property
    def verdicts_agree(self) -> bool:
        return len({r.is_closed for r in self.results.values()}) == 1


@dataclass(frozen=True)
class ComparisonReport:
    """Agreement and latency of the backends over a collection of contact sets."""

    methods: tuple[str, ...]
    outcomes: tuple[SetOutcome, ...]

    def kinds(self) -> list[str]:
        return list(dict.fromkeys(o.kind for o in self.outcomes))

    def agreement(self, kind: str | None = None, *, strict: bool = False) -> float:
        """Fraction of sets on which every backend gives the same verdict (or status)."""
        sel = [o for o in self.outcomes if kind is None or o.kind == kind]
        if not sel:
            return float("nan")
        return float(np.mean([o.statuses_agree if strict else o.verdicts_agree for o in sel]))

    def count(self, method: str, status: ClosureStatus, kind: str | None = None) -> int:
        return sum(
            1
            for o in self.outcomes
            if (kind is None or o.kind == kind) and o.results[method].status is status
        )

    def latency(self, method: str, q: float, kind: str | None = None) -> float:
        """Quantile ``q`` of the per-check time of ``method`` in seconds (one class or all)."""
        sel = [o.seconds[method] for o in self.outcomes if kind is None or o.kind == kind]
        return float(np.quantile(sel, q))

    def disagreements(self) -> list[SetOutcome]:
        return [o for o in self.outcomes if not o.statuses_agree]


def compare_backends(
    sets: Sequence[tuple[str, NDArray[np.float64]]],
    *,
    methods: Sequence[str] = tuple(METHODS),
    tol: Tolerances = DEFAULT_TOLERANCES,
) -> ComparisonReport:
    """Run every backend on every set, timing each call.

    Each backend runs over all the sets in its own pass (after one untimed warm-up call),
    so that one backend's work does not evict another's caches between timed calls.
    """
    results: dict[str, list[ClosureResult]] = {}
    seconds: dict[str, list[float]] = {}
    clock = time.perf_counter
    for method in methods:
        form_closure_wrench(sets[0][1], method=method, tol=tol)  # warm-up: imports, caches
        res, sec = [], []
        for _, w in sets:
            t0 = clock()
            res.append(form_closure_wrench(w, method=method, tol=tol))
            sec.append(clock() - t0)
        results[method], seconds[method] = res, sec
    outcomes = tuple(
        SetOutcome(
            kind,
            w.shape[1],
            {m: results[m][i] for m in methods},
            {m: seconds[m][i] for m in methods},
        )
        for i, (kind, w) in enumerate(sets)
    )
    return ComparisonReport(tuple(methods), outcomes)
