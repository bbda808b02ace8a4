from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

# Every property test runs the same examples on every run and machine (tests must be
# deterministic); a failure hypothesis finds becomes a named regression test.
settings.register_profile("jawopt", derandomize=True, database=None)
settings.load_profile("jawopt")

ROOT = Path(__file__).resolve().parent.parent
INSTANCES = sorted((ROOT / "instances").glob("*.json"))


@pytest.fixture(scope="session")
def instance_paths() -> list[Path]:
    return INSTANCES


UNIT_SQUARE = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
