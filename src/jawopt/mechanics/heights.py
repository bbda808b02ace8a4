"""What the toppling analysis answers, and how it samples (docs/model.md §4.4).

:class:`HeightSample` — the feasible toppling-tip heights for one pushing-tip height;
:class:`PairFeasibility` — those of one tip-edge pair; :class:`FeasibilityOptions` — the
sampling choices.  Computed by :mod:`jawopt.mechanics.feasible` walking the phases of
:mod:`jawopt.mechanics.sequence`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from jawopt.errors import InvalidArgumentError, UnknownMethodError
from jawopt.mechanics.backends import BACKENDS
from jawopt.mechanics.intervals import Intervals
from jawopt.mechanics.reasons import Reason

__all__ = ["DEFAULT_OPTIONS", "FeasibilityOptions", "HeightSample", "PairFeasibility"]


@dataclass(frozen=True)
class FeasibilityOptions:
    """Sampling choices (documented in docs/mechanics.md).

    Attributes
    ----------
    theta_step : float, radians (default 2°)
    mu_t_step : float, spacing of the fixed grid of jaw-friction values (multiples of the
        step inside [μ_t,min, μ_t,max], plus both ends) at which the rolling set is
        intersected; a fixed grid makes widening the range add samples, never move them
    z_ap_samples : int, pushing-tip heights tried (spaced geometrically up from the bottom)
    rest_step : float, radians, scan step for the rest windows (default 0.25°)
    refine : bool, batched zoom on the angles that bind the ends of the feasible set
    backend : "closed-form" (default) or "lp"
        How each height set is computed: the closed forms of
        :mod:`jawopt.mechanics.functions` or the contact-mode LPs
        (:mod:`jawopt.mechanics.lp_sets`, the slow reference).
    push_rear_share : float in [0, 1), the pushing margin: while the part is pushed along
        the table the rear support v_1 must carry at least this share of its weight
        (default 0.1), so that the push stays away from premature rolling (at 0 the part
        may slide with v_1 about to lift: the paper's condition, without margin)
    handover : bool, let the toppling tip hand over from e_j across a vertex to the next
        edge of the right chain when no height stays on e_j alone (default True;
        docs/model.md §3.2, "Hand-over")
    landing : bool, for a target on the next face (θ_d = θ_max): let the pushing tip ride the
        landing edge and slide off it, the jaws opening to lower the part onto its face
        (docs/model.md §3.5). Experimental, off by default: the motion models the tumble
        as P sliding the whole lowering with the right jaw at rest, which its modules would
        stop, and 4 of 18 generated triangles' designs fail the simulation or its errors
    """

    theta_step: float = math.radians(2.0)
    mu_t_step: float = 0.1
    z_ap_samples: int = 6
    rest_step: float = math.radians(0.25)
    refine: bool = True
    backend: str = "closed-form"
    push_rear_share: float = 0.1
    handover: bool = True
    landing: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.backend, str) or self.backend not in BACKENDS:
            known = "; ".join(f"{b.name} ({b.description})" for b in BACKENDS.values())
            raise UnknownMethodError(
                f"backend: expected one of {known}; got {self.backend!r}", field="backend"
            )
        if not (0 < self.theta_step <= math.radians(15)):
            raise InvalidArgumentError(
                f"theta_step: expected (0, 15°] in radians, got {self.theta_step}",
                field="theta_step",
            )
        if not self.mu_t_step > 0:
            raise InvalidArgumentError(
                f"mu_t_step: expected a step > 0, got {self.mu_t_step}", field="mu_t_step"
            )
        share = self.push_rear_share
        if isinstance(share, bool) or not isinstance(share, (int, float)) or not 0 <= share < 1:
            raise InvalidArgumentError(
                f"push_rear_share: expected a share of the weight in [0, 1), got {share!r}",
                field="push_rear_share",
            )
        if self.z_ap_samples < 1:
            raise InvalidArgumentError(
                f"z_ap_samples: expected a whole number >= 1, got {self.z_ap_samples}",
                field="z_ap_samples",
            )


DEFAULT_OPTIONS = FeasibilityOptions()


@dataclass(frozen=True)
class HeightSample:
    """Feasible toppling-tip heights for one pushing-tip height.

    Attributes
    ----------
    z_ap : float
    z_a : Intervals, feasible heights of A
    theta_f : float, end of the driven phase (max over the friction corners)
    theta_end : float, min(θ_f, θ_d)
    reason : Reason or None, why ``z_a`` is empty (None when it is not)
    handover : bool, the heights ``z_a`` hand over from e_j to the next edges of the right
        chain as the part turns (no height stays on e_j alone)
    push_friction : float or None, the table friction at which the final push is checked:
        the largest in the instance's range at which the part leaves the toppling tip
        before θ_d (μ_s,max when it does there; docs/model.md §3.4); None when it reaches
        θ_d on both tips at every table friction of the range, so that the right jaw
        still touches it there and nothing pushes it along the table alone
    """

    z_ap: float
    z_a: Intervals
    theta_f: float
    theta_end: float
    reason: Reason | None = None
    handover: bool = False
    push_friction: float | None = None


@dataclass(frozen=True)
class PairFeasibility:
    """The feasible tip heights of one tip-edge pair (e_i, e_j).

    Attributes
    ----------
    i, j : int, canonical edge indices of the placed part
    z_ap_candidates : Intervals, z_A′ heights that pass conditions 1–3
    samples : tuple of HeightSample
    reason : Reason or None, the first condition that fails for every height (None when
        feasible)
    exclusions : tuple of Reason, what removed each excluded height range
    """

    i: int
    j: int
    z_ap_candidates: Intervals
    samples: tuple[HeightSample, ...] = ()
    reason: Reason | None = None
    exclusions: tuple[Reason, ...] = field(default=())

    @property
    def feasible(self) -> bool:
        return any(not s.z_a.empty for s in self.samples)

    @property
    def feasible_z_ap(self) -> Intervals:
        """The sampled z_A′ values with a non-empty z_A set (as degenerate intervals)."""
        return Intervals.from_spans((s.z_ap, s.z_ap) for s in self.samples if not s.z_a.empty)

    def best(self) -> tuple[float, float, float] | None:
        """(z_A′, z_A, tolerance): the sample and height with the widest z_A margin.

        The tolerance is the half-width of the widest feasible z_A span (its centre is the
        chosen z_A); ties go to the lower z_A′ (a longer pushing module).
        """
        best = None
        for s in self.samples:
            span = s.z_a.widest()
            if span is None:
                continue
            tolerance = 0.5 * (span[1] - span[0])
            key = (round(tolerance, 12), -s.z_ap)
            if best is None or key > best[0]:
                best = (key, (s.z_ap, 0.5 * (span[0] + span[1]), tolerance))
        return None if best is None else best[1]
