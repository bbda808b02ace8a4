"""Toppling analysis of an instance: every tip-edge pair, with reasons (docs/model.md §4)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from jawopt.instance import Instance
from jawopt.mechanics._checks import finite, finite_array
from jawopt.mechanics.contacts import left_chain, right_chain, theta_t
from jawopt.mechanics.feasible import (
    DEFAULT_OPTIONS,
    FeasibilityOptions,
    PairFeasibility,
    check_tips,
    feasible_tip_heights_many,
    mu_t_values,
)
from jawopt.mechanics.functions import TipPair, jamming_height, rolling_height
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.reasons import Reason
from jawopt.mechanics.sequence import DEFAULT_SEQUENCE, PhaseSequence
from jawopt.part import Part

__all__ = [
    "THALES_TOL",
    "ToppleReport",
    "analyse_toppling",
    "geometric_functions",
    "inside_thales",
    "thales_value",
]


@dataclass(frozen=True)
class ToppleReport:
    """Toppling feasibility of an instance (in the canonical counter-clockwise frame).

    Attributes
    ----------
    part : Part, placed and (for a clockwise rotation) mirrored
    theta_d, theta_t, theta_max : float, radians
    mirrored : bool, True when the instance was mirrored to make the rotation CCW
    pairs : tuple of PairFeasibility, one per (left edge, right edge) at θ = 0
    edge_labels : dict canonical edge -> the user's edge index
    """

    part: Part
    theta_d: float
    theta_t: float
    theta_max: float
    mirrored: bool
    pairs: tuple[PairFeasibility, ...]
    edge_labels: dict[int, int]

    @property
    def feasible_pairs(self) -> list[PairFeasibility]:
        return [p for p in self.pairs if p.feasible]

    def diagnosis(self) -> str:
        """Why no pair works, in words (empty when some pair works)."""
        if self.feasible_pairs:
            return ""
        if not self.pairs:
            return "no edge pair faces the two jaws at θ = 0"
        if self.part.n == 3:
            thales = thales_value(self.part)
            if inside_thales(self.part):
                return (
                    "the apex lies inside the Thales circle over the support edge "
                    f"((x−½)² + z² − ¼ = {thales:.4g} < 0 in units of the edge): the apex angle "
                    "exceeds 90°, so the toppling moment cannot be produced at θ = 0 for any "
                    "friction or ε (docs/model.md §8)"
                )
        if self.theta_d > self.theta_t and self.theta_t >= self.theta_max:
            return (
                f"θ_t = {math.degrees(self.theta_t):.2f}° ≥ θ_max = "
                f"{math.degrees(self.theta_max):.2f}°: the part falls back before its COM "
                "passes over the pivot"
            )
        first = self.pairs[0]
        return f"every tip pair fails; e.g. e_{self.label(first.i)}/e_{self.label(first.j)}: " + (
            self.words(first.reason)
        )

    def label(self, k: int) -> int:
        """The user's edge index for a canonical edge."""
        return self.edge_labels[k]

    def words(self, reason: Reason | None) -> str:
        """A reason of the analysis in words, in the user's edge numbering ("" for None)."""
        return "" if reason is None else reason.text(self.label)


THALES_TOL = 1e-9
"""An apex within this of the Thales circle, in (x₃ − ½)² + z₃² − ¼ with the support edge
of unit length, is on the circle, not inside: far above the rounding of the expression (a
few 1e-17 for apexes of order 1), far below any apex one would draw."""


def inside_thales(part: Part) -> bool:
    """Whether a placed triangle's apex lies strictly inside the Thales circle over its
    support edge, by :data:`THALES_TOL` (an apex on the circle up to rounding is not)."""
    return thales_value(part) < -THALES_TOL


def thales_value(part: Part) -> float:
    """(x₃ − ½)² + z₃² − ¼ for the apex of a placed triangle, support edge scaled to unit:
    negative when the apex is inside the Thales circle over the support edge (docs/model.md §8)."""
    length = float(part.vertices[1][0])
    x3, z3 = part.vertices[2] / length
    return float((x3 - 0.5) ** 2 + z3**2 - 0.25)


def analyse_toppling(
    instance: Instance,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
    *,
    memo: AnalysisMemo | None = None,
    sequence: PhaseSequence = DEFAULT_SEQUENCE,
) -> ToppleReport:
    """Feasible tip heights for every tip-edge pair of an instance.

    ``memo`` keeps the pushing phase's and the fall's answers for later analyses of the
    same part (:class:`~jawopt.mechanics.memo.AnalysisMemo`; a fresh one when None);
    ``sequence`` is the phases of the closing to check (:mod:`jawopt.mechanics.sequence`).

    The instance is solved in its canonical frame (pivot at the origin, counter-clockwise
    rotation; a clockwise instance is mirrored).  Edge indices in the result are canonical;
    :attr:`ToppleReport.edge_labels` maps them to the user's numbering.
    """
    part = instance.canonical
    f = instance.friction
    theta_d = instance.theta_d
    lefts = left_chain(part, 0.0)
    rights = right_chain(part, 0.0)
    pairs = tuple(
        feasible_tip_heights_many(
            part,
            [(i, j) for i in lefts for j in rights],
            theta_d,
            epsilon=instance.epsilon,
            mu_s_max=f.mu_s_max,
            mu_t_min=f.mu_t_min,
            mu_t_max=f.mu_t_max,
            options=options,
            memo=memo,
            sequence=sequence,
            mu_s_min=f.mu_s_min,
        )
    )
    labels = {k: instance.part.input_edge(_to_part_edge(instance, k))[0] for k in range(part.n)}
    return ToppleReport(
        part, theta_d, theta_t(part), part.exterior_angle(0), instance.clockwise, pairs, labels
    )


def _to_part_edge(instance: Instance, k: int) -> int:
    """Canonical edge k of the placed (maybe mirrored) part -> edge of instance.part."""
    n = instance.part.n
    if not instance.clockwise:
        return (instance.support_edge + k) % n
    # mirrored: placed edge m maps to mirrored edge n - 2 - m, re-placed from edge n - 2
    m = (k + n - 2) % n  # edge of the mirrored (un-re-placed) part
    placed_edge = (n - 2 - m) % n
    return (instance.support_edge + placed_edge) % n


def geometric_functions(
    part: Part,
    i: int,
    j: int,
    thetas: ArrayLike,
    z_ap: float,
    *,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    mu_t_step: float = 0.1,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """H_j(θ) (max over the jaw-friction samples at μ_s,max) and J_j(θ) (at the maxima).

    Returns
    -------
    H, J : (k,) float; H = +inf where no height rolls, J = −inf where no wedge exists.
    """
    check_tips(part, i, j, 0.0, mu_s_max, mu_t_min, mu_t_max)
    th = finite_array(thetas, "thetas")
    z_ap = finite(z_ap, "z_ap")
    mus = mu_t_values(mu_t_min, mu_t_max, mu_t_step)
    h = np.array(
        [
            max(rolling_height(TipPair(part, i, j, mu_s_max, m), float(t), z_ap) for m in mus)
            for t in th
        ]
    )
    jj = np.array(
        [jamming_height(TipPair(part, i, j, mu_s_max, mu_t_max), float(t), z_ap) for t in th]
    )
    return h, jj
