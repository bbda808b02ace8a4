"""The rotation map (jawopt.rotations): its sampling, its assembly, its agreement with
single design_jaws calls, the JSON and the command (docs/rotations.md)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import jawopt
from jawopt.cli import main
from jawopt.errors import InvalidArgumentError
from jawopt.mechanics.reasons import Phase, Reason
from jawopt.rotations import (
    MAP_FORMAT,
    MAP_VERSION,
    RotationSample,
    at_rotation,
    feasible_rotations,
    first_angles,
    next_angles,
    rotation_map,
    rotation_map_to_dict,
    rotation_map_to_json,
)

from .conftest import ROOT

RAD = math.radians
DECAGON = ROOT / "instances" / "decagon-irregular.json"
PENTAGON = ROOT / "instances" / "pentagon-regular.json"
OBTUSE = ROOT / "instances" / "triangle-obtuse.json"


def _yes(deg: float, pair=(1, 2), module="dedicated") -> RotationSample:
    return RotationSample(
        RAD(deg),
        True,
        objective=10.0 + deg,
        closure_margin=0.5,
        certified=True,
        least_table_friction=0.05,
        pair=pair,
        tip_module=module,
        kind=("design", pair, module, False),
    )


def _no(deg: float, phase=Phase.GRASP, what="not-closed") -> RotationSample:
    reason = Reason.of(phase, what, "no closure")
    return RotationSample(
        RAD(deg),
        False,
        diagnosis="e_1/e_2: no closure",
        reason=reason,
        reason_pair=(1, 2),
        reason_words="no closure",
        kind=("none", frozenset({((1, 2), phase, what)})),
    )


def test_first_angles_cover_the_range_with_theta_t_and_theta_max():
    got = np.degrees(first_angles(RAD(36), RAD(72), RAD(2), RAD(0.1)))
    assert got[0] == pytest.approx(0.1) and got[-1] == pytest.approx(72)
    assert np.any(np.isclose(got, 36)) and np.all(np.diff(got) > 0)
    assert np.diff(got).max() == pytest.approx(2)
    # θ_t beyond θ_max is not sampled; nothing beyond θ_max is
    got = np.degrees(first_angles(RAD(50), RAD(45), RAD(2), RAD(0.1)))
    assert got.max() == pytest.approx(45) and not np.any(np.isclose(got, 50))


def test_next_angles_bisect_ends_to_the_resolution_and_kinds_to_fine():
    res, fine = RAD(0.1), RAD(0.25)
    # found / not found 2° apart: the midpoint
    assert np.degrees(next_angles([_no(10), _yes(12)], res, fine)) == pytest.approx([11])
    # 0.1° apart: done
    assert next_angles([_no(10), _yes(10.1)], res, fine) == ()
    # same kind: nothing between them
    assert next_angles([_yes(10), _yes(12)], res, fine) == ()
    assert next_angles([_no(10), _no(12)], res, fine) == ()
    # another kind: down to fine, not further
    assert np.degrees(next_angles([_yes(10), _yes(12, pair=(3, 1))], res, fine)) == (
        pytest.approx([11])
    )
    assert next_angles([_yes(10), _yes(10.2, pair=(3, 1))], res, fine) == ()
    assert len(next_angles([_no(10), _no(12, Phase.FALL, "fall-stops")], res, fine)) == 1


def test_next_angles_split_first_samples_between_which_a_final_push_jam_may_hide_designs():
    """Two neighbouring first samples whose answers agree — no design, some tip pair's final
    push jams — are split once: the engine names only the heaviest left-jaw profile's jam,
    and a lighter profile may pass between them (random_instance(8, seed=1029) had designs
    over 4.4–5.9° with two tip pairs jamming at 4° and at 6°, on the engine of e87a923)."""
    res, fine, first = RAD(0.1), RAD(0.25), (RAD(0.1), RAD(2), RAD(4), RAD(6))
    jam = [_no(4, Phase.FINAL_PUSH, "jam"), _no(6, Phase.FINAL_PUSH, "jam")]
    assert np.degrees(next_angles(jam, res, fine, first)) == pytest.approx([5])
    # once: the midpoint is no first sample, so its halves are not split by the rule
    assert next_angles([*jam, _no(5, Phase.FINAL_PUSH, "jam")], res, fine, first) == ()
    # only first samples: without them (or between refinement samples) nothing is split
    assert next_angles(jam, res, fine) == ()
    assert next_angles(jam, res, fine, (RAD(4),)) == ()
    # nor when they are fine apart already
    close = [_no(4, Phase.FINAL_PUSH, "jam"), _no(4.25, Phase.FINAL_PUSH, "jam")]
    assert next_angles(close, res, fine, (RAD(4), RAD(4.25))) == ()
    # a push that cannot slide the part hides nothing (a subset of its faces cannot slide
    # it either), nor does a failure of another phase
    for phase, what in [(Phase.FINAL_PUSH, "no-sliding"), (Phase.GRASP, "not-closed")]:
        same = [_no(4, phase, what), _no(6, phase, what)]
        assert next_angles(same, res, fine, first) == ()
    # samples with a design are not split by it
    assert next_angles([_yes(4), _yes(6)], res, fine, first) == ()


@pytest.mark.slow
def test_the_map_of_the_generated_8_gon_has_the_designs_near_5_degrees():
    """random_instance(8, seed=1029), the check's one miss on the engine of e87a923: designs
    over θ_d ≈ 4.4–5.9° between first samples at 4° and 6° that both jammed.  Since the
    final push is checked only where the part falls before θ_d (c3a3617) the designs there
    reach down to 0.1°; the map and single design_jaws calls must still agree (~15 s)."""
    from jawopt.generate import random_instance

    inst = random_instance(8, seed=1029)
    m = feasible_rotations(inst)
    for deg in (4.6, 5.0, 5.4):
        found = jawopt.design_jaws(at_rotation(inst, RAD(deg))).found
        assert m.feasible(RAD(deg)) == found, deg


def test_rotation_map_assembles_intervals_and_gaps_with_their_causes():
    inst = jawopt.load_instance(PENTAGON)
    samples = [
        _no(1),
        _no(2, Phase.FALL, "fall-stops"),
        _no(3, Phase.FALL, "fall-stops"),
        _yes(4),
        _yes(6),
        _no(8),
        _yes(9),
    ]
    m = rotation_map(inst, reversed(samples), step=RAD(2), resolution=RAD(0.1), fine=RAD(0.25))
    assert [(round(math.degrees(i.lo)), round(math.degrees(i.hi))) for i in m.intervals] == [
        (4, 6),
        (9, 9),
    ]
    assert [(round(math.degrees(g.lo)), round(math.degrees(g.hi))) for g in m.gaps] == [
        (1, 3),
        (8, 8),
    ]
    first = m.gaps[0].causes
    assert [c.phase for c in first] == [Phase.GRASP, Phase.FALL]
    assert math.degrees(first[1].lo) == pytest.approx(2) and first[1].words == "no closure"
    assert m.intervals[0].best.theta_d == pytest.approx(RAD(6))
    assert m.feasible(RAD(5)) and not m.feasible(RAD(7)) and m.found
    assert m.nearest(RAD(7)) == pytest.approx(RAD(6)) and m.nearest(RAD(5)) == RAD(5)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"step_deg": 0}, "step_deg"),
        ({"step_deg": float("nan")}, "step_deg"),
        ({"resolution_deg": 3.0}, "resolution_deg"),
        ({"fine_deg": 0.05}, "fine_deg"),
        ({"step_deg": 20.0}, "step_deg"),
    ],
)
def test_bad_sampling_is_refused_naming_the_field(kwargs, field):
    with pytest.raises(InvalidArgumentError) as exc:
        feasible_rotations(jawopt.load_instance(OBTUSE), **kwargs)
    assert exc.value.field == field


@pytest.fixture(scope="module")
def maps():
    return {p.stem: (jawopt.load_instance(p), None) for p in (DECAGON, PENTAGON, OBTUSE)}


@pytest.mark.parametrize(("path", "count"), [(PENTAGON, 10), (DECAGON, 6), (OBTUSE, 4)])
def test_the_map_agrees_with_single_design_jaws_calls(path, count):
    """At random θ_d away from 0.2° of the intervals' ends, an independent design_jaws
    call (fresh memo, default top) finds a design exactly inside the intervals; the
    full check (50 θ_d on 50 instances) is scripts/check_rotations.py."""
    inst = jawopt.load_instance(path)
    m = feasible_rotations(inst)
    assert m.samples and m.theta_max == pytest.approx(inst.canonical.exterior_angle(0))
    ends = [e for i in m.intervals for e in (i.lo, i.hi)]
    rng = np.random.default_rng(20)
    thetas = [t for t in rng.uniform(0.0, m.theta_max, 3 * count) if t > 0]
    thetas = [t for t in thetas if all(abs(t - e) >= RAD(0.2) for e in ends)][:count]
    for theta in thetas:
        result = jawopt.design_jaws(at_rotation(inst, theta))
        assert result.found == m.feasible(theta), math.degrees(theta)
    # every sample is the engine's own answer, and interval ends are bisected to 0.1°
    for s in m.samples:
        assert s.found == (s.objective is not None)
        assert s.found or s.reason is not None or s.diagnosis
    by_theta = [s.theta_d for s in m.samples]
    for i in m.intervals:
        k = by_theta.index(i.lo)
        if k > 0:
            assert i.lo - by_theta[k - 1] <= RAD(0.1) * (1 + 1e-6)
        k = by_theta.index(i.hi)
        if k + 1 < len(by_theta):
            assert by_theta[k + 1] - i.hi <= RAD(0.1) * (1 + 1e-6)
    if path == PENTAGON:  # the instance's own θ_d has a design (since c3a3617, which checks
        # the final push only where the part falls before θ_d, so do the θ_d below θ_t)
        assert m.found and m.feasible(inst.theta_d)


def test_json_is_versioned_and_in_degrees():
    inst = jawopt.load_instance(OBTUSE)
    m = feasible_rotations(inst, step_deg=5)
    data = json.loads(rotation_map_to_json(m))
    assert data == rotation_map_to_dict(m)
    assert data["format"] == MAP_FORMAT and data["version"] == MAP_VERSION == 1
    assert data["theta_max_deg"] == pytest.approx(math.degrees(m.theta_max), abs=1e-6)
    assert data["intervals"] == [] and len(data["gaps"]) == 1
    gap = data["gaps"][0]
    assert gap["lo_deg"] == pytest.approx(0.1) and "Thales" in gap["diagnosis"]
    assert data["sampling"]["samples"] == len(data["samples"]) == len(m.samples)


def test_a_clockwise_instance_is_mapped_in_its_own_direction():
    inst = jawopt.load_instance(OBTUSE)
    cw = inst.replace(rotation_deg=-10.0, target_edge=None)
    m = feasible_rotations(cw, step_deg=10)
    assert m.clockwise and at_rotation(cw, RAD(5)).rotation_value_deg == pytest.approx(-5)
    assert m.theta_max == pytest.approx(cw.canonical.exterior_angle(0))
    assert rotation_map_to_dict(m)["direction"] == "cw"


def test_the_command_prints_the_table_the_json_and_the_plot(tmp_path, capsys):
    assert main(["rotations", str(OBTUSE), "--step-deg", "10"]) == 0
    out = capsys.readouterr().out
    assert "no θ_d has a design" in out and "Thales" in out and "θ_max" in out
    png = tmp_path / "map.png"
    assert main(["rotations", str(OBTUSE), "--step-deg", "10", "--json", "--plot", str(png)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["format"] == MAP_FORMAT and png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["--plot", "map.txt"], "--plot: expected a .png, .svg or .pdf"),
        (["--plot", "missing/map.png"], "does not exist"),
        (["--step-deg", "0.5", "--resolution-deg", "0.9"], "--resolution-deg: expected at most"),
    ],
)
def test_the_command_refuses_bad_arguments_in_words(tmp_path, capsys, monkeypatch, argv, words):
    monkeypatch.chdir(tmp_path)
    assert main(["rotations", str(OBTUSE), *argv]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err
