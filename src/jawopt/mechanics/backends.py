"""The mechanics backends: how the toppling analysis computes each of its sets.

Two independent paths compute everything (docs/model.md §4): the contact-mode LPs
(Clarabel; the reference, :mod:`jawopt.mechanics.lp_sets`) and the closed forms (cone
membership by Cramer's rule with exact critical heights; the fast path,
:mod:`jawopt.mechanics.functions`, :mod:`jawopt.mechanics.phases`).  Each is one
:class:`MechanicsBackend` in :data:`BACKENDS`, selected by
``FeasibilityOptions(backend=...)``; a new backend is one more entry.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from jawopt.mechanics.functions import (
    TipPair,
    pinch_sets_rows,
    rolling_sets_rows,
    wedge_sets_rows,
)
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.lp_sets import (
    lp_pinch_set,
    lp_pushing_safe_set,
    lp_rest_possible,
    lp_rolling_set,
    lp_wedge_set,
)
from jawopt.mechanics.phases import pushing_safe_set, rest_possible_fast

__all__ = ["BACKENDS", "MechanicsBackend"]

# (tip set-ups, angles, z_A′ per row, optional bounds per row) -> one Intervals per row
RowsFn = Callable[..., list[Intervals]]


@dataclass(frozen=True)
class MechanicsBackend:
    """One way of computing the analysis' sets.

    Attributes
    ----------
    name : str
    rolling_rows, wedge_rows, pinch_rows : the rolling, wedge and pinch sets of z_A, one
        row per (tip set-up, θ, z_A′), batched: ``fn(pairs, thetas, z_ap, bounds=None)``
    pushing_safe : TipPair -> (the pushing-safe z_A′ set, {failure: heights}) at θ = 0
    rest_possible : the test whether the part can rest on {P, A′} at an angle (the fall)
    description : str, one line for listings
    """

    name: str
    rolling_rows: RowsFn
    wedge_rows: RowsFn
    pinch_rows: RowsFn
    pushing_safe: Callable[[TipPair], tuple[Intervals, dict[str, Intervals]]]
    rest_possible: Callable[..., Any]
    description: str


def _rows(fn: Callable[[TipPair, float, float], Intervals]) -> RowsFn:
    """A per-angle set function of the LP reference applied row by row (it has no batch):
    row k is ``fn(pairs[k], thetas[k], z_ap[k])``; ``z_ap`` is one height or one per row."""

    def many(
        pairs: Sequence[TipPair], thetas: Any, z_ap: Any, within: Any = None
    ) -> list[Intervals]:  # the LP decides every height: no bounds
        thetas = np.asarray(thetas, dtype=float)
        zs = np.broadcast_to(np.asarray(z_ap, dtype=float), thetas.shape)
        rows = zip(pairs, thetas, zs, strict=True)
        return [fn(pair, float(t), float(z)) for pair, t, z in rows]

    return many


BACKENDS: dict[str, MechanicsBackend] = {
    b.name: b
    for b in (
        MechanicsBackend(
            "closed-form",
            rolling_sets_rows,
            wedge_sets_rows,
            pinch_sets_rows,
            pushing_safe_set,
            rest_possible_fast,
            "closed forms: cone membership by Cramer's rule, exact critical heights (default)",
        ),
        MechanicsBackend(
            "lp",
            _rows(lp_rolling_set),
            _rows(lp_wedge_set),
            _rows(lp_pinch_set),
            lp_pushing_safe_set,
            lp_rest_possible,
            "contact-mode LPs solved by Clarabel (the slow reference)",
        ),
    )
}
