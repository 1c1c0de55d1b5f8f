"""Command line of ``polarguide check``: argument parsing and printing, on the CLI side.

:mod:`polarguide.rules` holds the regulatory checks and knows nothing of the command line
(no regulatory or physics module imports :mod:`polarguide.cli`).
"""

from __future__ import annotations

import argparse
import math

from polarguide.errors import InputError
from polarguide.rules import check as rules_check


def run_check(args: argparse.Namespace) -> int:
    """Runner of ``polarguide check``: prints the report or the JSON object; exit code 0.

    Bad input raises :class:`~polarguide.errors.InputError` (the CLI prints it and exits 2).
    """
    from polarguide.ship.model import (
        load_ship,  # imported on use: keeps the command line's start-up short
    )

    gm = getattr(args, "gm", None)
    if gm is not None and not math.isfinite(gm):
        raise InputError("must be a finite number", field="--gm", value=gm)
    ship = load_ship(args.ship)
    res = rules_check.check(ship, args.loading, gm_m=gm, c2=not getattr(args, "no_c2", False))
    if args.json:
        from polarguide.cli.common import (
            print_json,  # imported on use: keeps the command line's start-up short
        )

        print_json(res.to_dict())
    else:
        print(rules_check.format_report(res))
    return 0


def add_subparser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``check SHIP --loading NAME [--gm M] [--no-c2] [--json]``."""
    p = subparsers.add_parser(
        "check", help="IMO SGISC parametric-roll Level 1 and 2 (C1, C2) and ABS susceptibility",
        description="IMO SGISC (MSC.1/Circ.1627) parametric-roll Level 1, Level 2 (C1, C2) and "
                    "the ABS susceptibility check of one loading. Several regulatory constants "
                    "are recalled, not verified (see the report).")
    p.add_argument("ship", metavar="SHIP", help="ship TOML file or shipped ship name (demo)")
    p.add_argument("--loading", required=True, help="loading name from the ship file")
    p.add_argument("--gm", type=float, help="GM to use instead of the loading's [m]")
    p.add_argument("--no-c2", action="store_true",
                   help="skip the C2 roll simulations (c2 is null in the output)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_check)
    return p
