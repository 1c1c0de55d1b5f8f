"""Roll models: Mathieu stability, 1-DOF, 1.5-DOF and 3-DOF batched solvers (numba), scipy references.

The compiled kernels live in :mod:`.kernels`; :mod:`.reference` integrates the same equations
with :func:`scipy.integrate.solve_ivp`, case by case, for tests and benchmarks.
"""

from polarguide.roll.common import RollResult
from polarguide.roll.mathieu import floquet_multiplier, mathieu_unstable, steady_amplitude
from polarguide.roll.onedof import simulate_1dof
from polarguide.roll.onehalfdof import simulate_15dof, table_axes, wave_slope_moment
from polarguide.roll.threedof import simulate_3dof, simulate_forced_heave

__all__ = [
    "RollResult",
    "floquet_multiplier",
    "mathieu_unstable",
    "simulate_1dof",
    "simulate_15dof",
    "simulate_3dof",
    "simulate_forced_heave",
    "steady_amplitude",
    "table_axes",
    "wave_slope_moment",
]
