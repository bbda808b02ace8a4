"""Load benchmark of the web API: concurrent clients designing 10-gons against a local server.

Run: .venv/bin/python benchmarks/bench_web.py [--clients 8] [--requests 64] [--workers 2]

Starts `jawopt serve` on a free loopback port (its default settings: solver worker
processes, time limit), sends ``--requests`` POST /api/design requests for generated
10-gons (a different seed each) from ``--clients`` threads, and prints p50/p95 latency and
throughput.  Target (issue 6): p95 <= 300 ms on the reference machine.

First it prints what the engine alone needs: the CPU time of each design in a process
forked from a warmed one, one design after another as a kept solver process runs them
(the same instances, ``--engine`` of them; 0 skips), and the CPU per design that the
target allows.  With C closed-loop
clients on W cores a request waits for about C/W − 1 others, so p95 <= 300 ms needs
roughly 300 ms · W / C of CPU per design (75 ms for 8 clients on 2 cores); the CPU times
vary less than the loaded latencies on a shared VM.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from _webserver import post_design, serve

from jawopt.design import design_jaws
from jawopt.generate import random_instance
from jawopt.io import dump_instance, load_instance_text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--requests", type=int, default=64)
    ap.add_argument("--n", type=int, default=10, help="vertices of the generated parts")
    ap.add_argument("--engine", type=int, default=16, help="designs timed in-process first")
    args = ap.parse_args()
    bodies = [dump_instance(random_instance(args.n, seed=s)) for s in range(args.requests)]
    if args.engine:
        engine_cpu(bodies[: args.engine], args.clients)
    with serve() as (_, url):
        post_design(url, bodies[0])  # warm the solver fork server
        t0 = time.perf_counter()
        with concurrent.futures.ThreadPoolExecutor(args.clients) as pool:
            results = list(pool.map(lambda b: post_design(url, b), bodies))
        wall = time.perf_counter() - t0
    lat = sorted(r[0] for r in results)
    codes = sorted({r[1] for r in results})
    p95 = lat[min(len(lat) - 1, round(0.95 * (len(lat) - 1)))]
    print(
        f"{args.requests} designs of {args.n}-gons from {args.clients} clients: "
        f"p50 {statistics.median(lat) * 1e3:.0f} ms, p95 {p95 * 1e3:.0f} ms, "
        f"max {lat[-1] * 1e3:.0f} ms, throughput {args.requests / wall:.1f} designs/s, "
        f"HTTP statuses {codes} (target p95 <= 300 ms)"
    )


def engine_cpu(bodies, clients: int) -> None:
    """CPU seconds of each design, as the server runs it — one after another in a solver
    process forked from one that imported what the solver's fork server imports — against
    the budget the target allows."""
    from jawopt.web.warm import warm

    warm()  # the fork server's warm-up

    instances = [load_instance_text(b) for b in bodies]
    cpu = sorted(_forked_cpu(instances))
    cores = len(os.sched_getaffinity(0))
    budget = 0.3 * cores / clients
    print(
        f"engine alone, {len(cpu)} designs (in a solver process): CPU mean "
        f"{statistics.mean(cpu) * 1e3:.0f} ms, median {statistics.median(cpu) * 1e3:.0f} ms, "
        f"max {cpu[-1] * 1e3:.0f} ms; p95 <= 300 ms at {clients} clients on {cores} cores "
        f"needs about {budget * 1e3:.0f} ms per design"
    )


def _forked_cpu(instances) -> list[float]:
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: the designs in turn, their CPU times to the parent
        times = []
        for inst in instances:
            t0 = time.process_time()
            design_jaws(inst)
            times.append(time.process_time() - t0)
        os.write(write, repr(times).encode())
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as f:
        text = f.read()
    os.waitpid(pid, 0)
    return [float(x) for x in text.strip("[]").split(",")]


if __name__ == "__main__":
    main()
