"""``polarguide voyage``: screen a planned route against a wave forecast and the cube.

    polarguide voyage ROUTE --forecast FILE [FILE ...] --loading NAME [--gm M] [--cube CUBE]
                      [--step-h 3] [--json] [--out voyage.nc|.csv] [--pdf voyage.pdf]

ROUTE is an RTZ file (1.0-1.2), a CSV of waypoints, or ``demo`` (the shipped demo route and its
synthetic forecast). Bad input gets one message naming the file, field and value, and exit
status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

from polarguide.errors import InputError
from polarguide.voyage.demo import DEMO_FORECAST, DEMO_LOADING, DEMO_ROUTE, demo_dir

if TYPE_CHECKING:
    from polarguide.cube.query import CubeGuide
    from polarguide.voyage.forecast import Forecast
    from polarguide.voyage.route import Plan, Route

__all__ = ["add_subparser", "run"]

EXIT_INPUT = 2


def add_subparser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``voyage`` on the CLI's subparsers."""
    p = subparsers.add_parser(
        "voyage", help="screen a planned route against a wave forecast, step by step",
        description="The forecast along the planned route at every time step: wind sea and "
                    "swell at the ship, the zone from the cube, and for every step in caution "
                    "or danger the smallest change that clears it (speed on that leg, course "
                    "offset, later departure). ROUTE 'demo' runs the shipped demo voyage.")
    add_arguments(p)
    p.set_defaults(func=run)
    return p


def add_arguments(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    p.add_argument("route", metavar="ROUTE", help="RTZ route (1.0-1.2), CSV waypoints, or demo")
    p.add_argument("--forecast", nargs="+", metavar="FILE",
                   help="wave forecast files: GRIB 1/2 or CF netCDF (several: merged)")
    p.add_argument("--loading", help="loading name (as in the cube)")
    p.add_argument("--gm", type=float, help="GM, free-surface corrected [m] (default: the "
                                            "route's vesselGM)")
    p.add_argument("--cube", default="demo", help="cube file or shipped cube name (demo)")
    p.add_argument("--step-h", type=float, default=3.0, help="time step [h] (default 3)")
    p.add_argument("--departure", help="departure time, ISO 8601 UTC (default: the schedule's)")
    p.add_argument("--speed-kn", type=float,
                   help="speed on legs without a scheduled speed [kn]")
    p.add_argument("--max-roll-deg", type=float,
                   help="danger angle (default: the route's vesselMaxRoll, else the loading's "
                        "roll limit) [deg]")
    p.add_argument("--max-delay-h", type=float, default=48.0,
                   help="longest later departure searched [h] (default 48)")
    p.add_argument("--live", action="store_true",
                   help="run the live two-system simulation where wind sea and swell both "
                        "matter (slow: about a second or more per step)")
    p.add_argument("--live-points", type=int, default=10,
                   help="at most this many steps assessed live (default 10)")
    p.add_argument("--live-budget-s", type=float, default=120.0,
                   help="wall-clock budget of the live assessment [s] (default 120)")
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else")
    p.add_argument("--out", help="write the timeline as .csv or .nc")
    p.add_argument("--pdf", help="write the printed voyage page (PDF)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def load_inputs(args: argparse.Namespace
                ) -> tuple[Route, Plan, Forecast, CubeGuide, str, float]:
    """Route, plan, forecast and cube from the parsed arguments."""
    from polarguide.cube.query import (
        load_guide,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.voyage import (
        route as rt,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.voyage.forecast import (
        read_forecasts,  # imported on use: keeps the command line's start-up short
    )

    name = args.route
    forecasts = args.forecast
    loading = args.loading
    if name == "demo":
        d = demo_dir()
        name = str(d / DEMO_ROUTE)
        forecasts = forecasts or [str(d / DEMO_FORECAST)]
        loading = loading or DEMO_LOADING
    if not forecasts:
        raise InputError("give the forecast files", field="--forecast")
    if not loading:
        raise InputError("give the loading", field="--loading")
    r = rt.read_route(name)
    dep = None
    if args.departure:
        dep = rt.parse_time(args.departure, field="--departure")
    if args.speed_kn is not None and not (0 < args.speed_kn <= 60):
        raise InputError("must lie in (0, 60] kn", field="--speed-kn", value=args.speed_kn)
    plan = rt.plan_voyage(r, departure_s=dep, speed_kn=args.speed_kn)
    fc = read_forecasts(forecasts, area=rt.route_area(r))
    guide = load_guide(args.cube)
    gm = args.gm if args.gm is not None else r.vessel_gm_m
    if gm is None or not math.isfinite(gm):
        raise InputError("no GM: give --gm (the route's routeInfo has no vesselGM)",
                         source=r.source, field="--gm")
    return r, plan, fc, guide, loading, float(gm)


def run(args: argparse.Namespace) -> int:
    """Run ``polarguide voyage`` from parsed arguments; returns the exit status."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)
            return _run(args)
    except InputError as exc:
        print(f"polarguide voyage: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT
    except BrokenPipeError:          # output piped into a pager that closed
        return 0
    except (OSError, ValueError) as exc:
        print(f"polarguide voyage: error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT


def _one_line(exc) -> str:
    return " ".join(str(exc).split())


def _run(args) -> int:
    from polarguide.voyage import (  # imported on use: keeps the command line's start-up short
        assess,
        report,
    )

    if not (args.step_h > 0 and args.step_h <= 24):
        raise InputError("must lie in (0, 24] h", field="--step-h", value=args.step_h)
    if args.max_delay_h < 0:
        raise InputError("must be >= 0", field="--max-delay-h", value=args.max_delay_h)
    if args.out and Path(args.out).suffix.lower() not in (".csv", ".nc"):
        raise InputError("must end in .csv or .nc", field="--out", value=args.out)
    r, plan, fc, guide, loading, gm = load_inputs(args)
    max_roll = args.max_roll_deg if args.max_roll_deg is not None else r.vessel_max_roll_deg
    thr = assess.voyage_thresholds(guide, loading, max_roll,
                                   source=None if args.max_roll_deg is not None else r.source)
    n = assess.step_times(plan, args.step_h).size
    bar = None
    if not args.no_progress:
        from tqdm import (
            tqdm,  # imported on use: keeps the command line's start-up short
        )

        bar = tqdm(total=n, unit="step", desc="voyage", file=sys.stderr, disable=None,
                   leave=False)
    try:
        voy = assess.assess_voyage(plan, fc, guide, loading, gm, step_h=args.step_h,
                                   thresholds=thr, max_delay_h=args.max_delay_h,
                                   live=args.live, live_points=args.live_points,
                                   live_budget_s=args.live_budget_s,
                                   progress=(bar.update if bar is not None else None))
    finally:
        if bar is not None:
            bar.close()
    if args.out:
        report.write_output(voy, args.out)
    if args.pdf:
        report.write_pdf(voy, args.pdf)
    if args.json:
        print(json.dumps(report.to_json(voy), allow_nan=False))
    else:
        print(report.table_text(voy))
        for what, path in (("timeline", args.out), ("voyage page", args.pdf)):
            if path:
                print(f"wrote the {what}: {path}")
    return 0
