"""The landing on the next face, θ_d = θ_max (docs/model.md §3.5).

Hand checks: where the pushing tip leaves the landing edge (closed form against the
geometry), the final push of a box resting on its face (the classic tipping limit), why a
triangle on its face is never in form closure by the jaws alone and a box never even with
the table; then the bundled isosceles triangle onto its next face, with the table as a
fixture, through the engine and the simulation.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from jawopt.design import DesignOptions, design_jaws
from jawopt.design.export import result_to_dict
from jawopt.design.motion import left_track
from jawopt.design.scene import design_scene
from jawopt.io.instances import load_instance
from jawopt.mechanics.analysis import analyse_toppling
from jawopt.mechanics.contacts import edges_at
from jawopt.mechanics.heights import FeasibilityOptions
from jawopt.mechanics.landing import (
    is_landing,
    landing_edge,
    landing_supports,
    slide_off_angles,
)
from jawopt.mechanics.phases import final_push
from jawopt.part import Part

INSTANCES = "instances"
LANDING = FeasibilityOptions(landing=True)  # the experimental mode is off by default


def _onto_next_face(name: str):
    inst = load_instance(f"{INSTANCES}/{name}.json")
    n = inst.part.n
    return inst.replace(rotation_deg=None, target_edge=(inst.initial_edge - 1) % n)


def test_the_tip_leaves_the_landing_edge_where_its_far_vertex_sinks_to_the_tip():
    # unit square: v_{n-1} = (0, 1) at β = 90°, |P v| = 1, so θ_off = 90° − asin(z)
    sq = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    for z in (0.05, 0.3, 0.7):
        on, off = slide_off_angles(sq, z)
        assert on == pytest.approx(off)
        assert off == pytest.approx(math.pi / 2 - math.asin(z), abs=1e-12)
        c, s = math.cos(off), math.sin(off)
        assert s * 0.0 + c * 1.0 == pytest.approx(z, abs=1e-12)  # v_3's height there
    # with ε the edge contact ends where the contact point is ε from the vertex
    on, off = slide_off_angles(sq, 0.3, 0.1)
    assert on == pytest.approx(math.pi / 2 - math.asin(0.3 / 0.9), abs=1e-12) and on < off
    assert slide_off_angles(sq, 1.2)[1] == -math.inf  # never on the edge on the way down


def test_a_landed_part_stands_on_both_ends_of_its_face():
    tri = _onto_next_face("triangle-isosceles").canonical
    theta_max = tri.exterior_angle(0)
    assert is_landing(tri, theta_max) and not is_landing(tri, theta_max - 1e-6)
    sup = landing_supports(tri, theta_max)
    far = edges_at(tri, theta_max)[landing_edge(tri)].a
    assert sup.shape == (2, 2) and sup[0] == pytest.approx([0, 0])
    assert sup[1] == pytest.approx([far[0], 0.0], abs=1e-9) and abs(far[1]) < 1e-9
    assert landing_supports(tri, 0.5 * theta_max).shape == (1, 2)


def test_a_box_on_its_face_pushed_at_height_h_slides_below_w_over_2_mu():
    # a w × H box resting on its face, pushed from the left by a frictionless vertical face
    # at height h: sliding needs F = μ W, which tips it about its front corner when
    # F h > W w / 2, i.e. h > w / (2 μ) (moments about the front corner)
    w, big_h, mu = 2.0, 3.0, 0.4
    box = Part.from_vertices([(0, 0), (big_h, 0), (big_h, w), (0, w)])
    theta = math.pi / 2  # landed on its edge [v_3, P]: now w wide, P its right end
    supports = landing_supports(box, theta)
    assert supports[1] == pytest.approx([-w, 0.0])
    limit = w / (2 * mu)
    for h, slides in ((0.98 * limit, True), (1.02 * limit, False)):
        points = np.array([[-w, h], [-w, h]])
        normals = np.array([[1.0, 0.0], [1.0, 0.0]])
        why = final_push(
            box,
            theta,
            points,
            normals,
            mu_s_max=mu,
            mu_t_min=0.0,
            mu_t_max=0.0,
            supports=supports,
        )
        assert (why is None) is slides, (h, why)
    # P alone (the old model, a part standing on its pivot) cannot be slid by that push
    why = final_push(
        box,
        theta,
        np.array([[-w, 0.5]]),
        np.array([[1.0, 0.0]]),
        mu_s_max=mu,
        mu_t_min=0.0,
        mu_t_max=0.0,
    )
    assert why is not None


def _free_translation(normals: np.ndarray) -> np.ndarray | None:
    """A unit translation v with v · n >= 0 for every inward contact normal n (the part moves
    away from every contact), or None: the first-order test that form closure fails."""
    for a in np.linspace(0.0, 2 * math.pi, 3600, endpoint=False):
        v = np.array([math.cos(a), math.sin(a)])
        if np.all(normals @ v >= -1e-12):
            return v
    return None


@pytest.mark.parametrize("seed", range(40))
def test_a_triangle_on_its_face_is_never_in_form_closure_by_the_jaws_alone(seed):
    # at θ_max two edges face the jaws (the third lies on the table): all the jaws'
    # contacts have one of two inward normals, and two half-planes v · n >= 0 always share
    # a direction — a translation that leaves every contact, so no closure
    rng = np.random.default_rng(seed)
    apex = (rng.uniform(-0.5, 1.5), rng.uniform(0.3, 2.0))
    tri = Part.from_vertices([(0.0, 0.0), (1.0, 0.0), apex])
    theta_max = tri.exterior_angle(0)
    edges = edges_at(tri, theta_max)
    facing = [e.normal for k, e in enumerate(edges) if abs(e.normal[0]) > 1e-9]
    assert len(facing) == 2
    assert _free_translation(np.array(facing)) is not None


@pytest.mark.parametrize("name", ["square", "rectangle-1x2", "rectangle-2x1", "rectangle-3x2"])
def test_a_box_on_its_face_is_not_in_form_closure_even_with_the_table(name):
    # the jaws touch the two vertical sides (normals ±x), the table the bottom (+z): the
    # box can be lifted straight up, so no design exists onto the next face
    part = load_instance(f"{INSTANCES}/{name}.json").canonical
    theta_max = part.exterior_angle(0)
    normals = [e.normal for e in edges_at(part, theta_max) if abs(e.normal[0]) > 1e-9]
    normals.append(np.array([0.0, 1.0]))
    v = _free_translation(np.array(normals))
    assert v is not None and v[1] > 0.99
    result = design_jaws(
        _onto_next_face(name), options=DesignOptions(table_fixture=True, feasibility=LANDING)
    )
    assert not result.designs


def test_the_pushing_tip_on_the_landing_edge_is_allowed_and_lowered_not_refused():
    inst = _onto_next_face("square")
    off = analyse_toppling(inst).pairs[0]
    assert off.reason is not None and "--landing" in off.reason.text()  # off by default
    report = analyse_toppling(inst, LANDING)
    (pair,) = report.pairs
    assert pair.reason is None or pair.reason.what != "stops-facing"
    passed = [s for s in pair.samples if s.reason is None or s.reason.phase.value != "fall"]
    assert passed  # the fall no longer refuses the low tips (the jaws lower the part)
    part = inst.canonical
    for s in pair.samples:
        if not s.z_a.empty:
            off = slide_off_angles(part, s.z_ap)[0]
            assert s.theta_end <= off + 1e-12
            assert s.push_friction == pytest.approx(inst.friction.mu_s_max)


@pytest.fixture(scope="module")
def isosceles():
    inst = _onto_next_face("triangle-isosceles")
    return inst, design_jaws(inst, options=DesignOptions(table_fixture=True, feasibility=LANDING))


def test_an_acute_triangle_without_the_table_has_no_design_and_says_why():
    result = design_jaws(
        _onto_next_face("triangle-isosceles"), options=DesignOptions(feasibility=LANDING)
    )
    assert not result.designs
    assert "form closure" in result.diagnosis()


def test_the_isosceles_triangle_lands_on_its_next_face_held_with_the_table(isosceles):
    _, result = isosceles
    assert result.designs
    d = result.designs[0]
    part, theta_d = result.report.part, result.report.theta_d
    assert d.lands and d.table_fixture and d.certified
    assert any(m.is_tip and m.jaw == "L" for m in d.left)  # a dedicated pushing-tip module
    assert d.left_tip_setback > 0
    assert any("landing on the next face" in n for n in d.notes)
    assert any("fixture" in n for n in d.notes)
    # the table's two contacts are in the grasp
    points, normals = d.contacts
    up = np.all(np.isclose(normals, [0.0, 1.0]), axis=1)
    assert up.sum() == 2 and np.allclose(points[up][:, 1], 0.0, atol=1e-9)
    # the left jaw holds A′ on the landing edge up to θ_off and rests after
    m = d.motion
    assert m.slide_off is not None and m.theta_stop < m.slide_off < theta_d
    past = m.thetas > m.slide_off
    assert past.any() and np.ptp(m.x_left[past]) == 0.0
    fine = np.linspace(0.0, theta_d, 997)
    exact = left_track(part, m, m.thetas)
    assert np.allclose(exact, m.x_left, atol=1e-9 * part.scale)
    assert np.all(np.isfinite(left_track(part, m, fine)))
    # the final grasp: the left jaw closes onto the landed part, no closer than where it was
    assert d.x_final[0] >= m.x_left[-1] - 1e-12
    scene = design_scene(result, 0)
    assert [s.kind for s in scene.left.modules].count("tip") == 1
    doc = result_to_dict(result, instance_name="iso")["designs"][0]
    assert doc["left_jaw"][-1]["kind"] == "tip"
    assert doc["landing"]["table_fixture"] is True
    assert doc["landing"]["slide_off_deg"] == pytest.approx(math.degrees(m.slide_off))


@pytest.mark.slow
def test_the_isosceles_landing_passes_the_simulation_at_every_corner(isosceles):
    pytest.importorskip("pymunk")
    from jawopt.simulate import simulate_corners

    inst, result = isosceles
    runs = simulate_corners(result, inst, 0)
    assert len(runs) == 4
    for r in runs:
        assert r.passed, r.reason
        assert r.final_angle_deg == pytest.approx(math.degrees(result.report.theta_d), abs=0.5)
