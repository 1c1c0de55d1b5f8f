"""Long-crested irregular seas on the ship's encounter FFT grid: the names of
:mod:`polarguide.sea.synthesis` that the long-crested callers import from here.

:func:`irregular_sea` and :func:`irregular_sea_batch` draw the components on the encounter grid;
:func:`elevation`, :func:`effective_wave`, :func:`wave_slope_midship` and
:func:`wave_slope_hull_averaged` are the series of any sea of the synthesis.
"""

from __future__ import annotations

from polarguide.sea.synthesis import (
    SeaRealisation,
    _synthesise,
    effective_wave,
    elevation,
    irregular_sea,
    irregular_sea_batch,
    wave_slope_hull_averaged,
    wave_slope_midship,
)

__all__ = ["SeaRealisation", "irregular_sea", "irregular_sea_batch", "elevation", "effective_wave",
           "wave_slope_midship", "wave_slope_hull_averaged", "_synthesise"]
