from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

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


_ENDS = st.sampled_from([0.0, -0.0, 1.0, 2.5, -3.0]) | st.floats(-5, 5)


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 5), st.lists(st.tuples(st.integers(0, 4), _ENDS, _ENDS), max_size=30))
def test_many_sets_at_once_equal_one_from_spans_each(count, spans):
    """The batched normalisation (the geometric functions build every angle's set with
    it) gives each set exactly what from_spans gives its spans alone, ties and signed
    zeros included."""
    spans = [(k % count, a, b) for k, a, b in spans]
    got = Intervals.many_from_spans(
        count, [k for k, _, _ in spans], [a for _, a, _ in spans], [b for _, _, b in spans]
    )
    want = [Intervals.from_spans([(a, b) for k, a, b in spans if k == q]) for q in range(count)]
    assert got == want
    assert [[str(x) for x in s] for s in got] == [[str(x) for x in s] for s in want]


def test_cells_where_is_exact_at_critical_values():
    pred = lambda s: (s >= 0.3) & (s <= 0.7)  # noqa: E731
    out = cells_where(pred, 0.0, 1.0, [0.3, 0.7])
    assert out.spans == ((0.3, 0.7),)
    # an isolated feasible point survives
    out = cells_where(lambda s: np.isclose(s, 0.5), 0.0, 1.0, [0.5])
    assert out.spans == ((0.5, 0.5),)
    assert cells_where(pred, 1.0, 0.0, []).empty
