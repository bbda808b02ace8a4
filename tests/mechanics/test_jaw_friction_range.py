"""A jaw friction range: each sampled μ_t's rolling set binds up to that friction's own
θ_f (docs/model.md §3.2, §4.3).  Past it the part leaves the toppling tip and falls at
that friction while the jaws drive on to the largest θ_f, so its rolling set (which
empties there, N_A reaching 0) no longer binds."""

from __future__ import annotations

import math

import pytest

import jawopt
from jawopt.design import design_jaws
from jawopt.instance import Friction
from jawopt.mechanics.feasible import tip_heights_at

DATA = jawopt.__file__.rsplit("/src/", 1)[0] + "/instances"


def _hexagon():
    return jawopt.load_instance(f"{DATA}/hexagon-regular.json")


def test_a_range_is_not_more_than_its_ends_require():
    """The regular hexagon's pair e_5/e_1 (canonical 5, 1) at z_A′ = 0.1732: each jaw
    friction alone gives z_A in about [10.3, 17.15], and the range 8°–10° must give a
    non-empty subset of their intersection (it gave ∅ when 8°'s rolling set was asked
    for up to 10°'s θ_f, past 8°'s own: "H is above the edge")."""
    part = _hexagon().canonical
    t = lambda d: math.tan(math.radians(d))  # noqa: E731
    kw = dict(epsilon=0.2, mu_s_max=t(10))
    th_d = math.radians(45)
    alone = [
        tip_heights_at(part, 5, 1, th_d, 0.1732, mu_t_min=t(m), mu_t_max=t(m), **kw)
        for m in (8, 10)
    ]
    both = tip_heights_at(part, 5, 1, th_d, 0.1732, mu_t_min=t(8), mu_t_max=t(10), **kw)
    assert all(not a.z_a.empty for a in alone)
    assert not both.z_a.empty
    common = alone[0].z_a.intersect(alone[1].z_a)
    assert both.z_a.subtract(common).length <= 1e-9
    assert both.z_a.length >= 0.9 * common.length  # not a sliver
    assert both.theta_f == pytest.approx(max(a.theta_f for a in alone))


@pytest.mark.parametrize("jaw", [(8, 12), (5, 15)])
def test_bundled_designs_survive_a_jaw_friction_range(jaw):
    inst = _hexagon()
    ranged = inst.replace(friction=Friction.from_degrees(10, *jaw, 2))
    result = design_jaws(ranged, top=1)
    assert result.found, result.diagnosis()


def test_one_jaw_friction_is_unchanged():
    """With one μ_t value nothing changes (no per-friction ends are computed)."""
    part = _hexagon().canonical
    mu = math.tan(math.radians(10))
    a = tip_heights_at(part, 5, 1, math.radians(45), 0.1732, mu_s_max=mu, mu_t_min=mu, mu_t_max=mu)
    assert not a.z_a.empty
