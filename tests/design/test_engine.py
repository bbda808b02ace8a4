"""The design engine end to end: designs are form-closed and never penetrate the part."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import shapely

from jawopt import load_instance
from jawopt.closure import form_closure
from jawopt.design import design_jaws, result_to_json
from jawopt.design.graph import best_profiles
from jawopt.design.motion import jaw_motion
from jawopt.design.segments import CandidateSegment
from jawopt.design.slices import rotated_vertices
from jawopt.errors import InvalidArgumentError
from jawopt.mechanics.contacts import edge_at

from ..conftest import ROOT

SMALL = sorted(
    p.stem for p in (ROOT / "instances").glob("*.json") if not p.stem.startswith("random-")
)
FEASIBLE = [
    "hexagon-regular",
    "pentagon-regular",
    "rectangle-1x2",
]  # designs found (jawopt bench; recorded in each instance's expected block). The
# pentagon house had one until 2026-12-22: its right jaw's tip crossed the left jaw's plate


def _inst(name):
    return load_instance(ROOT / "instances" / f"{name}.json")


@pytest.fixture(scope="module", params=SMALL)
def solved(request):
    inst = _inst(request.param)
    assert inst.initial_edge == 0 and not inst.clockwise  # user labels = canonical edges
    return inst, design_jaws(inst, top=3)


def test_designs_are_ranked_or_explained(solved):
    inst, result = solved
    assert result.found == (inst.name in FEASIBLE)
    if not result.found:
        assert result.diagnosis()
        return
    # designs whose toppling tip keeps the tip margin (on its span) come first, each group
    # by length, designs within 3 % of each other ranked by their margins
    margin = 0.01 * result.report.part.scale

    def span(d):
        return min(d.z_a - d.z_a_tolerance[0], d.z_a_tolerance[1] - d.z_a)

    classes = [span(d) < margin * (1 - 1e-9) for d in result.designs]
    assert classes == sorted(classes)
    for a, b in zip(result.designs, result.designs[1:], strict=False):
        if (span(a) < margin * (1 - 1e-9)) == (span(b) < margin * (1 - 1e-9)):
            assert b.objective <= a.objective / (1 - 0.03) + 1e-9
    for d in result.designs:
        assert d.z_a_tolerance[0] <= d.z_a <= d.z_a_tolerance[1]
        assert d.tolerance == pytest.approx(min(span(d), d.tip_shift_tolerance))


def test_final_grasp_is_closed_by_both_backends(solved):
    _, result = solved
    part, theta_d = result.report.part, result.report.theta_d
    for d in result.designs:
        pts, nrm = [], []
        for s in (*d.left, *d.right):
            if s.is_tip:
                continue
            pts += list(s.endpoints(part, theta_d))
            nrm += [edge_at(part, s.edge, theta_d).normal] * 2
        for method in ("lp", "hull"):
            r = form_closure(pts, nrm, method=method, center=(0, 0), length=part.scale)
            assert r.is_closed, (method, r)


def _module_polygons(part, theta_d, d):
    big = 10 * part.scale
    x_l, x_r = d.x_final
    polys = []
    for s in d.left:
        e = edge_at(part, s.edge, theta_d)
        lo, hi = e.point_at_height(s.z_lo)[0] - x_l, e.point_at_height(s.z_hi)[0] - x_l
        polys.append(
            ("L", shapely.Polygon([(-big, s.z_lo), (lo, s.z_lo), (hi, s.z_hi), (-big, s.z_hi)]))
        )
    for s in d.right:
        if s.is_tip:  # the dedicated tip module: face from A down to its set-back corner
            poly = shapely.Polygon(
                [(0, s.z_hi), (d.tip_setback, s.z_lo), (big, s.z_lo), (big, s.z_hi)]
            )
        else:
            e = edge_at(part, s.edge, theta_d)
            lo, hi = e.point_at_height(s.z_lo)[0] - x_r, e.point_at_height(s.z_hi)[0] - x_r
            poly = shapely.Polygon([(big, s.z_lo), (lo, s.z_lo), (hi, s.z_hi), (big, s.z_hi)])
        polys.append(("R", poly))
    return polys


def test_modules_never_penetrate_on_a_finer_grid(solved):
    _, result = solved
    part, theta_d = result.report.part, result.report.theta_d
    for d in result.designs[:1]:
        fine = jaw_motion(
            part, d.pair[0], d.pair[1], d.z_ap, d.z_a, d.theta_end, theta_d, step=math.radians(0.05)
        )
        polys = _module_polygons(part, theta_d, d)
        for t, xl, xr in zip(fine.thetas, fine.x_left, fine.x_right, strict=True):
            body = shapely.Polygon(rotated_vertices(part, [t])[0])
            for jaw, poly in polys:
                moved = shapely.affinity.translate(poly, xoff=xl if jaw == "L" else xr)
                assert moved.intersection(body).area < 1e-8 * body.area, (jaw, math.degrees(t))
            # the bare plates stay clear of the part (2 % of its size by default)
            gap = 0.02 * part.scale * (1 - 1e-6)
            xs = rotated_vertices(part, [t])[0][:, 0]
            assert xl + d.plates[0] <= xs.min() - gap + 1e-6 * part.scale
            assert xr + d.plates[1] >= xs.max() + gap - 1e-6 * part.scale
        # and the final grasp: both jaws at their final positions
        body = shapely.Polygon(rotated_vertices(part, [theta_d])[0])
        for jaw, poly in polys:
            moved = shapely.affinity.translate(
                poly, xoff=d.x_final[0] if jaw == "L" else d.x_final[1]
            )
            assert moved.intersection(body).area < 1e-8 * body.area


def test_obtuse_triangle_has_no_design_and_says_why():
    result = design_jaws(_inst("triangle-obtuse"))
    assert not result.found
    assert "Thales circle" in result.diagnosis()


def test_json_is_deterministic_and_versioned():
    inst = _inst("pentagon-regular")
    a = result_to_json(design_jaws(inst, top=2), instance_name="p")
    b = result_to_json(design_jaws(inst, top=2), instance_name="p")
    assert a == b
    data = json.loads(a)
    assert data["format"] == "jawopt-design-result" and data["version"] == 4
    assert data["vertex_clearance"] == pytest.approx(0.01 * inst.part.scale)
    assert data["status"] == "designs" and data["designs"][0]["rank"] == 1


@pytest.mark.slow
def test_solve_reads_stdin_and_writes_json():
    text = (ROOT / "instances" / "pentagon-regular.json").read_text()
    out = subprocess.run(
        [sys.executable, "-m", "jawopt", "solve", "-"],
        input=text,
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["status"] == "designs"
    bad = subprocess.run(
        [sys.executable, "-m", "jawopt", "solve", "-"],
        input="{",
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2 and "not valid JSON" in bad.stderr and "Traceback" not in bad.stderr


def test_best_profiles_respect_required_gap_and_count():
    segs = [
        CandidateSegment("L", 3, 0, 10, 10),
        CandidateSegment("L", 2, 10, 20, 12),
        CandidateSegment("L", 2, 5, 15, 11),
        CandidateSegment("L", 1, 21, 30, 9),
    ]
    profiles = best_profiles(segs, required=[segs[0]], k=5)
    assert [p.length for p in profiles] == [31, 22, 19, 10]
    assert all(segs[0] in p.segments for p in profiles)
    assert all(segs[2] not in p.segments for p in profiles)  # conflicts with the required one
    assert best_profiles(segs, required=[segs[0]], max_modules=2, k=1)[0].length == 22
    gapped = best_profiles(segs, required=[segs[0]], min_gap=0.5, k=5)
    assert [p.length for p in gapped] == [19, 10]  # 10 -> 10 is closer than the gap


def test_a_design_whose_jaws_would_cross_is_dropped(monkeypatch):
    """A finger hangs from the gripper above, so its plate stands at every height of the
    other jaw's modules: the right jaw's tip must end right of the left jaw's plate. The
    pentagon house's toppling tip is above the part at θ_d; closing the right jaw a part
    size past the motion's last (the rule until 2026-12-22) ended its tip 16.6 past the
    left plate — a design the simulation passed, its kinematic jaws going through each
    other. The engine drops such a design (engine._jaws_cross) and closes the right jaw
    no further than keeps its tip right of where the left plate can be (PairSearch.
    _left_plate_bound); the house then has no design: its right modules, cut for that
    final position, no longer close the grasp."""
    import jawopt.design.engine as engine
    from jawopt.design.search import PairSearch

    house = _inst("pentagon-house")
    result = design_jaws(house, top=1)
    assert not result.found and "form closure" in result.diagnosis()
    check = engine._jaws_cross
    monkeypatch.setattr(PairSearch, "_left_plate_bound", lambda self, m, x: -math.inf)
    result = design_jaws(house, top=1)  # the old final position, the check on: dropped
    assert not result.found and "the jaws would collide" in result.diagnosis()
    monkeypatch.setattr(engine, "_jaws_cross", lambda *args: None)
    (d,) = design_jaws(house, top=1).designs  # and with neither: the crossing design
    left_plate = d.x_final[0] + d.plates[0]
    assert d.x_final[1] == pytest.approx(left_plate - 16.6, abs=0.05)
    # the rule itself, both ways, with the plate gap
    assert check((0.0, 10.0), (-2.0, 5.0), 0.5) is None
    assert check((0.0, -1.5), (-2.0, 5.0), 0.5) is None  # exactly the clearance
    words, side = check((0.0, -2.2), (-2.0, 5.0), 0.5)
    assert side == "right" and "0.2 past the left jaw's plate" in words
    words, side = check((0.0, -1.8), (-2.0, 5.0), 0.5)
    assert side == "right" and "0.2 short of the left jaw's plate" in words
    words, side = check((4.8, 3.5), (-5.0, 1.0), 0.5)
    assert side == "left" and "0.3 past the right jaw's plate" in words


def test_a_tip_choice_whose_right_jaw_is_past_the_left_plate_already_fails(monkeypatch):
    """Where the toppling tip misses the part at θ_d, the right jaw may close only while
    its tip stays the plate clearance right of where the left plate can be; a motion that
    leaves it past that fails the tip choice at once ("jaws-cross", PairSearch.tip_frame)
    — here forced by a bound no position meets."""
    from jawopt.design.search import PairSearch

    monkeypatch.setattr(PairSearch, "_left_plate_bound", lambda self, m, x: math.inf)
    result = design_jaws(_inst("pentagon-house"), top=1)
    assert not result.found
    assert "ends where the motion leaves it within the plate clearance" in result.diagnosis()


def test_tips_keep_off_the_vertices_by_default_and_say_so(crossing_allowed):
    """A tip on a vertex is fragile (the simulation's pushes on the pivot vertex fail):
    by default the tips and faces keep min_clearance (1 % of the part's size) off every
    vertex when the instance's ε is smaller, and each design says so. With min_clearance
    0 and ε = 0 the engine may put A′ on the pivot vertex (z_A′ = 0), and the design
    says that instead; with ε > min_clearance nothing is added."""
    from jawopt.design import DesignOptions

    inst = _inst("pentagon-house")
    c = 0.01 * inst.part.scale
    d = design_jaws(inst, top=1).designs[0]
    assert d.z_ap >= c * (1 - 1e-9) and not any("pivot vertex" in n for n in d.notes)
    assert any("off every vertex" in n and "min_clearance" in n for n in d.notes)
    bare = design_jaws(inst, top=1, options=DesignOptions(min_clearance=0.0)).designs[0]
    assert bare.z_ap == 0 and any("pivot vertex" in n for n in bare.notes)
    off = design_jaws(inst.replace(epsilon=0.5), top=1)
    assert off.vertex_clearance == 0.5
    assert not any("min_clearance" in n or "pivot vertex" in n for n in off.designs[0].notes)


def test_a_tip_tolerance_below_the_margin_is_marked_marginal(crossing_allowed):
    """Where a design's toppling tip sits closer than the tip margin to the end of its
    feasible span, the design says so instead of passing silently."""
    from jawopt.design import DesignOptions

    r = design_jaws(_inst("pentagon-house"), top=3, options=DesignOptions(tip_margin=5.0))
    assert r.designs
    for d in r.designs:
        assert d.tolerance < 5.0
        assert any(n.startswith("marginal:") for n in d.notes)
    default = design_jaws(_inst("hexagon-regular"), top=1).designs[0]
    assert not any(n.startswith("marginal:") for n in default.notes)


def test_reasons_are_keyed_by_the_users_edge_numbers():
    """DesignResult.reasons is keyed as Design.pair is, by the user's edge numbers (on a
    clockwise instance resting on edge 2 the canonical numbers differ), and why_not()
    puts each reason in words in that numbering."""
    from jawopt import Instance
    from jawopt.generate import regular_polygon

    inst = Instance(vertices=regular_polygon(5, 20.0), initial_edge=2, rotation_deg=-50.0)
    result = design_jaws(inst, top=1)
    report = result.report
    assert any(report.label(k) != k for k in report.edge_labels)  # the numberings differ
    assert any(not p.feasible for p in report.pairs)
    for p in report.pairs:
        if not p.feasible:
            assert result.reasons[report.label(p.i), report.label(p.j)] is p.reason
    assert set(result.reasons) <= {(report.label(p.i), report.label(p.j)) for p in report.pairs}
    for i, j, words in result.why_not():
        assert words == result.reasons[i, j].text(report.label)


def test_a_design_states_the_table_friction_its_lean_after_the_fall_needs():
    """After the fall the part rests on the left jaw while the jaws dwell; that lean holds
    only with enough table friction (a ladder condition). Each design states that least
    friction (Design.lean_friction, in the JSON too) and the table range it is certified
    for: from lean_safety × that friction when the instance's range starts lower (and it
    says so), the instance's whole range — certified — when it starts higher."""
    import math

    from jawopt import Friction
    from jawopt.design.graph import Profile
    from jawopt.design.grasp import grasp_contacts
    from jawopt.design.segments import CandidateSegment
    from jawopt.mechanics.phases import lean_friction

    inst = _inst("hexagon-regular")
    result = design_jaws(inst, top=1)
    d, report = result.designs[0], result.report
    assert d.theta_end < report.theta_d  # the part falls onto the left jaw
    canon = {v: c for c, v in report.edge_labels.items()}
    left = Profile(
        tuple(CandidateSegment("L", canon[s.edge], s.z_lo, s.z_hi, s.length) for s in d.left),
        0.0,
    )
    pts, nrm = grasp_contacts(report.part, report.theta_d, left, Profile((), 0.0))
    expect = lean_friction(report.part, report.theta_d, pts, nrm, mu_t=inst.friction.mu_t_min)
    assert d.lean_friction == expect and 0 < expect < inst.friction.mu_s_max / 2
    assert not d.certified and d.table_range == (2 * expect, inst.friction.mu_s_max)
    assert any(n.startswith("certified for table friction μ_s ∈") for n in d.notes)
    data = json.loads(result_to_json(result))["designs"][0]
    assert data["lean_friction"] == pytest.approx(expect) and data["certified"] is False
    assert data["table_range"] == pytest.approx([2 * expect, inst.friction.mu_s_max])
    above = math.degrees(math.atan(2 * expect)) + 0.5
    grippy = inst.replace(friction=Friction.from_degrees(10, 10, 10, table_min=above))
    g = design_jaws(grippy, top=1).designs[0]
    assert g.certified and g.table_range == (grippy.friction.mu_s_min, grippy.friction.mu_s_max)
    assert not any(n.startswith("certified for") for n in g.notes)


def test_certified_designs_rank_first():
    """A design certified for the instance's whole friction ranges ranks before any that is
    not, whatever their contact lengths."""
    for name in ("hexagon-regular", "pentagon-regular", "rectangle-1x2"):
        flags = [d.certified for d in design_jaws(_inst(name), top=5).designs]
        assert flags == sorted(flags, reverse=True)


def test_lean_safety_is_validated():
    from jawopt.design import DesignOptions
    from jawopt.errors import InvalidArgumentError

    for bad in (0.5, math.nan, "2"):
        with pytest.raises(InvalidArgumentError, match="lean_safety") as info:
            DesignOptions(lean_safety=bad)
        assert info.value.field == "lean_safety"


def test_a_design_past_theta_t_leans_on_a_slippery_table_though_it_does_not_fall():
    """θ_d ≤ θ_f at μ_s,max (no fall there), but θ_d > θ_t: on a slippery table θ_f drops
    to θ_t and the part falls onto the left jaw after all, so its lean is checked too (a
    generated 7-gon: certified from 2 × its lean friction, 0.114, not for the whole range;
    the simulation overshoots θ_d at 5 % of μ_s,max and passes at 0.114)."""
    from jawopt.generate import random_instance

    inst = random_instance(7, seed=1004, rotation_fraction=0.75)
    result = design_jaws(inst, top=1)
    d, report = result.designs[0], result.report
    assert not d.falls and report.theta_d > report.theta_t
    assert d.lean_friction == pytest.approx(0.0569, abs=1e-3)
    assert not d.certified
    assert d.table_range[0] == pytest.approx(2 * d.lean_friction)


def test_the_landing_needs_table_friction_in_proportion_to_the_fall():
    """A falling part whose lean holds without table friction still lands past θ_d on a
    slippery table when it falls far: the design is certified from landing_friction ×
    the COM's drop from θ_t to θ_d (a share of the part's size), and says so."""
    from jawopt.design import DesignOptions
    from jawopt.generate import random_instance
    from jawopt.geometry.transforms import rotate_many

    inst = random_instance(9, seed=1038, rotation_fraction=0.75)
    off = design_jaws(inst, top=1, options=DesignOptions(landing_friction=0)).designs[0]
    assert off.falls and off.lean_friction == 0 and off.certified
    result = design_jaws(inst, top=1)
    d, report = result.designs[0], result.report
    com = rotate_many(np.asarray(report.part.com)[None], [report.theta_t, report.theta_d])[:, 0]
    drop = (com[0, 1] - com[1, 1]) / report.part.scale
    assert drop == pytest.approx(0.104, abs=1e-3)
    assert not d.certified
    assert d.table_range is None and d.table_friction_needed == pytest.approx(3 * drop)
    assert any("the landing needs μ_s ≥ 3 × that" in n for n in d.notes)
    for bad in (-0.1, math.nan, True):
        with pytest.raises(InvalidArgumentError, match="landing_friction"):
            DesignOptions(landing_friction=bad)


def test_the_stated_tolerance_is_what_the_tip_module_can_be_moved_in_the_grasp():
    """A dedicated tip module made lower by its whole feasible-span tolerance ran into the
    part in the final grasp (the simulation: the part overshot θ_d). The stated tolerance
    is capped by how far the module can move and still clear the part at θ_d; at that
    tolerance the module clears, a little further it does not."""
    from jawopt.design.engine import tip_shift_tolerance
    from jawopt.generate import random_instance

    inst = random_instance(5, seed=1002, rotation_fraction=0.75)
    result = design_jaws(inst, top=1)
    d, report = result.designs[0], result.report
    span = min(d.z_a - d.z_a_tolerance[0], d.z_a_tolerance[1] - d.z_a)
    # the feasible span is far wider than what the module may move (3.6 since the right
    # jaw clears the free fall from θ_f with the drive's overtravel; 9.5 before)
    assert d.tip_module == "dedicated" and span > 30 * d.tolerance
    assert d.tolerance == d.tip_shift_tolerance == pytest.approx(0.103, abs=1e-3)
    assert any("runs into the part in the final grasp" in n for n in d.notes)
    tip = next(m for m in d.right if m.is_tip)
    args = (report.part, report.theta_d, d.x_final[1], tip.z_lo, tip.z_hi, d.tip_setback)
    assert tip_shift_tolerance(*args, (d.z_a - d.tolerance, d.z_a + d.tolerance)) == (
        pytest.approx(d.tolerance)
    )
    wider = (d.z_a - 1.5 * d.tolerance, d.z_a + 1.5 * d.tolerance)
    assert tip_shift_tolerance(*args, wider) == pytest.approx(d.tolerance, rel=1e-6)
