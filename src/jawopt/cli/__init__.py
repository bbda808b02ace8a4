"""The ``jawopt`` command line: a thin layer over the library.

User mistakes (bad files, bad arguments, an output path that cannot be written) print one
clear message and exit with status 2; a check that finds a problem (``validate``) and a
full disk exit with status 1.  No traceback is shown for either.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from jawopt._version import __version__
from jawopt.cli import _design, _inspect, _rotations
from jawopt.cli._common import (
    _EXTRA_OF,
    _FULL,
    EXIT_FOUND_PROBLEM,
    EXIT_OK,
    EXIT_USAGE,
    _extras_needed,  # noqa: F401  (re-exported for the tests of the extras)
    _missing_extra,
    _Parser,
    _require_extras,
)
from jawopt.errors import JawoptError

__all__ = ["main"]

# each command's parser, in the order `jawopt --help` lists them
_COMMANDS = [
    _inspect.add_validate,
    _inspect.add_poses,
    _design.add_solve,
    _design.add_render,
    _design.add_export,
    _design.add_simulate,
    _inspect.add_existence,
    _inspect.add_serve,
    _design.add_bench,
    _inspect.add_topple,
    _rotations.add_rotations,
    _inspect.add_closure_compare,
    _inspect.add_schema,
]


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
    for add in _COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    try:
        _require_extras(args)
        status = int(args.run(args))
        sys.stdout.flush()  # a full disk shows here, not after main returned
        return status
    except JawoptError as exc:
        print(f"jawopt {args.command}: {exc}", file=sys.stderr)
        return getattr(exc, "status", EXIT_USAGE)
    except ModuleNotFoundError as exc:  # an optional library _extras_needed did not foresee
        top = (exc.name or "").split(".")[0]
        if top not in _EXTRA_OF:
            raise
        print(f"jawopt {args.command}: {_missing_extra([_EXTRA_OF[top]], [top])}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:  # pragma: no cover - e.g. piping into head
        return EXIT_OK
    except OSError as exc:  # the output files report their own; this is standard output
        if exc.errno not in _FULL:
            raise
        _drop_stdout()
        print(
            f"jawopt {args.command}: cannot write the output: no space left on the device; "
            "free some space or send the output elsewhere",
            file=sys.stderr,
        )
        return EXIT_FOUND_PROBLEM


def _drop_stdout() -> None:
    """Point standard output at the null device, so that the interpreter's last flush of
    what could not be written does not fail again (with a traceback) at exit."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a file (a test's capture)
        return
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, fd)
    os.close(null)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
