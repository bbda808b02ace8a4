"""The part: a convex planar outline with a centre of mass (docs/model.md §1)."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from jawopt.errors import InvalidPartError
from jawopt.geometry.polygon import (
    centroid,
    characteristic_length,
    edge_directions,
    edge_lengths,
    inward_normals,
    normalize_polygon,
    signed_area,
)
from jawopt.geometry.transforms import mirror_x, rotation_matrix
from jawopt.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["Part"]


def _frozen(a: ArrayLike) -> NDArray[np.float64]:
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True, eq=False)
class Part:
    """A rigid part: the convex projection of an extruded polygon and its centre of mass.

    Construct with :meth:`Part.from_vertices`, which validates and normalises.

    Attributes
    ----------
    vertices : (n, 2) float, read-only
        Counter-clockwise vertices (x, z), collinear ones dropped.  Edge ``k`` runs from
        vertex ``k`` to vertex ``k + 1 (mod n)``.
    com : (2,) float, read-only
        Centre of mass, strictly inside.
    source : (n,) int, read-only
        For each vertex, its index in the outline the user gave.
    n_input : int
        Number of vertices the user gave (collinear ones included).
    """

    vertices: NDArray[np.float64]
    com: NDArray[np.float64]
    source: NDArray[np.intp] = field(repr=False)
    n_input: int = field(repr=False)

    @classmethod
    def from_vertices(
        cls,
        vertices: ArrayLike,
        com: ArrayLike | None = None,
        *,
        tol: Tolerances = DEFAULT_TOLERANCES,
    ) -> Part:
        """Validate an outline and build a part.

        Parameters
        ----------
        vertices : (n, 2) float
            The outline in order, clockwise or counter-clockwise, n >= 3.
        com : (2,) float, optional
            Centre of mass; default the area centroid (uniform density).
        tol : Tolerances

        Raises
        ------
        InvalidPartError, NonConvexPartError

        Examples
        --------
        >>> p = Part.from_vertices([(0, 0), (0, 1), (1, 1), (1, 0)])   # clockwise
        >>> p.vertices.tolist()
        [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
        >>> p.com.tolist()
        [0.5, 0.5]
        """
        n_input = len(np.asarray(vertices, dtype=object)) if np.ndim(vertices) else 0
        v, source = normalize_polygon(vertices, tol)
        if com is None:
            c = centroid(v)
        else:
            try:
                c = np.array(com, dtype=float).reshape(-1)
            except (TypeError, ValueError):
                raise InvalidPartError(
                    f"com: expected two numbers (x, z), got {com!r}", field="com"
                ) from None
            if c.shape != (2,) or not np.isfinite(c).all():
                raise InvalidPartError(
                    f"com: expected two finite numbers (x, z), got {np.asarray(com).tolist()}",
                    field="com",
                )
        depth = _inside_depth(v, c)
        scale = characteristic_length(v)
        if depth <= tol.com_inside * scale:
            where = "on the outline" if abs(depth) <= tol.com_inside * scale else "outside"
            raise InvalidPartError(
                f"com: the centre of mass must lie strictly inside the part, got "
                f"{c.tolist()} ({where}"
                f", signed distance {depth:.6g}); move it inside or omit it to use the centroid",
                field="com",
            )
        return cls(_frozen(v), _frozen(c), _frozen_int(source), int(n_input))

    # -- measures ---------------------------------------------------------------------
    @cached_property
    def n(self) -> int:
        """Number of vertices (and edges)."""
        return int(self.vertices.shape[0])

    @cached_property
    def area(self) -> float:
        """Area, positive."""
        return signed_area(self.vertices)

    @cached_property
    def scale(self) -> float:
        """Characteristic length (circumradius about the vertices' mean)."""
        return characteristic_length(self.vertices)

    @cached_property
    def edge_lengths(self) -> NDArray[np.float64]:
        """(n,) float."""
        return _frozen(edge_lengths(self.vertices))

    @cached_property
    def edge_directions(self) -> NDArray[np.float64]:
        """(n, 2) float, unit."""
        return _frozen(edge_directions(self.vertices))

    @cached_property
    def inward_normals(self) -> NDArray[np.float64]:
        """(n, 2) float, unit, the edge direction turned +90°."""
        return _frozen(inward_normals(self.vertices))

    @property
    def polygon(self) -> shapely.Polygon:
        """The outline as a shapely polygon."""
        return shapely.Polygon(self.vertices)

    def edge(self, k: int) -> NDArray[np.float64]:
        """Endpoints of edge k, (2, 2) float: [v_k, v_{k+1}]."""
        return self.vertices[[k % self.n, (k + 1) % self.n]]

    def exterior_angle(self, k: int) -> float:
        """Exterior (turn) angle at vertex k, radians in (0, π)."""
        d_in = self.edge_directions[(k - 1) % self.n]
        d_out = self.edge_directions[k % self.n]
        return float(np.arctan2(d_in[0] * d_out[1] - d_in[1] * d_out[0], d_in @ d_out))

    # -- numbering ---------------------------------------------------------------------
    def edge_from_input(self, k: int) -> int:
        """The edge of this part that holds the input outline's edge ``k``.

        Input edge k joins input vertices k and k + 1.  Reversal (clockwise input) and
        dropped collinear vertices are accounted for.
        """
        if not (isinstance(k, (int, np.integer)) and 0 <= k < self.n_input):
            raise IndexError(
                f"edge index: expected an integer in [0, {self.n_input - 1}], got {k!r}"
            )
        n_in = self.n_input
        src = [int(s) for s in self.source]
        steps = [(src[(m + 1) % self.n] - src[m]) % n_in for m in range(self.n)]
        forward = sum(steps) == n_in  # canonical order follows the input order
        a, b = int(k), (int(k) + 1) % n_in
        for m in range(self.n):
            s0, s1 = src[m], src[(m + 1) % self.n]
            if forward and (a - s0) % n_in < (s1 - s0) % n_in:
                return m
            if not forward and (s0 - b) % n_in < (s0 - s1) % n_in:
                return m
        raise AssertionError("unreachable: every input edge lies on a canonical edge")

    def input_edge(self, m: int) -> tuple[int, ...]:
        """The input edge indices that make up canonical edge ``m`` (several if collinear)."""
        return self._input_edges[m % self.n]

    @cached_property
    def _input_edges(self) -> tuple[tuple[int, ...], ...]:
        held = [self.edge_from_input(k) for k in range(self.n_input)]
        return tuple(tuple(k for k in range(self.n_input) if held[k] == m) for m in range(self.n))

    # -- transforms --------------------------------------------------------------------
    def transformed(self, rotation: float, translation: ArrayLike = (0.0, 0.0)) -> Part:
        """The part rotated counter-clockwise by ``rotation`` (rad) about the origin, then moved."""
        r = rotation_matrix(rotation)
        t = np.asarray(translation, dtype=float)
        return Part(
            _frozen(self.vertices @ r.T + t), _frozen(self.com @ r.T + t), self.source, self.n_input
        )

    def mirrored(self) -> Part:
        """The part mirrored x -> -x, re-normalised to counter-clockwise order."""
        v = mirror_x(self.vertices)[::-1]
        return Part(_frozen(v), _frozen(mirror_x(self.com)), self.source[::-1].copy(), self.n_input)

    def reindexed(self, start: int) -> Part:
        """The same part with vertex ``start`` renumbered 0 (edges shift alike)."""
        idx = (np.arange(self.n) + start) % self.n
        return Part(
            _frozen(self.vertices[idx]), self.com, _frozen_int(self.source[idx]), self.n_input
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Part):
            return NotImplemented
        return (
            self.vertices.shape == other.vertices.shape
            and bool(np.array_equal(self.vertices, other.vertices))
            and bool(np.array_equal(self.com, other.com))
        )

    __hash__ = None  # type: ignore[assignment]


def _frozen_int(a: ArrayLike) -> NDArray[np.intp]:
    out = np.array(a, dtype=np.intp)
    out.setflags(write=False)
    return out


def _inside_depth(v: NDArray[np.float64], c: NDArray[np.float64]) -> float:
    """Signed distance of point c inside a convex CCW polygon (negative outside)."""
    normals = inward_normals(v)
    return float(np.min(np.einsum("ij,ij->i", c - v, normals)))
