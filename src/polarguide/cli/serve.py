"""``polarguide serve``: the bridge dashboard, served locally (no internet)."""

from __future__ import annotations

import argparse
import sys

from polarguide.dashboard.server import APP_PATH, DEFAULT_ADDRESS, DEFAULT_PORT, serve


def add_subparser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``serve`` on the CLI's subparsers; sets ``func=run_cli``."""
    p = subparsers.add_parser(
        "serve", help="the bridge dashboard (offline web app)",
        description="Serve the bridge dashboard: polar danger zones and recommended course and "
                    "speed changes, read from a cube. Open http://ADDRESS:PORT/polarguide.")
    p.add_argument("--cube", default=None,
                   help="cube file or shipped cube name (default: the embedded demo cube)")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help="TCP port (default 5006)")
    p.add_argument("--address", default=DEFAULT_ADDRESS,
                   help="address to bind (default 127.0.0.1: this computer only; use the "
                        "bridge LAN address or 0.0.0.0 for other displays)")
    p.add_argument("--allow-websocket-origin", action="append", default=[],
                   metavar="HOST[:PORT]", help="extra host name the displays use (repeatable)")
    p.add_argument("--ship", default=None,
                   help="ship file or name the bridge expects (warns if the cube is for another)")
    p.add_argument("--show", action="store_true", help="open a browser")
    p.add_argument("--monitor", metavar="SOURCE", default=None,
                   help="motion sensors for the live strip and the parametric-roll alarm: a CSV "
                        "log (replayed at real time), udp://HOST:PORT or serial:///dev/ttyX")
    p.set_defaults(func=run_cli)
    return p


def run_cli(args: argparse.Namespace) -> int:
    """Run ``polarguide serve`` from parsed arguments; returns the exit code."""
    from polarguide.cube.query import (
        load_guide,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.errors import (
        InputError,  # imported on use: keeps the command line's start-up short
    )

    if not 0 <= args.port <= 65535:
        raise InputError("must be a TCP port 0-65535", field="--port", value=args.port)
    try:
        load_guide(args.cube or "demo")
    except InputError as exc:
        # still serve: the page explains the problem to whoever opens it
        print(f"polarguide serve: warning: {exc}; the page will say so", file=sys.stderr)
    url_host = "127.0.0.1" if args.address in ("0.0.0.0", "", "::") else args.address
    print(f"polarguide serve: http://{url_host}:{args.port}/{APP_PATH} (Ctrl-C to stop)",
          file=sys.stderr)
    hub = None
    if getattr(args, "monitor", None):
        from polarguide.dashboard.monitor_pane import (
            MonitorHub,  # imported on use: keeps the command line's start-up short
        )
        from polarguide.ship.model import (
            load_ship,  # imported on use: keeps the command line's start-up short
        )

        hub = MonitorHub(args.monitor, ship=load_ship(args.ship or "demo")).start()
    try:
        serve(args.cube, port=args.port, address=args.address, show=args.show,
              allow_websocket_origin=args.allow_websocket_origin, ship=args.ship, monitor=hub)
    except KeyboardInterrupt:
        return 0
    except OSError as exc:
        print(f"polarguide serve: error: cannot serve on {args.address}:{args.port} ({exc})",
              file=sys.stderr)
        return 2
    return 0
