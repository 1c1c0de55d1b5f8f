"""Short-crested and multi-system seas: the names of :mod:`polarguide.sea.synthesis` that the
short-crested callers import from here (wave systems, the cos-2s spreading and the
equal-energy components of :func:`short_crested_sea_batch`).
"""

from __future__ import annotations

from polarguide.sea.synthesis import (
    DEFAULT_SPREADING_S,
    DEFAULT_SWELL_SPREADING_S,
    N_COMPONENTS,
    OMEGA_MAX_FACTOR,
    OMEGA_MIN_FACTOR,
    ComponentSea,
    WaveSystem,
    cos2s,
    cos2s_moment,
    cos2s_normalisation,
    directional_moments,
    short_crested_sea_batch,
)

__all__ = ["WaveSystem", "ComponentSea", "short_crested_sea_batch", "cos2s",
           "cos2s_normalisation", "cos2s_moment", "directional_moments", "DEFAULT_SPREADING_S",
           "DEFAULT_SWELL_SPREADING_S", "N_COMPONENTS", "OMEGA_MAX_FACTOR", "OMEGA_MIN_FACTOR"]
