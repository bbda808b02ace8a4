"""The pushing margin: the rear support v_1 keeps a stated share of the weight while the
part is pushed along the table (docs/model.md §3.1), closed form vs the contact-mode LPs
and a hand-checked rectangle."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from jawopt.mechanics.functions import TipPair
from jawopt.mechanics.heights import FeasibilityOptions
from jawopt.mechanics.modes import pushing_modes
from jawopt.mechanics.phases import pushing_safe_set, rear_share
from jawopt.part import Part

MU = math.tan(math.radians(10))


def rect(w: float, h: float) -> Part:
    return Part.from_vertices([(0, 0), (w, 0), (w, h), (0, h)])


def tri(ax: float, az: float) -> Part:
    return Part.from_vertices([(0, 0), (1, 0), (ax, az)])


def _limit(w: float, c_x: float, share: float, mu_s: float, mu_t: float) -> float:
    """The highest safe A′ on a vertical left face: v_1's largest normal force is
    g − (c_x + z μ_s g)/L with g = 1/(1 − μ_s μ_t) (A′'s friction pointing down), and it
    must be >= share."""
    return (w - (share * w + c_x) * (1 - mu_s * mu_t)) / mu_s


@pytest.mark.parametrize("share", [0.0, 0.1, 0.3])
@pytest.mark.parametrize(("mu_s", "mu_t"), [(MU, MU), (MU, 0.0), (0.3, 0.5)])
def test_rectangle_limit_in_closed_form(share, mu_s, mu_t):
    part = rect(1, 4)
    safe, fails = pushing_safe_set(TipPair(part, 3, 1, mu_s, mu_t, rear_share=share))
    assert safe.lo == pytest.approx(0.0)
    assert safe.hi == pytest.approx(_limit(1.0, 0.5, share, mu_s, mu_t), abs=1e-9)
    if share > 0:  # the margin, not premature rolling, ends the safe heights
        assert fails["no sliding"].lo == pytest.approx(safe.hi, abs=1e-9)


@pytest.mark.parametrize("z", [0.2, 1.0, 2.0, 2.8])
def test_rear_share_at_a_height_in_closed_form(z):
    part = rect(1, 4)
    g = 1 / (1 - MU * MU)
    want = g - (0.5 + z * MU * g) / 1.0
    got = rear_share(TipPair(part, 3, 1, MU, MU), z)
    assert got == pytest.approx(max(want, 0.0) if want >= 0 else -1.0, abs=1e-9)


def test_rear_share_grows_no_safe_height():
    """A larger margin only removes heights."""
    part = tri(0.3, 1.5)
    sets = [
        pushing_safe_set(TipPair(part, 2, 1, MU, MU, rear_share=s))[0] for s in (0, 0.1, 0.2, 0.4)
    ]
    for a, b in itertools.pairwise(sets):
        assert b.subtract(a).length <= 1e-9


@pytest.mark.parametrize(
    ("part", "i"),
    [(rect(1, 4), 3), (rect(2, 1), 3), (tri(0.3, 1.5), 2), (tri(-0.2, 1.0), 2), (tri(0.6, 2.5), 2)],
)
@pytest.mark.parametrize("share", [0.1, 0.25])
def test_closed_form_agrees_with_the_lps(part, i, share):
    pair = TipPair(part, i, 1, MU, MU, rear_share=share)
    safe, _ = pushing_safe_set(pair)
    ends = [z for span in safe.spans for z in span]
    checked = 0
    for z in np.linspace(0.0, float(max(part.vertices[:, 1])), 31)[1:-1]:
        if any(abs(z - e) < 1e-6 for e in ends):
            continue  # at a set's end the two answers may round either way
        m = pushing_modes(pair, float(z))
        lp = (
            m["sliding"].possible
            and not m["premature rolling"].possible
            and not m["jamming"].possible
        )
        assert lp == safe.contains(float(z)), (z, safe)
        checked += 1
    assert checked >= 25


def test_the_option_reaches_the_analysis_and_is_checked():
    with pytest.raises(Exception, match="push_rear_share"):
        FeasibilityOptions(push_rear_share=1.0)
    with pytest.raises(Exception, match="rear_share"):
        TipPair(rect(1, 1), 3, 1, MU, MU, rear_share=-0.1)
