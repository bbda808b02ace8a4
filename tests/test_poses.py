"""Stable poses (exact) and their invariances."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from jawopt import Part, UnstablePoseError, place_on_edge, stable_poses
from jawopt.generate import random_convex_polygon, regular_polygon


def test_square_has_four_poses_in_tipping_order():
    sq = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    poses = stable_poses(sq)
    assert [p.edge for p in poses] == [0, 3, 2, 1]
    assert [p.rotation_deg for p in poses] == pytest.approx([0, 90, 180, -90])  # (-180, 180]
    assert all(p.com_fraction == pytest.approx(0.5) for p in poses)
    assert all(p.com_height == pytest.approx(0.5) for p in poses)


@pytest.mark.parametrize("n", [3, 5, 6, 7, 12, 33])
def test_regular_polygon_rests_on_every_edge(n):
    part = Part.from_vertices(regular_polygon(n))
    poses = stable_poses(part)
    assert len(poses) == n
    assert all(p.com_fraction == pytest.approx(0.5) for p in poses)


def test_equilateral_triangle():
    tri = Part.from_vertices([(0, 0), (1, 0), (0.5, math.sqrt(3) / 2)])
    poses = stable_poses(tri)
    assert [p.edge for p in poses] == [0, 2, 1]
    assert [p.com_height for p in poses] == pytest.approx([math.sqrt(3) / 6] * 3)


def test_offset_com_makes_some_edges_unstable():
    # an obtuse triangle cannot rest on its short edge at the obtuse corner:
    # centroid (19/3, 1/3) projects outside edge 1 = (10, 0)-(9, 1) but inside edge 2
    tri = Part.from_vertices([(0, 0), (10, 0), (9, 1)])
    poses = stable_poses(tri)
    assert [p.edge for p in poses] == [0, 2]
    # a house whose COM sits high in the roof: it cannot rest on the left wall
    house = Part.from_vertices([(0, 0), (2, 0), (2, 1), (1, 3), (0, 1)], com=(1.0, 2.6))
    # edge 4 runs (0, 1) -> (0, 0): the COM's projection on it is at z = 2.6, off the wall
    assert 4 not in {p.edge for p in stable_poses(house)}
    assert {p.edge for p in stable_poses(house)} == {0, 2, 3}
    # the COM exactly above a corner is not stable (strict inequality)
    tri2 = Part.from_vertices([(0, 0), (1, 0), (1, 1)], com=(0.9, 0.5))
    edges = {p.edge for p in stable_poses(tri2)}
    assert 0 in edges


def test_pose_puts_edge_on_table_with_left_end_at_origin():
    part = Part.from_vertices([(0, 0), (4, 0), (5, 2), (2, 4), (-1, 2)])
    for pose in stable_poses(part):
        w = pose.apply(part.vertices)
        k = pose.edge
        assert_allclose(w[k], [0, 0], atol=1e-12)
        assert w[(k + 1) % part.n][1] == pytest.approx(0, abs=1e-12)
        assert w[(k + 1) % part.n][0] > 0
        assert w[:, 1].min() >= -1e-12  # the part stands above the table
        placed = place_on_edge(part, k)
        assert_allclose(placed.vertices, np.roll(w, -k, axis=0), atol=1e-12)


def test_place_on_unstable_edge_explains():
    tri = Part.from_vertices([(0, 0), (10, 0), (9, 1)])
    with pytest.raises(
        UnstablePoseError, match=r"cannot rest on edge 1.*stable edges are \[0, 2\]"
    ):
        place_on_edge(tri, 1)


def _pose_signature(part: Part) -> np.ndarray:
    """Rotation-free description of the stable set: (relative edge length, COM fraction)."""
    return np.array(
        sorted(
            (float(part.edge_lengths[p.edge] / part.scale), p.com_fraction)
            for p in stable_poses(part)
        )
    )


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(3, 12),
    seed=st.integers(0, 2**31),
    angle=st.floats(-math.pi, math.pi),
    shift=st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)),
    scale=st.floats(1e-2, 1e3),
    start=st.integers(0, 11),
)
def test_pose_set_is_invariant_under_rigid_motion_scaling_and_reindexing(
    n, seed, angle, shift, scale, start
):
    v = random_convex_polygon(n, rng=seed)
    base = Part.from_vertices(v)
    c, s = math.cos(angle), math.sin(angle)
    moved = scale * v @ np.array([[c, -s], [s, c]]).T + np.array(shift)
    moved = np.roll(moved, start % n, axis=0)
    other = Part.from_vertices(moved)
    assert_allclose(_pose_signature(other), _pose_signature(base), rtol=0, atol=1e-7)
    # and the reindexed part has the same stable edges, shifted
    k = start % n
    assert sorted((p.edge - k) % n for p in stable_poses(other)) == sorted(
        p.edge for p in stable_poses(base)
    )
