"""The design commands: solve, render, export, simulate, bench."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from jawopt.cli._common import (
    EXIT_FOUND_PROBLEM,
    EXIT_OK,
    _add_closure_option,
    _add_design_options,
    _check_output,
    _design_options,
    _length,
    _load,
    _modules,
    _positive_int,
    _schedule,
    _solved,
    _writing,
)
from jawopt.errors import InstanceFormatError

__all__ = ["add_bench", "add_export", "add_render", "add_simulate", "add_solve"]

# render --frames: a strip of more pictures is too large a figure to read; a GIF has at
# most as many frames as the design's scene samples the motion (a few hundred)
MAX_STRIP_FRAMES, MAX_GIF_FRAMES = 24, 200


def add_solve(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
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
        "--suggest",
        action="store_true",
        help="without a design, say how far the closing got and what would make it work "
        "(another rotation, more table friction, other jaw friction: the engine asked again "
        "with one change each; seconds to a minute)",
    )
    _add_closure_option(p)
    _add_design_options(p)
    p.set_defaults(run=_cmd_solve)


def _print_suggestions(inst: Any, result: Any, closure: str, options: Any) -> None:
    from jawopt.mechanics.analysis import inside_thales
    from jawopt.suggest import furthest, suggest_changes

    closest = furthest(result)
    if closest is not None:
        print(
            f"closest: e_{closest.pair[0]}/e_{closest.pair[1]} got as far as the "
            f"{closest.phase.value} phase: {closest.words}"
        )
    if inst.canonical.n == 3 and inside_thales(inst.canonical):
        print("no rotation or friction can change that (docs/model.md §8)")
        return
    found = suggest_changes(inst, closure=closure, options=options)
    if not found:
        print(
            "no single change tried gives a design (another rotation, a table friction up "
            "to 30°, the jaw friction halved or doubled)"
        )
    for s in found:
        print(f"a design exists with {s.words}")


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

    options = _design_options(args)
    result = design_jaws(
        inst, top=args.top, closure=args.closure, options=options, schedule=_schedule(args)
    )
    if args.json:
        sys.stdout.write(result_to_json(result, instance_name=name))
        return EXIT_OK
    print(
        f"{name}: θ_t = {math.degrees(result.report.theta_t):.3f}°, θ_d = "
        f"{math.degrees(result.report.theta_d):.3f}°, closure by {args.closure}, tip margin "
        f"{options.resolve(result.report.part.scale).tip_margin:.4g}"
    )
    if not result.found:
        print(f"no design: {result.diagnosis()}")
        if args.suggest:
            _print_suggestions(inst, result, args.closure, options)
        else:
            print("(--suggest says what would make it work)")
        return EXIT_OK
    certified = sum(d.certified for d in result.designs)
    n = len(result.designs)
    f = inst.friction
    if certified < n:
        lows = [d.table_range[0] for d in result.designs if d.table_range and not d.certified]
        if n == 1:
            head, them = "the design is not", "it is"
        elif certified == 0:
            head, them = f"none of the {n} designs is", "they are"
        else:
            head, them = f"{certified} of the {n} designs are", "the others are"
        outside = sum(d.table_range is None for d in result.designs)
        rest = f"; {them} certified from table friction μ_s ≥ {min(lows):.3g}" if lows else ""
        if lows and outside:
            rest += f" ({outside} only above the instance's range)"
        if not lows and not certified and result.least_table_friction is not None:
            rest = (
                f"; designs exist for μ_s ≥ {result.least_table_friction:.3g}, none in the "
                f"instance's table range up to {f.mu_s_max:.3g}"
            )
        print(f"{head} certified for the instance's whole friction ranges{rest} (see the notes)")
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


def add_render(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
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
        "--frames",
        type=_positive_int,
        default=None,
        metavar="N",
        help=f"a strip of N pictures (2 to {MAX_STRIP_FRAMES}), or with a .gif OUT an "
        f"animation of N frames (2 to {MAX_GIF_FRAMES}; when the motion has fewer distinct "
        "frames, the GIF has those, and the line 'wrote OUT (M frames)' says how many)",
    )
    p.add_argument("--functions", action="store_true", help="plot H and J for the design's tips")
    p.add_argument("--intervals", action="store_true", help="plot the feasible z_A per angle")
    _add_design_options(p)
    p.set_defaults(run=_cmd_render)


def _cmd_render(args: argparse.Namespace) -> int:
    from jawopt.exports import drawing

    suffix = args.output.suffix.lower()
    allowed = (".gif",) if args.frames and suffix == ".gif" else (".svg", ".png", ".pdf", ".gif")
    if suffix not in allowed:
        raise InstanceFormatError(
            f"-o: expected a .svg, .png, .pdf or .gif file name, got {str(args.output)!r}"
        )
    gif = suffix == ".gif" and not (args.functions or args.intervals)
    if args.frames is not None and not (args.functions or args.intervals):
        limit, what = (MAX_GIF_FRAMES, "a GIF") if gif else (MAX_STRIP_FRAMES, "a strip")
        if not 2 <= args.frames <= limit:
            raise InstanceFormatError(
                f"--frames: expected 2 to {limit} frames for {what}, got {args.frames}; "
                f"give a number from 2 to {limit}"
            )
    _check_output("-o", args.output)
    inst, result = _solved(
        args.file, args.design, options=_design_options(args), schedule=_schedule(args)
    )
    k = args.design - 1
    d = result.designs[k]
    f = inst.friction
    pair = next(
        p
        for p in result.report.pairs
        if (result.report.label(p.i), result.report.label(p.j)) == d.pair
    )
    wrote = ""
    with _writing("-o", args.output) as out:
        if args.functions or args.intervals:
            from jawopt.plots import plot_geometric_functions, plot_tip_intervals

            friction = {"mu_s_max": f.mu_s_max, "mu_t_min": f.mu_t_min, "mu_t_max": f.mu_t_max}
            if args.functions:
                plot_geometric_functions(
                    result.report,
                    pair,
                    out,
                    epsilon=inst.epsilon,
                    tips=(d.z_ap, d.z_a, d.tolerance),
                    **friction,
                )
            else:
                plot_tip_intervals(
                    result.report,
                    pair,
                    out,
                    z_ap=d.z_ap,
                    z_a=d.z_a,
                    epsilon=inst.epsilon,
                    **friction,
                )
        elif gif:
            from jawopt.design.scene import design_scene

            asked = args.frames or 40
            drawing.render_gif(result, out, design=k, frames=asked)
            # render_gif draws `asked` of the scene's frames, or every one when it has fewer
            n = min(asked, len(design_scene(result, k).frames))
            wrote = f" ({n} frames)"
            if n < asked:
                wrote = (
                    f" ({n} frames: the motion has only {n} distinct frames, fewer than the "
                    f"{asked} asked for)"
                )
        elif args.frames:
            drawing.render_strip(result, out, design=k, frames=args.frames)
        else:
            try:
                drawing.render(result, out, design=k, theta_deg=args.theta_deg)
            except ValueError as exc:
                raise InstanceFormatError(f"--{exc}") from None
    print(f"wrote {args.output}{wrote}")
    return EXIT_OK


def add_export(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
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
    _add_design_options(p)
    p.set_defaults(run=_cmd_export)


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
        _check_output(flag, path)
    inst, result = _solved(
        args.file, args.design, options=_design_options(args), schedule=_schedule(args)
    )
    k = args.design - 1
    name = inst.name or args.file.stem
    if args.dxf:
        with _writing("--dxf", args.dxf) as out:
            n = write_dxf(
                result, out, design=k, instance_name=name, units=inst.units, made=args.made
            )
        print(f"wrote {args.dxf} ({n} entities)")
    if args.stl:
        with _writing("--stl", args.stl) as out:
            stls = write_stl(
                result, out, design=k, thickness=args.thickness, separate=args.separate
            )
        for p in stls:
            print(f"wrote {args.stl.parent / p.name}")
    if args.svg:
        with _writing("--svg", args.svg) as out:
            drawing.render(result, out, design=k)
        print(f"wrote {args.svg}")
    if args.json:
        with _writing("--json", args.json) as out:
            out.write_text(result_to_json(result, instance_name=name), encoding="utf-8")
        print(f"wrote {args.json}")
    return EXIT_OK


def add_simulate(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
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
    p.add_argument(
        "--perturb",
        action="store_true",
        help="also run under making and placing errors (the toppling tip at either end of its "
        "tolerance, the COM off, the part off its place, asymmetric closing) and list the "
        "ones the design survives",
    )
    _add_design_options(p)
    p.set_defaults(run=_cmd_simulate)


def _cmd_simulate(args: argparse.Namespace) -> int:

    from jawopt.simulate import SimulationOptions, simulate_corners

    _check_output("--trajectory", args.trajectory)
    inst, result = _solved(
        args.file, args.design, options=_design_options(args), schedule=_schedule(args)
    )
    runs = simulate_corners(
        result,
        inst,
        args.design - 1,
        options=SimulationOptions(trajectory=args.trajectory is not None),
    )
    name = inst.name or Path(args.file).stem
    failed = [r for r in runs if not r.passed]
    print(
        f"{name}, design {args.design} of {len(result.designs)} "
        f"({result.designs[args.design - 1].objective:.4g} of contact): "
        + (
            f"FAILS at {len(failed)} of {len(runs)} friction corners"
            if failed
            else f"passes at all {len(runs)} friction corners"
        )
    )
    d = result.designs[args.design - 1]
    print(
        "certified for the instance's whole friction ranges"
        if d.certified
        else f"certified for table friction μ_s ∈ [{d.table_range[0]:.3g}, {d.table_range[1]:.3g}]"
        if d.table_range
        else "certified for no table friction in the instance's range: run at the table "
        f"friction it needs, μ_s = {d.table_friction_needed:.3g}"
    )
    print(
        f"{'corner':<20} {'μ_s':>7} {'μ_t':>7} {'verdict':>7} {'final °':>9} {'θ_d °':>7} "
        f"{'penetr.':>9}  phases (s)"
    )
    for r in runs:
        phases = " ".join(f"{k} {v:.1f}" for k, v in r.phase_times.items())
        print(
            f"{r.corner:<20} {r.mu_s:>7.3g} {r.mu_t:>7.3g} {'pass' if r.passed else 'FAIL':>7} "
            f"{r.final_angle_deg:>9.2f} {r.target_deg:>7.2f} {r.peak_penetration:>9.3g}  {phases}"
        )
        if r.reason:
            print(f"{'':>21}{r.reason}")
        elif r.rebound_deg > 2.0:  # the pass band's tolerance elsewhere
            print(
                f"{'':>21}rebounded {r.rebound_deg:.1f}° as it tumbled onto its face (allowed "
                "there: it must not fall back past θ_t)"
            )
    if args.trajectory is not None:
        runs_json = json.dumps(
            [
                {
                    "corner": r.corner,
                    "mu_s": r.mu_s,
                    "mu_t": r.mu_t,
                    "passed": r.passed,
                    "columns": ["t", "theta_deg", "x_P", "z_P", "x_L", "x_R"],
                    "rows": [list(row) for row in r.trajectory],
                }
                for r in runs
            ]
        )
        with _writing("--trajectory", args.trajectory) as out:
            out.write_text(runs_json, encoding="utf-8")
        print(f"wrote {args.trajectory}")
    if args.perturb:
        failed += _print_perturbed(result, inst, args.design - 1)
    return EXIT_FOUND_PROBLEM if failed else EXIT_OK


def _print_perturbed(result: Any, inst: Any, k: int) -> list[Any]:
    """Run design k under the standard making and placing errors; print which it survives
    and return the failing runs."""
    from jawopt.simulate import simulate_perturbed

    runs = simulate_perturbed(result, inst, k)
    if result.designs[k].tip_module != "dedicated":
        print("\n(the toppling tip is the top corner of a flush module: no tip-height errors)")
    survived = [err.label for err, rs in runs if all(r.passed for r in rs)]
    print(f"\nunder making and placing errors: survives {len(survived)} of {len(runs)}")
    failing = []
    for err, rs in runs:
        bad = [r for r in rs if not r.passed]
        failing += bad
        verdict = (
            "pass" if not bad else "FAIL — " + "; ".join(f"{r.corner}: {r.reason}" for r in bad)
        )
        print(f"  {err.label:<36} {verdict}")
    return failing


def add_bench(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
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
        help="also simulate every design found (pymunk, at its certified friction corners)",
    )
    p.add_argument(
        "--perturb",
        action="store_true",
        help="with --simulate: also under making and placing errors (see 'simulate --perturb')",
    )
    p.set_defaults(run=_cmd_bench)


def _cmd_bench(args: argparse.Namespace) -> int:
    import statistics
    import time

    from jawopt.closure import form_closure
    from jawopt.design import design_jaws
    from jawopt.errors import InstanceFormatError

    if args.perturb and not args.simulate:
        raise InstanceFormatError(
            "--perturb: expected with --simulate (it adds errors to the simulation), got it "
            "alone; add --simulate"
        )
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
    sims = [0, 0, 0]  # designs simulated, passing every corner, certified for no table range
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
            from jawopt.simulate import simulate_corners, simulate_perturbed

            for k, d in enumerate(result.designs):
                runs = simulate_corners(result, inst, k)
                worst = "; ".join(
                    f"{r.corner} (μ_s {r.mu_s:.3g}, μ_t {r.mu_t:.3g}): {r.reason}"
                    for r in runs
                    if not r.passed
                )
                corners = " ".join("pass" if r.passed else "FAIL" for r in runs)
                errors = ""
                ok = all(r.passed for r in runs)
                if args.perturb:
                    perturbed = simulate_perturbed(result, inst, k)
                    lost = [e.label for e, rs in perturbed if not all(r.passed for r in rs)]
                    ok = ok and not lost
                    errors = f"; errors survived {len(perturbed) - len(lost)} of {len(perturbed)}"
                    errors += f" (not: {', '.join(lost)})" if lost else ""
                sims[0] += 1
                sims[1] += ok
                sims[2] += d.table_range is None
                print(
                    f"    design {k + 1} ({d.objective:.4g}) simulated: {corners}{errors}"
                    + (f" — {worst}" if worst else ""),
                    flush=True,
                )
    print(f"\n{len(files)} instances, {mismatches} mismatches")
    if args.simulate:
        print(
            f"simulation: {sims[1]} of {sims[0]} designs the analysis accepts pass at every "
            "corner of their certified friction ranges"
            + (" and under every making and placing error" if args.perturb else "")
            + (
                f" ({sims[2]} of them are certified for no table friction in their instance's "
                "range and are run at the table friction they need)"
                if sims[2]
                else ""
            )
        )
    failing = sims[0] - sims[1] if args.simulate else 0
    return EXIT_FOUND_PROBLEM if mismatches or failing else EXIT_OK
