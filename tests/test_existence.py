"""The existence map for triangles: the Thales-circle necessary condition, and the Dask path."""

from __future__ import annotations

import math

import numpy as np
import pytest

import jawopt.existence
from jawopt.existence import THALES_TOL, existence_map, existence_point, is_inside_thales


@pytest.mark.parametrize("friction_deg", [0.0, 10.0])
def test_no_apex_strictly_inside_the_thales_circle_has_a_design(friction_deg):
    """docs/model.md §8: an apex inside (x − ½)² + z² = ¼ means an apex angle above 90°, and no
    toppling moment at θ = 0 for any friction — the full engine must agree at every point."""
    for r in (0.1, 0.3, 0.45, 0.49):
        for a in np.linspace(0.15, math.pi - 0.15, 5):
            x3, z3 = 0.5 + r * math.cos(a), r * math.sin(a)
            ok, why = existence_point((x3, z3, friction_deg, (0.25, 0.5, 0.75)))
            assert not ok, (x3, z3)
            assert why


def test_a_tall_triangle_has_a_design():
    """A tall triangle far outside the circle (found on the 10° map) has a design."""
    ok, why = existence_point((-0.5, 1.33, 10.0, (0.25, 0.5, 0.75)))
    assert ok, why


def test_the_map_flags_its_circle_and_rejects_bad_grids():
    with pytest.raises(ValueError, match="grid"):
        existence_map(1)
    with pytest.raises(ValueError, match="friction_deg"):
        existence_map(3, friction_deg=95)


def test_an_apex_on_the_thales_circle_is_on_it_on_both_sides_of_the_map(monkeypatch):
    """Issue 22: on the 4 × 4 map (z_max 1.6) the grid holds (0.8, 0.4) and (0.2, 0.4), both
    on the circle; (x − ½)² + z² − ¼ rounds to −5.55e-17 for the first and +5.55e-17 for its
    mirror, and a bare `< 0` marked only the first inside.  On-circle points are decided by
    THALES_TOL, the same way on both sides."""
    monkeypatch.setattr(jawopt.existence, "existence_point", lambda p: (False, "stub"))
    m = existence_map(4, workers=1)
    assert m.xs[1] == pytest.approx(0.2) and m.xs[2] == pytest.approx(0.8)
    assert m.zs[0] == pytest.approx(0.4)
    assert not m.inside_thales[0, 1] and not m.inside_thales[0, 2]
    assert (m.inside_thales == m.inside_thales[:, ::-1]).all()  # the grid is symmetric


@pytest.mark.parametrize("a", np.linspace(0.05, math.pi - 0.05, 41))
def test_the_thales_test_is_symmetric_and_decides_the_circle_by_its_tolerance(a):
    x3, z3 = 0.5 + 0.5 * math.cos(a), 0.5 * math.sin(a)  # on the circle, up to rounding
    mirror = 1.0 - x3
    assert not is_inside_thales(x3, z3) and not is_inside_thales(mirror, z3)
    # just inside by more than the tolerance: inside, on both sides
    r = 0.5 - 4 * THALES_TOL  # (x − ½)² + z² − ¼ ≈ −4e-9 < −THALES_TOL
    x3, z3 = 0.5 + r * math.cos(a), r * math.sin(a)
    assert is_inside_thales(x3, z3) and is_inside_thales(1.0 - x3, z3)
    # within the band: on; outside: not inside
    r = 0.5 - 0.25 * THALES_TOL
    assert not is_inside_thales(0.5 + r * math.cos(a), r * math.sin(a))
    assert not is_inside_thales(0.5 + 0.6 * math.cos(a), 0.6 * math.sin(a))


def test_the_thales_test_takes_arrays_and_checks_its_tolerance():
    inside = is_inside_thales(np.array([0.5, 0.8, 0.2, 2.0]), np.array([0.4, 0.4, 0.4, 0.1]))
    assert inside.tolist() == [True, False, False, False]
    assert is_inside_thales(0.8, 0.4 - 1e-12, tol=0.0)
    with pytest.raises(ValueError, match="tol"):
        is_inside_thales(0.5, 0.4, tol=-1.0)


@pytest.mark.slow
def test_dask_cluster_gives_the_same_map_as_the_local_run():
    distributed = pytest.importorskip("distributed")
    local = existence_map(3, z_max=0.6, fractions=(0.5,), workers=1)
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, protocol="tcp", dashboard_address=None
    ) as cluster:
        remote = existence_map(3, z_max=0.6, fractions=(0.5,), scheduler=cluster.scheduler_address)
    assert cluster.scheduler_address.startswith("tcp://")
    assert (remote.feasible == local.feasible).all()
    assert (remote.reasons == local.reasons).all()
    assert (remote.inside_thales == is_inside_thales(*np.meshgrid(remote.xs, remote.zs))).all()


def test_the_landing_target_obeys_the_thales_circle_and_has_tall_triangles():
    """Onto the next face (θ_d = θ_max, the landing mode with the table as a fixture): the
    Thales argument bounds the toppling moment at θ = 0 whatever happens after, so no apex
    inside the circle gets a design; a tall triangle (the bundled isosceles' shape) does,
    and a map records that it is a landing map."""
    for r in (0.2, 0.45):
        for a in (0.6, math.pi / 2, math.pi - 0.6):
            ok, why = existence_point((0.5 + r * math.cos(a), r * math.sin(a), 10.0, (1.0,), True))
            assert not ok and why
    ok, why = existence_point((0.5, 1.2, 10.0, (1.0,), True))
    assert ok, why
    m = existence_map(2, landing=True, workers=1)
    assert m.landing and m.fractions == (1.0,)
    back = jawopt.existence.ExistenceMap.from_dict(m.to_dict())
    assert back.landing and np.array_equal(back.feasible, m.feasible)
