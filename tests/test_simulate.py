"""The rigid-body re-check of designs (pymunk): a hand-checked pass, a broken design, options."""

from __future__ import annotations

import dataclasses
import math

import pytest

from jawopt import load_instance
from jawopt.design import design_jaws
from jawopt.simulate import SimulationOptions, simulate_corners, simulate_design

from .conftest import ROOT


@pytest.fixture(scope="module")
def hexagon():
    inst = load_instance(ROOT / "instances" / "hexagon-regular.json")
    return inst, design_jaws(inst, top=1)


def test_hexagon_design_passes_at_full_table_friction(hexagon):
    """The regular hexagon's best design (A′ at P, A on e_1 at 10.2, five right modules):
    closing at μ_s = μ_t = tan 10° the part is pushed, topples, falls onto the left jaw's
    faces and is held at θ_d = 45° (checked by hand in the animation and the trajectory)."""
    inst, result = hexagon
    f = inst.friction
    run = simulate_design(
        result, mu_s=f.mu_s_max, mu_t=f.mu_t_max, options=SimulationOptions(trajectory=True)
    )
    assert run.passed, run.reason
    assert abs(run.final_angle_deg - 45.0) < 2.0
    assert list(run.phase_times) == ["push", "topple", "dwell", "close", "hold"]
    assert run.peak_penetration < 0.01 * result.report.part.scale
    thetas = [row[1] for row in run.trajectory]
    assert max(thetas) == pytest.approx(run.final_angle_deg, abs=2.0) and min(thetas) > -0.5


def test_a_design_without_its_toppling_tip_fails(hexagon):
    """Break the design: the right jaw loses its modules (toppling tip and faces).  The
    bare right plate's corner still topples the part (it turns to about θ_d), but with no
    right faces nothing holds it in the final grasp: the run must fail, saying so."""
    inst, result = hexagon
    d = result.designs[0]
    broken = dataclasses.replace(result, designs=(dataclasses.replace(d, right=()),))
    f = inst.friction
    run = simulate_design(broken, mu_s=f.mu_s_max, mu_t=f.mu_t_max)
    assert not run.passed
    assert "do not both hold" in run.reason


@pytest.mark.slow
def test_corners_cover_the_certified_friction_ranges(hexagon):
    """The design is simulated at the corners of the ranges it is certified for: the
    hexagon's best design from twice its lean friction up to μ_s,max, and it passes."""
    inst, result = hexagon
    runs = simulate_corners(result, inst)
    f, d = inst.friction, result.designs[0]
    assert d.table_range is not None and d.table_range[0] > 0.05 * f.mu_s_max
    assert {(round(r.mu_s, 9), round(r.mu_t, 9)) for r in runs} == {
        (round(ms, 9), round(mt, 9))
        for ms in (d.table_range[0], f.mu_s_max)
        for mt in (f.mu_t_min, f.mu_t_max)
    }
    assert all(r.passed for r in runs), [r.reason for r in runs]


def test_no_design_is_refused():
    inst = load_instance(ROOT / "instances" / "triangle-obtuse.json")
    with pytest.raises(ValueError, match="no design to simulate"):
        simulate_design(design_jaws(inst), mu_s=0.1, mu_t=0.1)


def test_the_friction_corners_are_the_ends_of_the_instances_ranges():
    """The table's low corner is μ_s,min (5 % of μ_s,max stands for 0); the jaw corners
    are μ_t,min and μ_t,max, one corner when the jaw friction is fixed."""
    import math

    from jawopt import Friction
    from jawopt.simulate import friction_corners

    inst = load_instance(ROOT / "instances" / "hexagon-regular.json")
    ranged = inst.replace(friction=Friction.from_degrees(10, 5, 15, table_min=2))
    corners = friction_corners(ranged)
    tan = [math.tan(math.radians(a)) for a in (2, 5, 10, 15)]
    assert [(label, round(ms, 9), round(mt, 9)) for label, ms, mt in corners] == [
        ("table low, jaw min", round(tan[0], 9), round(tan[1], 9)),
        ("table low, jaw max", round(tan[0], 9), round(tan[3], 9)),
        ("table max, jaw min", round(tan[2], 9), round(tan[1], 9)),
        ("table max, jaw max", round(tan[2], 9), round(tan[3], 9)),
    ]
    paper = inst.replace(friction=Friction.from_degrees(10, 10, 10))  # [0, 10°], 10°
    fixed = friction_corners(paper)
    assert [label for label, _, _ in fixed] == ["table low, jaw", "table max, jaw"]
    assert fixed[0][1] == 0.05 * paper.friction.mu_s_max


@pytest.mark.slow
def test_the_verdicts_do_not_depend_on_the_time_step(hexagon):
    """Halving the simulation's time step changes no verdict (the regular hexagon's best
    design at the corners of its certified ranges; on the bundled designs 0 of 16 changed,
    benchmarks/RESULTS.md)."""
    inst, result = hexagon
    base = simulate_corners(result, inst)
    fine = simulate_corners(result, inst, options=SimulationOptions(dt=1.0 / 800.0))
    assert [r.passed for r in base] == [r.passed for r in fine]
    for a, b in zip(base, fine, strict=True):
        assert a.final_angle_deg == pytest.approx(b.final_angle_deg, abs=0.5)


def test_the_standard_perturbations_are_the_designs_stated_tolerances(hexagon):
    """The errors a design is checked against: its dedicated toppling-tip module at either
    end of its stated tolerance, the right jaw mounted 0.5 % of the part's size higher or
    lower, the COM 0.5 % off four ways, one jaw 10 %
    faster either way."""
    from jawopt.simulate import perturbations

    _, result = hexagon
    d, size = result.designs[0], result.report.part.scale
    assert d.tip_module == "dedicated"
    errors = perturbations(result, 0)
    assert len(errors) == 10 and len({e.label for e in errors}) == 10
    assert {e.tip_dz for e in errors} == {0.0, d.tolerance, -d.tolerance}
    assert {e.jaw_dz for e in errors} == {(0.0, 0.0), (0.0, 0.005 * size), (0.0, -0.005 * size)}
    shifts = [e.com_shift for e in errors if e.com_shift != (0.0, 0.0)]
    assert len(shifts) == 4 and all(abs(math.hypot(*s) - 0.005 * size) < 1e-12 for s in shifts)
    assert {e.speed_ratio for e in errors} >= {(1.1, 0.9), (0.9, 1.1)}


@pytest.mark.slow
def test_a_nominal_perturbation_changes_nothing_and_an_error_is_applied(hexagon):
    from jawopt.simulate import Perturbation

    inst, result = hexagon
    f = inst.friction
    plain = simulate_design(result, mu_s=f.mu_s_max, mu_t=f.mu_t_max)
    nominal = simulate_design(
        result,
        mu_s=f.mu_s_max,
        mu_t=f.mu_t_max,
        options=SimulationOptions(perturbation=Perturbation()),
    )
    assert nominal.final_angle_deg == plain.final_angle_deg
    assert nominal.phase_times == plain.phase_times
    shifted = simulate_design(
        result,
        mu_s=f.mu_s_max,
        mu_t=f.mu_t_max,
        options=SimulationOptions(perturbation=Perturbation(speed_ratio=(1.1, 0.9))),
    )
    assert shifted.phase_times != plain.phase_times  # the jaws met the part at other times


@pytest.mark.slow
def test_the_lean_passes_at_its_certified_table_friction_and_fails_below_it(hexagon):
    """The regular hexagon's best design falls onto the left jaw and rests there leaning:
    a ladder condition, μ_s* = 0.0615 at the jaw's 5° (docs/model.md §3.3; the closed form
    is tested in tests/mechanics/test_hand_checks.py). At its certified low end, 2 μ_s*,
    the simulation passes; at half μ_s*, where the lean has no static hold, the part slides
    on past θ_d while the jaws dwell."""
    inst, result = hexagon
    d, mu_t = result.designs[0], inst.friction.mu_t_min
    assert d.lean_friction == pytest.approx(0.0615, abs=5e-4)
    assert d.table_range[0] == pytest.approx(2 * d.lean_friction)
    ok = simulate_design(result, mu_s=d.table_range[0], mu_t=mu_t)
    assert ok.passed, ok.reason
    slips = simulate_design(result, mu_s=0.5 * d.lean_friction, mu_t=mu_t)
    assert not slips.passed and "overshot θ_d" in slips.reason


@pytest.fixture(scope="module")
def house():
    return load_instance(ROOT / "instances" / "pentagon-house.json")


def test_the_drive_goes_on_past_theta_f_so_a_tip_off_its_height_still_tips_the_part(
    house, crossing_allowed
):
    """The pentagon house's design falls from θ_f = 42.4°, only 0.2° past θ_t = 42.2°: with
    the jaws stopped at θ_f's separation, its toppling tip made 0.07 higher (its stated
    tolerance) leaves the part resting on {P, A′} short of θ_t, and the final closing
    pushes it on with a turn back. The default drive goes on 1° past θ_f (Drive's
    overtravel), and the same error passes. (That design's right tip ends past the left
    jaw's plate, so the engine has not made it since 2026-12-22; the simulation's kinematic
    jaws pass through each other, and the drive is what this test is about: the engine as
    it was is used here.)"""
    from jawopt.design.schedule import DEFAULT_SCHEDULE
    from jawopt.simulate import perturbations

    def run(schedule):
        result = design_jaws(house, top=1, schedule=schedule)
        d = result.designs[0]
        tip_up = perturbations(result)[0]
        assert tip_up.tip_dz == pytest.approx(d.tolerance) and d.tolerance > 0
        options = SimulationOptions(perturbation=tip_up)
        return d, simulate_design(result, mu_s=d.table_friction_needed, mu_t=0.176, options=options)

    d, on = run(DEFAULT_SCHEDULE)
    assert d.motion.theta_stop == pytest.approx(d.theta_end + math.radians(1.0))
    assert on.passed, on.reason
    d0, stopped = run(DEFAULT_SCHEDULE.override(overtravel_deg=0.0))
    assert d0.motion.theta_stop == d0.theta_end
    assert not stopped.passed and "turned back" in stopped.reason


def test_the_jaws_close_until_they_grip():
    """A gripper grips with a force: the regular pentagon's fifth design holds its part
    with one short right module on a sloped face; with the right jaw mounted 0.1 (0.5 %)
    higher that face stands off the part, and jaws that stop at the design's separation
    never press it ("do not both hold"). Closing on until both touch (Close's and Hold's
    ``reach``) holds the part at θ_d."""
    from jawopt.design.schedule import DEFAULT_SCHEDULE
    from jawopt.simulate import perturbations

    inst = load_instance(ROOT / "instances" / "pentagon-regular.json")

    def run(schedule):
        result = design_jaws(inst, top=5, schedule=schedule)
        d = result.designs[4]
        higher = next(
            e
            for e in perturbations(result, 4)
            if e.label.startswith("right jaw") and "higher" in e.label
        )
        options = SimulationOptions(perturbation=higher)
        return simulate_design(
            result, 4, mu_s=d.table_range[0], mu_t=inst.friction.mu_t_max, options=options
        )

    gripping = run(DEFAULT_SCHEDULE)
    assert gripping.passed, gripping.reason
    assert abs(gripping.final_angle_deg - 54.0) < 2.0
    stopping = run(DEFAULT_SCHEDULE.override(reach=0.0))
    assert not stopping.passed and "do not both hold" in stopping.reason
