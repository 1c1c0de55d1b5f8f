"""The bridge dashboard (Panel + Bokeh): polar danger zones and recommended changes, offline.

``create_app(cube_path=None, ...)`` builds one page; ``serve(...)`` serves it
(``polarguide serve`` is :mod:`polarguide.cli.serve`). The logic lives in :mod:`polarguide.cube`
and :mod:`polarguide.guidance`; this package only draws.

Panel and Bokeh are imported on first use, so that registering the CLI command stays cheap.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "BridgeDashboard": "app", "build_dashboard": "app", "create_app": "app",
    "error_page": "app", "serve": "server",
    "websocket_origins": "server",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
