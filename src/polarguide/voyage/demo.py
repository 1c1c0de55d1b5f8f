"""The shipped demo voyage: a North Atlantic route (RTZ) and a small synthetic wave forecast
under ``data/voyage`` (``polarguide voyage demo``)."""

from __future__ import annotations

from pathlib import Path

from polarguide.ship.model import data_dir

DEMO_LOADING = "light load"
"""The demo voyage's loading (the demo ship's, in the demo cube)."""

DEMO_ROUTE = "demo.rtz"
"""The demo route file in :func:`demo_dir`."""

DEMO_FORECAST = "demo_forecast.nc"
"""The demo forecast file in :func:`demo_dir`."""


def demo_dir() -> Path:
    """The folder of the shipped demo voyage."""

    return data_dir() / "voyage"
