"""Solves off the event loop, one process per request, with a time limit.

Each solve runs in its own process forked from a preloaded fork server (numpy, scipy and
the engine imported once), so a request that times out, whose client goes away, or whose
process dies frees exactly its own worker: the process is killed, the other requests carry
on.  At most ``concurrent`` solves run at once; up to ``queue`` more wait; beyond that the
server answers 503 at once rather than let requests pile up.
"""

from __future__ import annotations

import asyncio
import multiprocessing as mp
from collections.abc import Callable
from typing import Any

__all__ = ["SolverBusy", "SolverDied", "SolverFailed", "SolverPool", "SolverTimeout"]

_PRELOAD = ["jawopt.web.warm", "jawopt.exports", "jawopt.io"]


class SolverBusy(Exception):
    """Too many solves running and waiting."""


class SolverTimeout(Exception):
    """The solve took longer than the limit (its process was killed)."""


class SolverDied(Exception):
    """The solver process ended without an answer."""


class SolverFailed(Exception):
    """The solve raised an exception (a bug: its type and message are kept)."""


def _child(conn, fn, args) -> None:  # pragma: no cover - runs in the solver process
    try:
        conn.send((True, fn(*args)))
    except BaseException as exc:
        conn.send((False, f"{type(exc).__name__}: {exc}"))
    finally:
        conn.close()


def _noop() -> None:  # pragma: no cover - runs in the solver process
    pass


class SolverPool:
    """Runs ``fn(*args)`` in a fresh process per call (see the module docstring)."""

    def __init__(self, concurrent: int = 2, queue: int = 16, timeout: float = 20.0):
        self.concurrent, self.queue, self.timeout = concurrent, queue, timeout
        self._ctx = mp.get_context("forkserver")
        self._ctx.set_forkserver_preload(_PRELOAD)
        self._sem: asyncio.Semaphore | None = None
        self._waiting = 0
        self.running: dict[int, Any] = {}  # pid -> process, for tests and monitoring

    def start(self) -> None:
        """Start the fork server now and wait until it is warm (it imports and warms the
        engine, see :mod:`jawopt.web.warm`, before it forks its first child), instead of
        at the first request."""
        proc = self._ctx.Process(target=_noop, daemon=True)
        proc.start()
        proc.join()

    async def run(self, fn: Callable[..., Any], *args, disconnected=None) -> Any:
        """The result of ``fn(*args)``; ``disconnected`` (an async callable) is polled and
        the solve cancelled when it says the client has gone."""
        if self._sem is None:
            self._sem = asyncio.Semaphore(self.concurrent)
        if self._sem.locked() and self._waiting >= self.queue:
            raise SolverBusy(
                f"{self.concurrent} solves are running and {self._waiting} waiting (the "
                "server's limit); try again shortly"
            )
        self._waiting += 1
        try:
            await self._sem.acquire()
        finally:
            self._waiting -= 1
        try:
            return await self._run_one(fn, args, disconnected)
        finally:
            self._sem.release()

    async def _run_one(self, fn, args, disconnected):
        loop = asyncio.get_running_loop()
        parent, child = self._ctx.Pipe(duplex=False)
        proc = self._ctx.Process(target=_child, args=(child, fn, args), daemon=True)
        await loop.run_in_executor(None, proc.start)
        child.close()
        self.running[proc.pid] = proc
        ready = asyncio.Event()
        loop.add_reader(parent.fileno(), ready.set)
        try:
            deadline = loop.time() + self.timeout
            while not ready.is_set():
                left = deadline - loop.time()
                if left <= 0:
                    raise SolverTimeout(f"no answer within {self.timeout:g} s")
                try:
                    await asyncio.wait_for(ready.wait(), timeout=min(left, 0.25))
                except TimeoutError:
                    pass
                if disconnected is not None and not ready.is_set() and await disconnected():
                    raise asyncio.CancelledError("the client went away")
            try:
                ok, value = parent.recv()
            except EOFError:
                proc.join(timeout=5)
                raise SolverDied(
                    f"the solver process stopped without an answer (exit code {proc.exitcode})"
                ) from None
            if not ok:
                raise SolverFailed(value)
            return value
        finally:
            loop.remove_reader(parent.fileno())
            parent.close()
            if proc.is_alive():
                proc.kill()
            await loop.run_in_executor(None, proc.join, 5)
            self.running.pop(proc.pid, None)
