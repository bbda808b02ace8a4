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
