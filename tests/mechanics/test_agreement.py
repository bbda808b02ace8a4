"""The closed forms agree with the contact-mode LPs on random convex parts (docs/model.md §4.2)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt.mechanics.agreement import AgreementStats, check_configuration, random_configuration


@pytest.mark.slow
@settings(max_examples=250, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**32 - 1))
def test_closed_forms_agree_with_the_lps(seed):
    stats = AgreementStats.empty()
    check_configuration(random_configuration(np.random.default_rng(seed)), stats)
    for name, bad in stats.disagreements.items():
        assert not bad, (name, bad[0])


def test_agreement_covers_the_hard_cases():
    """The random cases include every slip situation the literal construction gets wrong."""
    rng = np.random.default_rng(12345)
    seen = set()
    for _ in range(200):
        cfg = random_configuration(rng)
        pair = cfg.pair
        from jawopt.mechanics.contacts import edge_at

        ei = edge_at(pair.part, pair.i, cfg.theta)
        x_ap = ei.point_at_height(cfg.z_ap)[0]
        seen.add("x_A' > 0" if x_ap > 1e-9 else "x_A' < 0" if x_ap < -1e-9 else "A' sticks")
        if pair.i != pair.part.n - 1:
            seen.add("A' on an edge not incident to P")
        if pair.mu_s == 0 or pair.mu_t == 0:
            seen.add("frictionless contact")
    assert {
        "x_A' > 0",
        "x_A' < 0",
        "A' sticks",
        "A' on an edge not incident to P",
        "frictionless contact",
    } <= seen
