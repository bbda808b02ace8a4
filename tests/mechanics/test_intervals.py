from __future__ import annotations

import math

import numpy as np
import pytest

from jawopt.mechanics import Intervals
from jawopt.mechanics.intervals import cells_where


def test_normalisation_and_operations():
    a = Intervals.of((2, 3), (0, 1), (0.5, 1.5))
    assert a.spans == ((0, 1.5), (2, 3))
    assert a.lo == 0 and a.hi == 3 and a.length == pytest.approx(2.5)
    assert a.contains(2.5) and not a.contains(1.8)
    assert a.union(Intervals.of((1.5, 2))).spans == ((0, 3),)
    assert a.intersect(Intervals.of((1, 2.5))).spans == ((1, 1.5), (2, 2.5))
    assert a.subtract(Intervals.of((1, 2.5))).spans == ((0, 1), (2.5, 3))
    assert a.widest() == (0, 1.5)
    assert Intervals().empty and Intervals().lo == math.inf and Intervals().hi == -math.inf
    assert str(Intervals()) == "∅"


def test_cells_where_is_exact_at_critical_values():
    pred = lambda s: (s >= 0.3) & (s <= 0.7)  # noqa: E731
    out = cells_where(pred, 0.0, 1.0, [0.3, 0.7])
    assert out.spans == ((0.3, 0.7),)
    # an isolated feasible point survives
    out = cells_where(lambda s: np.isclose(s, 0.5), 0.0, 1.0, [0.5])
    assert out.spans == ((0.5, 0.5),)
    assert cells_where(pred, 1.0, 0.0, []).empty
