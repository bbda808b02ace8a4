"""The other commands: validate, poses, topple, closure-compare, schema, existence, serve."""

from __future__ import annotations

import argparse
import errno
import json
import math
import sys
from pathlib import Path

from jawopt.cli._common import (
    EXIT_FOUND_PROBLEM,
    EXIT_OK,
    _angle_deg,
    _check_output,
    _length,
    _load,
    _port,
    _positive_int,
    _writing,
)
from jawopt.errors import InstanceFormatError, JawoptError
from jawopt.io.schema import instance_json_schema
from jawopt.poses import stable_poses

__all__ = [
    "add_closure_compare",
    "add_existence",
    "add_poses",
    "add_schema",
    "add_serve",
    "add_topple",
    "add_validate",
]


def add_validate(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "validate",
        help="check instance files",
        description=(
            "Check instance files against the schema and the part model; print one line per "
            "file. Exit status 1 when any file is invalid."
        ),
    )
    p.add_argument("files", nargs="+", metavar="FILE", type=Path)
    p.set_defaults(run=_cmd_validate)


def _cmd_validate(args: argparse.Namespace) -> int:
    status = EXIT_OK
    for path in args.files:
        try:
            inst = _load(path)
        except JawoptError as exc:
            print(f"invalid {exc}", file=sys.stdout)
            status = EXIT_FOUND_PROBLEM
            continue
        print(
            f"ok {path}: {inst.name or path.stem}, {inst.part.n} vertices, rests on edge "
            f"{inst.initial_edge}, rotation {inst.rotation_value_deg:+.4g}°"
        )
    return status


def add_poses(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "poses",
        help="list the stable poses of a part",
        description=(
            "List every edge the part can rest on, in the order 'Next stable pose' cycles them "
            "(the order in which the part meets them tipping counter-clockwise)."
        ),
    )
    p.add_argument("file", metavar="FILE", type=Path)
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(run=_cmd_poses)


def _cmd_poses(args: argparse.Namespace) -> int:
    inst = _load(args.file)
    part = inst.part
    poses = stable_poses(part, start=inst.support_edge)
    rows = []
    for pose in poses:
        placed_com = pose.apply(part.com)
        rows.append(
            {
                "edge": part.input_edge(pose.edge)[0],
                "rotation_deg": round(pose.rotation_deg, 9),
                "com_fraction": round(pose.com_fraction, 9),
                "com_height": round(float(placed_com[1]), 9),
                "margin": round(pose.margin, 9),
                "initial": pose.edge == inst.support_edge,
            }
        )
    if args.json:
        print(json.dumps({"instance": inst.name, "stable_poses": rows}, indent=2))
        return EXIT_OK
    print(
        f"{inst.name or args.file.stem}: {len(rows)} stable poses of {part.n} edges "
        f"(order of 'Next stable pose')"
    )
    print(f"{'edge':>5} {'rotation °':>11} {'COM at':>8} {'COM height':>11} {'margin':>7}")
    for r in rows:
        mark = "  <- initial" if r["initial"] else ""
        print(
            f"{r['edge']:>5} {r['rotation_deg']:>11.3f} {r['com_fraction']:>8.3f} "
            f"{r['com_height']:>11.4g} {r['margin']:>7.3f}{mark}"
        )
    return EXIT_OK


def add_topple(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "topple",
        help="toppling analysis: feasible tip heights per edge pair",
        description=(
            "Print θ_t, the feasible pushing- and toppling-tip heights for every pair of tip "
            "edges, and why the rest fails. Angles in degrees, lengths in the instance's units."
        ),
    )
    p.add_argument("file", metavar="FILE", type=Path)
    p.add_argument(
        "--theta-deg",
        type=_angle_deg,
        nargs="+",
        metavar="DEG",
        help="also print H_j and J_j at these rotations, each from -180 to 180 degrees (at "
        "the chosen z_A′)",
    )
    p.add_argument(
        "--plot",
        type=Path,
        metavar="OUT.png",
        help="draw H_j(θ) and J_j(θ) of the best pair (PNG, SVG or PDF)",
    )
    p.add_argument(
        "--theta-step-deg", type=float, default=2.0, help="θ sampling step in degrees (default 2)"
    )
    p.add_argument(
        "--z-samples",
        type=_positive_int,
        default=5,
        help="pushing-tip heights tried per pair (default 5)",
    )
    p.set_defaults(run=_cmd_topple)


def _cmd_topple(args: argparse.Namespace) -> int:
    from jawopt.errors import InvalidInstanceError
    from jawopt.mechanics.analysis import analyse_toppling
    from jawopt.mechanics.feasible import FeasibilityOptions
    from jawopt.mechanics.functions import TipPair, jamming_height, rolling_height

    if not (0 < args.theta_step_deg <= 15):
        raise InvalidInstanceError(
            f"--theta-step-deg: expected a step in (0, 15] degrees, got {args.theta_step_deg}"
        )
    if args.plot is not None and args.plot.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InvalidInstanceError(
            f"--plot: expected a .png, .svg or .pdf file name, got {str(args.plot)!r}"
        )
    _check_output("--plot", args.plot)
    inst = _load(args.file)
    opts = FeasibilityOptions(
        theta_step=math.radians(args.theta_step_deg), z_ap_samples=args.z_samples
    )
    report = analyse_toppling(inst, opts)
    f = inst.friction
    sense = "clockwise, solved mirrored" if report.mirrored else "counter-clockwise"
    print(
        f"{inst.name or args.file.stem}: θ_t = {math.degrees(report.theta_t):.3f}°, "
        f"θ_d = {math.degrees(report.theta_d):.3f}° ({sense}), θ_max = "
        f"{math.degrees(report.theta_max):.3f}°; μ_s ≤ {f.mu_s_max:.4g}, μ_t ∈ "
        f"[{f.mu_t_min:.4g}, {f.mu_t_max:.4g}], ε = {inst.epsilon:g} {inst.units}"
    )
    for pair in report.pairs:
        head = f"A′ on e_{report.label(pair.i)}, A on e_{report.label(pair.j)}"
        if not pair.feasible:
            print(f"\n{head}: no feasible heights — {report.words(pair.reason)}")
        else:
            z_ap, z_a, tol = pair.best()
            print(f"\n{head}: feasible; best z_A′ = {z_ap:.4g}, z_A = {z_a:.4g} ± {tol:.3g}")
        print(
            f"  z_A′ candidates (on the edge over the motion, pushing safe): {pair.z_ap_candidates}"
        )
        for s in pair.samples:
            tail = f"z_A ∈ {s.z_a}" if not s.z_a.empty else f"none: {report.words(s.reason)}"
            print(f"  z_A′ = {s.z_ap:<10.4g} θ_f = {math.degrees(s.theta_f):7.3f}°  {tail}")
        for why in pair.exclusions:
            print(f"  excluded: {report.words(why)}")
        if args.theta_deg:
            best = pair.best()
            z_ap = best[0] if best else pair.z_ap_candidates.lo
            if math.isfinite(z_ap):
                for deg in args.theta_deg:
                    th = math.radians(deg)
                    tp = TipPair(report.part, pair.i, pair.j, f.mu_s_max, f.mu_t_max)
                    print(
                        f"  θ = {deg:g}°: H_j = {rolling_height(tp, th, z_ap):.6g}, "
                        f"J_j = {jamming_height(tp, th, z_ap):.6g} (z_A′ = {z_ap:.4g}, μ_t,max)"
                    )
    diagnosis = report.diagnosis()
    if diagnosis:
        print(f"\nno toppling design: {diagnosis}")
    if args.plot is not None:
        from jawopt.plots import plot_geometric_functions

        pairs = report.feasible_pairs or list(report.pairs)
        if pairs:
            best_pair = max(pairs, key=lambda p: (p.best() or (0, 0, -1))[2])
            with _writing("--plot", args.plot) as out:
                plot_geometric_functions(
                    report,
                    best_pair,
                    out,
                    mu_s_max=f.mu_s_max,
                    mu_t_min=f.mu_t_min,
                    mu_t_max=f.mu_t_max,
                    epsilon=inst.epsilon,
                    title=inst.name,
                )
            print(f"\nplot written to {args.plot}")
    return EXIT_OK


def add_closure_compare(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "closure-compare",
        help="compare the form-closure backends",
        description=(
            "Generate random (and with --degenerate, degenerate) contact sets, run every "
            "form-closure backend on each, and print their agreement, disagreements with "
            "margins and per-check latency side by side."
        ),
    )
    p.add_argument("--n", type=_positive_int, default=200, help="sets per class (default 200)")
    p.add_argument("--m", type=_positive_int, default=8, help="contacts per set (default 8)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument(
        "--degenerate",
        action="store_true",
        help="add degenerate classes: origin on a facet, parallel normals, concurrent "
        "normal lines, duplicates, rank 1 and rank 2",
    )
    p.set_defaults(run=_cmd_closure_compare)


def _cmd_closure_compare(args: argparse.Namespace) -> int:
    from jawopt.closure import ClosureStatus
    from jawopt.closure.compare import compare_backends, make_contact_sets

    sets = make_contact_sets(args.n, args.m, rng=args.seed, degenerate=args.degenerate)
    report = compare_backends(sets)
    methods = report.methods
    print(
        f"{len(sets)} contact sets (m = {args.m} for random sets, seed {args.seed}); "
        f"backends: {', '.join(methods)}"
    )
    print()
    print(
        f"{'class':<12} {'sets':>5} {'verdicts agree':>15} {'statuses agree':>15}  "
        + "  ".join(f"{m + ' closed':>18}" for m in methods)
    )
    for kind in [*report.kinds(), None]:
        n = sum(1 for o in report.outcomes if kind is None or o.kind == kind)
        closed = "  ".join(f"{report.count(m, ClosureStatus.CLOSED, kind):>18d}" for m in methods)
        print(
            f"{kind or 'all':<12} {n:>5} {report.agreement(kind):>14.1%} "
            f"{report.agreement(kind, strict=True):>15.1%}  {closed}"
        )
    bad = report.disagreements()
    print()
    print(f"disagreements (status): {len(bad)}" + (" — first 10:" if len(bad) > 10 else ""))
    for o in bad[:10]:
        parts = [f"{m}={o.results[m].status.value} ({o.results[m].margin:.3g})" for m in methods]
        print(f"  {o.kind:<10} m={o.m:<3} " + ", ".join(parts))
    print()
    kind = "random"
    base = report.latency("hull", 0.5, kind) if "hull" in methods else None
    print("latency per check on the random sets (flat sets are decided before any backend)")
    print(f"{'backend':<12} {'median µs':>10} {'p90 µs':>10} {'× hull':>8}")
    for m in methods:
        med, p90 = report.latency(m, 0.5, kind) * 1e6, report.latency(m, 0.9, kind) * 1e6
        ratio = f"{med / (base * 1e6):>8.2f}" if base else ""
        print(f"{m:<12} {med:>10.1f} {p90:>10.1f} {ratio}")
    return EXIT_OK


def add_schema(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "schema",
        help="print the instance JSON Schema",
        description=("Print the JSON Schema of the instance format."),
    )
    p.set_defaults(run=_cmd_schema)


def _cmd_schema(args: argparse.Namespace) -> int:
    print(json.dumps(instance_json_schema(), indent=2))
    return EXIT_OK


# The optional libraries, by the extra that installs them (pyproject.toml); the core
# commands (validate, poses, solve, topple, bench, closure-compare, schema) need none.
def add_existence(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "existence",
        help="map which triangles can be aligned at all (the full engine over a grid of apexes)",
        description=(
            "For triangles with the support edge from (0, 0) to (1, 0) and the apex on a grid "
            "over the stable region, whether any design exists (the full engine at rotations "
            "0.25, 0.5, 0.75 of the way from θ_t to θ_max), drawn against the Thales circle; "
            "the grid's results are saved as JSON beside the picture. Runs on a process pool, "
            "or on a Dask cluster with --scheduler."
        ),
    )
    p.add_argument("shape", choices=["triangle"], help="the family mapped (triangle)")
    p.add_argument("-o", "--output", type=Path, required=True, metavar="MAP.png")
    p.add_argument("--friction-deg", type=float, default=10.0, help="table and jaw cone half-angle")
    p.add_argument("--grid", type=_positive_int, default=12, help="points per side (default 12)")
    p.add_argument("--z-max", type=float, default=1.6, help="highest apex (default 1.6)")
    p.add_argument("--workers", type=_positive_int, default=None, help="processes (default: CPUs)")
    p.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT", help="Dask scheduler")
    p.add_argument(
        "--landing",
        action="store_true",
        help="experimental: the target on the next face instead (θ_d = θ_max, the landing "
        "mode with the table as a fixture of the grasp)",
    )
    p.set_defaults(run=_cmd_existence)


def _cmd_existence(args: argparse.Namespace) -> int:
    import json

    from jawopt.existence import existence_map, plot_existence

    if args.output.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InstanceFormatError(
            f"-o: expected a .png, .svg or .pdf file name, got {str(args.output)!r}"
        )
    if args.scheduler and not args.scheduler.startswith(("tcp://", "tls://", "inproc://")):
        raise InstanceFormatError(
            f"--scheduler: expected a Dask address such as tcp://host:8786, got {args.scheduler!r}"
        )
    _check_output("-o", args.output)
    try:
        m = existence_map(
            args.grid,
            friction_deg=args.friction_deg,
            z_max=args.z_max,
            workers=args.workers,
            scheduler=args.scheduler,
            landing=args.landing,
        )
    except ValueError as exc:
        raise InstanceFormatError(str(exc)) from None
    with _writing("-o", args.output) as out:  # the picture and the grid's JSON beside it
        plot_existence(m, out)
        out.with_suffix(".json").write_text(
            json.dumps(m.to_dict(), ensure_ascii=False), encoding="utf-8"
        )
    data = args.output.with_suffix(".json")
    print(
        f"{int(m.feasible.sum())} of {m.feasible.size} apexes have a design "
        f"(friction {m.friction_deg:g}°); {int((m.feasible & m.inside_thales).sum())} inside "
        f"the Thales circle; wrote {args.output} and {data}"
    )
    return EXIT_OK


def add_serve(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "serve",
        help="run the web CAD tool (a page and a JSON API) on this machine",
        description=(
            "Serve the web CAD tool: draw a part, set its COM and friction, pick the poses, "
            "design jaws and animate them. Listens on 127.0.0.1 unless told otherwise."
        ),
    )
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument("--port", type=_port, default=8000, help="port, from 1 to 65535 (default 8000)")
    p.add_argument("--open", action="store_true", help="open the page in a browser")
    p.add_argument(
        "--cache-mib",
        type=_length,
        default=16.0,
        help="memory for recent design results, MiB (default 16; 0 disables)",
    )
    p.set_defaults(run=_cmd_serve)


def _check_port(host: str, port: int) -> None:
    """Stop before serving when ``host``:``port`` cannot be listened on, saying why: bind
    it as the server will (every address of ``host``, reusing a port left in TIME_WAIT)."""
    import socket

    try:
        addresses = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)
    except socket.gaierror as exc:
        raise InstanceFormatError(
            f"--host: expected an address of this machine, got {host!r} ({exc.strerror}); "
            "give an address such as 127.0.0.1"
        ) from None
    for family, kind, proto, _, address in dict.fromkeys(addresses):
        with socket.socket(family, kind, proto) as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            if family == socket.AF_INET6 and hasattr(socket, "IPPROTO_IPV6"):
                s.setsockopt(socket.IPPROTO_IPV6, socket.IPV6_V6ONLY, 1)
            try:
                s.bind(address)
            except OSError as exc:
                where = f"port {port} on {address[0]}"
                if exc.errno == errno.EADDRINUSE:
                    why = (
                        f"--port: expected a free port, got {port}, which is already in use on "
                        f"{address[0]}; stop what listens there or give another port with --port"
                    )
                elif exc.errno in (errno.EACCES, errno.EPERM):
                    why = (
                        f"--port: no permission to listen on {where} (ports below 1024 need "
                        "privileges); give a port from 1024 to 65535 with --port"
                    )
                elif exc.errno == errno.EADDRNOTAVAIL:
                    why = (
                        f"--host: expected an address of this machine, got {host!r}; give an "
                        "address such as 127.0.0.1"
                    )
                else:
                    why = f"--port: cannot listen on {where} ({exc.strerror}); give another port"
                raise InstanceFormatError(why) from None


def _cmd_serve(args: argparse.Namespace) -> int:
    from jawopt.web.app import serve

    _check_port(args.host, args.port)
    serve(args.host, args.port, open_browser=args.open, cache_bytes=int(args.cache_mib * 2**20))
    return EXIT_OK
