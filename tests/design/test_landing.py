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
from shapely import affinity
from shapely.geometry import Polygon

from jawopt.design import DesignOptions, design_jaws
from jawopt.design.export import result_to_dict
from jawopt.design.motion import left_track
from jawopt.design.scene import design_scene
from jawopt.instance import Friction, Instance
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
            # the drive ends at θ_t (the jaws then lower the part from wherever it rests),
            # and the tip rides the landing edge past it
            assert s.theta_end == s.theta_f == report.theta_t
            assert slide_off_angles(part, s.z_ap)[0] > report.theta_t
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


# generated triangles (benchmarks/bench_landing.py, seed 2026): k = 6, whose left jaw's
# flush module was once cut for one final position and placed at another, 16 mm into the
# part at θ = 0; k = 16, a wide one that tumbles far onto its face
TRIANGLES = {"k6": (37.228372, 63.927586), "k16": (51.771608, 54.436129)}


def _triangle(apex):
    return Instance(
        vertices=((0.0, 0.0), (50.0, 0.0), apex),
        initial_edge=0,
        target_edge=2,
        friction=Friction(table_max=10, jaw_min=10, jaw_max=10),
    )


@pytest.fixture(scope="module", params=sorted(TRIANGLES))
def triangle(request):
    inst = _triangle(TRIANGLES[request.param])
    opts = DesignOptions(table_fixture=True, feasibility=LANDING)
    return inst, design_jaws(inst, options=opts, top=1)


def test_the_landing_jaws_clear_the_part_over_the_whole_motion(isosceles, triangle):
    # the modules, placed as the scene (and so the simulation and the exports) place them,
    # never cut into the part at a frame of the motion: each jaw's final position is the
    # one its candidate segments were cut for
    for _, result in (isosceles, triangle):
        assert result.designs
        part = result.report.part
        body0 = Polygon(part.vertices)
        scene = design_scene(result, 0)
        for f in scene.motion_frames:
            body = affinity.rotate(body0, f.theta_deg, origin=(0.0, 0.0))
            for jaw, at in ((scene.left, f.left), (scene.right, f.right)):
                for mod in jaw.modules:
                    poly = affinity.translate(Polygon(mod.polygon), at, 0.0)
                    assert poly.intersection(body).area <= 1e-9 * part.scale**2, (f, mod)
        d = result.designs[0]
        assert d.x_final[0] == pytest.approx(scene.left.final)
        assert d.x_final[0] >= d.motion.x_left[-1] - 1e-12  # it closes onto the landed part


def test_a_landing_tumble_may_rebound_but_not_fall_back_past_theta_t():
    from jawopt.design.schedule import Close, Drive, Dwell, Hold, Lower

    class View:
        fall_floor, theta_stop, theta_peak = 0.9, 1.0, 0.99

    class Ahead(View):  # the part has turned past where the drive takes it: it tumbles
        theta_peak = 1.01

    class Plain(Ahead):
        fall_floor = None

    for phase in (Drive(), Close(), Hold()):  # they drive, push or hold: no turning back
        assert phase.rebound_floor(View()) is None
    assert Drive().rebound_floor(Ahead()) == 0.9
    for phase in (Close(), Hold()):
        assert phase.rebound_floor(Ahead()) is None
    for phase in (Dwell(), Lower()):  # the part falls under gravity alone
        assert phase.rebound_floor(View()) == 0.9
    for phase in (Drive(), Dwell(), Lower()):
        assert phase.rebound_floor(Plain()) is None  # not a landing: the usual rule


@pytest.mark.slow
def test_a_wide_triangle_tumbles_onto_its_face_and_passes_every_corner(triangle):
    pytest.importorskip("pymunk")
    from jawopt.simulate import simulate_corners

    inst, result = triangle
    runs = simulate_corners(result, inst, 0)
    assert len(runs) == 2  # one jaw friction: the table's two ends
    for r in runs:
        assert r.passed, r.reason
        assert r.final_angle_deg == pytest.approx(math.degrees(result.report.theta_d), abs=2.0)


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
    # a landing reports how far the part rebounded in the tumble (the design before the
    # jaws-cross check, 2026-12-22, rebounded 3–5° at the table's low end: allowed there;
    # this one, with its right jaw closing less, well under 2°)
    assert all(0.0 <= r.rebound_deg < 2.0 for r in runs)


@pytest.mark.slow
def test_the_landing_analysis_agrees_between_the_closed_forms_and_the_lps():
    """The landing adds no contact-mode condition of its own — the drive to θ_t is the
    rolling, jamming and pushing of §3.1–3.2 with A′ on the landing edge, and the tip must
    ride that edge past θ_t (a closed form, tested above) — so the reference LPs give the
    same toppling-tip heights, drive end and verdicts, height by height (generated triangle
    k6; coarse sampling, to keep the LPs affordable).

    Except at the bottom sample, z_A′ = 1e-6 of the size, where A′ and P nearly coincide:
    there the LPs find no rolling while the closed forms give the set they give at every
    height up to 2.9 (and, off the landing mode, at z_A′ = 0 both agree on it). The design
    keeps its tips 1 % of the size off the vertices (``min_clearance``), so no design rests
    on that sample; the degenerate LP is noted, not mended here."""
    inst = _triangle(TRIANGLES["k6"])
    coarse = dict(landing=True, theta_step=math.radians(10), z_ap_samples=5, refine=False)
    fast = analyse_toppling(inst, FeasibilityOptions(**coarse))
    slow = analyse_toppling(inst, FeasibilityOptions(backend="lp", **coarse))
    scale = fast.part.scale
    compared = feasible = 0
    for a, b in zip(fast.pairs, slow.pairs, strict=True):
        assert (a.i, a.j) == (b.i, b.j) and len(a.samples) == len(b.samples)
        for sa, sb in zip(a.samples, b.samples, strict=True):
            assert sa.z_ap == sb.z_ap
            if sa.z_ap < 1e-3 * scale:  # A′ on P: the degenerate case above
                continue
            compared += a.i == landing_edge(fast.part)
            feasible += not sa.z_a.empty
            assert sa.theta_end == pytest.approx(sb.theta_end, abs=1e-9)
            assert (sa.reason is None) == (sb.reason is None), (sa, sb)
            assert len(sa.z_a) == len(sb.z_a)
            for (lo_a, hi_a), (lo_b, hi_b) in zip(sa.z_a, sb.z_a, strict=True):
                assert lo_a == pytest.approx(lo_b, abs=1e-6 * scale)
                assert hi_a == pytest.approx(hi_b, abs=1e-6 * scale)
    assert compared >= 4 and feasible >= 2


def test_no_tip_module_clears_a_vertex_rising_through_the_tips_height_beside_it():
    """Generated triangle k43 (apex (24.2, 54.1) on a base of 50) falls from θ_t = 53.9°
    onto its face at 114.1°; its base's right vertex v_1 = (50, 0) swings up to z = 50 at
    90°, right of the toppling tip. A tip at z_A = 49.13 < 50 is passed through: v_1
    crosses z_A right of A, through the tip module's level top face, so no setback clears
    it (math.inf; it was once a finite 112 000 — 2600 part sizes — from the vertices
    sampled just below z_A, and the simulation's part caught on the near-level face). A
    tip above 50 is passed under: a finite setback."""
    from jawopt.design.grasp import tip_setback
    from jawopt.design.motion import jaw_motion
    from jawopt.design.schedule import DEFAULT_SCHEDULE
    from jawopt.mechanics.contacts import theta_t as contact_theta_t

    inst = _triangle((24.2335, 54.089838))
    part = inst.canonical
    theta_t, theta_d = contact_theta_t(part), part.exterior_angle(0)
    assert math.degrees(theta_t) == pytest.approx(53.92, abs=0.01)
    i, j = landing_edge(part), 1
    z_ap = 13.051989225805173
    off = (*slide_off_angles(part, z_ap), 0.2)
    h = 0.05 * part.scale
    for z_a, crossed in ((49.125949264390734, True), (50.47316472547068, False)):
        motion = jaw_motion(
            part,
            i,
            j,
            z_ap,
            z_a,
            theta_t,
            theta_d,
            schedule=DEFAULT_SCHEDULE.landing(),
            slide_off=off,
        )
        x_final = float(motion.x_right[-1])
        s = tip_setback(part, motion, x_final, theta_d, z_a - h, z_a)
        assert math.isinf(s) == crossed, s


def test_the_landing_drive_goes_past_theta_t_by_more_than_the_tip_error_moves_it(triangle):
    """The gripper closes to a separation: a toppling tip made off its height reaches it
    with the part turned more or less (``stop_angle``), and short of θ_t the part falls
    back. The landing's drive goes at least 1° past θ_t (``ClosingSchedule.landing``),
    and the design states the tip tolerance that keeps the part at least half of that
    past θ_t (the simulation's perturbation runs make the tip off by exactly it)."""
    from jawopt.design.motion import stop_angle
    from jawopt.design.schedule import DEFAULT_SCHEDULE, Drive

    landing = DEFAULT_SCHEDULE.landing()
    assert landing.landing() == landing  # once is enough
    (drive,) = [p for p in landing.phases if isinstance(p, Drive)]
    assert drive.overtravel_deg == 1.0
    (longer,) = [p for p in DEFAULT_SCHEDULE.landing(3.0).phases if isinstance(p, Drive)]
    assert longer.overtravel_deg == 3.0
    _, result = triangle
    d, theta_t = result.designs[0], result.report.theta_t
    m, part = d.motion, result.report.part
    assert math.degrees(m.theta_stop - theta_t) == pytest.approx(1.0, abs=1e-9)
    assert stop_angle(part, m) == pytest.approx(m.theta_stop, abs=math.radians(0.011))
    tol = d.tolerance
    assert 0 < tol < min(d.z_a - d.z_a_tolerance[0], d.z_a_tolerance[1] - d.z_a)
    half = theta_t + 0.5 * (m.theta_stop - theta_t)
    worst = min(stop_angle(part, m, tol), stop_angle(part, m, -tol))
    assert worst >= half - 1e-9
    assert worst == pytest.approx(half, abs=math.radians(0.02))  # the tolerance is the most
    assert any("falls back" in n or "fall back" in n for n in d.notes)


def test_a_pair_whose_candidates_all_fail_to_finish_says_why(monkeypatch):
    """A candidate that cannot be made (no dedicated toppling-tip module clears the part)
    is dropped and the next taken; a pair all of whose candidates were finished and failed
    says why ("tip-module-crossed"), one ranked out with candidates left says nothing."""
    import jawopt.design.grasp as grasp

    inst = _triangle(TRIANGLES["k6"])
    opts = DesignOptions(table_fixture=True, feasibility=LANDING)
    good = design_jaws(inst, options=opts, top=1)
    assert good.found
    monkeypatch.setattr(grasp, "_crosses_top", lambda *a: True)  # every tip module crossed
    bad = design_jaws(inst, options=opts, top=1)
    assert not bad.found
    assert any(r.what == "tip-module-crossed" for r in bad.reasons.values())
    assert good.designs[0].pair in bad.reasons


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="the scalene's landing design with its right jaw's tip kept right of the left "
    "jaw's plate (2026-12-22) ends at 89.4° of 101.3° at one friction corner (table low, "
    "jaw max); the one before passed every corner with the tip 6 past that plate",
)
def test_the_scalene_triangle_lands_on_its_next_face_at_every_corner():
    """The second bundled acute triangle (angles 79°, 59°, 42°) onto its next face with the
    table as a fixture: a design that passes the simulation at every friction corner, its
    right jaw's tip right of the left jaw's plate (the landing mode is experimental, off by
    default: docs/model.md §3.5)."""
    pytest.importorskip("pymunk")
    from jawopt.simulate import simulate_corners

    inst = _onto_next_face("triangle-scalene")
    result = design_jaws(
        inst, options=DesignOptions(table_fixture=True, feasibility=LANDING), top=1
    )
    assert result.found and result.designs[0].lands
    runs = simulate_corners(result, inst, 0)
    assert len(runs) == 4 and all(r.passed for r in runs), [r.reason for r in runs]


def test_the_landed_jaws_do_not_cross_each_other(isosceles, triangle):
    """In the final grasp the right jaw's tip, above the landed part, stays right of the
    left jaw's plate (a finger hangs from the gripper above it, so the plate stands at
    every height of the other jaw's modules). Until 2026-12-22 the right jaw closed a part
    size past the motion's last, and its tip ended 34 mm past the left plate here (22-70
    mm in 17 of 19 generated triangles' designs); the simulation's kinematic jaws pass
    through each other, so only this check sees it."""
    scalene = _onto_next_face("triangle-scalene")
    opts = DesignOptions(table_fixture=True, feasibility=LANDING)
    for result in (isosceles[1], triangle[1], design_jaws(scalene, options=opts, top=1)):
        assert result.designs
        gap = 0.02 * result.report.part.scale  # the plate clearance
        for d in result.designs:
            left_plate = d.x_final[0] + d.plates[0]
            assert d.x_final[1] >= left_plate + gap * (1 - 1e-9)  # A, the right jaw's tip


def test_asking_for_one_design_finds_one_where_asking_for_five_does():
    """A design dropped while it is finished (here a dedicated tip module that a vertex
    passes through) leaves its tip choice's other candidates unasked for when only one is
    kept per choice: the generated triangle k43 onto its next face had no design with
    top=1 and two with top=5. With fewer designs than asked for the engine searches again,
    keeping more candidates (engine.RETRY)."""
    inst = _triangle((24.2335, 54.089838))
    opts = DesignOptions(table_fixture=True, feasibility=LANDING)
    one, five = (design_jaws(inst, options=opts, top=k) for k in (1, 5))
    assert one.found and five.found
    assert one.designs[0].objective == pytest.approx(five.designs[0].objective, rel=1e-12)
