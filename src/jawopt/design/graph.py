"""Module selection: k-best jaw profiles over the candidate segment graph (docs/model.md §7).

Nodes are one jaw's candidate segments; an arc u -> v joins two segments that can stand
one above the other (v starts at least ``min_gap`` above u's top).  A jaw profile is a path
(a chain of modules bottom to top), its weight the total contact length.  Segments that
must be used (the pushing tip's module) are enforced by dropping every segment that
conflicts with them and requiring them on the path.  The heaviest profiles are listed
best-first by dynamic programming over the DAG (networkx's topological order), keeping
the ``k`` best partial paths per node and module count — a resource-constrained k-best
longest path.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from jawopt.design.segments import CandidateSegment, Module

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["Profile", "best_profiles", "segment_graph"]


@dataclass(frozen=True)
class Profile:
    """A jaw profile: its modules bottom to top — flush candidate segments and, on the
    right jaw, maybe a dedicated :class:`~jawopt.design.segments.TipModule` — and their
    total contact length."""

    segments: tuple[Module, ...]
    length: float


def _conflict(a: Module, b: Module, gap: float) -> bool:
    return not (a.z_hi + gap <= b.z_lo or b.z_hi + gap <= a.z_lo)


def segment_graph(segments: Sequence[Module], min_gap: float = 0.0) -> nx.DiGraph:
    """The DAG of one jaw's segments (a networkx DiGraph): an arc u -> v when v can stand
    above u."""
    import networkx as nx  # lazy: 0.15 s of import time for every CLI start

    g = nx.DiGraph()
    for k, s in enumerate(segments):
        g.add_node(k, segment=s, weight=s.length)
    for a, sa in enumerate(segments):
        for b, sb in enumerate(segments):
            if a != b and sb.z_lo >= sa.z_hi + min_gap - 1e-12:
                g.add_edge(a, b)
    return g


def best_profiles(
    segments: Sequence[CandidateSegment],
    *,
    required: Sequence[Module] = (),
    min_gap: float = 0.0,
    max_modules: int | None = None,
    k: int = 10,
) -> list[Profile]:
    """The ``k`` heaviest profiles (best first) that contain every required segment.

    Parameters
    ----------
    segments : one jaw's candidate segments
    required : modules that must be on every profile (e.g. the pushing tip's module, or a
        dedicated toppling-tip module)
    min_gap : least vertical gap between two modules on the jaw
    max_modules : the most modules a profile may have (None: no limit)
    k : how many profiles
    """
    pool: list[Module] = [
        s for s in segments if s in required or not any(_conflict(s, r, min_gap) for r in required)
    ]
    for r in required:
        if r not in pool:
            pool.append(r)
    pool.sort(key=lambda s: (s.z_lo, s.z_hi))
    g = segment_graph(pool, min_gap)
    need = {pool.index(r) for r in required}
    limit = max_modules if max_modules is not None else len(pool)
    if len(need) > limit:
        return []
    # best[node] = list of (length, path) for paths ending at node, at most k per count
    import networkx as nx

    best: dict[int, list[tuple[float, tuple[int, ...]]]] = {}
    for v in nx.topological_sort(g):
        w = g.nodes[v]["weight"]
        cands: list[tuple[float, tuple[int, ...]]] = [(w, (v,))]
        for u in g.predecessors(v):
            cands += [
                (length + w, (*path, v)) for length, path in best.get(u, []) if len(path) < limit
            ]
        # keep the k best for each module count, so the count limit cannot starve us
        by_count: dict[int, list[tuple[float, tuple[int, ...]]]] = {}
        for c in cands:
            by_count.setdefault(len(c[1]), []).append(c)
        best[v] = [c for lst in by_count.values() for c in heapq.nlargest(k, lst)]
    complete = [
        (length, path) for lst in best.values() for length, path in lst if need <= set(path)
    ]
    if not complete and not need:
        return [Profile((), 0.0)]
    complete = heapq.nlargest(k, set(complete))
    return [Profile(tuple(pool[i] for i in path), float(length)) for length, path in complete]
