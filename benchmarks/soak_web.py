"""Soak run of the web API: 8 concurrent clients for a few minutes; memory and latency.

Run: .venv/bin/python benchmarks/soak_web.py [--minutes 3] [--clients 8]

Starts `jawopt serve` on a free loopback port and keeps ``--clients`` threads designing
generated 8-gons (a new seed per request) for ``--minutes``.  Prints, at the start, every
minute and at the end, the resident memory, open file descriptors and threads of the
server, of its long-lived children (the solver fork server) and of the solver processes
(children of the fork server, kept between requests and replaced every 200 solves), and
the p50/p95 latency per minute.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from _webserver import post_design, process_stats, serve

from jawopt.generate import random_instance
from jawopt.io import dump_instance


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=3.0)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--n", type=int, default=8)
    ap.add_argument("--cache-mib", type=float, default=None, help="the server's result cache")
    args = ap.parse_args()
    lat: list[tuple[float, float, int]] = []  # (finish time, latency, status)
    stop = time.monotonic() + 60 * args.minutes
    seed = iter(range(10**9))
    lock = threading.Lock()

    def client(url: str) -> None:
        while time.monotonic() < stop:
            with lock:
                s = next(seed)
            dt, status = post_design(url, dump_instance(random_instance(args.n, seed=s)))
            lat.append((time.monotonic(), dt, status))

    extra = () if args.cache_mib is None else ("--cache-mib", str(args.cache_mib))
    with serve(*extra) as (server, url):
        start = time.monotonic()
        snaps = [(0.0, process_stats(server.pid))]
        threads = [threading.Thread(target=client, args=(url,)) for _ in range(args.clients)]
        for t in threads:
            t.start()
        while time.monotonic() < stop:
            time.sleep(min(60.0, max(0.0, stop - time.monotonic())))
            snaps.append((time.monotonic() - start, process_stats(server.pid)))
        for t in threads:
            t.join()
        snaps.append((time.monotonic() - start, process_stats(server.pid)))
    for t, snap in snaps:
        parts = [
            f"{name} {m:.1f} MiB, {fds} fds, {th} threads" for name, (m, fds, th) in snap.items()
        ]
        done = [x for x in lat if x[0] - (stop - 60 * args.minutes) <= t]
        minute = sorted(x[1] for x in done if x[0] - (stop - 60 * args.minutes) > t - 60)
        p = f"; last minute p50 {statistics.median(minute) * 1e3:.0f} ms" if minute else ""
        print(f"  t = {t:6.0f} s: " + "; ".join(parts) + p)
    window = sorted(x[1] for x in lat)
    codes = sorted({x[2] for x in lat})
    p95 = window[round(0.95 * (len(window) - 1))]
    first, last = snaps[0][1], snaps[-1][1]
    growth = ", ".join(
        f"{name} {last[name][0] - first[name][0]:+.1f} MiB "
        f"({first[name][0]:.1f} -> {last[name][0]:.1f}), fds {first[name][1]} -> {last[name][1]}"
        for name in first
        if name in last
    )
    print(
        f"{len(lat)} designs of {args.n}-gons in {args.minutes:g} min from {args.clients} "
        f"clients: p50 {statistics.median(window) * 1e3:.0f} ms, p95 {p95 * 1e3:.0f} ms, "
        f"statuses {codes}; growth: {growth}"
    )


if __name__ == "__main__":
    main()
