"""The final push is checked where it happens (docs/model.md §3.4, "Where the push happens").

The left jaw pushes the part along the table alone only after the part has left the
toppling tip, i.e. at the table frictions where θ_f(μ_s) < θ_d.  The push is checked at the
largest of them (``HeightSample.push_friction``, ``Design.push_friction``), not at μ_s,max
for every design: that refused designs that reach θ_d on both tips at μ_s,max, and the
simulation passed every one of them (28 (part, θ_d) of generated parts 0–59).
"""

from __future__ import annotations

import math

import pytest

from jawopt.design import design_jaws
from jawopt.design.grasp import GraspCache
from jawopt.generate import random_instance
from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.phases import final_push, rest_windows
from jawopt.mechanics.sequence import Fall


def _theta_f(part, pair, z_ap, mu_s, mu_t, theta_d):
    w = rest_windows(TipPair(part, *pair, mu_s, mu_t), z_ap, max(theta_d, 0) + math.radians(1))
    return w.theta_f


@pytest.fixture(scope="module")
def heptagon():
    """A generated heptagon at a quarter of its rotation range: at μ_s,max the drive
    carries the part to θ_d on both tips; only on a table below μ_s ≈ 0.056 does it leave
    the toppling tip first."""
    inst = random_instance(7, seed=1004, rotation_fraction=0.25)
    return inst, design_jaws(inst, top=1)


def test_the_push_is_checked_at_the_largest_table_friction_at_which_the_part_falls(heptagon):
    inst, result = heptagon
    assert result.found
    d = result.designs[0]
    f = inst.friction
    assert d.push_friction is not None and f.mu_s_min < d.push_friction < f.mu_s_max
    part, theta_d = result.report.part, result.report.theta_d
    canon = {result.report.label(k): k for k in range(part.n)}
    pair = (canon[d.pair[0]], canon[d.pair[1]])
    step = (f.mu_s_max - f.mu_s_min) / 2**Fall.bisections
    # above it the part reaches θ_d on both tips at both jaw corners; a step below it
    # falls at one of them (the bisection's high side, within one step)
    for mu_t in (f.mu_t_min, f.mu_t_max):
        assert _theta_f(part, pair, d.z_ap, d.push_friction + 1e-9, mu_t, theta_d) >= theta_d
    assert any(
        _theta_f(part, pair, d.z_ap, d.push_friction - step, mu_t, theta_d) < theta_d
        for mu_t in (f.mu_t_min, f.mu_t_max)
    )
    assert any("only on a table with μ_s <" in n for n in d.notes)


def test_at_the_top_of_the_table_range_the_old_check_refused_the_design(heptagon):
    """At μ_s,max its left faces cannot slide the part — but nothing pushes it there."""
    inst, result = heptagon
    d = result.designs[0]
    part, theta_d = result.report.part, result.report.theta_d
    f = inst.friction
    points, normals = GraspCache(part, theta_d, f, "lp").faces(_left_profile(result, d))

    def push(mu_s):
        return final_push(
            part,
            theta_d,
            points,
            normals,
            mu_s_max=mu_s,
            mu_t_min=f.mu_t_min,
            mu_t_max=f.mu_t_max,
        )

    at_max = push(f.mu_s_max)
    assert at_max is not None and at_max.what == "no-sliding"
    at_fall = push(d.push_friction)
    assert at_fall is None


def _left_profile(result, d):
    """The design's left profile in the canonical frame (the design's modules carry the
    user's edge numbers)."""
    import dataclasses

    from jawopt.design.graph import Profile

    canon = {result.report.label(k): k for k in range(result.report.part.n)}
    segs = tuple(dataclasses.replace(m, edge=canon[m.edge]) for m in d.left)
    return Profile(segs, sum(m.length for m in segs))


def test_a_part_that_never_falls_has_no_final_push_and_no_lean():
    """A generated 10-gon whose part reaches θ_d on both tips even at μ_s,min: no push
    (push_friction None), no lean on the left jaw, so certified for the whole range."""
    inst = random_instance(10, seed=1007, rotation_fraction=0.5)
    result = design_jaws(inst, top=1)
    d = result.designs[0]
    assert d.push_friction is None
    assert d.certified and d.table_range == (inst.friction.mu_s_min, inst.friction.mu_s_max)
    assert d.lean_friction == 0.0
    assert any(n.startswith("no final push:") for n in d.notes)


def test_a_part_that_falls_at_the_top_of_the_range_is_pushed_there():
    from jawopt import load_instance

    from ..conftest import ROOT

    inst = load_instance(ROOT / "instances" / "hexagon-regular.json")
    result = design_jaws(inst, top=1)
    d = result.designs[0]
    assert d.theta_f < result.report.theta_d  # it falls at μ_s,max
    assert d.push_friction == inst.friction.mu_s_max


@pytest.mark.slow
def test_the_design_the_old_check_refused_passes_the_simulation(heptagon):
    from jawopt.simulate import simulate_corners

    inst, result = heptagon
    runs = simulate_corners(result, inst, 0)
    assert runs and all(r.passed for r in runs), [(r.corner, r.reason) for r in runs]
