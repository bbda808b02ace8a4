"""POST /api/rotations: the rotation map computed in the solver processes, cached, and
equal to the library's (jawopt.feasible_rotations)."""

from __future__ import annotations

import json
import time

import pytest
from fastapi.testclient import TestClient

from jawopt import feasible_rotations, load_instance_text
from jawopt.rotations import MAP_FORMAT, rotation_map_to_dict
from jawopt.web import ServerConfig, create_app

from ..conftest import ROOT

OBTUSE = json.loads((ROOT / "instances" / "triangle-obtuse.json").read_text(encoding="utf-8"))
PENTAGON = json.loads((ROOT / "instances" / "pentagon-regular.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def client():
    with TestClient(create_app(ServerConfig(workers=2, solve_timeout=60.0))) as c:
        yield c


def test_the_map_is_the_librarys_and_is_cached(client):
    body = {"instance": OBTUSE, "step_deg": 10}
    r = client.post("/api/rotations", json=body)
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["format"] == MAP_FORMAT and data["version"] == 1
    assert data["intervals"] == [] and "Thales" in data["gaps"][0]["diagnosis"]
    inst = load_instance_text(json.dumps(OBTUSE), source="test")
    assert data == json.loads(
        json.dumps(rotation_map_to_dict(feasible_rotations(inst, step_deg=10)))
    )
    hits = client.get("/api/health").json()["cache"]["hits"]
    start = time.perf_counter()
    again = client.post("/api/rotations", json=body)
    assert again.content == r.content and time.perf_counter() - start < 1.0
    assert client.get("/api/health").json()["cache"]["hits"] == hits + 1


def test_a_part_with_designs_gets_intervals_whose_samples_have_designs(client):
    r = client.post(
        "/api/rotations", json={"instance": PENTAGON, "step_deg": 15, "closure": "hull"}
    )
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["intervals"], data["gaps"]
    lo, hi = data["intervals"][-1]["lo_deg"], data["intervals"][-1]["hi_deg"]
    assert data["theta_t_deg"] < lo < 54.0 < hi < data["theta_max_deg"]
    inside = [s for s in data["samples"] if lo <= s["theta_deg"] <= hi]
    assert inside and all(s["found"] and s["objective"] > 0 for s in inside)
    assert data["sampling"]["closure"] == "hull"


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"instance": {**OBTUSE, "vertices": [[0, 0], [1, 0]]}}, "vertices"),
        ({"instance": OBTUSE, "step_deg": 0.01}, "step_deg"),
        ({"instance": OBTUSE, "closure": "lp-cvxpy"}, "closure"),
        ({"instance": OBTUSE, "options": {"max_modules": 2.5}}, "options"),
    ],
)
def test_bad_requests_are_refused_naming_the_field(client, body, field):
    r = client.post("/api/rotations", json=body)
    assert r.status_code == 422
    assert r.json()["error"]["field"] == field


def test_a_client_that_goes_away_stops_the_map_in_every_lane():
    """Two solver processes, two lanes of batches: a client that hangs up mid-map frees
    both within a few seconds, and no further batch starts (the decagon's map takes tens
    of seconds). The hang-up is ended quietly: no traceback in the server's log."""
    import logging
    import socket

    from .conftest import _Server

    logged: list[logging.LogRecord] = []
    catch = logging.Handler(logging.ERROR)
    catch.emit = logged.append  # type: ignore[method-assign]
    s = _Server(ServerConfig(workers=2, solve_timeout=60.0))
    logging.getLogger("uvicorn.error").addHandler(catch)  # after uvicorn set its logging up
    try:
        solver = s.server.config.app.state.solver
        doc = json.loads(
            (ROOT / "instances" / "decagon-irregular.json").read_text(encoding="utf-8")
        )
        body = json.dumps({"instance": doc}).encode()
        conn = socket.create_connection(("127.0.0.1", s.port))
        conn.sendall(
            b"POST /api/rotations HTTP/1.1\r\nHost: 127.0.0.1\r\n"
            b"Content-Type: application/json\r\n"
            + f"Content-Length: {len(body)}\r\n\r\n".encode()
            + body
        )
        deadline = time.monotonic() + 20
        while len(solver.running) < 2:  # both lanes at work
            assert time.monotonic() < deadline, "the map did not start in both processes"
            time.sleep(0.02)
        t0 = time.monotonic()
        conn.close()
        while solver.running:
            assert time.monotonic() - t0 < 3.0, "the map's batches ran on"
            time.sleep(0.02)
        time.sleep(1.0)
        assert not solver.running  # and no batch was started after the hang-up
        assert s.server.config.app.state.cache.stats()["entries"] == 0
        assert not logged, [r.getMessage() for r in logged]
    finally:
        s.stop()
        logging.getLogger("uvicorn.error").removeHandler(catch)
