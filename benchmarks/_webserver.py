"""A `jawopt serve` process on a free loopback port, for the web benchmarks, and what the
soak run watches of it: resident memory, open file descriptors and threads per process."""

from __future__ import annotations

import contextlib
import json
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

__all__ = ["post_design", "process_stats", "serve"]


@contextlib.contextmanager
def serve(*extra: str):
    """Start the server, wait for /api/health, yield (process, base URL); stop it after."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    url = f"http://127.0.0.1:{port}"
    server = subprocess.Popen(
        [sys.executable, "-m", "jawopt", "serve", "--port", str(port), *extra],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        for _ in range(400):
            try:
                urllib.request.urlopen(url + "/api/health", timeout=1).read()
                break
            except OSError:
                if server.poll() is not None:
                    raise SystemExit(f"the server exited with status {server.returncode}") from None
                time.sleep(0.05)
        else:
            raise SystemExit("the server did not answer /api/health within 20 s")
        yield server, url
    finally:
        server.terminate()
        server.wait(timeout=10)


def post_design(url: str, instance_json: str, timeout: float = 120) -> tuple[float, int]:
    """POST one instance to /api/design: (latency in s, HTTP status)."""
    body = json.dumps({"instance": json.loads(instance_json)}).encode()
    req = urllib.request.Request(
        url + "/api/design", data=body, headers={"Content-Type": "application/json"}
    )
    t0 = time.perf_counter()
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            r.read()
            status = r.status
    except urllib.error.HTTPError as e:
        status = e.code
    return time.perf_counter() - t0, status


def _status(pid: int) -> dict[str, str]:
    out = {}
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        key, _, value = line.partition(":")
        out[key] = value.strip()
    return out


def _children(pid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if int(_status(int(p.name)).get("PPid", -1)) == pid:
                    out.append(int(p.name))
            except (OSError, ValueError):
                continue
    return sorted(out)


def process_stats(pid: int) -> dict[str, tuple[float, int, int]]:
    """{name: (RSS MiB, open fds, threads)} of the server, its long-lived children (the
    solver fork server, the resource tracker) and the solver processes (children of the
    fork server, kept between requests and replaced after a number of solves, so their
    pids change over a run: "solver 1", "solver 2", … in pid order)."""
    pids = {"server": pid}
    for q in _children(pid):
        try:
            cmd = (
                Path(f"/proc/{q}/cmdline")
                .read_bytes()
                .replace(b"\0", b" ")
                .decode(errors="replace")
            )
        except OSError:
            continue
        if "forkserver" in cmd:
            pids["fork server"] = q
            for k, solver in enumerate(_children(q), start=1):
                pids[f"solver {k}"] = solver
        else:
            pids["resource tracker" if "resource_tracker" in cmd else f"child {q}"] = q
    out = {}
    for name, q in pids.items():
        try:
            st = _status(q)
            fds = len(list(Path(f"/proc/{q}/fd").iterdir()))
        except OSError:
            continue
        out[name] = (int(st["VmRSS"].split()[0]) / 1024, fds, int(st["Threads"]))
    return out
