"""The closed-form cone test's index plans and its verdicts against an LP oracle."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import linprog

from jawopt.mechanics.cones import _cramer_plan, _minor_plan, _subsets, in_cone


def _brute_minor_plan(ncols: int, d: int):
    """The plans as first written: dictionaries of itertools.combinations positions."""
    plans = []
    prev = {c: i for i, c in enumerate(itertools.combinations(range(ncols), 1))}
    for r in range(2, d + 1):
        subs = list(itertools.combinations(range(ncols), r))
        rest = [[prev[t[:p] + t[p + 1 :]] for p in range(r)] for t in subs]
        plans.append((np.array(subs).reshape(-1, r), np.array(rest).reshape(-1, r)))
        prev = {t: i for i, t in enumerate(subs)}
    return plans


def _brute_cramer_plan(k: int, d: int):
    pos = {t: n for n, t in enumerate(itertools.combinations(range(k + 1), d))}
    subs = list(itertools.combinations(range(k), d))
    base = [pos[s] for s in subs]
    repl = [[pos[s[:i] + s[i + 1 :] + (k,)] for i in range(d)] for s in subs]
    return np.array(base), np.array(repl).reshape(-1, d)


@pytest.mark.parametrize("d", [1, 2, 3, 4])
def test_index_plans_equal_the_itertools_construction(d):
    for k in range(d, 16):
        base, repl, sign = _cramer_plan(k, d)
        want_base, want_repl = _brute_cramer_plan(k, d)
        assert np.array_equal(base, want_base) and np.array_equal(repl, want_repl)
        assert np.array_equal(sign, [(-1.0) ** (d - 1 - i) for i in range(d)])
        for (col, rest), (want_col, want_rest) in zip(
            _minor_plan(k + 1, d), _brute_minor_plan(k + 1, d), strict=True
        ):
            assert np.array_equal(col, want_col) and np.array_equal(rest, want_rest)
    for k in range(0, 10):
        for size in range(1, k + 2):
            want = np.array(list(itertools.combinations(range(k), size))).reshape(-1, size)
            assert np.array_equal(_subsets(k, size), want)


def _lp_distance(b, g) -> float:
    """The L1 distance from b to the cone of the columns g (0 when inside): an LP."""
    d, k = g.shape
    c = np.concatenate([np.zeros(k), np.ones(2 * d)])
    a_eq = np.hstack([g, -np.eye(d), np.eye(d)])
    res = linprog(c, A_eq=a_eq, b_eq=b, bounds=[(0, None)] * (k + 2 * d), method="highs")
    assert res.status == 0
    return float(res.fun)


def _lp_depth(b, g) -> float:
    """The largest t <= 1 with b = g x and every x_i >= t (> 0 iff b is interior)."""
    d, k = g.shape
    c = np.concatenate([np.zeros(k), [-1.0]])
    a_eq = np.hstack([g, np.zeros((d, 1))])
    a_ub = np.hstack([-np.eye(k), np.ones((k, 1))])  # t - x_i <= 0
    res = linprog(
        c,
        A_ub=a_ub,
        b_ub=np.zeros(k),
        A_eq=a_eq,
        b_eq=b,
        bounds=[(None, None)] * k + [(None, 1.0)],
        method="highs",
    )
    return -float(res.fun) if res.status == 0 else -np.inf


@pytest.mark.parametrize("seed", range(4))
def test_cone_membership_agrees_with_an_lp_away_from_the_boundary(seed):
    """Random 3- and 4-row problems (the final push's column counts among them): inside by
    a margin (every coefficient >= 1e-4 in some representation) gives True, farther than
    1e-4 outside gives False; the band between is the tolerance's and is skipped."""
    rng = np.random.default_rng(seed)
    checked = 0
    for d in (3, 4):
        for k in (d, d + 2, 1 + 4 * 3, 2 + 4 * 3):
            cols = rng.normal(size=(30, d, k))
            b = rng.normal(size=(30, d))
            got = in_cone(b, cols)
            for n in range(30):
                g = cols[n] / np.linalg.norm(cols[n], axis=0)
                unit = b[n] / np.linalg.norm(b[n])
                if _lp_distance(unit, g) > 1e-4:
                    assert not got[n], (d, k, n)
                elif _lp_depth(unit, g) >= 1e-4:
                    assert got[n], (d, k, n)
                else:
                    continue
                checked += 1
    assert checked > 200


def test_large_plans_are_not_kept():
    """A kept solver process serves many requests: the plans beyond the default options'
    sizes (C(k, 4) grows as k⁴) are built for the call and not kept."""
    before = _cramer_plan.cache_info().currsize
    base, repl, _ = _cramer_plan(40, 4)
    assert len(base) == 91390 and repl.shape == (91390, 4)
    assert _cramer_plan.cache_info().currsize == before
    _cramer_plan(26, 4)
    assert _cramer_plan.cache_info().currsize <= before + 1


def _unit(a):
    a = np.asarray(a, dtype=float)
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def test_force_margin_known_answers():
    """Up allowed, right strong: u = (1, 0) gives c = 1; a strong direction opposite a
    weak one leaves c <= 0; a table cone of ±45° about the vertical and a face pushing at
    30° below the horizontal: the best allowed u is at 45° (the arc's end), c = cos 75°."""
    from jawopt.mechanics.cones import force_margin

    assert force_margin([[[0.0, 1.0]]], [[[1.0, 0.0]]])[0] == pytest.approx(1.0)
    assert force_margin([[[1.0, 0.0]]], [[[-1.0, 0.0]]])[0] <= 0.0
    weak = _unit([[[-1.0, 1.0], [1.0, 1.0]]])
    strong = _unit([[[np.cos(np.radians(-30)), np.sin(np.radians(-30))]]])
    assert force_margin(weak, strong)[0] == pytest.approx(np.cos(np.radians(75)))


@pytest.mark.parametrize("seed", range(40))
def test_force_margin_finds_the_best_direction(seed):
    """Against a search over 20 000 directions: never above the best allowed direction's
    margin, and equal to it whenever it is positive (the case the tests decide on)."""
    from jawopt.mechanics.cones import force_margin

    rng = np.random.default_rng(seed)
    weak = _unit(rng.normal(size=(1, rng.integers(1, 5), 2)) + np.array([0.0, 1.0]))
    strong = _unit(rng.normal(size=(1, rng.integers(1, 7), 2)) + np.array([1.0, 0.0]))
    a = np.linspace(0.0, 2 * np.pi, 20000, endpoint=False)
    u = np.column_stack([np.cos(a), np.sin(a)])
    allowed = (u @ weak[0].T).min(axis=1) >= 0.0
    best = (u @ strong[0].T).min(axis=1)[allowed].max(initial=-np.inf)
    got = force_margin(weak, strong)[0]
    assert got <= best + 1e-3
    if best > 1e-3:
        assert got >= best - 1e-3


def test_regression_force_margin_lost_the_arc_end_to_rounding():
    """A weak direction's normal, the end of the allowed arc, had a rounded dot of −3e-18
    with that direction (after normalising it again), so where the best u is that arc end
    it could count as not allowed (37 wedge-free angles on 16 generated 10-gons went to
    the full test).  One of those frames, as the engine builds its cone edges: the best u
    is the normal of A′'s lower edge, margin 0.74 (it read −0.57)."""
    from jawopt.mechanics.cones import force_margin

    weak = [[[0.17632698070846498, 1.0], [-0.17632698070846498, 1.0],
             [1.014610414567467, 0.04070516892233533],
             [0.9394999318326673, 0.38526754627424364]]]  # fmt: skip
    strong = [[[-0.42146845453915527, 0.9238265778565473],
               [-0.7120180951910436, 0.723962316868966]]]  # fmt: skip
    assert force_margin(weak, strong)[0] == pytest.approx(0.7404995021148766, abs=1e-12)
