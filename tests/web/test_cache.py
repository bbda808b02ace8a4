"""The server's result cache: repeated designs and exports of a known design are not
solved again, the answers are those of solving again, and the memory is bounded."""

from __future__ import annotations

import json

import pytest
from fastapi.testclient import TestClient
from hypothesis import given, settings
from hypothesis import strategies as st

from jawopt.web import ServerConfig, create_app
from jawopt.web.cache import CachedResult, ResultCache, request_key

from ..conftest import ROOT

# an instance with designs
HEXAGON = json.loads((ROOT / "instances" / "hexagon-regular.json").read_text(encoding="utf-8"))
NONE = json.loads((ROOT / "instances" / "triangle-obtuse.json").read_text(encoding="utf-8"))


def _counting(app) -> list[str]:
    """The names of the functions the app's solver runs, in order."""
    solver, calls = app.state.solver, []
    run = solver.run

    async def counted(fn, *args, **kwargs):
        calls.append(fn.__name__)
        return await run(fn, *args, **kwargs)

    solver.run = counted
    return calls


def test_a_repeated_design_is_answered_from_memory_with_the_same_bytes():
    app = create_app(ServerConfig(workers=1))
    calls = _counting(app)
    with TestClient(app) as c:
        first = c.post("/api/design", json={"instance": HEXAGON})
        reordered = dict(reversed(list(HEXAGON.items())))  # key order does not matter
        second = c.post("/api/design", json={"instance": reordered})
        third = c.post("/api/design", json={"instance": HEXAGON, "top": 2})  # another request
        stats = c.get("/api/health").json()["cache"]
    assert first.status_code == second.status_code == third.status_code == 200
    assert second.content == first.content and second.headers["content-type"] == "application/json"
    assert calls == ["_solve", "_solve"]
    assert stats["hits"] == 1 and stats["entries"] == 2 and 0 < stats["bytes"] <= stats["max_bytes"]


@pytest.mark.slow
def test_export_of_a_designed_instance_only_makes_the_file_and_matches_a_fresh_solve():
    app = create_app(ServerConfig(workers=1))
    calls = _counting(app)
    with TestClient(app) as c, TestClient(create_app(ServerConfig(cache_bytes=0))) as fresh:
        assert c.post("/api/design", json={"instance": HEXAGON}).status_code == 200
        for fmt in ("dxf", "stl", "svg"):
            body = {"instance": HEXAGON, "format": fmt}
            cached, solved = c.post("/api/export", json=body), fresh.post("/api/export", json=body)
            assert cached.status_code == solved.status_code == 200
            assert cached.content == solved.content, fmt
        assert fresh.app.state.cache.stats()["entries"] == 0  # a disabled cache keeps nothing
        # an export first, then the design: the design's answer is computed, not empty
        exported = c.post("/api/export", json={"instance": NONE, "format": "dxf"})
        designed = c.post("/api/design", json={"instance": NONE})
    assert calls == ["_solve", *["_export_cached"] * 3, "_export", "_solve"]
    assert exported.status_code == 422 and "no design" in exported.json()["error"]["message"]
    assert designed.status_code == 200 and designed.json()["result"]["designs"] == []


def test_request_key_sees_every_value_but_not_the_key_order():
    doc = {"vertices": [[0, 0], [1, 0], [0, 1]], "rotation_deg": 10}
    same = {"rotation_deg": 10, "vertices": [[0, 0], [1, 0], [0, 1]]}
    assert request_key(doc, 5, "lp", {}) == request_key(same, 5, "lp", {})
    other = dict(doc, rotation_deg=10.5)
    keys = {
        request_key(doc, 5, "lp", {}),
        request_key(other, 5, "lp", {}),
        request_key(doc, 4, "lp", {}),
        request_key(doc, 5, "hull", {}),
        request_key(doc, 5, "lp", {"min_gap": 1.0}),
    }
    assert len(keys) == 5


@settings(max_examples=200, deadline=None, derandomize=True)
@given(
    st.integers(0, 100),
    st.lists(st.tuples(st.integers(0, 9), st.integers(0, 60), st.booleans()), max_size=40),
)
def test_cache_stays_within_its_bytes_and_drops_the_least_recently_used(limit, ops):
    cache, model = ResultCache(limit), {}  # model: key -> size, in recency order
    for key, size, read in ops:
        k = str(key)
        if read:
            got = cache.get(k)
            assert (got is not None) == (k in model)
            if k in model:
                model[k] = model.pop(k)
            continue
        cache.put(k, CachedResult(b"x" * size, b""))
        model.pop(k, None)
        if size <= limit:
            while model and sum(model.values()) + size > limit:
                model.pop(next(iter(model)))
            model[k] = size
        assert cache.bytes == sum(model.values()) <= limit
        assert len(cache) == len(model)
