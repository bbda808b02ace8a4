"""The final grasp of a design: its contacts, form closure, the final push, the plates.

Everything here is at θ_d, in the canonical frame (pivot P at the origin):

* :func:`grasp_contacts` — both ends of every flush face, with the edge's inward normal;
* :class:`GraspCache` — one design_jaws call's answers per jaw profile (contacts, wrench
  columns, the final push) and the pairs' form closure (docs/model.md §6);
* :func:`pair_profiles` — a tip choice's profiles paired best-first, kept when closed;
* :func:`tip_setback` and :func:`plates` — the geometry a returned design is finished
  with (computed only for the designs returned).
"""

from __future__ import annotations

import functools
import heapq
import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, NamedTuple, TypeVar

import numpy as np
from numpy.typing import NDArray

from jawopt.closure import (
    ClosureResult,
    ClosureStatus,
    form_closure,
    form_closure_wrench,
    lp_not_closed_by,
    wrench_matrix,
)
from jawopt.design.graph import Profile
from jawopt.design.motion import JawMotion
from jawopt.design.segments import REFINE, CandidateSegment, Module, vertex_tracks
from jawopt.design.slices import part_right_extent, part_slices, rotated_vertices
from jawopt.instance import Friction
from jawopt.mechanics.contacts import edges_at
from jawopt.mechanics.landing import is_landing, landing_supports
from jawopt.mechanics.phases import final_push, lean_holds
from jawopt.mechanics.reasons import Phase, Reason
from jawopt.part import Part

if TYPE_CHECKING:
    from jawopt.design.engine import Design
    from jawopt.design.search import TipSetup

__all__ = [
    "Candidate",
    "GraspCache",
    "grasp_contacts",
    "left_plate_room",
    "may_lean",
    "pair_profiles",
    "plates",
    "tip_setback",
]

_AXES = np.vstack([np.eye(3), -np.eye(3)])  # wrench-space coordinate axes
_MAX_PAIRS = 400  # profile pairs tried per tip choice


def grasp_contacts(
    part: Part, theta_d: float, left: Profile, right: Profile
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The final grasp's contacts: both ends of every flush face, with the edge's inward
    normal (canonical edges, part at θ_d).  A dedicated tip module is no contact.

    Returns
    -------
    points, normals : (m, 2) float each
    """
    points, normals = [], []
    for s in (*left.segments, *right.segments):
        if s.is_tip or s.length <= 0:
            continue
        ends = s.endpoints(part, theta_d)
        n = edges_at(part, theta_d)[s.edge].normal
        points += [ends[0], ends[1]]
        normals += [n, n]
    return np.array(points).reshape(-1, 2), np.array(normals).reshape(-1, 2)


def closure_of(
    part: Part, contacts: tuple[NDArray[np.float64], NDArray[np.float64]], method: str
) -> ClosureResult:
    """Form closure of a grasp's contacts about the pivot, lengths in the part's size."""
    points, normals = contacts
    if len(points) == 0:
        points, normals = np.zeros((1, 2)), np.array([[1.0, 0.0]])
    return form_closure(points, normals, method=method, center=(0.0, 0.0), length=part.scale)


class GraspCache:
    """Answers shared by one design_jaws call about the final grasp.

    The same left profile recurs for many tip heights (each about four times on generated
    10-gons), so its final push is computed once, keyed by the profile's segments exactly
    (the answer is that of computing again); so are each profile's contacts and wrench
    columns, which pairs share.  Pairs of profiles hardly recur exactly (their segments'
    ends move by ~1e-12 with the motion), so form closure is not memoised; but with the
    LP backend a pair that is not closed is refuted without an LP when a coordinate axis
    or one of the last directions the LP returned separates its wrenches from the origin
    with room (:func:`jawopt.closure.lp_not_closed_by`; on 16 generated 10-gons 129 of 130
    refusals per design).
    """

    def __init__(
        self,
        part: Part,
        theta_d: float,
        friction: Friction,
        closure: str,
        lean_safety: float = 2.0,
        table_fixture: bool = False,
    ):
        self.part, self.theta_d, self.friction, self.method = part, theta_d, friction, closure
        self.lean_safety = lean_safety
        # where the part stands on the table at θ_d (both ends of the landed edge at θ_max)
        self.supports = landing_supports(part, theta_d)
        # the table under a landed part as contacts of the grasp (a fixture, on request)
        self.fixture = bool(table_fixture and len(self.supports) > 1)
        up = np.tile([0.0, 1.0], (len(self.supports), 1))
        self._table = (self.supports, up) if self.fixture else (np.zeros((0, 2)), up[:0])
        self._pushes: dict[tuple[tuple[Module, ...], float], Reason | None] = {}
        self._leans: dict[tuple[Module, ...], bool] = {}
        self._faces: dict[tuple[Module, ...], tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
        self._columns: dict[tuple[Module, ...], NDArray[np.float64]] = {}
        # the axes and the last directions the LP refuted with (unit rows)
        self._directions = _AXES

    def faces(self, profile: Profile) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The contacts of one jaw's flush faces (:func:`grasp_contacts` of that jaw alone)."""
        return _kept(
            self._faces,
            profile,
            lambda: grasp_contacts(self.part, self.theta_d, profile, Profile((), 0.0)),
        )

    def contacts(
        self, left: Profile, right: Profile
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """:func:`grasp_contacts` of a pair of profiles, from each jaw's faces."""
        (pl, nl), (pr, nr) = self.faces(left), self.faces(right)
        (pt, nt) = self._table
        return np.concatenate([pl, pr, pt]), np.concatenate([nl, nr, nt])

    def closure(self, left: Profile, right: Profile) -> ClosureResult:
        """Form closure of a pair of profiles, from each jaw's wrench columns (a contact's
        column depends on that contact alone)."""
        wl, wr = self._wrenches(left), self._wrenches(right)
        if wl.shape[1] + wr.shape[1] == 0:
            return closure_of(self.part, self.contacts(left, right), self.method)
        w = np.hstack([wl, wr, self._table_wrenches])
        if self.method == "lp":
            refuted = lp_not_closed_by(w, self._directions)
            if refuted is not None:
                return refuted
        result = form_closure_wrench(w, method=self.method)
        if result.status is ClosureStatus.NOT_CLOSED and result.direction is not None:
            last = self._directions[len(_AXES) :][-7:]
            self._directions = np.vstack([_AXES, last, np.asarray(result.direction)])
        return result

    @functools.cached_property
    def _table_wrenches(self) -> NDArray[np.float64]:
        """The table's columns in the grasp (none unless it is a fixture)."""
        points, normals = self._table
        if not len(points):
            return np.zeros((3, 0))
        return wrench_matrix(points, normals, center=(0.0, 0.0), length=self.part.scale)

    def _wrenches(self, profile: Profile) -> NDArray[np.float64]:
        def columns() -> NDArray[np.float64]:
            points, normals = self.faces(profile)
            if not len(points):
                return np.zeros((3, 0))
            return wrench_matrix(points, normals, center=(0.0, 0.0), length=self.part.scale)

        return _kept(self._columns, profile, columns)

    def lean_certified(self, left: Profile) -> bool:
        """Whether the part rests at θ_d leaning on the left jaw's flush faces (the jaws at
        rest, jaw friction μ_t,min) with the table friction μ_s,min / lean_safety: the
        lean holds down to the instance's μ_s,min with the safety factor. One cone test,
        kept per profile."""
        f = self.friction
        return _kept(
            self._leans,
            left,
            lambda: lean_holds(
                self.part,
                self.theta_d,
                *self.faces(left),
                mu_s=f.mu_s_min / self.lean_safety,
                mu_t=f.mu_t_min,
            ),
        )

    def final_push(self, left: Profile, mu_s: float | None) -> Reason | None:
        """Why the left jaw's flush faces cannot make the final push at table friction
        ``mu_s`` (None when they can, and when ``mu_s`` is None: the part reaches θ_d on
        both tips at every table friction, so nothing pushes it along the table alone)."""
        if mu_s is None:
            return None
        key = (left.segments, mu_s)
        if key not in self._pushes:
            fr = self.friction
            self._pushes[key] = final_push(
                self.part,
                self.theta_d,
                *self.faces(left),
                mu_s_max=mu_s,
                mu_t_min=fr.mu_t_min,
                mu_t_max=fr.mu_t_max,
                supports=self.supports,
            )
        return self._pushes[key]


_T = TypeVar("_T")


def _kept(store: dict[tuple[Module, ...], _T], profile: Profile, make: Callable[[], _T]) -> _T:
    """``store``'s answer for ``profile`` (keyed by its segments exactly), made once."""
    key = profile.segments
    if key not in store:
        store[key] = make()
    return store[key]


class Candidate(NamedTuple):
    """A design found, and how to finish it — ``finish()`` gives its tip setback, plates
    and pushing-tip setback (a landing's) — for when it is among the designs returned:
    most designs found are ranked out (on 16 generated 10-gons ~27 a call for at most 5
    returned)."""

    design: Design
    finish: Callable[[], tuple[float, tuple[float, float], float]]
    left_faces: tuple[NDArray[np.float64], NDArray[np.float64]]  # contacts, inward normals
    certified: bool  # its lean after the fall (if any) holds down to the instance's μ_s,min


class _Finisher:
    """What the returned designs of one tip choice need to finish: the part's vertices at
    the motion's samples (a small copy: the tip set-up is not kept alive for it), and the
    dedicated tip's setback, computed once, on tracks computed again — not the call's
    cached ones: a finisher that refers to the caches makes a cycle that outlives the
    call (18 MiB more peak RSS over 60 10-gons, measured)."""

    def __init__(self, st: TipSetup):
        self.part, self.motion = st.report.part, st.motion
        self.theta_d, self.x_final = st.report.theta_d, st.x_final
        self.z_a, self.tip_z_lo, self.gap = st.z_a, st.tip_z_lo, st.plate_gap
        self.clearance = st.module_clearance
        self.dedicated = st.tip_kind == "dedicated"
        self.vertices: NDArray[np.float64] | None = None
        self._setback: float | None = None
        self._left_setback: float | None = None

    def keep_vertices(self, st: TipSetup) -> None:
        """Copy the vertices at the motion's samples (once, at the first design found)."""
        if self.vertices is None:
            self.vertices = st.vertices[::REFINE].copy()

    def setback(self) -> float:
        if self._setback is None:
            self._setback = (
                tip_setback(
                    self.part,
                    self.motion,
                    self.x_final[1],
                    self.theta_d,
                    self.tip_z_lo,
                    self.z_a,
                    clearance=self.clearance,
                )
                if self.dedicated
                else 0.0
            )
        return self._setback

    def left_setback(self, lp: Profile) -> float:
        """The setback of the left jaw's dedicated pushing-tip module (a landing), 0 when
        A′ is a flush module's corner."""
        tip = next((m for m in lp.segments if m.is_tip), None)
        if tip is None:
            return 0.0
        if self._left_setback is None:
            self._left_setback = left_tip_setback(
                self.part,
                self.motion,
                self.x_final[0],
                self.theta_d,
                tip.z_lo,
                tip.z_hi,
                clearance=self.clearance,
            )
        return self._left_setback

    def __call__(self, lp: Profile, rp: Profile) -> tuple[float, tuple[float, float], float]:
        jaws = plates(
            self.part,
            self.motion,
            self.x_final,
            self.theta_d,
            lp,
            rp,
            self.setback(),
            self.gap,
            vertices=self.vertices,
            left_setback=self.left_setback(lp),
        )
        return self.setback(), jaws, self.left_setback(lp)


def _notes(st: TipSetup, grasps: GraspCache) -> tuple[str, ...]:
    """Cautions about every design of a tip choice, and what it does that a reader of the
    tips' edges would not expect, in words."""
    notes = []
    off = st.motion.slide_off
    if off is not None:
        notes.append(
            "a landing on the next face (experimental, --landing): the jaws drive the part "
            "just past θ_t and stop; it tumbles onto the pushing tip, the jaws open until "
            "the tip is past the landing edge's far vertex (at θ = "
            f"{math.degrees(off):.1f}°), and the part drops onto its face; then they close "
            "to the grasp. The tumble is dynamic, beyond the quasi-static analysis: check "
            "the design in the simulation"
        )
    if grasps.fixture:
        notes.append(
            "the final grasp counts the table under the landed face as contacts (a "
            "fixture): it holds the part on the table and cannot lift it"
        )
    if st.sample.z_ap <= 1e-9 * st.report.part.scale:
        notes.append(
            "the pushing tip sits on the pivot vertex (z_A′ = 0, allowed by ε = 0): the "
            "rigid-body simulation finds such vertex-on-vertex pushes fragile; a clearance "
            "ε > 0 keeps the tip on the edge"
        )
    if st.sample.handover:
        notes.append(handover_words(st.report, st.pair.j, st.sample.theta_end, st.z_a))
    return tuple(notes)


def handover_words(report: Any, j: int, theta_end: float, z_a: float) -> str:
    """The toppling tip's contact sequence in words ("A on e_1 to 23.4°, then on e_0 to
    θ_end = 41.2°"), for a tip that hands over along the right chain."""
    from jawopt.design.motion import chain_edges

    thetas = np.linspace(0.0, theta_end, 2001)
    edges = chain_edges(report.part, j, thetas, z_a)
    runs: list[tuple[int, float]] = []  # (edge, where it ends)
    for th, e in zip(thetas, edges, strict=True):
        if runs and runs[-1][0] == e:
            runs[-1] = (e, float(th))
        else:
            runs.append((e, float(th)))
    parts = [f"on e_{report.label(e)} to {math.degrees(end):.1f}°" for e, end in runs[:-1]]
    parts.append(f"on e_{report.label(runs[-1][0])} to θ_end = {math.degrees(theta_end):.1f}°")
    return (
        "the toppling tip hands over across a vertex as the part turns (no height stays on "
        "e_j alone): A " + ", then ".join(parts)
    )


def may_lean(design: Design, theta_t: float, theta_d: float) -> bool:
    """Whether the part may come to rest at θ_d leaning on the left jaw's faces: it falls
    there at μ_s,max (θ_d > θ_f), or θ_d lies past θ_t and at some table friction of the
    range θ_f(μ_s) < θ_d (θ_f falls to θ_t at μ_s = 0 unless A′'s friction cone holds
    the vertical): the design's ``push_friction`` is not None.  Never for a landing: the
    part ends resting on its next face."""
    if design.lands:
        return False
    return design.falls or (theta_d > theta_t + 1e-12 and design.push_friction is not None)


def _design(
    st: TipSetup, lp: Profile, rp: Profile, closure: ClosureResult, grasps: GraspCache
) -> Design:
    """The design of a tip choice with a pair of profiles in form closure (its tip
    setback and plates left to its finisher)."""
    from jawopt.design.engine import Design

    report, sample = st.report, st.sample
    return Design(
        objective=lp.length + rp.length,
        closure=closure,
        pair=(report.label(st.pair.i), report.label(st.pair.j)),
        z_ap=sample.z_ap,
        z_a=st.z_a,
        z_a_tolerance=st.span,
        left=tuple(_labelled(report.label, s) for s in lp.segments),
        right=tuple(_labelled(report.label, s) for s in rp.segments),
        tip_module=st.tip_kind,
        x_final=st.x_final,
        theta_end=sample.theta_end,
        theta_f=sample.theta_f,
        push_friction=sample.push_friction,
        tip_setback=math.nan,
        contacts=grasps.contacts(lp, rp),
        plates=(math.nan, math.nan),
        motion=st.motion,
        notes=_notes(st, grasps),
        lands=is_landing(report.part, report.theta_d),
        table_fixture=grasps.fixture,
    )


def pair_profiles(
    st: TipSetup, top: int, grasps: GraspCache
) -> tuple[list[Candidate], Reason | None]:
    """Pair one tip choice's profiles best-first by total contact length; keep the pairs in
    form closure (at most ``top``, of at most 400 pairs tried), or say why there are none."""
    finish = _Finisher(st)
    lefts, rights = st.left_profiles, st.right_profiles
    out: list[Candidate] = []
    tried = 0
    heap = [(-(lefts[0].length + rights[0].length), 0, 0)]
    seen = {(0, 0)}
    last: ClosureResult | None = None
    while heap and len(out) < top and tried < _MAX_PAIRS:
        _, a, b = heapq.heappop(heap)
        tried += 1
        lp, rp = lefts[a], rights[b]
        closure = last = grasps.closure(lp, rp)
        if closure.is_closed:
            finish.keep_vertices(st)
            design = _design(st, lp, rp, closure, grasps)
            out.append(
                Candidate(
                    design,
                    functools.partial(finish, lp, rp),
                    grasps.faces(lp),
                    # the part may lean on the left jaw at θ_d when it falls there at some
                    # table friction of the range: past θ_t it can on a slippery table
                    # (see may_lean), whether or not it falls at μ_s,max
                    not may_lean(design, st.report.theta_t, st.report.theta_d)
                    or grasps.lean_certified(lp),
                )
            )
        for na, nb in ((a + 1, b), (a, b + 1)):
            if lefts.has(na) and nb < len(rights) and (na, nb) not in seen:
                seen.add((na, nb))
                heapq.heappush(heap, (-(lefts[na].length + rights[nb].length), na, nb))
    if not out:
        why = last.reason if last is not None else "no profile pair"
        if len(grasps.supports) > 1 and not grasps.fixture:
            why += (
                "; landed on its face the part stands on the table, which a fixture holding "
                "it there may count as contacts: table_fixture (--table-fixture)"
            )
        return [], Reason.of(
            Phase.GRASP,
            "not-closed",
            f"no module arrangement is in form closure ({why})",
            edges=(st.pair.i, st.pair.j),
            theta=st.report.theta_d,
        )
    return out, None


def _labelled(label: Callable[[int], int], s: Module) -> Module:
    """A module with its edge in the user's numbering."""
    if s.is_tip:
        return s
    return CandidateSegment(s.jaw, label(s.edge), s.z_lo, s.z_hi, s.length)


def tip_setback(
    part: Part,
    motion: JawMotion,
    x_final: float,
    theta_d: float,
    z_lo: float,
    z_a: float,
    vertices: NDArray[np.float64] | None = None,
    clearance: float = 0.0,
) -> float:
    """The least setback s >= 0 of a dedicated tip module's lower face corner that keeps the
    module (face from A down to (s, z_lo) in the jaw frame) outside the part over the motion
    and in the final grasp, plus ``clearance`` (the face then clears the part by at least
    clearance·(z_A − z)/(z_A − z_lo) horizontally at height z: nothing at the tip A, which
    is a contact, the full clearance at the module's foot).

    The requirement x <= X(θ) + s (z_A − z)/(z_A − z_lo) is checked for the part's slices on
    a height grid at every sampled angle and for every vertex followed on a 16× finer grid
    of angles (a vertex can poke into the module between samples); ``vertices`` may pass
    the part's vertices on that grid (see :func:`vertex_tracks`).

    math.inf when no setback clears the part: it passes the tip's height right of A
    (:func:`_crosses_top`), through the module's level top face.
    """
    if z_a - z_lo <= 0:
        return 0.0
    h = z_a - z_lo
    heights = np.linspace(z_lo, z_a, 41)  # the module's, and z_A itself (its top face)
    zs = heights[:-1]
    thetas = np.concatenate([motion.thetas, [theta_d]])
    jaw = np.concatenate([motion.x_right, [x_final]])
    _, jaw_fine, verts = vertex_tracks(part, motion, +1, vertices=vertices)
    final = rotated_vertices(part, [theta_d])
    # vertex_tracks' grid holds the motion's own angles every REFINE-th
    at_samples = np.concatenate([verts[::REFINE], final])
    extent = part_right_extent(part, thetas, heights, vertices=at_samples)  # (T, Z + 1)
    if _crosses_top(part, extent[:, -1], jaw, verts, jaw_fine, z_a):
        return math.inf
    need = [((extent[:, :-1] - jaw[:, None]) * h / (z_a - zs)[None, :]).ravel()]
    for vv, jj in ((verts, jaw_fine[:, None]), (final, np.array([[x_final]]))):
        z = vv[..., 1]
        mask = (z >= z_lo) & (z < z_a)
        need.append(
            np.where(mask, (vv[..., 0] - jj) * h / np.where(mask, z_a - z, 1.0), -np.inf).ravel()
        )
    return _least_setback(need, part, clearance)


def _least_setback(need: list[NDArray[np.float64]], part: Part, clearance: float) -> float:
    """The least setback >= 0 that meets every requirement in ``need`` (with a hair of
    slack), plus ``clearance``: :func:`tip_setback` and :func:`left_tip_setback`."""
    flat = np.concatenate(need)
    flat = flat[np.isfinite(flat)]
    least = max(0.0, flat.max() if flat.size else 0.0) * (1 + 1e-6) + 1e-9 * part.scale
    return float(least + clearance) if clearance > 0 else float(least)


def _crosses_top(
    part: Part,
    top: NDArray[np.float64],
    jaw: NDArray[np.float64],
    verts: NDArray[np.float64],
    jaw_fine: NDArray[np.float64],
    z_a: float,
) -> bool:
    """Whether the part passes the toppling tip's height right of A at some point of the
    motion: at a sample (its right extent at z_A, ``top``, beyond the jaw's X) or between the fine
    samples (a vertex crossing z_A right of A). A dedicated tip module's top face runs level
    from A to the plate at z_A, so nothing clears such a part: a setback moves the face's
    foot, not its top (a vertex of a falling part that rises to the tip's height beside it
    asked for an ever larger setback — 2600 part sizes on a generated triangle — that the
    simulation then caught on the module's near-level face). Within 1e-4 of the part's
    size: A itself is the contact while the tip holds the part, and a vertex of e_j that
    passes through A as the tip leaves the edge crosses z_A there (the pentagon house's,
    interpolated between the fine samples 1.3e-6 of the size right of A)."""
    tol = 1e-4 * part.scale
    if np.any(top > jaw + tol):
        return True
    z0, z1 = verts[:-1, :, 1] - z_a, verts[1:, :, 1] - z_a
    cross = (z0 > 0) != (z1 > 0)  # through z_A, or from exactly on it
    if not cross.any():
        return False
    dx = verts[..., 0] - jaw_fine[:, None]
    t = z0[cross] / (z0[cross] - z1[cross])
    at = dx[:-1][cross] + t * (dx[1:][cross] - dx[:-1][cross])
    return bool(np.any(at > tol))


def left_tip_setback(
    part: Part,
    motion: JawMotion,
    x_final: float,
    theta_d: float,
    z_lo: float,
    z_hi: float,
    clearance: float = 0.0,
) -> float:
    """:func:`tip_setback` for a dedicated pushing-tip module on the left jaw (a landing,
    docs/model.md §3.5): its corner is A′ at ``z_lo``, its face runs up and back to
    (−s, z_hi) in the jaw frame; the least s >= 0 that keeps it outside the part over the
    motion and in the final grasp, plus ``clearance``: x >= X_L(θ) − s (z − z_lo)/h for the
    part's slices on a height grid at every sampled angle and every vertex on the 16×
    finer grid of angles."""
    if z_hi - z_lo <= 0:
        return 0.0
    h = z_hi - z_lo
    zs = np.linspace(z_lo, z_hi, 41)[1:]
    thetas = np.concatenate([motion.thetas, [theta_d]])
    jaw = np.concatenate([motion.x_left, [x_final]])
    x_min, _ = part_slices(part, thetas, zs)  # (T, Z), +inf where the height misses
    need = [((jaw[:, None] - x_min) * h / (zs - z_lo)[None, :]).ravel()]
    _, jaw_fine, verts = vertex_tracks(part, motion, -1)
    final = rotated_vertices(part, [theta_d])
    for vv, jj in ((verts, jaw_fine[:, None]), (final, np.array([[x_final]]))):
        z = vv[..., 1]
        mask = (z > z_lo) & (z <= z_hi)
        need.append(
            np.where(mask, (jj - vv[..., 0]) * h / np.where(mask, z - z_lo, 1.0), -np.inf).ravel()
        )
    return _least_setback(need, part, clearance)


def left_plate_room(
    part: Part,
    motion: JawMotion,
    x_left: float,
    theta_d: float,
    vertices: NDArray[np.float64] | None = None,
) -> float:
    """How far right of the left jaw's tip its plate may stand and touch the part, the
    least over the motion and the final grasp (negative: left of it); ``vertices`` may
    pass the part's vertices at the motion's angles. :func:`plates` keeps the plate a gap
    further left, and so does the bound on it (``PairSearch._left_plate_bound``)."""
    verts = rotated_vertices(part, motion.thetas) if vertices is None else vertices
    final = rotated_vertices(part, [theta_d])[0]
    return min(
        float(np.min(verts[..., 0].min(axis=1) - motion.x_left)),
        float(final[:, 0].min() - x_left),
    )


def plates(
    part: Part,
    motion: JawMotion,
    x_final: tuple[float, float],
    theta_d: float,
    left: Profile,
    right: Profile,
    setback: float,
    gap: float,
    vertices: NDArray[np.float64] | None = None,
    left_setback: float = 0.0,
) -> tuple[float, float]:
    """Plate positions (jaw frames): behind every module face and ``gap`` clear of the part.

    A bare plate is a vertical line at X(θ) + plate; it must stay clear of the part's
    extreme vertex at every sampled angle and in the final grasp.  ``vertices`` may pass
    the part's vertices at the motion's angles.
    """
    verts = rotated_vertices(part, motion.thetas) if vertices is None else vertices
    final = rotated_vertices(part, [theta_d])[0]
    left_room = left_plate_room(part, motion, x_final[0], theta_d, verts)
    right_room = max(
        float(np.max(verts[..., 0].max(axis=1) - motion.x_right)),
        float(final[:, 0].max() - x_final[1]),
    )
    edges = edges_at(part, theta_d)
    faces_l = [
        edges[s.edge].point_at_height(z)[0] - x_final[0]
        for s in left.segments
        if not s.is_tip
        for z in (s.z_lo, s.z_hi)
    ]
    faces_r = [
        edges[s.edge].point_at_height(z)[0] - x_final[1]
        for s in right.segments
        if not s.is_tip
        for z in (s.z_lo, s.z_hi)
    ]
    faces_r += [0.0, setback]  # the toppling tip and its module's set-back corner
    faces_l.append(-left_setback)  # a dedicated pushing-tip module's set-back corner
    plate_l = min([left_room - gap, *faces_l, 0.0])
    plate_r = max([right_room + gap, *faces_r])
    return (plate_l, plate_r)
