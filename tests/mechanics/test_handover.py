"""The toppling tip's hand-over along the right chain (docs/model.md §3.2, "Hand-over").

A tip at a fixed height on the right jaw touches the part at its rightmost point at that
height; when no height stays feasible on e_j alone, the analysis lets the contact move on
across a vertex to the next edge.  Checked here: the hand-over only adds heights (at every
angle its set holds the single edge's), the closed forms and the contact-mode LPs agree on
it, a generated part that has no design on single edges gets one that names its contact
sequence and whose right jaw follows the part, and it survives the simulation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt.design import design_jaws
from jawopt.design.motion import chain_edges, chain_track
from jawopt.design.options import DesignOptions
from jawopt.generate import random_instance
from jawopt.geometry.transforms import rotate_many
from jawopt.mechanics.contacts import left_chain, right_chain, theta_t
from jawopt.mechanics.heights import FeasibilityOptions
from jawopt.mechanics.memo import AnalysisMemo
from jawopt.mechanics.sequence import AnalysisProblem

SINGLE = DesignOptions(feasibility=FeasibilityOptions(handover=False))


def _problem(inst, backend="closed-form"):
    part = inst.canonical
    f = inst.friction
    tips = tuple((i, j) for i in left_chain(part, 0.0) for j in right_chain(part, 0.0))
    return AnalysisProblem(
        part,
        tips,
        inst.theta_d,
        0.01 * part.scale,
        f.mu_s_max,
        (f.mu_t_min, f.mu_t_max) if f.mu_t_min < f.mu_t_max else (f.mu_t_max,),
        theta_t(part),
        FeasibilityOptions(backend=backend),
        AnalysisMemo(),
        f.mu_s_min,
    )


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    n=st.integers(3, 10),
    seed=st.integers(0, 10_000),
    fraction=st.sampled_from([0.25, 0.5, 0.75]),
    at=st.floats(0.05, 0.95),
)
def test_the_hand_over_only_adds_heights(n, seed, fraction, at):
    """At every angle past 0 the hand-over's set holds the single edge's set within the
    heights that start on e_j (the hand-over's sets are kept to them), and at θ = 0 it is
    the single edge's (a height on another edge there is that edge's own pair)."""
    inst = random_instance(n, seed=seed, rotation_fraction=fraction)
    pb = _problem(inst)
    if not pb.tips:
        return
    theta = at * pb.theta_d
    z_ap = 0.02 * pb.part.scale
    for q in range(len(pb.tips)):
        for th in (0.0, theta):
            args = (np.array([th]), np.array([z_ap]), np.array([q]))
            single, _ = pb.feasible_many(*args)[0]
            single = single.intersect(pb.handover_many.start_range(q))
            chain, _ = pb.handover_many(*args)[0]
            assert chain.intersect(single).length == pytest.approx(single.length, abs=1e-9)
            if th == 0.0:
                assert chain.length == pytest.approx(single.length, abs=1e-12)


def test_the_hand_over_sets_agree_between_the_closed_forms_and_the_lps():
    """The hand-over is a union of tip-on-edge sets, so the reference LPs give it too: on
    the generated heptagon below, at angles where the tip has moved on to e_4, both
    backends give the same set (its best design's tips: canonical e_6/e_4, the user's
    e_0/e_5, A′ at 0.485; the tip leaves e_4 for e_3 at 8.4°)."""
    inst = random_instance(7, seed=1028, rotation_fraction=0.25)
    fast, slow = _problem(inst), _problem(inst, backend="lp")
    q = fast.tips.index((6, 4))
    z_ap = 0.4853104323273199
    thetas = np.radians([4.0, 12.0, 20.0])
    zs, which = np.full(3, z_ap), np.full(3, q)
    for (a, _), (b, _) in zip(
        fast.handover_many(thetas, zs, which), slow.handover_many(thetas, zs, which), strict=True
    ):
        assert len(a) == len(b)
        for (lo_a, hi_a), (lo_b, hi_b) in zip(a, b, strict=True):
            assert lo_a == pytest.approx(lo_b, abs=1e-6 * fast.part.scale)
            assert hi_a == pytest.approx(hi_b, abs=1e-6 * fast.part.scale)


@pytest.fixture(scope="module")
def heptagon():
    """A generated heptagon at a quarter of its rotation range: on single edges every tip
    pair fails in the toppling ("no height of e_j works at all angles"); with the
    hand-over its best design's toppling tip starts on e_5 and moves on to e_4."""
    inst = random_instance(7, seed=1028, rotation_fraction=0.25)
    return inst, design_jaws(inst, top=1, options=SINGLE), design_jaws(inst, top=1)


def test_a_part_without_a_design_on_single_edges_gets_one_with_the_hand_over(heptagon):
    _, single, handed = heptagon
    assert not single.found
    assert any(r.what == "no-common-height" for r in single.reasons.values())
    assert handed.found
    d = handed.designs[0]
    words = [n for n in d.notes if "hands over" in n]
    assert len(words) == 1 and "A on e_5 to " in words[0] and ", then on e_4 to θ_end" in words[0]
    assert d.table_range is not None  # certified for part of the table range


def test_the_right_jaw_follows_the_part_across_the_vertex(heptagon):
    """Over the driven phase the right tip (X_R(θ), z_A) lies on the part's boundary —
    first on e_5, then on e_4 — and never inside it."""
    _, _, handed = heptagon
    d = handed.designs[0]
    part = handed.report.part
    canon = {handed.report.label(k): k for k in range(part.n)}
    j = canon[d.pair[1]]
    m = d.motion
    drive = m.thetas <= m.theta_end
    thetas = m.thetas[drive]
    x, _ = chain_track(part, j, thetas, d.z_a)
    assert np.allclose(x, m.x_right[drive], atol=1e-9 * part.scale)
    edges = chain_edges(part, j, thetas, d.z_a)
    assert edges[0] == j and edges[-1] == canon[4] and sorted(set(edges)) == sorted({j, canon[4]})
    verts = rotate_many(part.vertices, thetas)
    for th, xv, poly in zip(thetas, x, verts, strict=True):
        shape = shapely.Polygon(poly)
        tip = shapely.Point(xv, d.z_a)
        assert shape.exterior.distance(tip) < 1e-7 * part.scale, math.degrees(th)


@pytest.mark.slow
def test_the_hand_over_design_passes_the_simulation(heptagon):
    from jawopt.simulate import simulate_corners, simulate_perturbed

    inst, _, handed = heptagon
    runs = simulate_corners(handed, inst, 0)
    assert runs and all(r.passed for r in runs), [r.reason for r in runs if not r.passed]
    for err, rs in simulate_perturbed(handed, inst, 0):
        assert all(r.passed for r in rs), (err.label, [r.reason for r in rs if not r.passed])


def test_the_hand_over_takes_no_design_away():
    """The hand-over only adds tip heights, so it must not cost a part its designs: on the
    bundled 32-gon many pairs gain hand-over heights that find no design, and they once
    took the full tip grid's budget (``grid_pairs``) from the pair whose designs show only
    there. Pairs that work on one edge now come first among those without a first-pass
    design."""
    from jawopt import load_instance

    from ..conftest import ROOT

    inst = load_instance(ROOT / "instances" / "random-32-gon-seed32.json")
    single = design_jaws(inst, options=SINGLE)
    handed = design_jaws(inst)
    assert single.found
    assert [round(d.objective, 9) for d in handed.designs] == [
        round(d.objective, 9) for d in single.designs
    ]


def test_the_flat_box_cannot_hand_its_tip_over_the_lower_right_corner():
    """The 2 × 1 box (w = 2 wide, h = 1 tall, A′ on the left face e_3, A on the right face
    e_1, canonical edges), hand-checked.  Below θ_t the rolling set on e_1 starts at the
    rectangle's closed form H(θ) = z_A′ + w sin θ + μ_t w cos θ (docs/model.md §4.2), and
    the lower right corner v_1 stands at w sin θ.  A tip at a fixed height z on e_1 rolls
    the part only while z ≥ H(θ), and it reaches the corner only when w sin θ = z — where
    z − H = −(z_A′ + μ_t w cos θ) < 0: it stops rolling *before* the corner comes up to it,
    for any jaw friction and any z_A′ ≥ ε > 0, so the transit band of the hand-over is never
    admitted and the tip cannot go on under the rising bottom face e_0 (whose own sets do
    reach the corner).  With z ≤ h − ε on e_1 at θ = 0 the tip rolls the box at most to
    the θ* where w sin θ* + μ_t w cos θ* = h − ε − z_A′.  (A part vertex on a jaw face does
    better: v_1 riding a face whose inward normal is 20° above the horizontal rolls the box
    from 5° to past θ_t in the rolling-mode LP, but it then rises past the toppling tip's
    height, into the tip's module on a two-dimensional jaw — jawopt does not build such
    faces; docs/model.md §3.2.)"""
    from jawopt.mechanics.functions import TipPair, rolling_height
    from jawopt.part import Part

    w, h, mu = 2.0, 1.0, math.tan(math.radians(15))
    box = Part.from_vertices([(0, 0), (w, 0), (w, h), (0, h)])
    pair = TipPair(box, 3, 1, math.tan(math.radians(10)), mu)
    eps, z_ap = 0.01 * box.scale, 0.01 * box.scale
    for deg in (2.0, 6.0, 10.0, 14.0):
        th = math.radians(deg)
        closed = z_ap + w * math.sin(th) + mu * w * math.cos(th)
        assert rolling_height(pair, th, z_ap) == pytest.approx(closed, abs=1e-9)
        corner = w * math.sin(th)  # a tip at this height meets the corner now
        assert closed - corner == pytest.approx(z_ap + mu * w * math.cos(th), abs=1e-12)
        assert closed > corner + eps  # not even the transit band's upper end rolls
    # the most the box turns on e_1, and the engine's diagnosis stops there
    top = h - eps - z_ap
    star = math.asin(top / math.hypot(w, mu * w)) - math.atan2(mu * w, w)
    assert w * math.sin(star) + mu * w * math.cos(star) == pytest.approx(top, abs=1e-12)
    from jawopt.instance import Friction, Instance

    inst = Instance(  # the box at 20 × its size, the rotation of rectangle-2x1.json
        vertices=np.asarray(box.vertices) * 20.0,
        initial_edge=0,
        rotation_deg=77.0,
        epsilon=0.0,
        friction=Friction.from_degrees(10.0, 15.0, 15.0),
    )
    result = design_jaws(inst, top=1)
    assert not result.found
    why = result.reasons[(3, 1)]
    assert why.what == "no-common-height"
    assert star - 1e-9 <= why.theta <= star + math.radians(2.5)
