"""Soak run of the web API: 8 concurrent clients for a few minutes; memory and latency.

Run: .venv/bin/python benchmarks/soak_web.py [--minutes 3] [--clients 8]

Starts `jawopt serve` on a free loopback port and keeps ``--clients`` threads designing
generated 8-gons (a new seed per request) for ``--minutes``.  Prints the server's resident
memory (its own process; each solve runs in a short-lived child) at the start, every
minute and at the end, and the p50/p95 latency per minute.
"""

from __future__ import annotations

import argparse
import json
import socket
import statistics
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

from jawopt.generate import random_instance
from jawopt.io import dump_instance


def rss_mib(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=3.0)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--n", type=int, default=8)
    args = ap.parse_args()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    url = f"http://127.0.0.1:{port}"
    server = subprocess.Popen(
        [sys.executable, "-m", "jawopt", "serve", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    lat: list[tuple[float, float, int]] = []  # (finish time, latency, status)
    stop = time.monotonic() + 60 * args.minutes
    seed = iter(range(10**9))
    lock = threading.Lock()

    def client():
        while time.monotonic() < stop:
            with lock:
                s = next(seed)
            body = json.dumps(
                {"instance": json.loads(dump_instance(random_instance(args.n, seed=s)))}
            ).encode()
            req = urllib.request.Request(
                url + "/api/design", data=body, headers={"Content-Type": "application/json"}
            )
            t0 = time.perf_counter()
            try:
                with urllib.request.urlopen(req, timeout=120) as r:
                    r.read()
                    status = r.status
            except urllib.error.HTTPError as e:
                status = e.code
            lat.append((time.monotonic(), time.perf_counter() - t0, status))

    try:
        for _ in range(200):
            try:
                urllib.request.urlopen(url + "/api/health", timeout=1).read()
                break
            except OSError:
                time.sleep(0.05)
        start = time.monotonic()
        mem = [(0.0, rss_mib(server.pid))]
        threads = [threading.Thread(target=client) for _ in range(args.clients)]
        for t in threads:
            t.start()
        while time.monotonic() < stop:
            time.sleep(min(60.0, max(0.0, stop - time.monotonic())))
            mem.append((time.monotonic() - start, rss_mib(server.pid)))
        for t in threads:
            t.join()
    finally:
        server.terminate()
        server.wait(timeout=10)
    for t, m in mem:
        print(f"  t = {t:6.0f} s: server RSS {m:.1f} MiB")
    window = sorted(x[1] for x in lat)
    codes = sorted({x[2] for x in lat})
    p95 = window[round(0.95 * (len(window) - 1))]
    print(
        f"{len(lat)} designs of {args.n}-gons in {args.minutes:g} min from {args.clients} "
        f"clients: p50 {statistics.median(window) * 1e3:.0f} ms, p95 {p95 * 1e3:.0f} ms, "
        f"statuses {codes}; memory growth {mem[-1][1] - mem[0][1]:+.1f} MiB "
        f"({mem[0][1]:.1f} -> {mem[-1][1]:.1f})"
    )


if __name__ == "__main__":
    main()
