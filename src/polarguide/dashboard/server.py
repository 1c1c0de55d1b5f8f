"""Serving the dashboard: ``polarguide serve [--cube CUBE.nc] [--port 5006] [--address 127.0.0.1]``.

Offline by construction (ecosystem notes §1): Bokeh and Panel resources come from the server's
own ``/static`` (the default "server" resource mode; ``BOKEH_RESOURCES`` must not be ``inline``
or ``cdn``), no Tabler icons, no Google-font designs, a single app (no index page).
"""

from __future__ import annotations

import logging
import os
import socket
import time
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import threading
    from collections.abc import Iterable
    from typing import Any

    from bokeh.server.server import Server
    from panel.io.threads import StoppableThread

    from polarguide.dashboard.monitor_pane import MonitorHub

DEFAULT_PORT = 5006
DEFAULT_ADDRESS = "127.0.0.1"
APP_PATH = "polarguide"
"""URL path of the app: ``http://ADDRESS:PORT/polarguide`` (``/`` redirects there)."""


def websocket_origins(address: str, port: int, extra: Iterable[str] | None = ()) -> list[str]:
    """Hosts the browser may open the websocket from.

    Parameters
    ----------
    address : str
        Address the server binds. ``127.0.0.1``/``localhost``: only this computer. A specific
        address: that address (and this computer). ``0.0.0.0`` or ``""``: every name and
        address of this computer.
    port : int
    extra : iterable of str
        More ``HOST[:PORT]`` entries (``--allow-websocket-origin``).

    Returns
    -------
    list of str
        ``HOST:PORT`` entries.
    """
    hosts = {"127.0.0.1", "localhost"}
    if address not in ("127.0.0.1", "localhost", "::1"):
        if address in ("0.0.0.0", "", "::"):
            name = socket.gethostname()
            hosts.update({name, socket.getfqdn()})
            try:
                hosts.update(ai[4][0] for ai in socket.getaddrinfo(name, None))
            except OSError:
                pass
        else:
            hosts.add(address)
    out = sorted(f"{h}:{port}" for h in hosts if h)
    for e in extra or ():
        out.append(e if ":" in e else f"{e}:{port}")
    return out


def serve(cube: str | os.PathLike[str] | None = None, port: int = DEFAULT_PORT,
          address: str = DEFAULT_ADDRESS, show: bool = False, *, threaded: bool = False,
          allow_websocket_origin: Iterable[str] = (), ship: str | os.PathLike[str] | None = None,
          monitor: MonitorHub | None = None, **kwargs: Any) -> Server | StoppableThread:
    """Serve the bridge dashboard with Panel.

    Parameters
    ----------
    cube : str or path, optional
        Cube file or shipped cube name (default ``demo``); a missing or corrupt cube gives a
        clear page in the browser.
    port : int
        TCP port (0 = any free port).
    address : str
        Address to bind: ``127.0.0.1`` (default, this computer only) or the ship's LAN address
        / ``0.0.0.0``.
    show : bool
        Open a browser.
    threaded : bool
        Run the server in a background thread and return it (tests, benchmarks); otherwise
        block until interrupted.
    allow_websocket_origin : iterable of str
        Extra ``HOST[:PORT]`` the browser may connect from.
    ship : str or path, optional
        The ship the bridge expects (warns when the cube is for another ship).
    **kwargs
        Passed to :func:`panel.serve`.

    Returns
    -------
    panel server or thread
        With ``url`` (the app's address) and ``port`` attributes; ``.stop()`` ends it.
    """
    import panel as pn  # imported on use: keeps the command line's start-up short

    from polarguide.dashboard.app import create_app  # imported on use: keeps the command line's start-up short

    if os.environ.get("BOKEH_RESOURCES", "server") not in ("server", "server-dev"):
        # inline/cdn modes fetch CSS from CDNs (ecosystem notes §1): the ship has no internet
        os.environ["BOKEH_RESOURCES"] = "server"

    def factory():
        from polarguide.dashboard.monitor_pane import attach  # --monitor: live strip and alarm (monitor_pane.py)

        return attach(create_app(cube, ship=ship), monitor)

    # warm up once (imports, cube cache, ship check) so that the first session is quick
    factory()
    prepare_live_model(cube, ship)

    if port == 0:
        with socket.socket() as s:
            s.bind((address or "127.0.0.1", 0))
            port = s.getsockname()[1]
    origins = websocket_origins(address, port, allow_websocket_origin)
    server = pn.serve({APP_PATH: factory}, port=port, address=address, show=show,
                      websocket_origin=origins, title="polarguide bridge dashboard",
                      threaded=threaded, start=True, verbose=not threaded, **kwargs)
    host = "127.0.0.1" if address in ("0.0.0.0", "", "::", None) else address
    if threaded:
        # pn.serve(threaded=True) returns before the thread's server listens, and a thread
        # stopped before it registers its server keeps running (the interpreter then never
        # exits): hand back only a server that accepts connections
        _wait_listening(server, host, port)
    try:
        server.url = f"http://{host}:{port}/{APP_PATH}"
        server.port = port
    except AttributeError:  # pragma: no cover - read-only attribute on some Panel versions
        pass
    return server


def prepare_live_model(cube: str | os.PathLike[str] | None = None,
                       ship: str | os.PathLike[str] | None = None) -> threading.Thread | None:
    """Start preparing the live assessment's model (ship, hp tables from their disk cache,
    compiled kernels) in a background thread, so that it is ready when the page is."""
    try:
        from polarguide.cube.query import load_guide  # imported on use: keeps the command line's start-up short
        from polarguide.guidance import live  # imported on use: keeps the command line's start-up short

        guide = load_guide(cube or "demo")
        a = guide.attrs
        ref = ship
        if ref is None:
            p = a.get("ship_path")
            ref = str(p) if p and os.path.exists(str(p)) else a.get("ship_key")
        if ref is None:
            return None
        return live.prepare_in_background(ref, list(guide.loadings),
                                          str(a.get("model", "1.5dof")))
    except Exception:  # the page works without it; the first press then prepares it
        logging.getLogger(__name__).exception("live model preparation not started")
        return None


SERVER_START_TIMEOUT_S = 120.0
"""How long a threaded server may take to accept connections. [s]"""


def _wait_listening(thread, host, port, timeout_s=SERVER_START_TIMEOUT_S):
    """Block until ``host:port`` accepts a TCP connection; stop ``thread`` and raise otherwise."""

    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            with socket.create_connection((host, port), timeout=1.0):
                return
        except OSError:
            if not thread.is_alive():
                break
            time.sleep(0.05)
    if thread.is_alive():
        try:
            thread.stop()
        except Exception:  # noqa: BLE001 - best effort: the error below is the message
            pass
    raise RuntimeError(f"the dashboard server on {host}:{port} did not accept connections "
                       f"within {timeout_s:.0f} s")
