"""Finite unions of closed intervals on the real line (tip-height sets)."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Intervals", "cells_where"]


@dataclass(frozen=True)
class Intervals:
    """A finite union of disjoint closed intervals, sorted: ((lo, hi), ...).

    Endpoints are treated as closed; where a bound is strict in the mechanics (the jamming
    function J is a strict lower bound), the caller says so in words.

    Examples
    --------
    >>> a = Intervals.of((0, 1), (2, 3))
    >>> a.intersect(Intervals.of((0.5, 2.5))).spans
    ((0.5, 1.0), (2.0, 2.5))
    >>> a.subtract(Intervals.of((0.5, 2.5))).spans
    ((0.0, 0.5), (2.5, 3.0))
    """

    spans: tuple[tuple[float, float], ...] = ()

    @classmethod
    def of(cls, *spans: tuple[float, float]) -> Intervals:
        return cls.from_spans(spans)

    @classmethod
    def from_spans(cls, spans: Iterable[tuple[float, float]], gap: float = 0.0) -> Intervals:
        """Normalise: drop empty spans, sort, merge overlapping (or closer than ``gap``)."""
        items = sorted((float(a), float(b)) for a, b in spans if b >= a)
        if len(items) <= 1:  # nothing to merge (the commonest case)
            return cls(tuple(items))
        merged: list[list[float]] = []
        for a, b in items:
            if merged and a <= merged[-1][1] + gap:
                merged[-1][1] = max(merged[-1][1], b)
            else:
                merged.append([a, b])
        return cls(tuple((a, b) for a, b in merged))

    @classmethod
    def many_from_spans(
        cls, count: int, sets: ArrayLike, lo: ArrayLike, hi: ArrayLike
    ) -> list[Intervals]:
        """``from_spans`` of ``count`` sets at once: span k, (lo[k], hi[k]), belongs to set
        ``sets[k]``.  The same sets as one ``from_spans`` call each with its spans in the
        given order, for many small sets at the cost of one sort.

        >>> Intervals.many_from_spans(3, [2, 0, 2], [0.0, 5.0, 1.0], [2.0, 6.0, 3.0])
        [Intervals(spans=((5.0, 6.0),)), Intervals(spans=()), Intervals(spans=((0.0, 3.0),))]
        """
        sets, lo, hi = np.asarray(sets), np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        keep = hi >= lo
        sets, lo, hi = sets[keep], lo[keep], hi[keep]
        order = np.lexsort((hi, lo, sets))  # stable: ties keep their given order
        rows, a, b = sets[order].tolist(), lo[order].tolist(), hi[order].tolist()
        out = [cls()] * count
        k, total = 0, len(rows)
        while k < total:
            row = rows[k]
            merged: list[list[float]] = []
            while k < total and rows[k] == row:
                if merged and a[k] <= merged[-1][1]:
                    merged[-1][1] = max(merged[-1][1], b[k])
                else:
                    merged.append([a[k], b[k]])
                k += 1
            out[row] = cls(tuple((x, y) for x, y in merged))
        return out

    @property
    def empty(self) -> bool:
        return not self.spans

    @property
    def lo(self) -> float:
        """Infimum (+inf when empty)."""
        return self.spans[0][0] if self.spans else math.inf

    @property
    def hi(self) -> float:
        """Supremum (-inf when empty)."""
        return self.spans[-1][1] if self.spans else -math.inf

    @property
    def length(self) -> float:
        return float(sum(b - a for a, b in self.spans))

    def contains(self, x: float, tol: float = 0.0) -> bool:
        return any(a - tol <= x <= b + tol for a, b in self.spans)

    def union(self, other: Intervals) -> Intervals:
        return Intervals.from_spans(self.spans + other.spans)

    def intersect(self, other: Intervals) -> Intervals:
        out = []
        i = j = 0
        while i < len(self.spans) and j < len(other.spans):
            a0, a1 = self.spans[i]
            b0, b1 = other.spans[j]
            lo, hi = max(a0, b0), min(a1, b1)
            if lo <= hi:
                out.append((lo, hi))
            if a1 < b1:
                i += 1
            else:
                j += 1
        return Intervals(tuple(out))

    def subtract(self, other: Intervals) -> Intervals:
        """Points of self not in the interior of other (boundaries kept)."""
        result = list(self.spans)
        for b0, b1 in other.spans:
            nxt = []
            for a0, a1 in result:
                if b1 <= a0 or b0 >= a1:
                    nxt.append((a0, a1))
                    continue
                if a0 < b0:
                    nxt.append((a0, b0))
                if b1 < a1:
                    nxt.append((b1, a1))
            result = nxt
        return Intervals.from_spans(result)

    def widest(self) -> tuple[float, float] | None:
        """The longest span, or None."""
        return max(self.spans, key=lambda s: s[1] - s[0]) if self.spans else None

    def __iter__(self) -> Iterator[tuple[float, float]]:
        return iter(self.spans)

    def __len__(self) -> int:
        return len(self.spans)

    def __str__(self) -> str:
        if not self.spans:
            return "∅"
        return " ∪ ".join(f"[{a:.6g}, {b:.6g}]" for a, b in self.spans)


def cells_where(
    predicate: Callable[[NDArray[np.float64]], NDArray[np.bool_]],
    lo: float,
    hi: float,
    critical: Sequence[float] | NDArray[np.float64],
) -> Intervals:
    """The set {s in [lo, hi] : predicate(s)}, given every point where it may change.

    ``critical`` must contain every value at which the predicate can switch (roots of
    the Cramer numerators and denominators, slip transitions); between two consecutive
    critical values the predicate is constant, so one test at each cell's midpoint decides
    the whole cell.  The endpoints of the result are therefore exact critical values.
    Critical values are also tested themselves, so isolated feasible points are kept.

    ``predicate`` is vectorised: (k,) float -> (k,) bool.
    """
    if hi < lo:
        return Intervals()
    cuts = np.asarray(critical, dtype=float)
    cuts = cuts[np.isfinite(cuts) & (cuts > lo) & (cuts < hi)]
    cuts = np.unique(np.concatenate([[lo], cuts, [hi]]))
    if cuts.size == 1:
        return Intervals.of((lo, hi)) if bool(predicate(cuts)[0]) else Intervals()
    mids = 0.5 * (cuts[:-1] + cuts[1:])
    ok = np.asarray(predicate(np.concatenate([mids, cuts])), dtype=bool)
    ok_mid, ok_pt = ok[: mids.size], ok[mids.size :]
    spans = [(cuts[i], cuts[i + 1]) for i in np.flatnonzero(ok_mid)]
    spans += [(c, c) for c, flag in zip(cuts, ok_pt, strict=True) if flag]
    return Intervals.from_spans(spans)
