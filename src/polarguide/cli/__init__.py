"""Command line: ``polarguide`` (also ``python -m polarguide``), one module per command.

Each subcommand is a few lines that call the modules; bad input prints one message naming the
file, field and value and exits with status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence

from polarguide import __version__
from polarguide.cli.common import EXIT_INPUT
from polarguide.errors import InputError

__all__ = []


# ----------------------------------------------------------------------------------------------
def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="polarguide", description=(
        "Operator guidance against parametric roll: hydrostatics in waves, roll simulation, "
        "polar danger zones."))
    p.add_argument("--version", action="version", version=f"polarguide {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")

    from polarguide.cli import (
        check,
        cube,
        hydrostatics,
        monitor,
        serve,
        sheets,
        ship,
        simulate,
        voyage,  # imported on use: keeps the command line's start-up short
    )

    hydrostatics.add_subparser(sub)
    simulate.add_subparser(sub)
    cube.add_subparser(sub)
    serve.add_subparser(sub)
    sheets.add_subparser(sub)
    check.add_subparser(sub)
    ship.add_subparser(sub)
    monitor.add_subparser(sub)
    voyage.add_subparser(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_INPUT
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            return int(args.func(args) or 0)
    except InputError as exc:
        print(f"polarguide: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except (OSError, ValueError) as exc:
        print(f"polarguide: error: {exc}", file=sys.stderr)
        return EXIT_INPUT


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
