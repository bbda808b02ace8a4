"""The existence map for triangles (docs/model.md §8): which apex positions have a design?

The support edge runs from (0, 0) to (1, 0); the apex (x₃, z₃) is put on a grid over the
stable region (x₃ ∈ (−1, 2), z₃ > 0) and the **full engine** is run at several desired
rotations between θ_t and θ_max (the angle at which the next edge lands); a point is
feasible when any of them gives a design.  The Thales circle (x₃ − ½)² + z₃² = ¼ bounds
the necessary condition: no apex strictly inside it can have a design.  An apex counts as
inside only when (x₃ − ½)² + z₃² − ¼ < −``THALES_TOL`` (10⁻⁹, the support edge being 1):
a point on the circle up to rounding is on it, whatever the side it was computed from —
(0.8, 0.4) and its mirror (0.2, 0.4) alike (:func:`is_inside_thales`).

The grid runs on a process pool on one machine, or on a Dask cluster when given a
scheduler address (the same function, mapped by ``distributed.Client``).
"""

from __future__ import annotations

import concurrent.futures
import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

# an apex within THALES_TOL of the Thales circle is on it, not inside: the core's tolerance,
# so that the map, the diagnosis and the web page's circle agree
from jawopt.mechanics.analysis import THALES_TOL

__all__ = [
    "ExistenceMap",
    "THALES_TOL",
    "existence_map",
    "existence_point",
    "is_inside_thales",
    "plot_existence",
]

FRACTIONS = (0.25, 0.5, 0.75)  # desired rotations tried: θ_t + f (θ_max − θ_t)


def is_inside_thales(x3: ArrayLike, z3: ArrayLike, *, tol: float = THALES_TOL) -> np.ndarray:
    """Whether the apex (x₃, z₃) lies strictly inside the Thales circle over the support
    edge (0, 0)–(1, 0): (x₃ − ½)² + z₃² − ¼ < −``tol``.

    Parameters
    ----------
    x3, z3 : float or (…) float, the apex, in units of the support edge (broadcast)
    tol : float, the band around the circle that counts as on it (default
        ``THALES_TOL`` = 1e-9); a point of the band is not inside

    Returns
    -------
    inside : (…) bool

    The test is symmetric about x₃ = ½: it uses |x₃ − ½|, and the tolerance absorbs the
    rounding of the apex's coordinates, so an apex and its mirror get the same answer.  The
    4 × 4 map's apexes (0.8, 0.4) and (0.2, 0.4), both on the circle, are the grid's
    0.7999999999999998 and 0.19999999999999996, whose values round to −5.6e-17 and
    +5.6e-17: a bare ``< 0`` put the first inside and not its mirror; both are on it.

    >>> bool(is_inside_thales(0.8, 0.4)), bool(is_inside_thales(0.2, 0.4))
    (False, False)
    >>> bool(is_inside_thales(0.5, 0.4)), bool(is_inside_thales(0.5, 0.5 - 1e-6))
    (True, True)
    """
    if not (math.isfinite(tol) and tol >= 0):
        raise ValueError(f"tol: expected a finite tolerance ≥ 0, got {tol}")
    d = np.abs(np.asarray(x3, dtype=float) - 0.5)
    z = np.asarray(z3, dtype=float)
    return np.asarray(d**2 + z**2 - 0.25 < -tol)


@dataclass(frozen=True)
class ExistenceMap:
    """Attributes
    ----------
    xs, zs : (X,), (Z,) float, the grid's apex coordinates
    feasible : (Z, X) bool, a design exists at some tried rotation
    inside_thales : (Z, X) bool, the apex lies strictly inside the Thales circle, by more
        than ``THALES_TOL`` (:func:`is_inside_thales`; an apex on it is not inside)
    reasons : (Z, X) object, why not (the engine's diagnosis at the middle rotation)
    friction_deg : float, the table and jaw friction (cone half-angles)
    fractions : tuple of float, the rotations tried
    landing : bool, the target is the next face instead (θ_d = θ_max, the experimental
        landing mode with the table as a fixture: docs/model.md §3.5); ``fractions`` is
        then (1.0,)
    """

    xs: np.ndarray
    zs: np.ndarray
    feasible: np.ndarray
    inside_thales: np.ndarray
    reasons: np.ndarray
    friction_deg: float
    fractions: tuple[float, ...]
    landing: bool = False

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ExistenceMap:
        """Read back :meth:`to_dict`'s data."""
        if data.get("format") != "jawopt-existence-map":
            raise ValueError(f"format: expected 'jawopt-existence-map', got {data.get('format')!r}")
        return cls(
            np.array(data["x3"], dtype=float),
            np.array(data["z3"], dtype=float),
            np.array(data["feasible"], dtype=bool),
            np.array(data["inside_thales"], dtype=bool),
            np.array(data["reasons"], dtype=object),
            float(data["friction_deg"]),
            tuple(data["fractions"]),
            bool(data.get("landing", False)),
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "format": "jawopt-existence-map",
            "version": 1,
            "friction_deg": self.friction_deg,
            "fractions": list(self.fractions),
            "landing": self.landing,
            "x3": [float(x) for x in self.xs],
            "z3": [float(z) for z in self.zs],
            "feasible": self.feasible.astype(int).tolist(),
            "inside_thales": self.inside_thales.astype(int).tolist(),
            "reasons": self.reasons.tolist(),
        }


def existence_point(args: tuple[Any, ...]) -> tuple[bool, str]:
    """Whether a triangle with apex (x₃, z₃) has a design at any tried rotation — or, with
    ``landing``, onto its next face (the left edge, toppled over the left base vertex;
    the experimental landing mode with the table as a fixture, docs/model.md §3.5).

    ``args`` = (x₃, z₃, friction_deg, fractions[, landing]); a plain tuple so that process
    pools and Dask workers can take it.
    """
    from jawopt.design import design_jaws
    from jawopt.errors import JawoptError
    from jawopt.instance import Friction, Instance
    from jawopt.mechanics.contacts import theta_t as contact_theta_t
    from jawopt.mechanics.memo import AnalysisMemo

    x3, z3, friction_deg, fractions = args[:4]
    landing = bool(args[4]) if len(args) > 4 else False
    verts = ((0.0, 0.0), (1.0, 0.0), (float(x3), float(z3)))
    friction = Friction.from_degrees(friction_deg, friction_deg, friction_deg)
    try:
        probe = Instance(vertices=verts, initial_edge=0, rotation_deg=1e-3, friction=friction)
        placed = probe.placed
    except JawoptError as exc:
        return False, f"not a usable triangle: {exc}"
    theta_t = contact_theta_t(placed)
    theta_max = placed.exterior_angle(0)
    if theta_t >= theta_max:
        return False, "θ_t ≥ θ_max: the part falls back before its COM passes over the pivot"
    if landing:
        from jawopt.design import DesignOptions
        from jawopt.mechanics.heights import FeasibilityOptions
        from jawopt.poses import is_stable_edge

        if not is_stable_edge(probe.canonical, probe.canonical.n - 1):
            return False, "the next face is not a stable pose: the part would not rest on it"
        opts = DesignOptions(table_fixture=True, feasibility=FeasibilityOptions(landing=True))
        result = design_jaws(probe.replace(rotation_deg=None, target_edge=2), top=1, options=opts)
        return (True, "") if result.found else (False, result.diagnosis())
    why = ""
    memo = AnalysisMemo()  # the rotations share the pushing phase's answers
    for f in sorted(fractions, key=lambda f: abs(f - 0.5)):
        deg = math.degrees(theta_t + f * (theta_max - theta_t))
        result = design_jaws(probe.replace(rotation_deg=deg), top=1, memo=memo)
        if result.found:
            return True, ""
        why = why or result.diagnosis()
    return False, why


def existence_map(
    grid: int = 12,
    *,
    friction_deg: float = 10.0,
    z_max: float = 1.6,
    fractions: tuple[float, ...] = FRACTIONS,
    workers: int | None = None,
    scheduler: str | None = None,
    landing: bool = False,
) -> ExistenceMap:
    """Run :func:`existence_point` over a grid×grid lattice of x₃ ∈ (−1, 2), z₃ ∈ (0, z_max];
    with ``landing``, for the target on the next face (``fractions`` unused).

    ``scheduler`` (a Dask address such as ``tcp://host:8786``) maps the points on that
    cluster; otherwise a process pool of ``workers`` (default: the CPU count) runs them.
    """
    if grid < 2:
        raise ValueError(f"grid: expected at least 2 points per side, got {grid}")
    if not (math.isfinite(friction_deg) and 0 <= friction_deg < 90):
        raise ValueError(f"friction_deg: expected a cone half-angle in [0, 90), got {friction_deg}")
    xs = np.linspace(-1.0, 2.0, grid + 2)[1:-1]  # strictly inside the stable band
    zs = np.linspace(0.0, z_max, grid + 1)[1:]
    if landing:
        fractions = (1.0,)
    points = [
        (float(x), float(z), float(friction_deg), tuple(fractions), landing) for z in zs for x in xs
    ]
    if scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise ValueError(
                "scheduler: the Dask path needs dask[distributed] (pip install "
                "'dask[distributed]'); without --scheduler a local process pool runs the grid"
            ) from None

        with Client(scheduler) as client:
            out = client.gather(client.map(existence_point, points, pure=False))
    elif workers == 1:
        out = [existence_point(p) for p in points]
    else:
        n = workers or os.cpu_count() or 1
        with concurrent.futures.ProcessPoolExecutor(max_workers=n) as pool:
            out = list(pool.map(existence_point, points, chunksize=4))
    feasible = np.array([ok for ok, _ in out], dtype=bool).reshape(len(zs), len(xs))
    reasons = np.array([why for _, why in out], dtype=object).reshape(len(zs), len(xs))
    X, Z = np.meshgrid(xs, zs)
    inside = is_inside_thales(X, Z)
    return ExistenceMap(
        xs, zs, feasible, inside, reasons, float(friction_deg), tuple(fractions), landing
    )


def plot_existence(m: ExistenceMap, path: str | os.PathLike[str]) -> None:
    """The map: feasible apexes, infeasible ones, the Thales circle and the support edge."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.6), dpi=130)
    X, Z = np.meshgrid(m.xs, m.zs)
    ax.scatter(X[~m.feasible], Z[~m.feasible], s=14, c="#d0d5db", marker="s", label="no design")
    ax.scatter(X[m.feasible], Z[m.feasible], s=18, c="#1f6feb", marker="s", label="a design exists")
    t = np.linspace(0, math.pi, 200)
    ax.plot(0.5 + 0.5 * np.cos(t), 0.5 * np.sin(t), color="#b42318", lw=1.5, label="Thales circle")
    ax.plot([0, 1], [0, 0], color="#1d2733", lw=3, label="support edge")
    ax.set_aspect("equal")
    ax.set_xlabel("apex x₃")
    ax.set_ylabel("apex z₃")
    what = (
        "onto the next face (landing mode, table as fixture)"
        if m.landing
        else f"rotations {', '.join(f'{f:g}' for f in m.fractions)} of the way from θ_t to θ_max"
    )
    ax.set_title(f"Triangles with a jaw design (friction {m.friction_deg:g}°, {what})", fontsize=9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=4, fontsize=7, frameon=False)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
