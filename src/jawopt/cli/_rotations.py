"""The rotations command: which θ_d of an instance have a design (docs/rotations.md)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from jawopt.cli._common import (
    EXIT_OK,
    _add_closure_option,
    _add_design_options,
    _check_output,
    _design_options,
    _load,
    _parsed,
    _schedule,
    _writing,
)
from jawopt.errors import InstanceFormatError

__all__ = ["add_rotations"]


def _degrees(what: str, low: float, high: float):
    def convert(text: str) -> float:
        ok = lambda v: math.isfinite(v) and low <= v <= high  # noqa: E731
        return float(_parsed(text, float, f"{what} from {low:g} to {high:g} degrees", ok))

    return convert


def add_rotations(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "rotations",
        help="which desired rotations θ_d have a design (intervals, and why the gaps have none)",
        description=(
            "Map the desired rotations θ_d in (0, θ_max] of FILE's part, pose and friction that "
            "have a design: the engine is run at samples of θ_d (every --step-deg, bisected to "
            "--resolution-deg at the ends of every interval) and the intervals, their best "
            "contact length, closure margin and certified table friction, and the reason for "
            "every gap are printed. The instance's own θ_d is only marked."
        ),
    )
    p.add_argument("file", metavar="FILE", type=Path)
    p.add_argument("--json", action="store_true", help="print the JSON map instead of a table")
    p.add_argument(
        "--plot",
        type=Path,
        metavar="OUT.png",
        help="draw contact length and closure margin against θ_d (PNG, SVG or PDF)",
    )
    p.add_argument(
        "--step-deg",
        type=_degrees("a step", 0.1, 15.0),
        default=2.0,
        help="degrees between the first samples (default 2)",
    )
    p.add_argument(
        "--resolution-deg",
        type=_degrees("a resolution", 0.01, 1.0),
        default=0.1,
        help="interval ends are bisected to this (default 0.1)",
    )
    _add_closure_option(p)
    _add_design_options(p)
    p.set_defaults(run=_cmd_rotations)


def _cmd_rotations(args: argparse.Namespace) -> int:
    from jawopt.rotations import feasible_rotations, rotation_map_to_json

    if args.plot is not None and args.plot.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InstanceFormatError(
            f"--plot: expected a .png, .svg or .pdf file name, got {str(args.plot)!r}"
        )
    if args.resolution_deg > args.step_deg:
        raise InstanceFormatError(
            f"--resolution-deg: expected at most --step-deg ({args.step_deg:g}), got "
            f"{args.resolution_deg:g}"
        )
    _check_output("--plot", args.plot)
    inst = _load(args.file)
    name = inst.name or args.file.stem
    m = feasible_rotations(
        inst,
        step_deg=args.step_deg,
        resolution_deg=args.resolution_deg,
        fine_deg=max(0.25, args.resolution_deg),
        closure=args.closure,
        options=_design_options(args),
        schedule=_schedule(args),
    )
    if args.plot is not None:
        from jawopt.rotation_plot import plot_rotation_map

        with _writing("--plot", args.plot) as out:
            plot_rotation_map(m, out, title=name)
    if args.json:
        sys.stdout.write(rotation_map_to_json(m))
    else:
        _print_table(m, name)
        if args.plot is not None:
            print(f"\nplot written to {args.plot}")
    return EXIT_OK


def _print_table(m, name: str) -> None:
    deg = math.degrees
    sense = "clockwise" if m.clockwise else "counter-clockwise"
    print(
        f"{name}: θ_t = {deg(m.theta_t):.3f}°, θ_max = {deg(m.theta_max):.3f}° ({sense}); "
        f"{len(m.samples)} θ_d evaluated (every {deg(m.step):g}°, interval ends to "
        f"{deg(m.resolution):g}°); the file's θ_d = {deg(m.theta_d):.3f}° "
        + ("has a design" if m.feasible(m.theta_d) else "has none")
    )
    if not m.intervals:
        print("no θ_d has a design")
    else:
        print(
            f"\n{'θ_d from °':>10} {'to °':>7} {'best contact':>13} {'at °':>7} "
            f"{'closure margin':>15} {'certified':>10}  table friction μ_s from"
        )
        for i in m.intervals:
            best = i.best
            lo, hi = i.closure_margins
            cert = (
                "all"
                if i.certified_everywhere
                else ("some" if any(s.certified for s in i.samples) else "none")
            )
            tf = i.table_friction
            table = (
                "— (above μ_s,max)"
                if tf is None
                else (f"{tf[0]:.3g}" if tf[1] - tf[0] < 5e-4 else f"{tf[0]:.3g}–{tf[1]:.3g}")
            )
            print(
                f"{deg(i.lo):>10.2f} {deg(i.hi):>7.2f} {best.objective or 0.0:>13.4g} "
                f"{deg(best.theta_d):>7.2f} {f'{lo:.3g}–{hi:.3g}':>15} {cert:>10}  {table}"
            )
    print("\nno design:")
    for g in m.gaps:
        told = g.diagnosis  # the analysis's own verdict, when it is not per tip pair
        overall = "" if told.startswith(("every tip pair fails", "e_")) else f": {told}"
        print(f"  {deg(g.lo):6.2f}–{deg(g.hi):6.2f}°{overall}")
        for c in g.causes:
            pair = "" if c.pair is None else f"e_{c.pair[0]}/e_{c.pair[1]} "
            phase = "" if c.phase is None else f"[{c.phase.value}] "
            words = c.words or c.diagnosis
            print(f"    {deg(c.lo):6.2f}–{deg(c.hi):6.2f}°  {phase}{pair}{words}")
