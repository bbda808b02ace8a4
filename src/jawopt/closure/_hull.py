"""Hull backend: qhull (scipy.spatial.ConvexHull) in wrench space."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from jawopt.closure._result import ClosureResult, ClosureStatus
from jawopt.tolerances import Tolerances

__all__ = ["closure_hull"]


def closure_hull(w: NDArray[np.float64], tol: Tolerances) -> ClosureResult:
    """Origin strictly inside the convex hull of the columns of a full-rank (3, m) ``w``.

    qhull's facet equations n·x + d <= 0 (unit n) hold inside; at the origin each facet
    gives d, so the margin ``-max d`` is the distance to the nearest facet when the origin
    is inside and minus the violation of the most violated facet plane when it is not.
    The caller has already rejected flat (rank < 3 or affinely flat) sets.
    """
    from scipy.spatial import ConvexHull, QhullError  # lazy: 0.5 s of import time

    try:
        hull = ConvexHull(w.T)
    except QhullError as exc:  # only reached for sets at the edge of the flatness check
        return ClosureResult(
            ClosureStatus.MARGINAL,
            0.0,
            "hull",
            3,
            reason="qhull could not build the hull of a nearly flat wrench set "
            f"({exc.args[0][:60]})",
        )
    eq = hull.equations
    worst = int(np.argmax(eq[:, 3]))
    margin = float(-eq[worst, 3])
    facet = eq[worst].copy()
    if margin > tol.closure:
        return ClosureResult(
            ClosureStatus.CLOSED,
            margin,
            "hull",
            3,
            facet=facet,
            reason=f"the origin is inside the wrench hull, {margin:.3g} from the nearest facet",
        )
    if margin >= -tol.closure:
        return ClosureResult(
            ClosureStatus.MARGINAL,
            margin,
            "hull",
            3,
            facet=facet,
            reason="the origin lies on the wrench hull's boundary (within the tolerance)",
        )
    return ClosureResult(
        ClosureStatus.NOT_CLOSED,
        margin,
        "hull",
        3,
        facet=facet,
        direction=-facet[:3],
        reason=f"the origin is outside the wrench hull, {-margin:.3g} beyond a facet plane",
    )
