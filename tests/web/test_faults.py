"""Faults and limits of the solver processes: a killed worker, a client that goes away, a
full queue.  Loopback only, bounded in time."""

from __future__ import annotations

import json
import os
import signal
import socket
import threading
import time

import pytest
from fastapi.testclient import TestClient

from jawopt.web import ServerConfig, create_app

from ..conftest import ROOT

SLOW = json.loads((ROOT / "instances" / "random-32-gon-seed32.json").read_text(encoding="utf-8"))
SQUARE = json.loads((ROOT / "instances" / "square.json").read_text(encoding="utf-8"))


def _wait(predicate, timeout=20.0):
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.02)


def test_a_killed_worker_fails_its_request_and_the_server_keeps_serving():
    app = create_app(ServerConfig(workers=2, solve_timeout=60))
    solver = app.state.solver
    with TestClient(app) as client:
        out = {}
        t = threading.Thread(
            target=lambda: out.update(r=client.post("/api/design", json={"instance": SLOW}))
        )
        t.start()
        _wait(lambda: solver.running)
        os.kill(next(iter(solver.running)), signal.SIGKILL)
        t.join(timeout=30)
        r = out["r"]
        assert r.status_code == 503
        assert "stopped without an answer" in r.json()["error"]["message"]
        assert client.post("/api/design", json={"instance": SQUARE}).status_code == 200
    assert not solver.running


def test_a_full_queue_answers_503_at_once():
    app = create_app(ServerConfig(workers=1, max_queue=0, solve_timeout=60))
    solver = app.state.solver
    with TestClient(app) as client:
        t = threading.Thread(target=lambda: client.post("/api/design", json={"instance": SLOW}))
        t.start()
        _wait(lambda: solver.running)
        t0 = time.monotonic()
        r = client.post("/api/design", json={"instance": SQUARE})
        assert r.status_code == 503 and "busy" in r.json()["error"]["message"]
        assert time.monotonic() - t0 < 2.0
        for proc in list(solver.running.values()):
            proc.kill()  # end the slow one quickly
        t.join(timeout=30)


def test_a_client_that_goes_away_frees_its_worker(server):
    solver = server.server.config.app.state.solver
    body = json.dumps({"instance": SLOW}).encode()
    s = socket.create_connection(("127.0.0.1", server.port))
    s.sendall(
        b"POST /api/design HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
        + f"Content-Length: {len(body)}\r\n\r\n".encode()
        + body
    )
    _wait(lambda: solver.running)
    t0 = time.monotonic()
    s.close()  # the client hangs up mid-solve (the 32-gon takes several seconds)
    _wait(lambda: not solver.running, timeout=30)
    assert time.monotonic() - t0 < 3.0, time.monotonic() - t0


def _pid_of_next_solve(solver, client, body):
    """Post a design and note the pid of the process that solved it."""
    seen = []
    done = threading.Event()

    def watch():
        while not done.is_set():
            seen.extend(solver.running)
            time.sleep(0.002)

    t = threading.Thread(target=watch)
    t.start()
    try:
        r = client.post("/api/design", json={"instance": body, "top": 1})
    finally:
        done.set()
        t.join()
    return r, set(seen)


@pytest.mark.slow
def test_solver_processes_are_kept_recycled_and_replaced():
    """A solve runs in a kept process (no start per request); after ``recycle`` solves
    the process is replaced; a process that times out is killed and the next request
    gets a new one."""
    slow_start = json.loads(
        (ROOT / "instances" / "random-16-gon-seed16.json").read_text(encoding="utf-8")
    )
    app = create_app(ServerConfig(workers=1, recycle=2, solve_timeout=60, cache_bytes=0))
    solver = app.state.solver
    with TestClient(app) as client:
        pids = []
        for _ in range(3):
            r, seen = _pid_of_next_solve(solver, client, SLOW if not pids else slow_start)
            assert r.status_code == 200 and len(seen) == 1
            pids.append(seen.pop())
        assert pids[0] == pids[1] != pids[2]  # kept for two solves, then replaced
        solver.timeout = 0.05
        r = client.post("/api/design", json={"instance": SLOW})
        assert r.status_code == 504
        assert not any(p.pid == pids[2] and p.is_alive() for p in solver._idle)
        solver.timeout = 60
        r, seen = _pid_of_next_solve(solver, client, slow_start)
        assert r.status_code == 200 and pids[2] not in seen
    assert not solver.running and not solver._idle  # all ended with the server


def test_a_solve_goes_to_the_idle_process_that_last_solved_its_instance():
    """Two solves started together take one process each; afterwards each affinity finds
    its own process again (the last idle one would serve both), one without an affinity
    takes any, and a busy process is never waited for."""
    import asyncio

    from jawopt.web.solver import SolverPool

    pool = SolverPool(concurrent=2)
    pool.start()

    async def scenario():
        a, b = await asyncio.gather(
            pool.run(os.getpid, affinity="a"), pool.run(os.getpid, affinity="b")
        )
        assert a != b
        again = [await pool.run(os.getpid, affinity=k) for k in ("b", "a", "a", "b")]
        assert again == [b, a, a, b]
        assert await pool.run(os.getpid) in (a, b)
        slow = asyncio.ensure_future(pool.run(time.sleep, 0.5, affinity="a"))
        await asyncio.sleep(0.1)  # "a"'s process is busy: another one answers at once
        assert await pool.run(os.getpid, affinity="a") == b
        await slow

    failed = []

    def in_own_loop():  # an earlier test may leave an event loop running in this thread
        try:
            asyncio.run(scenario())
        except BaseException as exc:  # re-raised below, in the test's thread
            failed.append(exc)

    try:
        t = threading.Thread(target=in_own_loop)
        t.start()
        t.join(timeout=60)
    finally:
        pool.close()
    assert not t.is_alive()
    if failed:
        raise failed[0]
