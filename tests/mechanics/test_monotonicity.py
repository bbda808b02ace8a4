"""Friction monotonicity claims of docs/model.md §4.3 and docs/mechanics.md, and the LP backend."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt import Part
from jawopt.mechanics import (
    FeasibilityOptions,
    TipPair,
    pinch_set,
    rolling_set,
    tip_heights_at,
    wedge_set,
)
from jawopt.mechanics.agreement import random_configuration
from jawopt.mechanics.contacts import tip_angle_range
from jawopt.mechanics.phases import rest_possible_fast

MU = math.tan(math.radians(10))


def _with(pair, **kw):
    return TipPair(pair.part, pair.i, pair.j, kw.get("mu_s", pair.mu_s), kw.get("mu_t", pair.mu_t))


def _subset(a, b, tol=1e-7):
    return a.subtract(b).length <= tol


@pytest.mark.slow
@settings(max_examples=120, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**32 - 1), extra=st.floats(0.01, 0.5))
def test_full_cone_sets_grow_with_friction(seed, extra):
    cfg = random_configuration(np.random.default_rng(seed))
    p, th, z = cfg.pair, cfg.theta, cfg.z_ap
    more_t = _with(p, mu_t=p.mu_t + extra)
    more_s = _with(p, mu_s=p.mu_s + extra)
    assert _subset(wedge_set(p, th, z), wedge_set(more_t, th, z))
    assert _subset(wedge_set(p, th, z), wedge_set(more_s, th, z))
    assert _subset(pinch_set(p, th, z), pinch_set(more_t, th, z))
    assert pinch_set(p, th, z).spans == pinch_set(more_s, th, z).spans  # no table force
    thetas = np.linspace(0, 1.5, 16)
    assert np.all(rest_possible_fast(p, thetas, z) <= rest_possible_fast(more_t, thetas, z))
    assert np.all(rest_possible_fast(p, thetas, z) <= rest_possible_fast(more_s, thetas, z))


@settings(max_examples=150, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**32 - 1), extra=st.floats(0.01, 0.5))
def test_h_monotone_in_mu_s(seed, extra):
    """H is non-decreasing in μ_s (docs/model.md §4.3, the paper's μ_s* = μ_s,max) for every tip
    edge a design can use.  Not for A on the lifting support edge e_0 (a right-chain edge
    only for θ > 0, never a toppling edge since e_j must face the right jaw at θ = 0): there
    seed 19116 moves H down from 1.4e-4 to 9.3e-5 when μ_s rises by 0.5."""
    cfg = random_configuration(np.random.default_rng(seed))
    p, th, z = cfg.pair, cfg.theta, cfg.z_ap
    if p.j == 0:
        return
    lo, hi = rolling_set(p, th, z).lo, rolling_set(_with(p, mu_s=p.mu_s + extra), th, z).lo
    assert hi >= lo - 1e-9 or math.isinf(lo)


def test_h_is_not_monotone_in_mu_t():
    """Some configuration has H rising and another falling with μ_t: it must be sampled."""
    rng = np.random.default_rng(7)
    up = down = False
    for _ in range(400):
        cfg = random_configuration(rng)
        p = _with(cfg.pair, mu_t=0.05)
        h0 = rolling_set(p, cfg.theta, cfg.z_ap).lo
        h1 = rolling_set(_with(p, mu_t=0.4), cfg.theta, cfg.z_ap).lo
        if math.isfinite(h0) and math.isfinite(h1):
            up |= h1 > h0 + 1e-6
            down |= h1 < h0 - 1e-6
        if up and down:
            break
    assert up and down


@pytest.mark.slow
def test_lp_backend_agrees_with_the_closed_forms():
    sq = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    kw = dict(epsilon=0.01, mu_s_max=MU, mu_t_min=MU, mu_t_max=MU)
    opts = dict(theta_step=math.radians(9), refine=False, rest_step=math.radians(1.5))
    fast = tip_heights_at(
        sq, 3, 1, math.radians(60), 0.02, options=FeasibilityOptions(**opts), **kw
    )
    slow = tip_heights_at(
        sq, 3, 1, math.radians(60), 0.02, options=FeasibilityOptions(backend="lp", **opts), **kw
    )
    assert fast.theta_f == pytest.approx(slow.theta_f, abs=1e-6)
    assert len(fast.z_a) == len(slow.z_a) == 1
    assert fast.z_a.lo == pytest.approx(slow.z_a.lo, abs=1e-6)
    assert fast.z_a.hi == pytest.approx(slow.z_a.hi, abs=1e-6)
    with pytest.raises(ValueError, match="backend"):
        FeasibilityOptions(backend="simplex")


def test_tip_angle_range_on_the_square():
    """A tip at height z on the square's left face leaves it when the face's top, at
    height cos θ, drops below z: θ_leave = arccos(z) (ε = 0)."""
    sq = Part.from_vertices([(0, 0), (1, 0), (1, 1), (0, 1)])
    a, b = tip_angle_range(sq, 3, 0.6, 0.0, math.radians(89))
    assert a == 0 and b == pytest.approx(math.acos(0.6), abs=1e-9)
    assert tip_angle_range(sq, 3, 0.6, 0.0, 0.5) == (0.0, 0.5)
    assert tip_angle_range(sq, 3, 1.5, 0.0, 1.0) is None
