"""``polarguide cube build|info``: the offline cube of maximum roll and its summary.
"""

from __future__ import annotations

import argparse
import sys
import textwrap

from polarguide.cli.common import print_json

__all__ = []


def cmd_cube_build(args: argparse.Namespace) -> int:
    from polarguide.cube.build import (
        build_cube,  # imported on use: keeps the command line's start-up short
    )

    out = build_cube(args.ship, args.grid, args.out, scheduler=args.scheduler,
                     workers=args.workers, progress=not args.quiet, in_process=args.in_process)
    print(f"wrote {out}", file=sys.stderr)
    return 0


def cmd_cube_info(args: argparse.Namespace) -> int:
    from polarguide.cube.build import (
        cube_info,  # imported on use: keeps the command line's start-up short
    )

    info = cube_info(args.cube)
    if args.json:
        print_json(info)
        return 0
    print(f"cube {info['path']}: {info['ship_name']}, {info['cells']} cells")
    print(textwrap.fill(info["method"], width=96, initial_indent="  ", subsequent_indent="  "))
    for k, v in info["axes"].items():
        print(f"  {k:14s} {v}")
    m = info["max_roll_deg"]
    print(f"  max roll [deg]  min {m['min']:.1f}  mean {m['mean']:.1f}  max {m['max']:.1f};"
          f"  largest p_capsize {info['p_capsize_max']:.2f}")
    for k in ("model", "duration_s", "realizations", "seed", "polarguide_version", "created",
              "ship_sha256"):
        print(f"  {k:18s} {info['attrs'].get(k)}")
    return 0


def add_subparser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``cube`` on the command line's subparsers."""
    c = sub.add_parser("cube", help="build or inspect a roll cube")
    csub = c.add_subparsers(dest="cube_command", metavar="CUBECOMMAND")
    cb = csub.add_parser("build", help="build a cube from a ship and a grid file")
    cb.add_argument("ship", metavar="SHIP")
    cb.add_argument("--grid", required=True, help="grid TOML (interfaces section 4)")
    cb.add_argument("--out", required=True, help="cube file to write (.nc)")
    cb.add_argument("--scheduler", help="existing Dask scheduler, e.g. tcp://HOST:8786")
    cb.add_argument("--workers", type=int, help="local Dask workers (default: all cores)")
    cb.add_argument("--in-process", action="store_true",
                    help="no Dask: run in this process with numba threads")
    cb.add_argument("--quiet", action="store_true", help="no progress bar")
    cb.set_defaults(func=cmd_cube_build)
    ci = csub.add_parser("info", help="summary of a cube")
    ci.add_argument("cube", metavar="CUBE")
    ci.add_argument("--json", action="store_true")
    ci.set_defaults(func=cmd_cube_info)

    return c
