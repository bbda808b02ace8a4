"""A design problem: part, initial pose, rotation, clearance and friction (docs/model.md §1)."""

from __future__ import annotations

import math
import threading
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import Any, Literal

import numpy as np

from jawopt.errors import InvalidFrictionError, InvalidInstanceError, InvalidRotationError
from jawopt.geometry.polygon import as_vertex_array
from jawopt.part import Part
from jawopt.poses import place_on_edge
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["Friction", "Instance", "MAX_FRICTION_COEFFICIENT"]

_MAX_HALF_ANGLE_DEG = 89.0
MAX_FRICTION_COEFFICIENT = math.tan(math.radians(_MAX_HALF_ANGLE_DEG))  # 57.29


@dataclass(frozen=True)
class Friction:
    """Friction ranges: part–table μ_s ∈ [table_min, table_max], part–jaw μ_t ∈ [jaw_min,
    jaw_max].  ``table_min`` defaults to 0, the paper's problem (and what a version-1
    instance file means).

    The values are kept in the unit they were given in (``unit``) so that nothing the user
    wrote is changed; :attr:`mu_s_max`, :attr:`mu_t_min`, :attr:`mu_t_max` give
    coefficients.  A cone half-angle φ gives μ = tan φ.

    Examples
    --------
    >>> f = Friction.from_degrees(10, 10, 10)
    >>> round(f.mu_t_max, 6)
    0.176327
    """

    table_max: float = 10.0
    jaw_min: float = 10.0
    jaw_max: float = 10.0
    unit: Literal["degrees", "coefficient"] = "degrees"
    table_min: float = 0.0

    def __post_init__(self) -> None:
        if self.unit not in ("degrees", "coefficient"):
            raise InvalidFrictionError(
                f"friction.unit: expected 'degrees' or 'coefficient', got {self.unit!r}",
                field="friction.unit",
            )
        suffix = "_deg" if self.unit == "degrees" else ""
        for name in ("table_min", "table_max", "jaw_min", "jaw_max"):
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise InvalidFrictionError(
                    f"friction.{name}{suffix}: expected a finite number, got {value!r}",
                    field=f"friction.{name}{suffix}",
                )
            if value < 0:
                raise InvalidFrictionError(
                    f"friction.{name}{suffix}: must be ≥ 0, got {value}; "
                    "friction cannot be negative",
                    field=f"friction.{name}{suffix}",
                )
            if self.unit == "degrees" and value > _MAX_HALF_ANGLE_DEG:
                raise InvalidFrictionError(
                    f"friction.{name}{suffix}: a cone half-angle must be ≤ {_MAX_HALF_ANGLE_DEG}°, "
                    f"got {value}",
                    field=f"friction.{name}{suffix}",
                )
            if self.unit == "coefficient" and value > MAX_FRICTION_COEFFICIENT:
                raise InvalidFrictionError(
                    f"friction.{name}: a coefficient must be ≤ {MAX_FRICTION_COEFFICIENT:.4f} "
                    f"(tan {_MAX_HALF_ANGLE_DEG:g}°, the same limit as for angles), got {value}",
                    field=f"friction.{name}",
                )
        if self.table_max < self.table_min:
            raise InvalidFrictionError(
                f"friction.table_max{suffix}: must be ≥ table_min{suffix}, got "
                f"{self.table_max} < {self.table_min}; the table friction range is empty "
                "(swap the two, or lower table_min)",
                field=f"friction.table_max{suffix}",
            )
        if self.jaw_max < self.jaw_min:
            raise InvalidFrictionError(
                f"friction.jaw_max{suffix}: must be ≥ jaw_min{suffix}, got "
                f"{self.jaw_max} < {self.jaw_min}; the jaw friction range is empty",
                field=f"friction.jaw_max{suffix}",
            )

    @classmethod
    def from_degrees(
        cls, table_max: float, jaw_min: float, jaw_max: float, table_min: float = 0.0
    ) -> Friction:
        """Friction ranges from cone half-angles in degrees."""
        return cls(table_max, jaw_min, jaw_max, "degrees", table_min)

    @classmethod
    def from_coefficients(
        cls, table_max: float, jaw_min: float, jaw_max: float, table_min: float = 0.0
    ) -> Friction:
        """Friction ranges from Coulomb coefficients."""
        return cls(table_max, jaw_min, jaw_max, "coefficient", table_min)

    def _mu(self, value: float) -> float:
        return math.tan(math.radians(value)) if self.unit == "degrees" else float(value)

    @property
    def mu_s_min(self) -> float:
        """Smallest part–table coefficient."""
        return self._mu(self.table_min)

    @property
    def mu_s_max(self) -> float:
        """Largest part–table coefficient."""
        return self._mu(self.table_max)

    @property
    def mu_t_min(self) -> float:
        """Smallest part–jaw coefficient."""
        return self._mu(self.jaw_min)

    @property
    def mu_t_max(self) -> float:
        """Largest part–jaw coefficient."""
        return self._mu(self.jaw_max)


@dataclass(frozen=True, eq=False)
class Instance:
    """One design problem, validated (docs/model.md §1).

    Edge indices are in the numbering of the outline as the user gave it (edge k joins
    vertices k and k + 1); :attr:`support_edge` is the same edge in the part's canonical
    numbering.  The rotation is either ``rotation_deg`` (signed, counter-clockwise
    positive) or ``target_edge`` (rest on that edge after tipping ``target_direction``).

    Attributes
    ----------
    vertices : tuple of (x, z)
        The outline exactly as given (either orientation; collinear vertices kept here,
        dropped from :attr:`part`).
    com : (x, z) or None
        Centre of mass as given; None means the area centroid.
    initial_edge : int
    rotation_deg : float or None
    target_edge : int or None
    target_direction : "ccw" or "cw"
    epsilon : float, vertex clearance radius (part units), ≥ 0
    friction : Friction
    name, description, units : str
    expected : mapping, optional
        Known results of a benchmark instance (free-form here; checked by the bench).
    generator : mapping, optional
        How a generated instance was made (kind, n, seed), for reproduction.
    """

    vertices: tuple[tuple[float, float], ...]
    initial_edge: int
    com: tuple[float, float] | None = None
    rotation_deg: float | None = None
    target_edge: int | None = None
    target_direction: Literal["ccw", "cw"] = "ccw"
    epsilon: float = 0.0
    friction: Friction = field(default_factory=Friction)
    name: str = ""
    description: str = ""
    units: str = "mm"
    expected: Mapping[str, Any] | None = None
    generator: Mapping[str, Any] | None = None
    tol: Tolerances = field(default=DEFAULT_TOLERANCES, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "vertices", _as_tuple_points(self.vertices))
        if self.com is not None:
            try:
                com = tuple(float(c) for c in np.ravel(self.com))
            except (TypeError, ValueError):  # not numbers: the Part says so, naming the field
                Part.from_vertices(self.vertices, self.com, tol=self.tol)
                raise
            object.__setattr__(self, "com", com)
        _ = self.part  # validates the outline and the COM
        for name in ("expected", "generator"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, MappingProxyType(dict(value)))
        if not (isinstance(self.epsilon, (int, float)) and math.isfinite(self.epsilon)):
            raise InvalidInstanceError(
                f"epsilon: expected a finite number, got {self.epsilon!r}", field="epsilon"
            )
        if self.epsilon < 0:
            raise InvalidInstanceError(
                f"epsilon: the vertex clearance radius must be ≥ 0, got {self.epsilon}",
                field="epsilon",
            )
        if (self.rotation_deg is None) == (self.target_edge is None):
            raise InvalidRotationError(
                "rotation: give exactly one of rotation_deg (signed degrees, counter-clockwise "
                "positive) or target_edge (the edge to rest on)"
                f"; got rotation_deg={self.rotation_deg!r}, target_edge={self.target_edge!r}",
                field="rotation_deg",
            )
        if self.target_direction not in ("ccw", "cw"):
            raise InvalidRotationError(
                f"target_direction: expected 'ccw' or 'cw', got {self.target_direction!r}",
                field="target_direction",
            )
        _ = self.support_edge  # raises for a bad index or an unstable pose
        _ = self.rotation  # raises for an impossible rotation

    # -- derived -------------------------------------------------------------------------
    @cached_property
    def part(self) -> Part:
        """The validated part in the frame the vertices were given in."""
        vertices = _exact(self.vertices)
        assert vertices is not None
        return _validated_part(vertices, _exact(self.com), self.tol)

    @cached_property
    def support_edge(self) -> int:
        """The initial support edge in the part's canonical numbering."""
        try:
            return self.part.edge_from_input(self.initial_edge)
        except IndexError as exc:
            raise InvalidRotationError(f"initial_edge: {exc}", field="initial_edge") from None

    @cached_property
    def placed(self) -> Part:
        """The part in the world frame at θ = 0, support edge renumbered 0, pivot at the origin.

        For a clockwise rotation this is the placed part *before* mirroring; see
        :meth:`canonical`.
        """
        return _placed(self.part, self.support_edge, self.tol)

    @cached_property
    def rotation(self) -> float:
        """Signed desired rotation θ_d in radians, counter-clockwise positive.

        Raises
        ------
        InvalidRotationError
            Zero, or beyond the angle at which the neighbouring edge reaches the table
            (the part would have to pass through the table).
        """
        placed = self.placed
        ccw_limit = placed.exterior_angle(0)  # e_n lands when θ reaches the turn at P
        cw_limit = placed.exterior_angle(1)  # e_2 lands for clockwise tipping about v_2
        if self.target_edge is not None:
            try:
                target = self.part.edge_from_input(self.target_edge)
            except IndexError as exc:
                raise InvalidRotationError(f"target_edge: {exc}", field="target_edge") from None
            rel = (target - self.support_edge) % self.part.n
            want = self.part.n - 1 if self.target_direction == "ccw" else 1
            if rel != want:
                raise InvalidRotationError(
                    f"target_edge: tipping {self.target_direction} about one pivot from edge "
                    f"{self.initial_edge} can only bring the part to rest on the neighbouring "
                    f"edge {self._neighbour_input(want)}, got {self.target_edge}",
                    field="target_edge",
                )
            return ccw_limit if self.target_direction == "ccw" else -cw_limit
        value = self.rotation_deg
        if not (isinstance(value, (int, float)) and math.isfinite(value)):
            raise InvalidRotationError(
                f"rotation_deg: expected a finite number, got {value!r}", field="rotation_deg"
            )
        theta = math.radians(value)
        if abs(theta) <= 1e-12:
            raise InvalidRotationError(
                "rotation_deg: the desired rotation must be non-zero, got 0; the part already "
                "rests in the initial orientation",
                field="rotation_deg",
            )
        limit = ccw_limit if theta > 0 else cw_limit
        if abs(theta) > limit + 1e-12:
            side = "counter-clockwise about the left" if theta > 0 else "clockwise about the right"
            raise InvalidRotationError(
                f"rotation_deg: tipping {side} end of the support edge can turn the part at most "
                f"{math.degrees(limit):.4f}° before the next edge lands on the table, got {value}°",
                field="rotation_deg",
            )
        return theta

    def _neighbour_input(self, rel: int) -> int:
        m = (self.support_edge + rel) % self.part.n
        return self.part.input_edge(m)[0]

    @property
    def rotation_value_deg(self) -> float:
        """θ_d in degrees (signed)."""
        return math.degrees(self.rotation)

    @property
    def clockwise(self) -> bool:
        """True when the desired rotation is clockwise (solved by mirroring)."""
        return self.rotation < 0

    @cached_property
    def canonical(self) -> Part:
        """The placed part in the frame the engine solves in: counter-clockwise toppling.

        For a clockwise rotation the instance is mirrored (x -> -x) and re-placed so that
        the mirrored right end of the support edge is the pivot at the origin; the engine's
        design is mirrored back afterwards (docs/model.md §1).
        """
        if not self.clockwise:
            return self.placed
        # mirroring reverses the vertex order: the support edge (v_0, v_1) becomes edge n - 2
        mirrored = self.placed.mirrored()
        on_table = self.placed.n - 2
        return place_on_edge(mirrored, on_table, tol=self.tol)

    def replace(self, **changes: Any) -> Instance:
        """A copy with some fields changed (validated again)."""
        import dataclasses

        return dataclasses.replace(self, **changes)

    @property
    def theta_d(self) -> float:
        """|θ_d| in radians, the rotation in the canonical (counter-clockwise) frame."""
        return abs(self.rotation)


def _exact(values: Any) -> tuple[bytes, tuple[int, ...]] | None:
    """A key that tells every float apart (−0.0 from 0.0, unlike the floats themselves)."""
    if values is None:
        return None
    a = np.asarray(values, dtype=float)
    return a.tobytes(), a.shape


_Exact = tuple[bytes, tuple[int, ...]]


def _validated_part(vertices: _Exact, com: _Exact | None, tol: Tolerances) -> Part:
    """:meth:`Part.from_vertices` of the exact floats, remembered: instances that differ
    only in their rotation or options (a rotation map asks for dozens) share one
    validated, immutable part.  An outline that lost vertices in validation (collinear
    ones dropped, with a warning) is not remembered, so that every instance made from it
    warns again."""
    key = (vertices, com, tol)
    known = _PARTS.get(key)
    if known is not None:
        return known
    v = np.frombuffer(vertices[0], dtype=float).reshape(vertices[1])
    c = None if com is None else np.frombuffer(com[0], dtype=float).reshape(com[1])
    part = Part.from_vertices(v, c, tol=tol)
    if part.n == part.n_input:
        with _PARTS_LOCK:  # the web server validates instances on several threads
            while len(_PARTS) >= 256:
                _PARTS.pop(next(iter(_PARTS)))
            _PARTS[key] = part
    return part


_PARTS: dict[tuple[_Exact, _Exact | None, Tolerances], Part] = {}
_PARTS_LOCK = threading.Lock()


def _placed(part: Part, support_edge: int, tol: Tolerances) -> Part:
    """:func:`place_on_edge`, remembered on the (immutable) part object, which the
    instances sharing it (:func:`_validated_part`) then share too."""
    placements = part.__dict__.setdefault("_placements", {})
    key = (support_edge, tol)
    if key not in placements:
        placements[key] = place_on_edge(part, support_edge, tol=tol)
    return placements[key]


def _as_tuple_points(vertices: Any) -> tuple[tuple[float, float], ...]:
    v = as_vertex_array(vertices)
    return tuple((float(x), float(z)) for x, z in v)
