"""polarguide: onboard operator guidance against parametric roll.

The entry points a Python user needs:

* :func:`load_ship` a ship file (or a shipped ship's name, ``"demo"``);
* :func:`open_cube` a cube and :func:`describe_cube` the method that made it;
* :func:`load_guide` a cube for queries: ``load_guide("demo").query(loading, gm_m, hs_m, tp_s)``
  gives the polar (zones, probabilities) at any GM and sea state inside the cube;
* :func:`recommend` course and speed changes from that polar;
* :func:`simulate_statistics` roll in irregular seas (exposure statistics), :func:`simulate_regular`
  roll in a regular wave;
* :func:`assess_now` the live assessment of the sea as it is (one or two wave systems);
* :func:`mathieu_unstable` and :func:`encounter_frequency` (interfaces section 6).

Names are imported on first use, so that ``import polarguide`` and the command line start fast.
"""

from __future__ import annotations

import importlib

__version__ = "0.4.0"

_EXPORTS = {
    "InputError": "polarguide.errors",
    "load_ship": "polarguide.ship.model",
    "open_cube": "polarguide.cube.io",
    "describe_cube": "polarguide.cube.io",
    "load_guide": "polarguide.cube.query",
    "recommend": "polarguide.guidance.advice",
    "minimum_safe_gm": "polarguide.guidance.loading",
    "simulate_statistics": "polarguide.roll.simulate",
    "simulate_regular": "polarguide.roll.simulate",
    "assess_now": "polarguide.guidance.live",
    "mathieu_unstable": "polarguide.roll.mathieu",
    "encounter_frequency": "polarguide.sea.encounter",
}

__all__ = ["__version__", *sorted(_EXPORTS)]


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'polarguide' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
