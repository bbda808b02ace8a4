"""The existence map for triangles: the Thales-circle necessary condition, and the Dask path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jawopt.existence import existence_map, existence_point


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
    assert (
        remote.inside_thales
        == (
            (np.meshgrid(remote.xs, remote.zs)[0] - 0.5) ** 2
            + np.meshgrid(remote.xs, remote.zs)[1] ** 2
            < 0.25
        )
    ).all()
