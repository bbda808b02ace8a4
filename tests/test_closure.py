"""Form closure: known answers on every backend, agreement and invariance properties."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from jawopt import UnknownMethodError
from jawopt.closure import (
    METHODS,
    ClosureStatus,
    InvalidContactsError,
    form_closure,
    form_closure_batch,
    form_closure_wrench,
    lp_not_closed_by,
    wrench_matrix,
)

BACKENDS = sorted(METHODS)
CLOSED, NOT_CLOSED = ClosureStatus.CLOSED, ClosureStatus.NOT_CLOSED


def _box_once_per_side(a, b, c, e):
    """Unit square touched at left (0, a), right (1, b), bottom (c, 0), top (e, 1)."""
    pts = [(0, a), (1, b), (c, 0), (e, 1)]
    nrm = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    return pts, nrm


@pytest.fixture(params=BACKENDS)
def method(request):
    return request.param


class TestKnownAnswers:
    def test_modern_robotics_example_12_7(self, method):
        # Lynch & Park, Modern Robotics, Example 12.7 (planar, columns (m_z, f_x, f_y))
        w = np.array([[0, 0, -1, 2], [-1, 0, 1, 0], [0, -1, 0, 1]], dtype=float)
        r = form_closure_wrench(w, method=method)
        assert r.status is CLOSED
        assert r.rank == 3
        assert r.margin > 0

    @pytest.mark.parametrize(
        ("a", "b", "c", "e"),
        [
            (0.2, 0.7, 0.3, 0.6),
            (0.7, 0.2, 0.3, 0.6),
            (0.2, 0.7, 0.6, 0.3),
            (0.8, 0.1, 0.9, 0.05),
            (0.5, 0.5, 0.3, 0.6),
            (0.2, 0.7, 0.4, 0.4),
        ],
    )
    def test_rectangle_touched_once_per_side(self, method, a, b, c, e):
        pts, nrm = _box_once_per_side(a, b, c, e)
        r = form_closure(pts, nrm, method=method)
        expected = (b - a) * (c - e) < 0
        assert r.is_closed == expected
        if (b - a) * (c - e) == 0:  # exactly on the boundary: never "closed"
            assert r.status is not CLOSED

    def test_equilateral_triangle_at_edge_midpoints(self, method):
        v = np.array([(0, 0), (1, 0), (0.5, math.sqrt(3) / 2)])
        mids = (v + np.roll(v, -1, axis=0)) / 2
        d = np.roll(v, -1, axis=0) - v
        nrm = np.column_stack([-d[:, 1], d[:, 0]])
        r = form_closure(mids, nrm, method=method)
        assert r.status is NOT_CLOSED  # 3 contacts with concurrent normal lines
        # even doubled (6 contacts, each normal through the centre) it is not closed
        r2 = form_closure(np.vstack([mids, mids]), np.vstack([nrm, nrm]), method=method)
        assert not r2.is_closed

    def test_concurrent_normals_with_four_contacts(self, method):
        # four normals through one point: every contact force has zero moment about it
        ang = np.array([0.1, 1.7, 3.3, 4.9])
        pts = np.column_stack([np.cos(ang), np.sin(ang)])
        r = form_closure(pts, -pts, method=method)
        assert r.status is NOT_CLOSED and r.rank == 2

    def test_box_on_two_opposite_faces(self, method):
        pts = [(0, 0.2), (0, 0.8), (1, 0.2), (1, 0.8)]
        nrm = [(1, 0), (1, 0), (-1, 0), (-1, 0)]
        r = form_closure(pts, nrm, method=method)
        assert r.status is NOT_CLOSED
        assert r.rank == 2

    @pytest.mark.parametrize("m", [1, 2, 3])
    def test_fewer_than_four_contacts_never_close(self, method, m):
        rng = np.random.default_rng(m)
        for _ in range(20):
            pts = rng.normal(size=(m, 2))
            nrm = rng.normal(size=(m, 2))
            assert form_closure(pts, nrm, method=method).status is NOT_CLOSED

    def test_flat_line_contacts_square(self, method):
        # a square held flush on all four faces (8 contacts): closed
        pts = [(0, 0.1), (0, 0.9), (1, 0.1), (1, 0.9), (0.1, 0), (0.9, 0), (0.1, 1), (0.9, 1)]
        nrm = [(1, 0)] * 2 + [(-1, 0)] * 2 + [(0, 1)] * 2 + [(0, -1)] * 2
        assert form_closure(pts, nrm, method=method).status is CLOSED

    def test_certificates(self, method):
        pts, nrm = _box_once_per_side(0.2, 0.7, 0.3, 0.6)
        w = wrench_matrix(pts, nrm)
        r = form_closure_wrench(w, method=method)
        if r.weights is not None:
            assert np.all(r.weights >= 1 - 1e-6)
            assert_allclose(w @ r.weights, 0, atol=1e-6)
        if r.facet is not None:
            assert r.facet[3] < 0
        pts, nrm = _box_once_per_side(0.7, 0.2, 0.3, 0.6)
        w = wrench_matrix(pts, nrm)
        r = form_closure_wrench(w, method=method)
        assert r.direction is not None
        assert np.linalg.norm(r.direction) == pytest.approx(1)
        assert np.min(r.direction @ w) >= -1e-7


class TestInput:
    @pytest.mark.parametrize(
        ("points", "normals", "match"),
        [
            ([(0, 0), (1, float("nan"))], [(1, 0), (0, 1)], "finite"),
            ([(0, 0), (1, 1)], [(1, 0), (0, 0)], "normal 1 has zero length"),
            ([(0, 0), (1, 1)], [(1, 0)], "one normal per point"),
            (np.zeros((0, 2)), np.zeros((0, 2)), "empty"),
            ([(0, 0, 0)], [(1, 0, 0)], r"\(m, 2\)"),
            ("x", "y", "numbers|array"),
        ],
    )
    def test_bad_contacts(self, points, normals, match):
        with pytest.raises(InvalidContactsError, match=match):
            form_closure(points, normals)

    def test_bad_wrench_matrix(self):
        with pytest.raises(InvalidContactsError, match=r"\(3, m\)"):
            form_closure_wrench(np.zeros((2, 4)))
        with pytest.raises(InvalidContactsError, match="finite"):
            form_closure_wrench([[np.inf, 0, 0, 0]] * 3)

    def test_unknown_method_lists_the_valid_ones(self):
        with pytest.raises(UnknownMethodError, match=r"expected one of \['hull', 'lp'"):
            form_closure([(0, 0)], [(1, 0)], method="simplex")

    def test_result_has_no_truth_value(self):
        r = form_closure(*_box_once_per_side(0.2, 0.7, 0.3, 0.6))
        with pytest.raises(TypeError, match="is_closed"):
            bool(r)


def _random_contacts(seed, m, spread=1.0):
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-spread, spread, size=(m, 2))
    ang = rng.uniform(0, 2 * np.pi, size=m)
    return pts, np.column_stack([np.cos(ang), np.sin(ang)])


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(4, 16))
def test_backends_agree_away_from_the_tolerance_band(seed, m):
    pts, nrm = _random_contacts(seed, m)
    hull = form_closure(pts, nrm, method="hull")
    assume(abs(hull.margin) > 1e-6)
    for method in ("lp", "lp-inradius"):
        r = form_closure(pts, nrm, method=method)
        assert r.status is hull.status, (method, r, hull)
        if method == "lp-inradius" and r.is_closed:
            # r/√3 <= hull margin <= r
            assert r.margin / math.sqrt(3) <= hull.margin + 1e-7
            assert hull.margin <= r.margin + 1e-7


@settings(max_examples=200, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    m=st.integers(4, 16),
    half=st.booleans(),
    tries=st.integers(1, 8),
)
def test_refutation_without_an_lp_is_the_lp_verdict(seed, m, half, tries):
    """lp_not_closed_by answers only when the LP says NOT_CLOSED, with the LP's reason
    and a margin at least the LP's; random sets, half of them squeezed into a half-plane
    of normals (mostly not closed), refuted with random directions and the axes."""
    rng = np.random.default_rng(seed)
    pts, nrm = _random_contacts(seed, m)
    if half:
        nrm[:, 1] = np.abs(nrm[:, 1])  # every normal pushes up: nothing holds the part down
    w = wrench_matrix(pts, nrm)
    lp = form_closure_wrench(w, method="lp")
    directions = [*np.vstack([np.eye(3), -np.eye(3)]), *rng.normal(size=(tries, 3))]
    quick = lp_not_closed_by(w, directions)
    if quick is not None:
        assert quick.status is lp.status and quick.reason == lp.reason
        if lp.status is NOT_CLOSED and np.isfinite(lp.margin) and lp.margin < 0:
            assert lp.margin <= quick.margin + 1e-6
    if lp.direction is not None and lp.status is NOT_CLOSED and np.isfinite(lp.margin):
        # the LP's own certificate refutes the set whenever it leaves room
        again = lp_not_closed_by(w, [lp.direction])
        assert again is None or again.status is NOT_CLOSED


def test_refutation_needs_room():
    """A set in form closure is never refuted, whatever the directions; one that is not
    closed by a clear margin is refuted by a separating direction, and the bound holds."""
    box = wrench_matrix(
        [(1, 0), (1, 0.5), (-1, 0), (-1, -0.5), (0, 1), (0.5, 1), (0, -1), (-0.5, -1)],
        [(-1, 0), (-1, 0), (1, 0), (1, 0), (0, -1), (0, -1), (0, 1), (0, 1)],
    )
    assert form_closure_wrench(box).is_closed
    rng = np.random.default_rng(1)
    assert lp_not_closed_by(box, [*np.eye(3), *-np.eye(3), *rng.normal(size=(50, 3))]) is None
    up = wrench_matrix(
        [(0, 0), (1, 0), (0.5, 0.2), (0.2, 0.7)], [(0, 1), (0.3, 1), (-0.3, 1), (0, 1)]
    )
    lp = form_closure_wrench(up)
    quick = lp_not_closed_by(up, [(0.0, 1.0, 0.0)])
    assert quick is not None and quick.status is NOT_CLOSED is lp.status
    assert lp.margin <= quick.margin + 1e-9 and quick.reason == lp.reason


def test_refutation_takes_the_first_direction_that_proves_it():
    """The directions are tried in their order (as an array, a list or a generator, the
    same answer); the first that proves the verdict gives its direction and bound; none,
    or an empty list, gives None."""
    up = wrench_matrix(
        [(0, 0), (1, 0), (0.5, 0.2), (0.2, 0.7)], [(0, 1), (0.3, 1), (-0.3, 1), (0, 1)]
    )
    dirs = np.array([(1.0, 0.0, 0.0), (0.0, 2.0, 0.0), (0.0, 1.0, 0.1)])
    answers = [lp_not_closed_by(up, d) for d in (dirs, list(dirs), (t for t in dirs))]
    for quick in answers:
        assert quick is not None and quick.status is NOT_CLOSED
        assert np.array_equal(quick.direction, (0.0, 1.0, 0.0))  # the second, made unit
        assert quick.margin == answers[0].margin < 0
    assert lp_not_closed_by(up, dirs[:1]) is None
    assert lp_not_closed_by(up, []) is None


def test_regression_inradius_lp_stalled_when_the_origin_is_just_outside():
    """Found by the agreement test above: the origin 2.2e-5 outside the hull made the
    inradius LP (infeasible by a hair) stop at Clarabel's iteration limit, a SolverError;
    the balance LP now decides, as the other backends do."""
    pts = [[-0.00188346, 0.02104673], [0.44978856, -0.55122374]]
    pts += [[-0.12632703, -0.23865646], [-0.50280493, 0.10004949]]
    nrm = [[-0.99601972, -0.08913313], [0.77479201, 0.63221621]]
    nrm += [[0.88381932, -0.46782839], [0.1951567, 0.98077207]]
    for method in ("hull", "lp", "lp-inradius"):
        r = form_closure(np.array(pts), np.array(nrm), method=method, center=(0.0, 0.0), length=1.0)
        assert r.status is ClosureStatus.NOT_CLOSED, (method, r)
        assert r.direction is not None


def test_cvxpy_reference_matches_clarabel_direct():
    for seed in range(40):
        pts, nrm = _random_contacts(seed, 4 + seed % 9)
        a = form_closure(pts, nrm, method="lp")
        b = form_closure(pts, nrm, method="lp-cvxpy")
        assert a.status is b.status
        if np.isfinite(a.margin):
            assert a.margin == pytest.approx(b.margin, abs=1e-6)


@settings(max_examples=80, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    m=st.integers(4, 12),
    angle=st.floats(-math.pi, math.pi),
    shift=st.tuples(st.floats(-100, 100), st.floats(-100, 100)),
    method=st.sampled_from(["lp", "hull"]),
)
def test_verdict_invariant_under_rigid_motion_and_reordering(seed, m, angle, shift, method):
    pts, nrm = _random_contacts(seed, m)
    base = form_closure(pts, nrm, method="hull")
    assume(abs(base.margin) > 1e-6)
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s], [s, c]])
    perm = np.random.default_rng(seed).permutation(m)
    moved = form_closure((pts @ rot.T + shift)[perm], (nrm @ rot.T)[perm], method=method)
    assert moved.status is base.status
    if method == "hull":  # the default centre and length move with the contacts
        assert moved.margin == pytest.approx(base.margin, abs=1e-9)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), m=st.integers(4, 12), method=st.sampled_from(BACKENDS))
def test_adding_a_contact_never_breaks_closure(seed, m, method):
    pts, nrm = _random_contacts(seed, m + 1)
    w = wrench_matrix(pts, nrm, center=(0, 0), length=1.0)  # fixed scaling for both sets
    fewer = form_closure_wrench(w[:, :m], method=method)
    if fewer.is_closed:
        assert form_closure_wrench(w, method=method).status is CLOSED


def test_batch_gives_the_same_answers_as_single_calls(method):
    sets = [wrench_matrix(*_random_contacts(s, 6)) for s in range(30)]
    sets.append(wrench_matrix(*_box_once_per_side(0.2, 0.7, 0.3, 0.6))[:, [0, 1, 2, 3, 0, 1]])
    flat = wrench_matrix(
        [(0, 0.2), (0, 0.8), (1, 0.2), (1, 0.8), (0, 0.5), (1, 0.5)],
        [(1, 0), (1, 0), (-1, 0), (-1, 0), (1, 0), (-1, 0)],
    )
    sets.append(flat)
    single = [form_closure_wrench(w, method=method) for w in sets]
    for batch in (
        form_closure_batch(np.stack(sets), method=method),
        form_closure_batch(sets, method=method),
    ):
        assert [r.status for r in batch] == [r.status for r in single]
        assert [r.rank for r in batch] == [r.rank for r in single]
        for a, b in zip(batch, single, strict=True):
            assert a.margin == pytest.approx(b.margin, abs=1e-9) or (
                np.isinf(a.margin) and np.isinf(b.margin)
            )
    assert single[-1].status is NOT_CLOSED and single[-1].rank == 2


@pytest.mark.parametrize("kind", ["on-facet", "parallel", "concurrent", "rank1", "rank2"])
def test_rotated_degenerate_sets_are_never_closed(method, kind):
    """Regression: flatness was once tested on eigenvalues of W Wᵀ, which squares the
    condition number; rotated parallel/concurrent sets then slipped through as 'closed'."""
    from jawopt.closure.compare import make_contact_sets

    sets = [(k, w) for k, w in make_contact_sets(40, 8, rng=3, degenerate=True) if k == kind]
    for _, w in sets:
        r = form_closure_wrench(w, method=method)
        assert r.status is not CLOSED
        if kind in ("parallel", "concurrent", "rank1", "rank2"):
            assert r.rank < 3 and r.status is NOT_CLOSED
        else:  # origin exactly on a facet, up to round-off: within the band
            assert r.status is ClosureStatus.MARGINAL or (
                r.status is NOT_CLOSED and abs(r.margin) < 1e-6
            )


def test_compare_report_agrees_on_every_class():
    from jawopt.closure.compare import compare_backends, make_contact_sets

    report = compare_backends(make_contact_sets(30, 8, rng=7, degenerate=True))
    assert report.kinds() == [
        "random",
        "on-facet",
        "parallel",
        "concurrent",
        "duplicates",
        "rank1",
        "rank2",
    ]
    assert report.agreement() == 1.0
    assert report.agreement(strict=True) == 1.0
    assert report.disagreements() == []
    assert report.latency("hull", 0.5) > 0
