"""The ``jawopt`` command line: a thin layer over the library.

User mistakes (bad files, bad arguments) print one clear message and exit with status 2;
a check that finds a problem (``validate``) exits with status 1.  No traceback is shown
for a user mistake.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from jawopt._version import __version__
from jawopt.cli import _design, _inspect
from jawopt.cli._common import (
    _EXTRA_OF,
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
        return int(args.run(args))
    except JawoptError as exc:
        print(f"jawopt {args.command}: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except ModuleNotFoundError as exc:  # an optional library _extras_needed did not foresee
        top = (exc.name or "").split(".")[0]
        if top not in _EXTRA_OF:
            raise
        print(f"jawopt {args.command}: {_missing_extra([_EXTRA_OF[top]], [top])}", file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:  # pragma: no cover - e.g. piping into head
        return EXIT_OK


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
