"""Feasible tip heights over the motion: verdicts, monotonicity, sampling invariance."""

from __future__ import annotations

import dataclasses
import math

import pytest

from jawopt import Instance, Part, load_instance
from jawopt.mechanics import (
    FeasibilityOptions,
    analyse_toppling,
    feasible_tip_heights,
    tip_heights_at,
)
from jawopt.mechanics.feasible import mu_t_values

from ..conftest import ROOT

MU = math.tan(math.radians(10))
SQUARE = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
COARSE = FeasibilityOptions(theta_step=math.radians(3), z_ap_samples=5)


def _inst(name):
    return load_instance(ROOT / "instances" / f"{name}.json")


def test_square_is_feasible_with_tolerance():
    r = feasible_tip_heights(
        SQUARE,
        3,
        1,
        math.radians(60),
        epsilon=0.01,
        mu_s_max=MU,
        mu_t_min=MU,
        mu_t_max=MU,
        options=COARSE,
    )
    assert r.feasible
    z_ap, z_a, tol = r.best()
    assert 0.01 <= z_ap < 0.5 and 0.8 < z_a <= 0.99 and tol > 0
    # the chosen heights satisfy the rolling function at θ_end: H = z_A′ + sin θ + μ cos θ
    sample = next(s for s in r.samples if s.z_ap == z_ap)
    th = sample.theta_end
    assert sample.z_a.lo >= z_ap + math.sin(th) + MU * math.cos(th) - 1e-6


@pytest.mark.parametrize(
    ("name", "feasible", "words"),
    [
        ("square", True, ""),
        ("triangle-isosceles", True, ""),
        ("triangle-obtuse", False, "Thales circle"),
        ("rectangle-2x1", False, "no height of e_1 works"),
    ],
)
def test_bundled_verdicts(name, feasible, words):
    report = analyse_toppling(_inst(name), COARSE)
    assert bool(report.feasible_pairs) == feasible
    assert words in report.diagnosis()


@pytest.mark.parametrize(
    "name", ["square", "triangle-isosceles", "triangle-obtuse", "rectangle-1x2"]
)
def test_halving_the_theta_step_keeps_the_verdicts(name):
    inst = _inst(name)
    a = analyse_toppling(inst, FeasibilityOptions(theta_step=math.radians(4), z_ap_samples=5))
    b = analyse_toppling(inst, FeasibilityOptions(theta_step=math.radians(2), z_ap_samples=5))
    assert [p.feasible for p in a.pairs] == [p.feasible for p in b.pairs]
    for pa, pb in zip(a.pairs, b.pairs, strict=True):
        for sa, sb in zip(pa.samples, pb.samples, strict=True):
            assert sa.z_a.empty == sb.z_a.empty
            if not sa.z_a.empty:  # refinement catches the binding angle: ends agree closely
                assert sa.z_a.lo == pytest.approx(sb.z_a.lo, abs=1e-3 * SQUARE.scale * 40)


def _f(**kw):
    args = dict(epsilon=0.01, mu_s_max=MU, mu_t_min=MU, mu_t_max=MU, options=COARSE)
    args.update(kw)
    return tip_heights_at(SQUARE, 3, 1, math.radians(60), 0.02, **args).z_a


def _subset(small, big):
    return small.subtract(big).length <= 1e-9


def test_raising_epsilon_never_enlarges_the_heights():
    assert _subset(_f(epsilon=0.05), _f(epsilon=0.01))
    assert _subset(_f(epsilon=0.15), _f(epsilon=0.05))
    a = feasible_tip_heights(
        SQUARE,
        3,
        1,
        math.radians(60),
        epsilon=0.0,
        mu_s_max=MU,
        mu_t_min=MU,
        mu_t_max=MU,
        options=COARSE,
    )
    b = feasible_tip_heights(
        SQUARE,
        3,
        1,
        math.radians(60),
        epsilon=0.1,
        mu_s_max=MU,
        mu_t_min=MU,
        mu_t_max=MU,
        options=COARSE,
    )
    assert _subset(b.z_ap_candidates, a.z_ap_candidates)


def test_widening_friction_ranges_never_enlarges_the_heights():
    base = _f()
    assert _subset(_f(mu_s_max=0.3), base)
    assert _subset(_f(mu_t_max=0.3), base)
    assert _subset(_f(mu_t_min=0.05), base)
    assert _subset(_f(mu_t_min=0.0, mu_t_max=0.35), _f(mu_t_min=0.05, mu_t_max=0.3))


def test_friction_samples_nest_when_the_range_widens():
    narrow = set(mu_t_values(0.1, 0.3, 0.1))
    wide = set(mu_t_values(0.05, 0.35, 0.1))
    assert narrow - {0.1, 0.3} <= wide
    assert mu_t_values(MU, MU, 0.1) == [MU]


def test_the_landing_edge_at_theta_max_is_not_refused_for_no_longer_facing_the_left_jaw():
    # e_4 of the square lies on the table at θ_max = 90°: it no longer faces the left jaw
    # there, which refused the target until the landing (docs/model.md §3.5) — its tip
    # slides off the far vertex and the jaws lower the part onto that face
    assert not COARSE.landing  # experimental, off by default
    r = feasible_tip_heights(
        SQUARE, 3, 1, math.radians(90), mu_s_max=MU, mu_t_min=MU, mu_t_max=MU, options=COARSE
    )  # without the landing mode it is refused, and the words say so
    assert not r.feasible and "no longer faces the left jaw" in r.reason.text()
    assert "--landing" in r.reason.text()
    landing = dataclasses.replace(COARSE, landing=True)
    r = feasible_tip_heights(
        SQUARE, 3, 1, math.radians(90), mu_s_max=MU, mu_t_min=MU, mu_t_max=MU, options=landing
    )
    assert r.reason is None or "no longer faces the left jaw" not in r.reason.text()
    assert r.samples and all(s.reason is None or s.reason.what != "fall-stops" for s in r.samples)


def test_options_are_validated():
    with pytest.raises(ValueError, match="theta_step"):
        FeasibilityOptions(theta_step=0)
    with pytest.raises(ValueError, match="mu_t_step"):
        FeasibilityOptions(mu_t_step=0)


def test_clockwise_instance_is_solved_mirrored():
    ccw = Instance(vertices=[(0, 0), (1, 0), (1.0, 1.0)], initial_edge=0, rotation_deg=100)
    cw = Instance(vertices=[(0, 0), (1, 0), (0.0, 1.0)], initial_edge=0, rotation_deg=-100)
    a, b = analyse_toppling(ccw, COARSE), analyse_toppling(cw, COARSE)
    assert b.mirrored and not a.mirrored
    assert [p.feasible for p in a.pairs] == [p.feasible for p in b.pairs]
    assert a.pairs[0].best() == pytest.approx(b.pairs[0].best())


@pytest.mark.parametrize("name", ["square", "hexagon-regular", "pentagon-house", "rectangle-1x2"])
def test_the_phase_sequence_without_its_cheap_first_screen_answers_the_same(name):
    """ToppleStart (toppling at θ = 0 before the fall) only saves work: a sequence without
    it gives every pair the same feasible heights (the reasons of failing heights may name
    the fall instead), so the phases compose as the sequence lists them."""
    from jawopt import load_instance
    from jawopt.mechanics.analysis import analyse_toppling
    from jawopt.mechanics.feasible import DEFAULT_OPTIONS, feasible_tip_heights_many
    from jawopt.mechanics.sequence import (
        DEFAULT_SEQUENCE,
        Fall,
        PhaseSequence,
        Pushing,
        Setup,
        Toppling,
    )

    inst = load_instance(ROOT / "instances" / f"{name}.json")
    report = analyse_toppling(inst)
    f = inst.friction
    tips = [(p.i, p.j) for p in report.pairs]
    kw = dict(epsilon=inst.epsilon, mu_s_max=f.mu_s_max, mu_t_min=f.mu_t_min, mu_t_max=f.mu_t_max)
    plain = PhaseSequence((Setup(), Pushing()), (Fall(), Toppling()))
    a = feasible_tip_heights_many(report.part, tips, inst.theta_d, **kw, sequence=plain)
    b = feasible_tip_heights_many(
        report.part, tips, inst.theta_d, **kw, sequence=DEFAULT_SEQUENCE, options=DEFAULT_OPTIONS
    )
    assert [[s.z_a for s in p.samples] for p in a] == [[s.z_a for s in p.samples] for p in b]
    assert any(p.feasible for p in b) == any(p.feasible for p in a)
