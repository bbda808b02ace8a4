"""Feasible tip heights of a tip-edge pair over the whole motion (docs/model.md §4.2–4.4).

For the pushing tip A′ on left edge e_i and the toppling tip A on right edge e_j, and a
desired rotation θ_d, find the heights (z_A′, z_A) at which closing the gripper pushes the
part, topples it about P to θ_end = min(θ_f, θ_d), lets it fall on to θ_d, for every
friction value in the ranges.

The conditions (each a phase of :mod:`jawopt.mechanics.sequence`, which this module's
front ends walk in the order Setup 1–2, Pushing 3, ToppleStart 5 at θ = 0, Fall 4,
Toppling 5; the first that fails is the diagnosis):

1. e_i faces the left jaw at 0 and at θ_d, e_j faces the right jaw at 0;
2. A′ stays on e_i, at least ε from its vertices, for θ in [0, θ_d] (a fixed height on the
   jaw: the intersection of the edge's height ranges);
3. pushing at θ = 0 is safe (sliding, no premature rolling, no jamming) for every sampled
   jaw friction at μ_s,max;
4. for each sampled z_A′: the fall from θ_f to θ_d does not stop early (no rest on
   {P, A′} in (θ_f, θ_d) at any friction corner);
5. for each θ in the sampled [0, θ_end) (up to θ_f − 1e-6 rad, where N_A reaches 0, or to
   θ_d itself when θ_d < θ_f): z_A on e_j with ε clearance, in the rolling set
   for every sampled μ_t (at μ_s,max), outside the wedge set and outside the pinch set (at
   μ_s,max, μ_t,max).

Friction (docs/model.md §4.3): H is non-decreasing in μ_s (so μ_s,max), but not monotone in
μ_t, so the rolling set is intersected over the jaw-friction values of a grid of
``mu_t_step`` over [μ_t,min, μ_t,max]; the wedge and pinch sets only grow with the cones,
so their worst case is (μ_s,max, μ_t,max); premature rolling is worst at μ_t,min and
jamming at μ_t,max, both covered by the samples; θ_f is taken at the friction corner that
maximises it and the next rest window at the corner that minimises it.

Sampling (docs/model.md §4.4): θ on a grid of ``theta_step`` plus 0, θ_t and θ_end, with a
batched zoom (two rounds of 12 angles) around the angle that binds each end of the
feasible set; z_A′ on ``z_ap_samples`` heights spread over its candidate range.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from jawopt.errors import InvalidArgumentError
from jawopt.mechanics._checks import edge_index, finite, friction, height, non_negative
from jawopt.mechanics.contacts import theta_t
from jawopt.mechanics.height_sets import feasible_sets
from jawopt.mechanics.heights import (
    DEFAULT_OPTIONS,
    FeasibilityOptions,
    HeightSample,
    PairFeasibility,
)
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.sequence import DEFAULT_SEQUENCE, AnalysisProblem, PhaseSequence
from jawopt.part import Part

__all__ = [
    "DEFAULT_OPTIONS",
    "FeasibilityOptions",
    "HeightSample",
    "PairFeasibility",
    "check_problem",
    "check_tips",
    "feasible_sets_at",
    "feasible_tip_heights",
    "feasible_tip_heights_many",
    "mu_t_values",
    "tip_heights_at",
]


def check_problem(
    part: object,
    i: object,
    j: object,
    theta_d: object,
    epsilon: object,
    mu_s_max: object,
    mu_t_min: object,
    mu_t_max: object,
) -> None:
    """Raise :class:`~jawopt.errors.InvalidArgumentError` unless the arguments describe a
    toppling problem: :func:`check_tips` and a finite 0 < θ_d < π."""
    check_tips(part, i, j, epsilon, mu_s_max, mu_t_min, mu_t_max)
    theta_d = finite(theta_d, "theta_d", "a finite angle in radians")
    if not 0 < theta_d < math.pi:
        raise InvalidArgumentError(
            f"theta_d: expected a counter-clockwise rotation in radians, 0 < θ_d < π; got "
            f"{theta_d!r} (a clockwise rotation is solved on the mirrored part: use "
            "Instance.canonical)"
        )


def check_tips(
    part: object,
    i: object,
    j: object,
    epsilon: object,
    mu_s_max: object,
    mu_t_min: object,
    mu_t_max: object,
) -> None:
    """Raise :class:`~jawopt.errors.InvalidArgumentError` unless the arguments describe a
    tip pair: a placed Part, two different edge indices, non-negative finite ε and
    friction with μ_t,min <= μ_t,max (for the callers without a rotation)."""
    if not isinstance(part, Part):
        raise InvalidArgumentError(
            f"part: expected a jawopt Part (placed), got {type(part).__name__}; "
            "take Instance.canonical"
        )
    hint = "Tip edges come from left_chain / right_chain of the placed part."
    if edge_index(i, part.n, "i", hint) == edge_index(j, part.n, "j", hint):
        raise InvalidArgumentError(f"i, j: the two tips need different edges, got e_{i} for both")
    non_negative(epsilon, "epsilon")
    friction(mu_s_max, "mu_s_max")
    if friction(mu_t_min, "mu_t_min") > friction(mu_t_max, "mu_t_max"):
        raise InvalidArgumentError(
            f"mu_t_min, mu_t_max: expected mu_t_min <= mu_t_max, got {mu_t_min!r} > "
            f"{mu_t_max!r}; swap them"
        )


def mu_t_values(mu_t_min: float, mu_t_max: float, step: float) -> list[float]:
    """The jaw-friction samples: both ends and the multiples of ``step`` between them."""
    inner = np.arange(math.floor(mu_t_min / step) + 1, math.ceil(mu_t_max / step)) * step
    inner = inner[(inner > mu_t_min + 1e-12) & (inner < mu_t_max - 1e-12)]
    return sorted({float(mu_t_min), float(mu_t_max), *map(float, inner)})


def feasible_tip_heights(
    part: Part,
    i: int,
    j: int,
    theta_d: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
    memo: AnalysisMemo | None = None,
    sequence: PhaseSequence = DEFAULT_SEQUENCE,
    mu_s_min: float = 0.0,
) -> PairFeasibility:
    """Feasible (z_A′, z_A) for A′ on e_i and A on e_j (placed part, counter-clockwise θ_d).

    See the module docstring for the conditions and the sampling; ``memo`` keeps answers
    for later calls on the same part (:class:`~jawopt.mechanics.memo.AnalysisMemo`);
    ``sequence``: the phases to walk (:mod:`jawopt.mechanics.sequence`).
    """
    return feasible_tip_heights_many(
        part,
        [(i, j)],
        theta_d,
        epsilon=epsilon,
        mu_s_max=mu_s_max,
        mu_t_min=mu_t_min,
        mu_t_max=mu_t_max,
        options=options,
        memo=memo,
        sequence=sequence,
        mu_s_min=mu_s_min,
    )[0]


def feasible_tip_heights_many(
    part: Part,
    tips: Iterable[tuple[int, int]],
    theta_d: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
    memo: AnalysisMemo | None = None,
    sequence: PhaseSequence = DEFAULT_SEQUENCE,
    mu_s_min: float = 0.0,
) -> list[PairFeasibility]:
    """:func:`feasible_tip_heights` of several tip-edge pairs ``tips`` = [(i, j), ...] of
    one part, in lockstep: each stage of the height sampling (θ = 0, each block of the
    grid's angles, each zoom round) is one batched evaluation over every pair's heights
    still alive.  Each pair's answer
    is the one a call for it alone gives.  ``memo``, ``sequence``: as for
    :func:`feasible_tip_heights` (a fresh memo when None)."""
    memo = AnalysisMemo() if memo is None else memo
    tips = list(tips)
    for tip in tips:
        if not isinstance(tip, tuple | list) or len(tip) != 2:
            raise InvalidArgumentError(
                f"tips: expected (i, j) pairs of edge indices, got {tip!r:.60}"
            )
        check_problem(part, tip[0], tip[1], theta_d, epsilon, mu_s_max, mu_t_min, mu_t_max)
    pb = AnalysisProblem(
        part,
        tuple((tip[0], tip[1]) for tip in tips),
        theta_d,
        epsilon,
        mu_s_max,
        tuple(mu_t_values(mu_t_min, mu_t_max, options.mu_t_step)),
        theta_t(part),
        options,
        memo,
        friction(mu_s_min, "mu_s_min"),
    )
    if pb.mu_s_min > mu_s_max:
        raise InvalidArgumentError(
            f"mu_s_min, mu_s_max: expected mu_s_min <= mu_s_max, got {mu_s_min!r} > "
            f"{mu_s_max!r}; swap them",
            field="mu_s_min",
        )
    return sequence.pairs(pb)


def tip_heights_at(
    part: Part,
    i: int,
    j: int,
    theta_d: float,
    z_ap: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
    memo: AnalysisMemo | None = None,
    sequence: PhaseSequence = DEFAULT_SEQUENCE,
) -> HeightSample:
    """Feasible toppling-tip heights for one given pushing-tip height (conditions 4–5);
    ``memo`` as for :func:`feasible_tip_heights`."""
    check_problem(part, i, j, theta_d, epsilon, mu_s_max, mu_t_min, mu_t_max)
    z_ap = height(z_ap, part.scale, "z_ap")
    mus = tuple(mu_t_values(mu_t_min, mu_t_max, options.mu_t_step))
    memo = AnalysisMemo() if memo is None else memo
    pb = AnalysisProblem(
        part, ((i, j),), theta_d, epsilon, mu_s_max, mus, theta_t(part), options, memo
    )
    return sequence.heights(pb, [(0, z_ap)])[0]


def feasible_sets_at(
    part: Part,
    i: int,
    j: int,
    thetas: ArrayLike,
    z_ap: float,
    *,
    epsilon: float = 0.0,
    mu_s_max: float,
    mu_t_min: float,
    mu_t_max: float,
    options: FeasibilityOptions = DEFAULT_OPTIONS,
) -> list[Intervals]:
    """The feasible toppling-tip heights at each angle for one pushing-tip height — the
    per-angle sets the analysis intersects over the driven phase (condition 5): the usable
    part of e_j, in the rolling set at every sampled jaw friction, outside the wedge and
    pinch sets."""
    check_tips(part, i, j, epsilon, mu_s_max, mu_t_min, mu_t_max)
    z_ap = height(z_ap, part.scale, "z_ap")
    mus = tuple(mu_t_values(mu_t_min, mu_t_max, options.mu_t_step))
    thetas = np.atleast_1d(np.asarray(thetas, dtype=float))
    sets = feasible_sets(
        part,
        ((i, j),),
        epsilon,
        mu_s_max,
        mus,
        options,
        thetas,
        np.full(len(thetas), z_ap),
        np.zeros(len(thetas), dtype=np.intp),
    )
    return [f for f, _ in sets]
