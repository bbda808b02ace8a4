"""What the ``jawopt`` commands share: the parser class, exit codes, argument types,
loading an instance, and the optional libraries each command needs."""

from __future__ import annotations

import argparse
import contextlib
import errno
import importlib.util
import math
import os
import shutil
import sys
import tempfile
import warnings
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

from jawopt.errors import InstanceFormatError, JawoptError
from jawopt.instance import Instance
from jawopt.io import load_instance

EXIT_OK, EXIT_FOUND_PROBLEM, EXIT_USAGE = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's own usage errors: status 2
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def _parsed(text: str, convert: Callable[[str], Any], what: str, ok: Callable[[Any], bool]) -> Any:
    """``text`` converted, or an argparse error saying what was expected and what came."""
    try:
        value = convert(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
    if not ok(value):
        raise argparse.ArgumentTypeError(f"expected {what}, got {value}")
    return value


def _positive_int(text: str) -> int:
    return int(_parsed(text, int, "a positive whole number", lambda v: v >= 1))


def _length(text: str) -> float:
    return float(
        _parsed(text, float, "a length (a number >= 0)", lambda v: math.isfinite(v) and v >= 0)
    )


def _share(text: str) -> float:
    what = "a share of the weight (a number from 0 up to, not including, 1)"
    return float(_parsed(text, float, what, lambda v: math.isfinite(v) and 0 <= v < 1))


def _port(text: str) -> int:
    return int(_parsed(text, int, "a port number from 1 to 65535", lambda v: 1 <= v <= 65535))


def _angle_deg(text: str) -> float:
    what = "an angle in degrees from -180 to 180"
    return float(_parsed(text, float, what, lambda v: math.isfinite(v) and -180 <= v <= 180))


# a full disk is no user mistake: status 1, as for a check that finds a problem
_FULL = {errno.ENOSPC, getattr(errno, "EDQUOT", errno.ENOSPC), errno.EFBIG}


class OutputError(JawoptError):
    """An output file that cannot be written; :attr:`status` is the exit status."""

    def __init__(self, message: str, status: int = EXIT_USAGE) -> None:
        super().__init__(message)
        self.status = status


def _output_error(flag: str, path: Path, exc: OSError) -> OutputError:
    """What went wrong writing ``path`` (given as ``flag``), in words, and what to do."""
    parent = path.parent
    head = f"{flag}: cannot write {path}: "
    if exc.errno in _FULL:
        return OutputError(
            head + "no space left on the device; free some space or give a path on another disk",
            EXIT_FOUND_PROBLEM,
        )
    if not parent.exists():
        why = f"the directory {parent} does not exist; give a path in an existing directory"
    elif not parent.is_dir():
        why = f"{parent} is not a directory; give a path in an existing directory"
    elif exc.errno in (errno.EACCES, errno.EPERM):
        why = f"no permission to write in {parent}; give a path in a directory you can write to"
    elif exc.errno == errno.EROFS:
        why = f"{parent} is on a read-only file system; give a path in a directory you can "
        why += "write to"
    else:
        why = f"{parent} takes no new files ({exc.strerror or exc}); give a path in a "
        why += "directory you can write to"
    return OutputError(head + why)


def _check_output(flag: str, path: Path | None) -> None:
    """Stop before any work when ``path`` (given as ``flag``) cannot be written: its
    directory is missing, is no directory or takes no files, or ``path`` is a directory."""
    if path is None:
        return
    if path.is_dir():
        raise OutputError(f"{flag}: cannot write {path}: it is a directory; give a file name")
    try:
        os.rmdir(tempfile.mkdtemp(dir=path.parent, prefix=".jawopt-"))
    except OSError as exc:
        raise _output_error(flag, path, exc) from None


@contextlib.contextmanager
def _writing(flag: str, path: Path) -> Iterator[Path]:
    """A path to write ``path`` to (given as ``flag``): in a fresh hidden directory beside
    it, every file written there moved beside ``path`` at the end (the files a writer
    derives from the name too: OUT-L.stl, the .json beside a map).  On a failure no file
    is left, an old ``path`` stands, and an OSError becomes one message."""
    try:
        work = Path(tempfile.mkdtemp(dir=path.parent, prefix=".jawopt-"))
    except OSError as exc:
        raise _output_error(flag, path, exc) from None
    try:
        yield work / path.name
        for f in sorted(work.iterdir()):
            os.replace(f, path.parent / f.name)
    except OSError as exc:
        raise _output_error(flag, path, exc) from None
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _load(path: Path) -> Instance:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        inst = load_instance(path)
    for w in caught:
        print(f"{path}: warning: {w.message}", file=sys.stderr)
    return inst


def _add_closure_option(p: argparse.ArgumentParser) -> None:
    """``--closure``: the form-closure backends (``closure.METHODS``, held equal by a test;
    written out so that building the parser imports no solver)."""
    p.add_argument(
        "--closure",
        choices=["lp", "hull", "lp-cvxpy", "lp-inradius"],
        default="lp",
        help="form-closure backend (default lp)",
    )


def _add_design_options(p: argparse.ArgumentParser) -> None:
    """The design options a command that designs takes (solve, render, export, simulate),
    so that each can design what `solve` designed."""
    p.add_argument(
        "--tip-margin",
        type=_length,
        default=None,
        metavar="LENGTH",
        help="least distance from the toppling tip to the ends of its feasible interval, in "
        "the instance's units (default 1%% of the part's size)",
    )
    p.add_argument(
        "--min-clearance",
        type=_length,
        default=None,
        metavar="LENGTH",
        help="least distance of the tips and module faces from the part's vertices, applied "
        "when the instance's epsilon is smaller (default 1%% of the part's size; 0 allows a "
        "tip on a vertex)",
    )
    p.add_argument(
        "--module-clearance",
        type=_length,
        default=None,
        metavar="LENGTH",
        help="least distance between the modules and the part over the motion, apart from "
        "the intended contacts (default 0.5%% of the part's size; 0 cuts the modules at "
        "the part's swept outline)",
    )
    p.add_argument(
        "--push-margin",
        type=_share,
        default=None,
        metavar="SHARE",
        help="share of the part's weight the rear support must keep while the part is "
        "pushed along the table, away from premature rolling (default 0.1; 0 is the "
        "paper's condition)",
    )
    p.add_argument(
        "--landing",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="experimental: for a target on the next face (target_edge), let the pushing tip "
        "slide off the landing edge while the jaws open to lower the part onto its face "
        "(docs/model.md §3.5; off by default: the tumble is not yet modelled well enough, "
        "and a few of its designs fail the simulation — check them with jawopt simulate "
        "--perturb)",
    )
    p.add_argument(
        "--table-fixture",
        action="store_true",
        help="for a target on the next face (target_edge, θ_d = θ_max): count the table "
        "under the landed face as contacts of the final grasp — a fixture that holds the "
        "part on the table, not a grasp that lifts it (a triangle on its face needs it: "
        "the jaws alone touch it along two directions only)",
    )
    p.add_argument(
        "--schedule",
        choices=["dwell", "closing-fall"],
        default="dwell",
        help="how the gripper closes: the jaws dwell while the part falls (default), or the "
        "right jaw keeps closing during the fall (investigated, not better: "
        "docs/simulation.md)",
    )


def _schedule(args: argparse.Namespace) -> Any:
    from jawopt.design.schedule import SCHEDULES

    return SCHEDULES[getattr(args, "schedule", "dwell")]


def _design_options(args: argparse.Namespace) -> Any:
    import dataclasses

    from jawopt.design import DesignOptions
    from jawopt.mechanics.feasible import DEFAULT_OPTIONS

    feasibility = DEFAULT_OPTIONS
    if args.push_margin is not None:
        feasibility = dataclasses.replace(DEFAULT_OPTIONS, push_rear_share=args.push_margin)
    if getattr(args, "landing", None) is not None:
        feasibility = dataclasses.replace(feasibility, landing=args.landing)
    return DesignOptions(
        tip_margin=args.tip_margin,
        min_clearance=args.min_clearance,
        module_clearance=args.module_clearance,
        feasibility=feasibility,
        table_fixture=bool(getattr(args, "table_fixture", False)),
    )


def _solved(
    path: Path, rank: int, need_design: bool = True, options: Any = None, schedule: Any = None
):
    from jawopt.design import DesignOptions, design_jaws
    from jawopt.design.schedule import DEFAULT_SCHEDULE

    inst = _load(path)
    result = design_jaws(
        inst,
        top=max(rank, 5),
        options=options or DesignOptions(),
        schedule=schedule or DEFAULT_SCHEDULE,
    )
    if need_design and not result.designs:
        raise InstanceFormatError(f"{path}: no design to draw or export: {result.diagnosis()}")
    if need_design and rank > len(result.designs):
        raise InstanceFormatError(
            f"--design: expected a rank from 1 to {len(result.designs)}, got {rank}"
        )
    return inst, result


def _modules(segments) -> str:
    """One jaw's modules as "edge:z_lo–z_hi" (a dedicated tip module as "tip:…")."""
    return " ".join(f"{'tip' if m.is_tip else m.edge}:{m.z_lo:.4g}–{m.z_hi:.4g}" for m in segments)


_EXTRA_OF = {
    "matplotlib": "plot",
    "ezdxf": "export",
    "stl": "export",
    "fastapi": "web",
    "starlette": "web",
    "uvicorn": "web",
    "pymunk": "sim",
    "dask": "dask",
    "distributed": "dask",
}
_DISTRIBUTION = {"stl": "numpy-stl", "distributed": "dask.distributed"}


def _extras_needed(args: argparse.Namespace) -> list[tuple[str, tuple[str, ...]]]:
    """(extra, its modules) of every extra this command line uses."""
    c = args.command
    if c == "serve":  # the page's downloads are the exports
        return [("web", ("fastapi", "uvicorn", "matplotlib", "ezdxf", "stl"))]
    if c == "simulate" or (c == "bench" and args.simulate):
        return [("sim", ("pymunk",))]
    if c == "render" or (c in ("topple", "rotations") and args.plot is not None):
        return [("plot", ("matplotlib",))]
    if c == "existence":
        dask = [("dask", ("distributed",))] if args.scheduler else []
        return [("plot", ("matplotlib",)), *dask]
    if c == "export":
        wanted = (("ezdxf", args.dxf), ("stl", args.stl), ("matplotlib", args.svg))
        return [("export", tuple(m for m, path in wanted if path is not None))]
    return []


def _missing_extra(extras: Sequence[str], modules: Sequence[str]) -> JawoptError:
    names = [_DISTRIBUTION.get(m, m) for m in modules]
    listed = names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"
    return JawoptError(
        f"{listed} {'is' if len(names) == 1 else 'are'} not installed; install "
        f"{'the extra' if len(extras) == 1 else 'the extras'}: "
        f"pip install 'jawopt[{','.join(extras)}]'"
    )


def _require_extras(args: argparse.Namespace) -> None:
    """Stop before any work when the command needs an optional library that is missing."""
    extras, missing = [], []
    for extra, modules in _extras_needed(args):
        absent = [m for m in modules if importlib.util.find_spec(m) is None]
        if absent:
            extras.append(extra)
            missing += absent
    if missing:
        raise _missing_extra(extras, missing)
