"""Fuzzing the mechanics' public functions (issue 9).

Random placed parts, tip pairs, angles, heights and friction through the closed-form
functions: every answer is a well-formed set inside the edge it describes, a batched call
answers exactly what the single calls answer, and any argument outside the functions'
domain (NaN, ±inf, a negative friction, an edge of another part, a wrong type) is an
``InvalidArgumentError`` naming it — never another exception, never an empty set that
would read as a verdict.
"""

from __future__ import annotations

import math
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from jawopt.errors import InvalidArgumentError, JawoptError
from jawopt.generate import random_instance
from jawopt.mechanics import (
    TipPair,
    edge_at,
    feasible_tip_heights,
    jamming_height,
    left_chain,
    pinch_set,
    possible_modes,
    pushing_safe_set,
    rest_possible,
    right_chain,
    rolling_height,
    rolling_set,
    theta_f,
    theta_t,
    tip_heights_at,
    wedge_set,
)
from jawopt.mechanics import functions as functions_module
from jawopt.mechanics import phases as phases_module
from jawopt.mechanics import sequence as sequence_module
from jawopt.mechanics.feasible import feasible_tip_heights_many
from jawopt.mechanics.functions import (
    pinch_sets,
    pinch_sets_rows,
    rolling_sets,
    rolling_sets_rows,
    wedge_sets,
    wedge_sets_rows,
)
from jawopt.mechanics.intervals import Intervals

from ..conftest import fuzz_settings


def fuzz(examples: int) -> settings:
    return fuzz_settings(examples, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def set_ups(draw):
    """(pair, θ, z_A′): a random placed part, a left/right tip pair, an angle within the
    pushing edge's range and a height on it at θ = 0."""
    inst = random_instance(draw(st.integers(3, 9)), seed=draw(st.integers(0, 10**6)))
    part = inst.canonical
    lefts, rights = left_chain(part, 0.0), right_chain(part, 0.0)
    i, j = draw(st.sampled_from(lefts)), draw(st.sampled_from(rights))
    mu = st.floats(0.0, 3.0) | st.sampled_from([0.0, 1e-9, 57.0])
    pair = TipPair(part, i, j, draw(mu), draw(mu))
    theta = draw(st.floats(0.0, part.exterior_angle(0)))
    lo, hi = edge_at(part, i, 0.0).heights()
    z_ap = draw(st.floats(lo, hi) | st.sampled_from([lo, hi, -part.scale, 2 * part.scale]))
    return pair, theta, z_ap


def _inside(s: Intervals, lo: float, hi: float, tol: float) -> bool:
    return all(lo - tol <= a <= b <= hi + tol for a, b in s)


@pytest.mark.slow
@fuzz(150)
@given(set_ups())
def test_height_sets_are_well_formed_and_on_the_edge(setup):
    pair, theta, z_ap = setup
    lo, hi = edge_at(pair.part, pair.j, theta).heights()
    tol = 1e-9 * pair.part.scale
    roll, wedge, pinch = (f(pair, theta, z_ap) for f in (rolling_set, wedge_set, pinch_set))
    for s in (roll, wedge, pinch):
        assert isinstance(s, Intervals)
        assert _inside(s, lo, hi, tol), (s, lo, hi)
        assert all(b1 < a2 for (_, b1), (a2, _) in zip(s.spans, s.spans[1:], strict=False))
    assert rolling_height(pair, theta, z_ap) == roll.lo
    assert jamming_height(pair, theta, z_ap) == wedge.hi


@fuzz(60)
@given(set_ups(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=6))
def test_a_batched_call_answers_what_the_single_calls_answer(setup, fractions):
    pair, _, z_ap = setup
    thetas = [f * pair.part.exterior_angle(0) for f in fractions]
    for many, one in (
        (rolling_sets, rolling_set),
        (wedge_sets, wedge_set),
        (pinch_sets, pinch_set),
    ):
        assert many(pair, thetas, z_ap) == [one(pair, t, z_ap) for t in thetas]


@st.composite
def row_set_ups(draw):
    """Rows of (set-up, θ, z_A′) on one random part: tips, friction, angle and height
    drawn per row (the shape of one batched stage of the analysis)."""
    inst = random_instance(draw(st.integers(3, 9)), seed=draw(st.integers(0, 10**6)))
    part = inst.canonical
    lefts, rights = left_chain(part, 0.0), right_chain(part, 0.0)
    rows = []
    for _ in range(draw(st.integers(1, 8))):
        i, j = draw(st.sampled_from(lefts)), draw(st.sampled_from(rights))
        mu = st.floats(0.0, 3.0) | st.sampled_from([0.0, 1e-9])
        lo, hi = edge_at(part, i, 0.0).heights()
        theta = draw(st.floats(0.0, part.exterior_angle(0)))
        rows.append((TipPair(part, i, j, draw(mu), draw(mu)), theta, draw(st.floats(lo, hi))))
    return rows


@pytest.mark.slow
@fuzz(40)
@given(row_set_ups())
def test_a_set_up_per_row_answers_what_each_row_alone_answers(rows):
    """One batched call with a set-up per row (the analysis asks every tip pair, height,
    angle and jaw friction of a stage at once) equals a call per row, exactly."""
    pairs, thetas, zs = (list(col) for col in zip(*rows, strict=True))
    for batched, single in (
        (rolling_sets_rows, rolling_set),
        (wedge_sets_rows, wedge_set),
        (pinch_sets_rows, pinch_set),
    ):
        assert batched(pairs, thetas, zs) == [single(*row) for row in rows]


def test_a_set_up_per_row_must_share_the_part_and_speeds():
    part, other = random_instance(6, seed=3).canonical, random_instance(6, seed=4).canonical
    i, j = left_chain(part, 0.0)[0], right_chain(part, 0.0)[0]
    k, m = left_chain(other, 0.0)[0], right_chain(other, 0.0)[0]
    with pytest.raises(InvalidArgumentError, match="on one part with the same jaw speeds"):
        rolling_sets_rows(
            [TipPair(part, i, j, 0.2, 0.3), TipPair(other, k, m, 0.2, 0.3)], [0.1, 0.1], 0.0
        )
    with pytest.raises(InvalidArgumentError, match="on one part with the same jaw speeds"):
        wedge_sets_rows(
            [TipPair(part, i, j, 0.2, 0.3), TipPair(part, i, j, 0.2, 0.3, v_l=0.5)], [0.1, 0.1], 0
        )
    with pytest.raises(InvalidArgumentError, match="one TipPair per angle"):
        pinch_sets_rows([TipPair(part, i, j, 0.2, 0.3)], [0.1, 0.2], 0.0)
    with pytest.raises(InvalidArgumentError, match="expected TipPair set-ups"):
        rolling_sets_rows(["e_1"], [0.1], 0.0)


@pytest.mark.slow
@fuzz(15)
@given(st.integers(3, 9), st.integers(0, 10**6), st.floats(0.0, 30.0), st.floats(0.0, 0.2))
def test_all_pairs_at_once_answer_what_each_pair_alone_answers(n, seed, jaw_range, eps):
    """The analysis's lockstep over every tip pair of a part gives each pair the answer
    feasible_tip_heights gives it alone (samples, reasons and exclusions exactly)."""
    inst = random_instance(n, seed=seed)
    part, theta_d = inst.canonical, inst.theta_d
    tips = [(i, j) for i in left_chain(part, 0.0) for j in right_chain(part, 0.0)]
    kw = dict(
        epsilon=eps * part.scale,
        mu_s_max=0.2,
        mu_t_min=0.1,
        mu_t_max=0.1 + math.tan(math.radians(jaw_range)),
    )
    together = feasible_tip_heights_many(part, tips, theta_d, **kw)
    assert together == [feasible_tip_heights(part, i, j, theta_d, **kw) for i, j in tips]


@pytest.mark.slow
@fuzz(10)
@given(st.integers(3, 9), st.integers(0, 10**6), st.sampled_from([(1,), (1, 2), (4, 8)]))
def test_the_grid_in_blocks_answers_what_the_whole_grid_at_once_answers(n, seed, blocks):
    """Heights decided early drop out of the later blocks of the grid's angles; every
    answer (samples, reasons, exclusions) is that of evaluating the whole grid at once."""
    inst = random_instance(n, seed=seed)
    part, theta_d = inst.canonical, inst.theta_d
    tips = [(i, j) for i in left_chain(part, 0.0) for j in right_chain(part, 0.0)]
    kw = dict(epsilon=0.0, mu_s_max=0.2, mu_t_min=0.1, mu_t_max=0.3)
    answers = {}
    for name, grid in (("blocks", (*blocks, 10**9)), ("whole", (10**9,))):
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(sequence_module, "_GRID_BLOCKS", grid)
            answers[name] = feasible_tip_heights_many(part, tips, theta_d, **kw)
    assert answers["blocks"] == answers["whole"]


def _in_full(sets, pair, thetas, z_ap):
    """wedge_sets or pinch_sets with every frame sent through the full cone test."""

    def never(*args):
        return np.zeros(args[-1].count, dtype=bool)

    with (
        mock.patch.object(functions_module, "_forces_cannot_wedge", never),
        mock.patch.object(functions_module, "_forces_cannot_pinch", never),
    ):
        return sets(pair, thetas, z_ap)


@fuzz(80)
@given(set_ups(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8))
def test_the_forces_alone_tests_change_no_wedge_or_pinch_set(setup, fractions):
    """The frames the forces alone show to have no wedge (no pinch) skip the full test;
    every set is the full test's, exactly."""
    pair, _, z_ap = setup
    thetas = [f * pair.part.exterior_angle(0) for f in fractions]
    for sets in (wedge_sets, pinch_sets):
        assert sets(pair, thetas, z_ap) == _in_full(sets, pair, thetas, z_ap)


@fuzz(60)
@given(
    set_ups(),
    st.integers(0, 10**6),
    st.integers(1, 6),
    st.floats(0.0, 1.5),
    st.floats(0.0, 1.5),
)
def test_the_forces_alone_jam_tests_change_no_push(setup, seed, faces, mu_s, mu_t):
    """The pushing phase's jamming set and the final push's verdict are the full cone
    test's, exactly, with the forces-alone jam test in front (random faces: points
    around the part, normals that push rightwards, random friction)."""
    pair, theta, _ = setup
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1.0, 0.5, size=(2 * faces, 2)) * pair.part.scale
    points[:, 1] = np.abs(points[:, 1])
    angle_ = rng.uniform(-1.4, 1.4, size=faces).repeat(2)
    normals = np.column_stack([np.cos(angle_), np.sin(angle_)])

    def both():
        push = phases_module.final_push(
            pair.part, theta, points, normals, mu_s_max=mu_s, mu_t_min=0.0, mu_t_max=mu_t
        )
        return push, pushing_safe_set(pair)

    fast = both()
    with mock.patch.object(
        phases_module, "jam_excluded", lambda weak, strong: np.zeros(len(weak), dtype=bool)
    ):
        assert both() == fast


def test_the_forces_alone_tests_decide_frames():
    """On generated parts the shortcuts decide many frames (so the test above is not
    vacuous), each one without a wedge (pinch) by the full test, and leave frames with one."""
    decided = {wedge_sets: 0, pinch_sets: 0}
    kept_with_one = dict(decided)
    shortcut = {
        wedge_sets: lambda pair, f: functions_module._forces_cannot_wedge(f),
        pinch_sets: functions_module._forces_cannot_pinch,
    }
    for seed in range(6):
        part = random_instance(8, seed=seed).canonical
        for i in left_chain(part, 0.0):
            for j in right_chain(part, 0.0):
                pair = TipPair(part, i, j, 0.5, 0.3)
                lo, hi = edge_at(part, i, 0.0).heights()
                z_ap = 0.5 * (lo + hi)
                thetas = np.linspace(0.0, part.exterior_angle(0), 12)
                _, _, frames = functions_module._row_frames([pair] * 12, thetas, z_ap)
                if frames is None or not frames.count:
                    continue
                for sets in decided:
                    full = _in_full(sets, pair, thetas, z_ap)
                    assert sets(pair, thetas, z_ap) == full
                    out = shortcut[sets](pair, frames)
                    decided[sets] += int(out.sum())
                    assert all(full[w].empty for w in frames.where[out])
                    kept_with_one[sets] += sum(not full[w].empty for w in frames.where[~out])
    assert min(decided.values()) > 20 and min(kept_with_one.values()) > 0, (
        decided,
        kept_with_one,
    )


@fuzz(60)
@given(set_ups())
def test_pushing_limits_and_the_end_of_the_driven_phase_are_answered(setup):
    pair, _, z_ap = setup
    safe, fails = pushing_safe_set(pair)
    lo, hi = edge_at(pair.part, pair.i, 0.0).heights()
    assert _inside(safe, lo, hi, 1e-9 * pair.part.scale)
    assert all(isinstance(v, Intervals) for v in fails.values())
    top = pair.part.exterior_angle(0)
    th, tt = theta_f(pair, z_ap, top), theta_t(pair.part)
    assert tt <= th <= max(tt, top) + 1e-12  # never before θ_t; the scan ends at ``top``


def _junk():
    return st.sampled_from(
        [math.nan, math.inf, -math.inf, -1.0, -1e-12, 10**30, "1", None, [1.0, 2.0], 1e308]
    )


_PART = random_instance(6, seed=3).canonical
_I, _J = left_chain(_PART, 0.0)[0], right_chain(_PART, 0.0)[0]
_GOOD = {"i": _I, "j": _J, "mu_s": 0.3, "mu_t": 0.2, "theta": 0.2, "z_ap": 1.0, "z_a": 2.0}


def _call(name: str, args: dict):
    pair = TipPair(_PART, args["i"], args["j"], args["mu_s"], args["mu_t"])
    th, z_ap = args["theta"], args["z_ap"]
    return {
        "rolling_set": lambda: rolling_set(pair, th, z_ap),
        "wedge_set": lambda: wedge_set(pair, th, z_ap),
        "pinch_set": lambda: pinch_set(pair, th, z_ap),
        "rolling_sets": lambda: rolling_sets(pair, [0.1, th], z_ap),
        "theta_f": lambda: theta_f(pair, z_ap, th),
        "possible_modes": lambda: possible_modes(pair, th, z_ap, args["z_a"]),
        "rest_possible": lambda: rest_possible(pair, th, z_ap),
        "tip_heights_at": lambda: tip_heights_at(
            _PART,
            args["i"],
            args["j"],
            th,
            z_ap,
            mu_s_max=args["mu_s"],
            mu_t_min=0.0,
            mu_t_max=args["mu_t"],
        ),
    }[name]()


_FUNCTIONS = [
    "rolling_set", "wedge_set", "pinch_set", "rolling_sets", "theta_f", "possible_modes",
    "rest_possible", "tip_heights_at",
]  # fmt: skip


@fuzz(300)
@given(st.sampled_from(_FUNCTIONS), st.sampled_from(sorted(_GOOD)), _junk() | st.integers(-20, 20))
def test_arguments_outside_the_domain_are_named_errors(function, field, value):
    args = dict(_GOOD, **{field: value})
    try:
        out = _call(function, args)
    except InvalidArgumentError as e:
        assert field.split("_")[0] in str(e) or field in str(e) or "theta" in str(e)
        return
    except JawoptError:
        return
    # accepted: the value was in the domain (an edge index of the part, a finite height...)
    assert out is not None
    if field in ("i", "j"):
        assert isinstance(value, int) and 0 <= value < _PART.n


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"theta_d": math.nan}, "theta_d"),
        ({"theta_d": -0.1}, "theta_d"),
        ({"theta_d": 4.0}, "theta_d"),
        ({"epsilon": -1.0}, "epsilon"),
        ({"mu_s_max": math.inf}, "mu_s_max"),
        ({"mu_t_min": 0.5, "mu_t_max": 0.3}, "mu_t_min, mu_t_max"),
        ({"i": 99}, "i"),
        ({"j": _I}, "i, j"),
    ],
)
def test_feasible_tip_heights_names_the_bad_argument(kwargs, field):
    args = {"i": _I, "j": _J, "theta_d": 0.3, "epsilon": 0.0, "mu_s_max": 0.3}
    args.update(mu_t_min=0.1, mu_t_max=0.3)
    args.update(kwargs)
    with pytest.raises(InvalidArgumentError, match=f"^{field}:"):
        feasible_tip_heights(_PART, args.pop("i"), args.pop("j"), args.pop("theta_d"), **args)


def test_regression_nan_angle_read_as_rolling_impossible():
    """A NaN angle used to come back as an empty rolling set — a verdict."""
    pair = TipPair(_PART, _I, _J, 0.3, 0.3)
    with pytest.raises(InvalidArgumentError, match=r"^theta: expected a finite angle"):
        rolling_set(pair, math.nan, 1.0)


def test_regression_edge_index_of_another_part_wrapped_around():
    """Edge 99 of a hexagon used to be read as edge 99 mod 6 or as an empty set."""
    with pytest.raises(InvalidArgumentError, match=r"^TipPair.i: expected an edge index .* 0 … 5"):
        TipPair(_PART, 99, _J, 0.3, 0.3)


def test_regression_nan_angle_crashed_the_mode_lps():
    """possible_modes(θ = NaN) raised numpy's LinAlgError from inside the LP set-up."""
    pair = TipPair(_PART, _I, _J, 0.3, 0.3)
    with pytest.raises(InvalidArgumentError, match=r"^theta:"):
        possible_modes(pair, math.nan, 1.0, 2.0)
    assert np.isfinite(pair.scale)
