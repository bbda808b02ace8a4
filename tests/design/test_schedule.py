"""The closing schedule (design/schedule.py), the scene's types and rotate_many.

A new schedule is one phase class and one ClosingSchedule value: here the right jaw keeps
closing during the fall (schedule.ClosingFall, the one alternative kept), and the jaw
motion, the animation and the simulation follow it.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from jawopt import Part, load_instance
from jawopt.design import design_jaws
from jawopt.design.motion import jaw_motion
from jawopt.design.scene import (
    PLATE_THICKNESS,
    DesignScene,
    Frame,
    PartScene,
    design_scene,
    part_scene,
    plate_thickness,
)
from jawopt.design.schedule import (
    CLOSING_FALL,
    DEFAULT_SCHEDULE,
    Close,
    ClosingSchedule,
    Drive,
    Dwell,
    Hold,
)
from jawopt.geometry.transforms import rotate, rotate_many
from jawopt.simulate import SimulationOptions, simulate_design

from ..conftest import ROOT

SQUARE = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])


def test_rotate_many_shapes_direction_and_bits():
    pts = np.array([[1.0, 0.0], [0.3, 0.7], [-2.0, 5.0]])
    th = np.array([0.0, math.pi / 2, 0.3, -1.1])
    out = rotate_many(pts, th)
    assert out.shape == (4, 3, 2)
    assert out[1, 0] == pytest.approx([0.0, 1.0])  # counter-clockwise
    for t, theta in enumerate(th):
        assert out[t] == pytest.approx(rotate(pts, theta))
        c, s = np.cos(theta), np.sin(theta)
        hand = np.column_stack([c * pts[:, 0] - s * pts[:, 1], s * pts[:, 0] + c * pts[:, 1]])
        assert np.array_equal(out[t], hand)  # the same expression: the same bits
    assert rotate_many(pts[1], th).shape == (4, 2)
    assert np.array_equal(rotate_many(pts[1], th), out[:, 1])
    assert rotate_many(pts, 0.3).shape == (1, 3, 2)


def test_default_schedule():
    assert [type(p) for p in DEFAULT_SCHEDULE.phases] == [Drive, Dwell, Close, Hold]
    assert DEFAULT_SCHEDULE.phases[1].dwell == 1.5 and DEFAULT_SCHEDULE.phases[2].squeeze == 0.002
    tuned = DEFAULT_SCHEDULE.override(dwell=0.5, squeeze=0.01, speed=0.05)
    assert tuned.phases[1].dwell == 0.5 and tuned.phases[2].squeeze == 0.01
    assert tuned.speed == 0.05 and DEFAULT_SCHEDULE.phases[1].dwell == 1.5
    with pytest.raises(ValueError, match="no parameter"):
        DEFAULT_SCHEDULE.override(dwel=1.0)
    with pytest.raises(ValueError, match="speed"):
        ClosingSchedule(speed=0.0)


def test_motion_spans_follow_the_schedule():
    m = jaw_motion(SQUARE, 3, 1, 0.05, 0.9, math.radians(46.46), math.radians(60))
    assert m.schedule is DEFAULT_SCHEDULE
    (d0, d1), (f0, f1), close, hold = m.spans
    assert d0 == 0 and d1 == f0 and f1 == len(m.thetas) and close == hold == (f1, f1)
    # a fall follows, so the drive goes on 1° past θ_f (the default overtravel) to θ_stop
    assert m.theta_stop == pytest.approx(math.radians(46.46 + 1.0), abs=1e-12)
    assert np.all(m.thetas[:d1] <= m.theta_stop) and np.all(m.thetas[f0:] > m.theta_stop)
    assert m.thetas[d1 - 1] == pytest.approx(m.theta_stop, abs=1e-12)
    assert np.all(m.slide[:d1] == 0) and np.all(np.diff(m.slide[f0:]) >= 0)
    same = jaw_motion(
        SQUARE, 3, 1, 0.05, 0.9, math.radians(46.46), math.radians(60), schedule=DEFAULT_SCHEDULE
    )
    assert np.array_equal(same.x_right, m.x_right) and np.array_equal(same.thetas, m.thetas)


@pytest.fixture(scope="module")
def hexagon():
    inst = load_instance(ROOT / "instances" / "hexagon-regular.json")
    return inst, design_jaws(inst, top=1)


def _with_schedule(result, schedule):
    d = result.designs[0]
    pair, part = d.pair, result.report.part
    canon = {v: c for c, v in result.report.edge_labels.items()}
    motion = jaw_motion(
        part,
        canon[pair[0]],
        canon[pair[1]],
        d.z_ap,
        d.z_a,
        d.theta_end,
        result.report.theta_d,
        schedule=schedule,
    )
    return dataclasses.replace(result, designs=(dataclasses.replace(d, motion=motion),))


def test_a_new_schedule_is_one_phase(hexagon):
    inst, result = hexagon
    base, new = _with_schedule(result, DEFAULT_SCHEDULE), _with_schedule(result, CLOSING_FALL)
    mb, mn = base.designs[0].motion, new.designs[0].motion
    # the design's own motion is the default schedule's
    assert np.array_equal(mb.x_right, result.designs[0].motion.x_right)
    (_, end), (lo, hi) = mn.spans[:2]
    assert np.array_equal(mn.x_left, mb.x_left) and np.array_equal(
        mn.x_right[:end], mb.x_right[:end]
    )
    assert np.all(mn.x_right[lo:hi] < mb.x_right[lo:hi])  # R closes on during the fall

    sb, sn = design_scene(base, 0), design_scene(new, 0)
    assert [f.phase for f in sn.frames] == [f.phase for f in sb.frames]
    fall = [k for k, f in enumerate(sn.frames) if f.phase == "fall"]
    assert all(sn.frames[k].right < sb.frames[k].right for k in fall)

    f = inst.friction
    run = simulate_design(
        new, mu_s=f.mu_s_max, mu_t=f.mu_t_max, options=SimulationOptions(trajectory=True)
    )
    assert list(run.phase_times) == ["push", "topple", "dwell", "close", "hold"]
    during = [
        row
        for row in run.trajectory
        if run.phase_times["dwell"] < row[0] < run.phase_times["close"]
    ]
    assert len(during) > 2
    assert max(r[4] for r in during) - min(r[4] for r in during) < 1e-12  # L at rest
    assert during[-1][5] < during[0][5]  # R closing


def test_scene_types_and_wire_format(hexagon):
    _, result = hexagon
    part, scene = part_scene(result), design_scene(result, 0)
    assert isinstance(part, PartScene) and isinstance(scene, DesignScene)
    wire = scene.to_dict()
    assert list(wire) == [
        "rank",
        "objective",
        "closure_margin",
        "pair",
        "tip_module",
        "tolerance",
        "z_toppling_tolerance",
        "top",
        "left",
        "right",
        "frames",
    ]
    assert list(wire["left"]) == ["modules", "plate", "tip", "final"]
    flush = next(m for m in wire["left"]["modules"] if m["kind"] == "flush")
    assert list(flush) == ["kind", "edge", "z", "contact_length", "polygon"]
    assert list(wire["frames"][0]) == ["theta_deg", "left", "right", "phase"]
    assert json.loads(json.dumps(wire)) == wire and json.loads(json.dumps(part.to_dict()))
    assert [f.phase for f in scene.frames][:1] == ["approach"] and scene.frames[-1].phase == "close"
    assert {f.phase for f in scene.motion_frames} == {"topple", "fall"}
    assert scene.final_frame() == Frame(
        scene.frames[-1].theta_deg, scene.left.final, scene.right.final, "final grasp"
    )
    thick = plate_thickness(part.scale)
    outline = scene.right.plate_outline(scene.top, thick, at=1.0)
    assert outline[0] == (1.0 + scene.right.plate, 0.0)
    assert outline[1][0] - outline[0][0] == pytest.approx(thick)  # the right plate grows right
    left = scene.left.plate_outline(scene.top, thick)
    assert left[1][0] - left[0][0] == pytest.approx(-thick) and left[2][1] == scene.top


def test_the_web_page_draws_the_plates_as_thick():
    """app.js cannot read the plate's thickness from the scene (the wire format has none)."""
    js = (ROOT / "src" / "jawopt" / "web" / "static" / "app.js").read_text(encoding="utf-8")
    assert f"thick = part.scale * {PLATE_THICKNESS}" in js


def test_design_jaws_designs_for_the_schedule_it_is_given(hexagon):
    """The schedule reaches the design: its jaw motion (which the modules must clear) is
    sampled under it, and the design carries it to its scene and simulation."""
    inst, result = hexagon
    other = design_jaws(inst, top=1, schedule=CLOSING_FALL)
    assert other.designs[0].motion.schedule is CLOSING_FALL
    assert result.designs[0].motion.schedule is DEFAULT_SCHEDULE
    d, e = result.designs[0], other.designs[0]
    if d.theta_end < result.report.theta_d:  # there is a fall: the right jaw moves in it
        assert not np.array_equal(d.motion.x_right, e.motion.x_right)
