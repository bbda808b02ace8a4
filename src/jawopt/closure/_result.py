"""The result type shared by every form-closure backend."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["ClosureResult", "ClosureStatus"]


class ClosureStatus(enum.Enum):
    """Verdict of a form-closure test.

    CLOSED
        The origin lies strictly inside the convex hull of the wrenches, by more than the
        tolerance: the contacts immobilise the part to first order.
    NOT_CLOSED
        The origin is outside the hull or on it, or the wrenches are flat (rank < 3).
    MARGINAL
        The origin lies within the tolerance band of the hull boundary: the verdict would
        flip under a perturbation of the order of the tolerance.  Treat as not closed.
    """

    CLOSED = "closed"
    NOT_CLOSED = "not closed"
    MARGINAL = "marginal"


@dataclass(frozen=True, eq=False)
class ClosureResult:
    """Outcome of one form-closure test.

    Attributes
    ----------
    status : ClosureStatus
    margin : float
        Backend-specific, positive when closed (see :func:`jawopt.closure.form_closure`):
        ``hull`` — signed distance from the origin to the nearest hull facet (scaled wrench
        units); ``lp``/``lp-cvxpy`` — the balance margin, the least contact weight when the
        balancing weights have mean 1, in [-inf, 1]; ``lp-inradius`` — radius r of the
        largest L1 ball (octahedron) about the origin inside the hull, with
        r/√3 <= hull margin <= r.
    method : str
    rank : int
        Rank of the (scaled) wrench matrix.
    weights : (m,) float or None
        For CLOSED with an LP backend: weights k >= 1 with W k = 0 (Lynch & Park's form).
    facet : (4,) float or None
        For the hull backend: the nearest facet (unit normal n, offset d; n·w + d <= 0
        inside) when closed, the most violated one when not.
    direction : (3,) float or None
        For NOT_CLOSED: a unit wrench-space direction t with t·w_k >= 0 for every contact
        (up to the tolerance): a twist that no contact resists.
    reason : str
        One sentence in words.
    """

    status: ClosureStatus
    margin: float
    method: str
    rank: int
    weights: NDArray[np.float64] | None = None
    facet: NDArray[np.float64] | None = None
    direction: NDArray[np.float64] | None = None
    reason: str = ""

    @property
    def is_closed(self) -> bool:
        """True only for CLOSED (a marginal verdict is not trusted)."""
        return self.status is ClosureStatus.CLOSED

    def __bool__(self) -> bool:  # a result is not a truth value: say what you mean
        raise TypeError(
            "ClosureResult has no truth value; use result.is_closed or compare result.status"
        )
