"""``polarguide monitor SOURCE [--ship SHIP --loading NAME] [--json]``."""

from __future__ import annotations

import argparse
import json
import sys

from polarguide.errors import InputError


def add_subparser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``monitor`` on the CLI's subparsers."""
    p = subparsers.add_parser(
        "monitor", help="read the ship's motion sensors: roll period, GM check, parametric-roll alarm",
        description="Read roll and pitch (and heave) from a CSV log (t_s,roll_deg,pitch_deg"
                    "[,heave_m]), udp://HOST:PORT or serial:///dev/ttyX[?baud=N] (NMEA 0183: "
                    "XDR angles, PSXN,23, PHTRO); print the roll period, the GM it implies and "
                    "the parametric-roll onset alarm. Data-quality counts go to stderr at the end.")
    p.add_argument("source", metavar="SOURCE",
                   help="CSV log, udp://HOST:PORT or serial:///dev/ttyX[?baud=N]")
    p.add_argument("--ship", help="ship TOML or shipped ship name, for the GM check")
    p.add_argument("--loading", help="loading name (with --ship)")
    p.add_argument("--gm", type=float, help="GM as entered by the master, instead of the "
                                            "loading's [m]")
    p.add_argument("--replay", choices=("fast", "realtime"), default="fast",
                   help="CSV logs: as fast as possible (default) or at real time")
    p.add_argument("--every", type=float, default=2.0, metavar="S",
                   help="print a status row every S seconds of motion time (default 2)")
    p.add_argument("--json", action="store_true",
                   help="one JSON object per line: {t_s, roll_deg, pitch_deg, roll_period_s, "
                        "gm_from_period_m, alarm, ...}")
    p.set_defaults(func=run_cli)
    return p


def run_cli(args: argparse.Namespace) -> int:
    from polarguide.monitor.engine import (
        run_monitor,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.ship.model import (
        load_ship,  # imported on use: keeps the command line's start-up short
    )

    if (args.ship is None) != (args.loading is None):
        raise InputError("--ship and --loading go together", field="--ship/--loading",
                         value=[args.ship, args.loading])
    if args.every is not None and not args.every > 0:
        raise InputError("must be positive", field="--every", value=args.every)
    ship = load_ship(args.ship) if args.ship else None
    if ship is not None:
        ship.loading(args.loading)
    if args.gm is not None and not (args.gm > 0):
        raise InputError("must be a positive number", field="--gm", value=args.gm)
    try:
        mon = run_monitor(args.source, ship=ship, loading=args.loading, gm_m=args.gm,
                          replay=args.replay, json_out=args.json, every_s=args.every)
    except KeyboardInterrupt:
        return 0
    q = mon.stats.as_dict()
    print("polarguide monitor: data quality " + json.dumps(q), file=sys.stderr)
    return 0
