"""The ``jawopt`` command line: a thin layer over the library.

User mistakes (bad files, bad arguments) print one clear message and exit with status 2;
a check that finds a problem (``validate``) exits with status 1.  No traceback is shown
for a user mistake.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

from jawopt._version import __version__
from jawopt.errors import InstanceFormatError, JawoptError
from jawopt.instance import Instance
from jawopt.io import load_instance
from jawopt.io.schema import instance_json_schema
from jawopt.poses import stable_poses

__all__ = ["main"]

EXIT_OK, EXIT_FOUND_PROBLEM, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's own usage errors: status 2
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="jawopt",
        description=(
            "Design parallel-jaw gripper jaws that topple a part from its resting pose to a "
            "desired orientation and then hold it in form closure."
        ),
        epilog="Run 'jawopt COMMAND --help' for the options of one command.",
    )
    parser.add_argument("--version", action="version", version=f"jawopt {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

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

    p = sub.add_parser(
        "solve",
        help="design jaws for an instance (ranked designs or a diagnosis)",
        description=(
            "Design jaws for an instance and print the ranked designs, or why none exists. "
            "FILE '-' reads the instance from standard input and writes the JSON result to "
            "standard output, for programs that embed jawopt as a solver backend."
        ),
    )
    p.add_argument("file", metavar="FILE", help="instance file, or - for standard input")
    p.add_argument("--top", type=_positive_int, default=5, help="designs to keep (default 5)")
    p.add_argument("--json", action="store_true", help="print the JSON result")
    p.add_argument(
        "--closure",
        choices=["lp", "hull", "lp-cvxpy", "lp-inradius"],
        default="lp",
        help="form-closure backend (default lp)",
    )
    p.add_argument(
        "--tip-margin",
        type=_length,
        default=None,
        metavar="LENGTH",
        help="least distance from the toppling tip to the ends of its feasible interval, in "
        "the instance's units (default 1%% of the part's size)",
    )
    p.set_defaults(run=_cmd_solve)

    p = sub.add_parser(
        "render",
        help="draw a design: one picture, a strip of the motion, an animated GIF, or plots",
        description=(
            "Draw design K of FILE: the final grasp (default), the pose at --theta-deg, a strip "
            "of --frames pictures over the motion, or (.gif) an animation; --functions draws the "
            "rolling and jamming functions of the design's tip pair, --intervals the feasible "
            "toppling-tip heights over θ. The output format follows -o's suffix."
        ),
    )
    p.add_argument("file", metavar="FILE", type=Path)
    p.add_argument("-o", "--output", type=Path, required=True, metavar="OUT")
    p.add_argument("--design", type=_positive_int, default=1, help="design rank (default 1)")
    p.add_argument("--theta-deg", type=float, default=None, help="draw the pose at this θ")
    p.add_argument(
        "--frames", type=_positive_int, default=None, help="a strip (or GIF) of N frames"
    )
    p.add_argument("--functions", action="store_true", help="plot H and J for the design's tips")
    p.add_argument("--intervals", action="store_true", help="plot the feasible z_A per angle")
    p.set_defaults(run=_cmd_render)

    p = sub.add_parser(
        "export",
        help="write a design for making: DXF profiles, STL solids, SVG drawing, JSON",
        description=(
            "Write design K of FILE: --dxf (each jaw's profile, plate and modules on named "
            "layers, in the instance's units), --stl (each jaw extruded to --thickness), --svg "
            "(the drawing), --json (the design result)."
        ),
    )
    p.add_argument("file", metavar="FILE", type=Path)
    p.add_argument("--design", type=_positive_int, default=1, help="design rank (default 1)")
    p.add_argument("--dxf", type=Path, metavar="OUT.dxf")
    p.add_argument("--stl", type=Path, metavar="OUT.stl")
    p.add_argument("--svg", type=Path, metavar="OUT.svg")
    p.add_argument("--json", type=Path, metavar="OUT.json")
    p.add_argument(
        "--thickness", type=_length, default=None, help="STL extrusion (default 20%% of the part)"
    )
    p.add_argument(
        "--separate", action="store_true", help="one STL file per jaw (OUT-L.stl, OUT-R.stl)"
    )
    p.add_argument("--made", default=None, help="date of making for the DXF title block")
    p.set_defaults(run=_cmd_export)

    p = sub.add_parser(
        "simulate",
        help="re-check a design in a rigid-body simulation (pymunk) at the friction corners",
        description=(
            "Simulate the whole closing of design K of FILE with pymunk: the part dynamic, the "
            "jaws kinematic, closing slowly; run at the corners of the friction ranges. Prints, "
            "per corner, the verdict, the final angle, the peak penetration and when each "
            "phase began."
        ),
    )
    p.add_argument("file", metavar="FILE", type=Path)
    p.add_argument("--design", type=_positive_int, default=1, help="design rank (default 1)")
    p.add_argument(
        "--trajectory",
        type=Path,
        default=None,
        metavar="OUT.json",
        help="write every run's trajectory (t, θ°, x_P, z_P, x_L, x_R) as JSON",
    )
    p.set_defaults(run=_cmd_simulate)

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
    p.set_defaults(run=_cmd_existence)

    p = sub.add_parser(
        "serve",
        help="run the web CAD tool (a page and a JSON API) on this machine",
        description=(
            "Serve the web CAD tool: draw a part, set its COM and friction, pick the poses, "
            "design jaws and animate them. Listens on 127.0.0.1 unless told otherwise."
        ),
    )
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument("--port", type=_positive_int, default=8000, help="port (default 8000)")
    p.add_argument("--open", action="store_true", help="open the page in a browser")
    p.add_argument(
        "--cache-mib",
        type=_length,
        default=16.0,
        help="memory for recent design results, MiB (default 16; 0 disables)",
    )
    p.set_defaults(run=_cmd_serve)

    p = sub.add_parser(
        "bench",
        help="solve every instance in a folder and compare with the expected outcomes",
        description=(
            "Solve every instance in DIR (default: instances/) and print, per instance, n, the "
            "median solve time over R runs, designs found, best objective, the best design's "
            "closure verdict by both backends, and whether it matches the instance's expected "
            "block. Exit status 1 on a mismatch."
        ),
    )
    p.add_argument("dir", nargs="?", default="instances", type=Path, metavar="DIR")
    p.add_argument("--repeat", type=_positive_int, default=1, help="runs per instance (default 1)")
    p.add_argument(
        "--simulate",
        action="store_true",
        help="also simulate every design found (pymunk, at the friction corners)",
    )
    p.set_defaults(run=_cmd_bench)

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
        type=float,
        nargs="+",
        metavar="DEG",
        help="also print H_j and J_j at these rotations (at the chosen z_A′)",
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

    p = sub.add_parser(
        "schema",
        help="print the instance JSON Schema",
        description=("Print the JSON Schema of the instance format."),
    )
    p.set_defaults(run=_cmd_schema)
    return parser


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a positive whole number, got {text!r}"
        ) from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {value}")
    return value


def _length(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a length (a number >= 0), got {text!r}"
        ) from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"expected a length (a number >= 0), got {value}")
    return value


def _load(path: Path) -> Instance:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        inst = load_instance(path)
    for w in caught:
        print(f"{path}: warning: {w.message}", file=sys.stderr)
    return inst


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


def _cmd_solve(args: argparse.Namespace) -> int:
    from jawopt.design import design_jaws, result_to_json
    from jawopt.io import load_instance_text

    if args.file == "-":
        inst = load_instance_text(sys.stdin.buffer.read(), source="<stdin>")
        args.json = True
        name = inst.name or "stdin"
    else:
        inst = _load(Path(args.file))
        name = inst.name or Path(args.file).stem
    from jawopt.design import DesignOptions

    options = DesignOptions(tip_margin=args.tip_margin)
    result = design_jaws(inst, top=args.top, closure=args.closure, options=options)
    if args.json:
        sys.stdout.write(result_to_json(result, instance_name=name))
        return EXIT_OK
    print(
        f"{name}: θ_t = {math.degrees(result.report.theta_t):.3f}°, θ_d = "
        f"{math.degrees(result.report.theta_d):.3f}°, closure by {args.closure}, tip margin "
        f"{args.tip_margin if args.tip_margin is not None else 0.01 * result.report.part.scale:.4g}"
    )
    if not result.found:
        print(f"no design: {result.diagnosis()}")
        return EXIT_OK
    print(
        f"{'rank':>4} {'contact':>9} {'margin':>8} {'tips (e_i/e_j)':>15} {'z_A′':>8} "
        f"{'z_A ± tol':>16}  modules (edge: z_lo–z_hi), L | R"
    )
    for k, d in enumerate(result.designs, 1):
        mods = f"{_modules(d.left)} | {_modules(d.right)}"
        print(
            f"{k:>4} {d.objective:>9.4g} {d.closure.margin:>8.3g} "
            f"{f'e_{d.pair[0]}/e_{d.pair[1]}':>15} {d.z_ap:>8.4g} "
            f"{f'{d.z_a:.4g} ± {d.tolerance:.3g}':>16}  {mods}"
        )
        for note in d.notes:
            print(f"{'':>6}note: {note}")
    return EXIT_OK


def _solved(path: Path, rank: int, need_design: bool = True):
    from jawopt.design import design_jaws

    inst = _load(path)
    result = design_jaws(inst, top=max(rank, 5))
    if need_design and not result.designs:
        raise InstanceFormatError(f"{path}: no design to draw or export: {result.diagnosis()}")
    if need_design and rank > len(result.designs):
        raise InstanceFormatError(
            f"--design: expected a rank from 1 to {len(result.designs)}, got {rank}"
        )
    return inst, result


def _cmd_render(args: argparse.Namespace) -> int:
    from jawopt.exports import drawing

    suffix = args.output.suffix.lower()
    allowed = (".gif",) if args.frames and suffix == ".gif" else (".svg", ".png", ".pdf", ".gif")
    if suffix not in allowed:
        raise InstanceFormatError(
            f"-o: expected a .svg, .png, .pdf or .gif file name, got {str(args.output)!r}"
        )
    inst, result = _solved(args.file, args.design)
    k = args.design - 1
    d = result.designs[k]
    f = inst.friction
    pair = next(
        p
        for p in result.report.pairs
        if (result.report.label(p.i), result.report.label(p.j)) == d.pair
    )
    if args.functions or args.intervals:
        from jawopt.plots import plot_geometric_functions, plot_tip_intervals

        friction = {"mu_s_max": f.mu_s_max, "mu_t_min": f.mu_t_min, "mu_t_max": f.mu_t_max}
        if args.functions:
            plot_geometric_functions(
                result.report,
                pair,
                args.output,
                epsilon=inst.epsilon,
                tips=(d.z_ap, d.z_a, d.tolerance),
                **friction,
            )
        else:
            plot_tip_intervals(
                result.report,
                pair,
                args.output,
                z_ap=d.z_ap,
                z_a=d.z_a,
                epsilon=inst.epsilon,
                **friction,
            )
    elif suffix == ".gif":
        drawing.render_gif(result, args.output, design=k, frames=args.frames or 40)
    elif args.frames:
        drawing.render_strip(result, args.output, design=k, frames=args.frames)
    else:
        try:
            drawing.render(result, args.output, design=k, theta_deg=args.theta_deg)
        except ValueError as exc:
            raise InstanceFormatError(f"--{exc}") from None
    print(f"wrote {args.output}")
    return EXIT_OK


def _cmd_export(args: argparse.Namespace) -> int:
    from jawopt.design import result_to_json
    from jawopt.exports import drawing, write_dxf, write_stl

    if not any((args.dxf, args.stl, args.svg, args.json)):
        raise InstanceFormatError("export: expected at least one of --dxf, --stl, --svg, --json")
    for flag, path, suffix in (
        ("--dxf", args.dxf, ".dxf"),
        ("--stl", args.stl, ".stl"),
        ("--svg", args.svg, ".svg"),
        ("--json", args.json, ".json"),
    ):
        if path is not None and path.suffix.lower() != suffix:
            raise InstanceFormatError(f"{flag}: expected a {suffix} file name, got {str(path)!r}")
    inst, result = _solved(args.file, args.design)
    k = args.design - 1
    name = inst.name or args.file.stem
    if args.dxf:
        n = write_dxf(
            result, args.dxf, design=k, instance_name=name, units=inst.units, made=args.made
        )
        print(f"wrote {args.dxf} ({n} entities)")
    if args.stl:
        for p in write_stl(
            result, args.stl, design=k, thickness=args.thickness, separate=args.separate
        ):
            print(f"wrote {p}")
    if args.svg:
        drawing.render(result, args.svg, design=k)
        print(f"wrote {args.svg}")
    if args.json:
        args.json.write_text(result_to_json(result, instance_name=name), encoding="utf-8")
        print(f"wrote {args.json}")
    return EXIT_OK


def _cmd_simulate(args: argparse.Namespace) -> int:
    import json

    from jawopt.simulate import SimulationOptions, simulate_corners

    inst, result = _solved(args.file, args.design)
    runs = simulate_corners(
        result,
        inst,
        args.design - 1,
        options=SimulationOptions(trajectory=args.trajectory is not None),
    )
    print(
        f"{'μ_s':>7} {'μ_t':>7} {'verdict':>7} {'final °':>9} {'θ_d °':>7} {'penetr.':>9}"
        "  phases (s)"
    )
    for r in runs:
        phases = " ".join(f"{k} {v:.1f}" for k, v in r.phase_times.items())
        print(
            f"{r.mu_s:>7.3g} {r.mu_t:>7.3g} {'pass' if r.passed else 'FAIL':>7} "
            f"{r.final_angle_deg:>9.2f} {r.target_deg:>7.2f} {r.peak_penetration:>9.3g}  {phases}"
        )
        if r.reason:
            print(f"{'':>16}{r.reason}")
    if args.trajectory is not None:
        args.trajectory.write_text(
            json.dumps(
                [
                    {
                        "mu_s": r.mu_s,
                        "mu_t": r.mu_t,
                        "passed": r.passed,
                        "columns": ["t", "theta_deg", "x_P", "z_P", "x_L", "x_R"],
                        "rows": [list(row) for row in r.trajectory],
                    }
                    for r in runs
                ]
            ),
            encoding="utf-8",
        )
        print(f"wrote {args.trajectory}")
    return EXIT_OK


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
    try:
        m = existence_map(
            args.grid,
            friction_deg=args.friction_deg,
            z_max=args.z_max,
            workers=args.workers,
            scheduler=args.scheduler,
        )
    except ValueError as exc:
        raise InstanceFormatError(str(exc)) from None
    plot_existence(m, args.output)
    data = args.output.with_suffix(".json")
    data.write_text(json.dumps(m.to_dict(), ensure_ascii=False), encoding="utf-8")
    print(
        f"{int(m.feasible.sum())} of {m.feasible.size} apexes have a design "
        f"(friction {m.friction_deg:g}°); {int((m.feasible & m.inside_thales).sum())} inside "
        f"the Thales circle; wrote {args.output} and {data}"
    )
    return EXIT_OK


def _cmd_serve(args: argparse.Namespace) -> int:
    from jawopt.web.app import serve

    serve(args.host, args.port, open_browser=args.open, cache_bytes=int(args.cache_mib * 2**20))
    return EXIT_OK


def _modules(segments) -> str:
    """One jaw's modules as "edge:z_lo–z_hi" (a dedicated tip module as "tip:…")."""
    return " ".join(
        f"{'tip' if m.is_tip else m.edge}:{m.z_lo:.4g}–{m.z_hi:.4g}" for m in segments
    )


def _cmd_bench(args: argparse.Namespace) -> int:
    import statistics
    import time

    from jawopt.closure import form_closure
    from jawopt.design import design_jaws
    from jawopt.errors import InstanceFormatError

    files = sorted(args.dir.glob("*.json")) if args.dir.is_dir() else []
    if not files:
        raise InstanceFormatError(
            f"{args.dir}: expected a folder of instance .json files, found none"
        )
    print(
        f"{'instance':<24} {'n':>3} {'time ms':>8} {'designs':>7} {'best':>9} "
        f"{'lp':>10} {'hull':>10}  expected"
    )
    mismatches = 0
    sims = [0, 0]  # designs simulated, passing every corner
    bar = sys.stderr.isatty()  # a progress bar on a terminal only
    for k, path in enumerate(files, 1):
        if bar:
            done = round(30 * (k - 1) / len(files))
            print(
                f"\r[{'#' * done}{'.' * (30 - done)}] {k}/{len(files)} solving {path.stem[:30]}",
                end="",
                file=sys.stderr,
                flush=True,
            )
        inst = _load(path)
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            result = design_jaws(inst, top=5)
            times.append(time.perf_counter() - t0)
        verdicts = ["-", "-"]
        best = result.designs[0] if result.designs else None
        if best is not None:
            scale = result.report.part.scale
            verdicts = [
                form_closure(*best.contacts, method=m, center=(0, 0), length=scale).status.value
                for m in ("lp", "hull")
            ]
        exp = inst.expected or {}
        status = "—"
        if "design_exists" in exp:
            ok = bool(exp["design_exists"]) == result.found
            if ok and best is not None and "best_objective" in exp:
                # 1e-3 relative: catches a changed design, not round-off
                ok = abs(best.objective - exp["best_objective"]) <= 1e-3 * exp["best_objective"]
            status = "ok" if ok else "MISMATCH"
            mismatches += not ok
        if bar:
            print("\r\033[K", end="", file=sys.stderr, flush=True)  # clear the bar's line
        print(
            f"{path.stem:<24} {inst.part.n:>3} {statistics.median(times) * 1e3:>8.0f} "
            f"{len(result.designs):>7} {best.objective if best else float('nan'):>9.4g} "
            f"{verdicts[0]:>10} {verdicts[1]:>10}  {status}",
            flush=True,
        )
        if args.simulate:
            from jawopt.simulate import simulate_corners

            for k, d in enumerate(result.designs):
                runs = simulate_corners(result, inst, k)
                sims[0] += 1
                sims[1] += all(r.passed for r in runs)
                worst = "; ".join(
                    f"μ_s {r.mu_s:.3g}, μ_t {r.mu_t:.3g}: {r.reason}" for r in runs if not r.passed
                )
                corners = " ".join("pass" if r.passed else "FAIL" for r in runs)
                print(
                    f"    design {k + 1} ({d.objective:.4g}) simulated: {corners}"
                    + (f" — {worst}" if worst else ""),
                    flush=True,
                )
    print(f"\n{len(files)} instances, {mismatches} mismatches")
    if args.simulate:
        print(
            f"simulation: {sims[1]} of {sims[0]} designs the analysis accepts pass at every "
            "friction corner"
        )
    return EXIT_FOUND_PROBLEM if mismatches else EXIT_OK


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
            plot_geometric_functions(
                report,
                best_pair,
                args.plot,
                mu_s_max=f.mu_s_max,
                mu_t_min=f.mu_t_min,
                mu_t_max=f.mu_t_max,
                epsilon=inst.epsilon,
                title=inst.name,
            )
            print(f"\nplot written to {args.plot}")
    return EXIT_OK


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


def _cmd_schema(args: argparse.Namespace) -> int:
    print(json.dumps(instance_json_schema(), indent=2))
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    try:
        return int(args.run(args))
    except JawoptError as exc:
        print(f"jawopt {args.command}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:  # pragma: no cover - e.g. piping into head
        return EXIT_OK


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
