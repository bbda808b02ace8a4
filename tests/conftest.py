from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

# Every property test runs the same examples on every run and machine (tests must be
# deterministic); a failure hypothesis finds becomes a named regression test.  A longer
# fuzzing campaign, outside the suite: JAWOPT_FUZZ_SCALE=k multiplies the fuzz tests'
# example counts, JAWOPT_FUZZ_RANDOM=1 draws new examples each run (docs/testing.md).
FUZZ_SCALE = float(os.environ.get("JAWOPT_FUZZ_SCALE", "1"))
FUZZ_RANDOM = os.environ.get("JAWOPT_FUZZ_RANDOM", "") == "1"
settings.register_profile("jawopt", derandomize=not FUZZ_RANDOM, database=None)
settings.load_profile("jawopt")


def fuzz_settings(examples: int, **kwargs) -> settings:
    """Settings of a fuzz test with ``examples`` cases (scaled by JAWOPT_FUZZ_SCALE),
    derandomised unless JAWOPT_FUZZ_RANDOM=1, no deadline."""
    return settings(
        max_examples=max(1, round(examples * FUZZ_SCALE)),
        deadline=None,
        derandomize=not FUZZ_RANDOM,
        **kwargs,
    )


ROOT = Path(__file__).resolve().parent.parent
INSTANCES = sorted((ROOT / "instances").glob("*.json"))


@pytest.fixture(scope="session")
def instance_paths() -> list[Path]:
    return INSTANCES


UNIT_SQUARE = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]


@pytest.fixture
def crossing_allowed(monkeypatch):
    """The engine as it was before 2026-12-22 — the right jaw closing a part size past the
    motion's last when its tip misses the part at θ_d, and no check that the jaws do not
    cross — for tests of something else on the pentagon house, whose design then passes
    its right tip 16.6 through the left jaw's plate
    (tests/design/test_engine.py::test_a_design_whose_jaws_would_cross_is_dropped)."""
    import math

    import jawopt.design.engine as engine
    from jawopt.design.search import PairSearch

    monkeypatch.setattr(engine, "_jaws_cross", lambda *args: None)
    monkeypatch.setattr(PairSearch, "_left_plate_bound", lambda self, m, x: -math.inf)
