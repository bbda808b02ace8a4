"""The one place where numerical tolerances live.

Every function that compares computed floats takes ``tol: Tolerances`` and uses the
fields below; nothing else in jawopt hard-codes a tolerance.  Lengths are relative to
the part's characteristic length (its circumradius about the centroid) unless the
field says otherwise, so verdicts do not change when an instance is rescaled.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["DEFAULT_TOLERANCES", "Tolerances"]


@dataclass(frozen=True)
class Tolerances:
    """Numerical tolerances, passed down as ``tol=``.

    Attributes
    ----------
    length : float
        Relative length below which two points coincide or a distance is zero
        (relative to the part's characteristic length).
    collinear : float
        Sine of the turn angle below which three consecutive vertices count as collinear.
    stability_margin : float
        Relative margin by which the COM's vertical projection must lie inside a support
        edge for the pose to count as stable (fraction of the edge length).
    com_inside : float
        Relative distance by which the COM must lie inside the outline.
    closure : float
        Form-closure tolerance on scaled wrenches: the origin must lie inside the
        wrench hull by more than this (hull facet offset, LP margin).  Values 1e-12 to
        1e-9 gave no false "closed" on exact-boundary sets (docs/model.md §6).
    closure_lp : float
        Band around zero of the LP backend's balance margin (the least contact weight when
        the balancing weights have mean 1) inside which the verdict is *marginal*; set by
        the interior-point solver's accuracy (~1e-8).
    rank : float
        Relative singular-value threshold for the rank of a wrench matrix.
    mode_slack : float
        Least slack τ (relative to the jaw speed) for a contact mode's kinematics LP to
        count as strictly feasible; above Clarabel's accuracy (~1e-8) so that a twist that
        is zero up to round-off is not taken for a motion.
    """

    length: float = 1e-9
    collinear: float = 1e-9
    stability_margin: float = 1e-6
    com_inside: float = 1e-9
    closure: float = 1e-9
    closure_lp: float = 1e-7
    rank: float = 1e-9
    mode_slack: float = 1e-7

    def __post_init__(self) -> None:
        for name in (
            "length",
            "collinear",
            "stability_margin",
            "com_inside",
            "closure",
            "closure_lp",
            "rank",
            "mode_slack",
        ):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value >= 0 and value < 1):
                raise ValueError(f"Tolerances.{name}: expected a number in [0, 1), got {value!r}")


DEFAULT_TOLERANCES = Tolerances()
