"""Solves off the event loop, in solver processes, with a time limit.

The solver processes are forked from a preloaded fork server (numpy, scipy and the engine
imported and warmed once) and kept: each solves one request at a time, so a request does
not pay for a process start or for warming a fresh process's memory (about 40 ms of CPU a
design on the reference machine).  A process is replaced after ``recycle`` solves, so
whatever a solve leaves behind (the engine's bounded caches) cannot grow without end.  A
request that times out, whose client goes away, or whose process dies frees exactly its
own process: it is killed, the other requests carry on, and a new process is forked for
the next request.  At most ``concurrent`` solves run at once; up to ``queue`` more wait;
beyond that the server answers 503 at once rather than let requests pile up.

A solve may name an ``affinity`` (the server passes a digest of the instance): it goes to
the idle process that last solved with the same one, when there is one, so a part that
is designed again with other options (top, closure, jaw options) or exported finds the
toppling analysis's answers in that process's memo (10–25 % less CPU per design on
generated 10-gons) — never a wait: when that process is busy another one solves.
"""

from __future__ import annotations

import asyncio
import multiprocessing as mp
from collections.abc import Callable
from typing import Any

__all__ = ["ClientGone", "SolverBusy", "SolverDied", "SolverFailed", "SolverPool", "SolverTimeout"]

_PRELOAD = ["jawopt.web._preload", "jawopt.exports", "jawopt.io"]


class ClientGone(Exception):
    """The client went away before the answer: its solve was stopped (the app ends the
    request quietly; nobody is left to read an answer)."""


class SolverBusy(Exception):
    """Too many solves running and waiting."""


class SolverTimeout(Exception):
    """The solve took longer than the limit (its process was killed)."""


class SolverDied(Exception):
    """The solver process ended without an answer."""


class SolverFailed(Exception):
    """The solve raised an exception (a bug: its type and message are kept)."""


def _worker(conn) -> None:  # pragma: no cover - runs in the solver process
    """A solver process: solve each job the pool sends, one at a time, until told to stop
    (None) or the pool's end of the pipe closes."""
    while True:
        try:
            job = conn.recv()
        except (EOFError, OSError):
            return
        if job is None:
            return
        fn, args = job
        try:
            conn.send((True, fn(*args)))
        except BaseException as exc:
            conn.send((False, f"{type(exc).__name__}: {exc}"))


def _noop() -> None:  # pragma: no cover - runs in the solver process
    pass


class _Worker:
    """One solver process and the pool's end of its pipe."""

    def __init__(self, ctx):
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(target=_worker, args=(child,), daemon=True)
        self.process.start()
        child.close()
        self.solves = 0
        self.affinity: str | None = None  # that of the last solve it finished

    def stop(self, grace: float = 1.0) -> None:
        """End the process: asked to stop, killed if it has not within ``grace`` seconds."""
        try:
            self.conn.send(None)
        except OSError:
            pass
        self.process.join(timeout=grace)
        self.kill()

    def kill(self) -> None:
        if self.process.is_alive():
            self.process.kill()
        self.process.join(timeout=5)
        self.conn.close()


class SolverPool:
    """Runs ``fn(*args)`` in a kept solver process (see the module docstring)."""

    def __init__(
        self, concurrent: int = 2, queue: int = 16, timeout: float = 20.0, recycle: int = 200
    ):
        self.concurrent, self.queue, self.timeout = concurrent, queue, timeout
        self.recycle = recycle
        self._ctx = mp.get_context("forkserver")
        self._ctx.set_forkserver_preload(_PRELOAD)
        self._sem: asyncio.Semaphore | None = None
        self._waiting = 0
        self._idle: list[_Worker] = []
        self.running: dict[int, Any] = {}  # pid -> process while it solves, for tests

    def start(self) -> None:
        """Start the fork server now and wait until it is warm (it imports and warms the
        engine, see :mod:`jawopt.web.warm`, before it forks its first child), and fork the
        solver processes, instead of at the first requests."""
        proc = self._ctx.Process(target=_noop, daemon=True)
        proc.start()
        proc.join()
        while len(self._idle) < self.concurrent:
            self._idle.append(_Worker(self._ctx))

    def close(self) -> None:
        """End every solver process (the running ones are killed)."""
        for proc in list(self.running.values()):
            proc.kill()
        while self._idle:
            self._idle.pop().stop()

    async def run(
        self, fn: Callable[..., Any], *args, disconnected=None, affinity: str | None = None
    ) -> Any:
        """The result of ``fn(*args)``; ``disconnected`` (an async callable) is polled and
        the solve cancelled when it says the client has gone; ``affinity``: see the module
        docstring."""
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
            return await self._run_one(fn, args, disconnected, affinity)
        finally:
            self._sem.release()

    def _take_idle(self, affinity: str | None) -> _Worker | None:
        """The idle process that last solved with ``affinity``, else the last one idle."""
        if not self._idle:
            return None
        same = [k for k, w in enumerate(self._idle) if w.affinity == affinity]
        return self._idle.pop(same[-1] if affinity is not None and same else -1)

    async def _run_one(self, fn, args, disconnected, affinity):
        loop = asyncio.get_running_loop()
        worker = self._take_idle(affinity)
        if worker is None or not worker.process.is_alive():
            if worker is not None:
                worker.kill()
            worker = await loop.run_in_executor(None, _Worker, self._ctx)
        proc, conn = worker.process, worker.conn
        self.running[proc.pid] = proc
        keep = False
        ready = asyncio.Event()
        loop.add_reader(conn.fileno(), ready.set)
        try:
            try:
                await loop.run_in_executor(None, conn.send, (fn, args))
            except OSError:
                raise SolverDied(
                    "the solver process stopped before it took the request "
                    f"(exit code {proc.exitcode})"
                ) from None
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
                    raise ClientGone("the client went away")
            try:
                ok, value = conn.recv()
            except (EOFError, OSError):
                proc.join(timeout=5)
                raise SolverDied(
                    f"the solver process stopped without an answer (exit code {proc.exitcode})"
                ) from None
            keep = True
            if affinity is not None:
                worker.affinity = affinity
            if not ok:
                raise SolverFailed(value)
            return value
        finally:
            loop.remove_reader(conn.fileno())
            self.running.pop(proc.pid, None)
            worker.solves += 1
            if keep and proc.is_alive() and worker.solves < self.recycle:
                self._idle.append(worker)
            else:  # killed mid-solve, timed out, abandoned, dead, or due for replacement
                await loop.run_in_executor(None, worker.stop if keep else worker.kill)
