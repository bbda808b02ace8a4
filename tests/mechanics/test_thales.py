"""The existence result for triangles (docs/model.md §8, the paper's §5)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt import Instance, Part
from jawopt.mechanics import TipPair, analyse_toppling, rolling_set


def _apex_inside(r, phi):
    return 0.5 + 0.5 * r * math.cos(phi), 0.5 * r * math.sin(phi)


@settings(max_examples=120, deadline=None, derandomize=True)
@given(
    r=st.floats(0.05, 0.98),
    phi=st.floats(0.05, math.pi - 0.05),
    mu_s=st.floats(0, 1.0),
    mu_t=st.floats(0, 1.0),
    frac=st.floats(0, 1),
)
def test_apex_inside_the_circle_never_topples(r, phi, mu_s, mu_t, frac):
    x3, z3 = _apex_inside(r, phi)
    part = Part.from_vertices([(0, 0), (1, 0), (x3, z3)])
    z_ap = frac * z3  # any pushing-tip height on e_3 (edge 2, apex -> P)
    s = rolling_set(TipPair(part, 2, 1, mu_s, mu_t), 0.0, z_ap)
    # no height of e_2 (edge 1) can start the toppling (the apex itself is not a contact)
    assert s.empty or (s.length <= 1e-9 and s.lo >= z3 - 1e-9)


@settings(max_examples=80, deadline=None, derandomize=True)
@given(x3=st.floats(-0.9, 1.9), z3=st.floats(0.05, 2.5))
def test_apex_well_outside_topples_without_friction(x3, z3):
    value = (x3 - 0.5) ** 2 + z3**2 - 0.25
    if value < 0.05:  # only the apex well outside the circle
        return
    part = Part.from_vertices([(0, 0), (1, 0), (x3, z3)])
    s = rolling_set(TipPair(part, 2, 1, 0.0, 0.0), 0.0, 0.0)
    assert not s.empty and s.length > 0
    # and the lowest height is the foot of the perpendicular from P on e_2 (G_j for μ = 0)
    d = np.array([x3 - 1, z3])
    t = -np.dot(np.array([1.0, 0.0]), d) / np.dot(d, d)
    foot = np.array([1.0, 0.0]) + max(t, 0.0) * d
    assert s.lo == pytest.approx(foot[1], abs=1e-9)


@pytest.mark.parametrize("apex", [(0.5, 0.4), (0.3, 0.3), (0.8, 0.35)])
@pytest.mark.parametrize("epsilon", [0.0, 0.01])
def test_full_engine_reports_the_thales_circle(apex, epsilon):
    inst = Instance(
        vertices=[(0, 0), (1, 0), apex], initial_edge=0, rotation_deg=80, epsilon=epsilon
    )
    report = analyse_toppling(inst)
    assert not report.feasible_pairs
    assert "Thales circle" in report.diagnosis()
