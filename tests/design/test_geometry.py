"""Design groundwork: part slices, jaw motion, usable heights (checked with shapely)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt import Part, place_on_edge, stable_poses
from jawopt.design.motion import jaw_motion
from jawopt.design.segments import facing_edges, usable_heights
from jawopt.design.slices import part_slices, rotated_vertices
from jawopt.generate import random_convex_polygon
from jawopt.mechanics.contacts import edge_at
from jawopt.mechanics.intervals import Intervals

SQUARE = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])


@settings(max_examples=60, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**32 - 1), theta=st.floats(0, 1.2), frac=st.floats(0.01, 0.99))
def test_slices_match_shapely(seed, theta, frac):
    part = Part.from_vertices(random_convex_polygon(7, rng=seed))
    placed = place_on_edge(part, max(stable_poses(part), key=lambda p: p.margin).edge)
    poly = shapely.Polygon(rotated_vertices(placed, [theta])[0])
    z_lo, z_hi = poly.bounds[1], poly.bounds[3]
    z = z_lo + frac * (z_hi - z_lo)
    x_min, x_max = part_slices(placed, [theta], [z])
    line = shapely.LineString([(-10, z), (10, z)])
    cut = poly.intersection(line)
    assert x_min[0, 0] == pytest.approx(cut.bounds[0], abs=1e-9)
    assert x_max[0, 0] == pytest.approx(cut.bounds[2], abs=1e-9)
    above = part_slices(placed, [theta], [z_hi + 1.0])
    assert np.isinf(above[0][0, 0]) and np.isinf(above[1][0, 0])


def test_left_jaw_is_world_fixed_during_the_fall():
    """During the fall both jaws dwell: L stays on A′ while P slides by ∫ k_A′ dθ, so the
    left jaw's world position x_left + Δx_P is constant (a check of K2 with the jaws at
    rest and of the integration)."""
    m = jaw_motion(SQUARE, 3, 1, 0.05, 0.9, math.radians(46.46), math.radians(60))
    k = int(np.searchsorted(m.thetas, m.theta_stop))  # the drive goes on to θ_stop > θ_f
    assert m.theta_stop > m.theta_end
    world = (m.x_left + m.slide)[k:]
    assert np.ptp(world) < 1e-5
    assert np.all(np.diff(m.slide[k:]) >= 0)  # P slides right
    # while driving, each tip sits on its edge
    for t, xl, xr in zip(m.thetas[:k], m.x_left[:k], m.x_right[:k], strict=True):
        assert xl == pytest.approx(edge_at(SQUARE, 3, float(t)).point_at_height(0.05)[0])
        assert xr == pytest.approx(edge_at(SQUARE, 1, float(t)).point_at_height(0.9)[0])


def _module(part, edge, theta_d, z_lo, z_hi, x_final, plate_x):
    """The left-jaw trapezoid (plate to the flush face) in the jaw frame."""
    e = edge_at(part, edge, theta_d)
    f_lo = e.point_at_height(z_lo)[0] - x_final
    f_hi = e.point_at_height(z_hi)[0] - x_final
    return shapely.Polygon([(plate_x, z_lo), (f_lo, z_lo), (f_hi, z_hi), (plate_x, z_hi)])


def test_usable_heights_never_penetrate_on_a_finer_grid():
    theta_d, theta_end = math.radians(60), math.radians(46.46)
    motion = jaw_motion(SQUARE, 3, 1, 0.05, 0.9, theta_end, theta_d)  # the default 0.1° step
    fine = jaw_motion(SQUARE, 3, 1, 0.05, 0.9, theta_end, theta_d, step=math.radians(0.025))
    x_final = motion.x_left[-1]
    for k in facing_edges(SQUARE, theta_d, -1):
        usable = usable_heights(SQUARE, k, -1, motion, x_final, theta_d, 0.0)
        for a, b in usable:
            mod = _module(SQUARE, k, theta_d, a, b, x_final, -5.0)
            for t, xl in zip(fine.thetas, fine.x_left, strict=True):
                part = shapely.Polygon(rotated_vertices(SQUARE, [t])[0])
                moved = shapely.affinity.translate(mod, xoff=xl)
                # penetration between the search's samples is second order in the step:
                # below 1e-8 of the part's area at 0.1° (it was 1e-6 at 1°)
                assert moved.intersection(part).area < 1e-8
        # and the rest of the edge does penetrate somewhere
        lo, hi = edge_at(SQUARE, k, theta_d).heights(0.0)
        for a, b in Intervals_complement(usable, max(lo, 0.0), hi):
            if b - a < 1e-3:
                continue
            mod = _module(SQUARE, k, theta_d, a, b, x_final, -5.0)
            hits = [
                shapely.affinity.translate(mod, xoff=xl)
                .intersection(shapely.Polygon(rotated_vertices(SQUARE, [t])[0]))
                .area
                for t, xl in zip(fine.thetas, fine.x_left, strict=True)
            ]
            assert max(hits) > 1e-9


def Intervals_complement(s, lo, hi):
    from jawopt.mechanics.intervals import Intervals

    return Intervals.of((lo, hi)).subtract(s)


def test_the_pushing_module_hinges_onto_its_edge():
    """A′'s module face lies on e_i at θ_d and, by convexity, outside the part before: the
    heights from z_A′ up are usable on e_i."""
    theta_d, theta_end = math.radians(60), math.radians(46.46)
    motion = jaw_motion(SQUARE, 3, 1, 0.05, 0.9, theta_end, theta_d)
    usable = usable_heights(SQUARE, 3, -1, motion, motion.x_left[-1], theta_d, 0.0)
    assert usable.contains(0.05) and usable.contains(0.3)


def _refined_everywhere(part, edge, side, motion, x_final, theta_d, refine=16):
    """usable_heights by brute force, one face at a time: at every refined angle, every
    part edge that crosses the face removes the heights where it lies beyond it."""
    from jawopt.design.segments import _FACE_TOL, vertex_tracks

    e = edge_at(part, edge, theta_d)
    lo, hi = e.heights(0.0)
    lo = max(lo, 0.0)
    _, jaw, verts = vertex_tracks(part, motion, side, refine)
    d = e.direction
    c1 = d[0] / d[1]
    c0 = e.a[0] - e.a[1] * c1 - x_final
    tol = _FACE_TOL * part.scale
    a, b = verts, np.roll(verts, -1, axis=1)  # every part edge at every refined angle
    g0 = (side * (c0 + c1 * a[..., 1] + jaw[:, None] - a[..., 0]) + tol).ravel()
    g1 = (side * (c0 + c1 * b[..., 1] + jaw[:, None] - b[..., 0]) + tol).ravel()
    za, zb = a[..., 1].ravel(), b[..., 1].ravel()
    spans = []
    for m in np.flatnonzero((g0 < 0) | (g1 < 0)):
        t = min(max(g0[m] / (g0[m] - g1[m]), 0.0), 1.0) if g0[m] != g1[m] else 0.0
        t_lo, t_hi = (0.0 if g0[m] < 0 else t), (1.0 if g1[m] < 0 else t)
        z1, z2 = za[m] + t_lo * (zb[m] - za[m]), za[m] + t_hi * (zb[m] - za[m])
        if max(z1, z2) > lo and min(z1, z2) < hi:
            spans.append((min(z1, z2), max(z1, z2)))
    return Intervals.of((lo, hi)).subtract(Intervals.from_spans(spans))


def _random_motion(n: int, seed: int):
    """A generated n-gon (placed), its θ_d, and the jaw motion for tips on its first left
    and last right edge (pushing tip mid-edge, toppling tip at 0.3 of the part's size)."""
    from jawopt.generate import random_instance
    from jawopt.mechanics import left_chain, right_chain

    inst = random_instance(n, seed=seed)
    part, theta_d = inst.canonical, inst.theta_d
    i, j = left_chain(part, 0.0)[0], right_chain(part, 0.0)[-1]
    lo, hi = edge_at(part, i, 0.0).heights(0.0)
    motion = jaw_motion(part, i, j, 0.5 * (lo + hi), 0.3 * part.scale, theta_d, theta_d)
    return part, theta_d, motion


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6))
def test_pruned_refinement_equals_refining_everywhere(seed):
    """The bounds that skip refined angles and edges are sound, and all faces of a jaw at
    once answer what each face alone does: the usable heights equal a brute force over
    every part edge at every refined angle, one face at a time, on random parts, both jaws."""
    from jawopt.design.segments import usable_heights_many

    part, theta_d, motion = _random_motion(7 + seed, 100 + seed)
    for side, x_final in ((-1, motion.x_left[-1]), (1, motion.x_right[-1])):
        edges = facing_edges(part, theta_d, side)
        got = usable_heights_many(part, edges, side, motion, x_final, theta_d, 0.0)
        for k, heights in zip(edges, got, strict=True):
            assert heights == _refined_everywhere(part, k, side, motion, x_final, theta_d)


def test_heights_clear_at_the_samples_contain_the_usable_ones():
    """The design search bounds profiles by the heights clear at the motion's samples:
    every usable interval lies inside one of them (to the bit), on random parts, both
    jaws — and so does every candidate segment inside one clear at the samples."""
    from jawopt.design.segments import JawCandidates, UsableHeights

    checked = 0
    for seed in range(10):
        part, theta_d, motion = _random_motion(5 + seed, 200 + seed)
        for side, x_final in ((-1, motion.x_left[-1]), (1, motion.x_right[-1])):
            edges = facing_edges(part, theta_d, side)
            heights = UsableHeights(part, edges, side, motion, x_final, theta_d, 0.0)
            for clear, usable in zip(heights.at_samples(), heights.refined(), strict=True):
                for a, b in usable:
                    assert any(c <= a and b <= d for c, d in clear)
                    checked += 1
            jaw = JawCandidates(part, motion, theta_d, 0.0, side, x_final, 0.01 * part.scale)
            for s in jaw.refined():
                assert any(
                    t.edge == s.edge
                    and t.z_lo <= s.z_lo
                    and s.z_hi <= t.z_hi
                    and t.length >= s.length
                    for t in jaw.at_samples()
                )
    assert checked >= 10


@pytest.mark.parametrize("seed", range(4))
def test_the_right_extent_alone_is_the_slices_x_max(seed):
    from jawopt.design.slices import part_right_extent
    from jawopt.generate import random_instance

    part = random_instance(5 + seed, seed=seed).canonical
    thetas = np.linspace(0.0, 1.2, 37)
    heights = np.concatenate([np.linspace(-0.1, 1.1, 50) * part.scale, part.vertices[:, 1]])
    x_min, x_max = part_slices(part, thetas, heights)
    assert np.array_equal(part_right_extent(part, thetas, heights), x_max)
    assert np.all(x_min[np.isfinite(x_min)] <= x_max[np.isfinite(x_min)])
    # thin bands (a tip module's), where only the edges reaching the band are evaluated;
    # the square's horizontal edges at θ = 0 and at its vertices' heights included
    for p in (part, SQUARE):
        for z0 in np.concatenate([np.linspace(-0.1, 1.0, 12) * p.scale, p.vertices[:, 1]]):
            band = np.linspace(z0, z0 + 0.05 * p.scale, 41)[:-1]
            angles = np.concatenate([[0.0], thetas])
            assert np.array_equal(
                part_right_extent(p, angles, band), part_slices(p, angles, band)[1]
            )
