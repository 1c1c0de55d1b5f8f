"""The damped Mathieu equation: Floquet stability chart and the averaged steady amplitude.

Equation (methods-reference sections 3.2 and 10)::

    phi'' + 2 zeta w0 phi' + w0^2 (1 + h cos(we t)) phi = 0

Stability depends only on the frequency ratio ``we / w0``, on ``h`` and on ``zeta``. It is
computed by Floquet theory: the monodromy matrix (fundamental solution over one excitation
period 2 pi / we) is integrated numerically in a numba kernel, and the trivial solution is
unstable when its largest |multiplier| exceeds 1. This covers every instability tongue
(we ~ 2 w0 / n, n = 1, 2, ...) and any h, not only the first-order principal zone.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from polarguide.errors import InputError
from polarguide.roll import kernels

#: RK4 steps per period of the fastest motion in the Floquet integration. With 200 the
#: multipliers are accurate to about 1e-8 (halving the steps changes the h = 4 zeta threshold
#: by < 1e-6 relative).
FLOQUET_STEPS_PER_CYCLE = 200

#: Multipliers up to 1 + this count as stable: growth below 1e-8 per excitation period is
#: below the integration accuracy and of no physical consequence.
FLOQUET_TOLERANCE = 1e-8


def floquet_multiplier(frequency_ratio: ArrayLike, h: ArrayLike, zeta: ArrayLike, *,
                       steps_per_cycle: int = FLOQUET_STEPS_PER_CYCLE) -> NDArray[np.float64]:
    """Largest |Floquet multiplier| of the damped Mathieu equation over one excitation period.

    Parameters
    ----------
    frequency_ratio : array_like
        Excitation over natural frequency, we / w0 (> 0). [-]
    h : array_like
        Relative amplitude of the stiffness variation, GM_a / GM_m. [-]
    zeta : array_like
        Damping ratio (>= 0). [-]
    steps_per_cycle : int, optional
        RK4 steps per period of the fastest motion.

    Returns
    -------
    numpy.ndarray
        Spectral radius of the monodromy matrix, broadcast shape of the inputs. Above 1 the
        roll grows by that factor each excitation period. [-]
    """
    ratio, hh, zz = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64)
                                          for a in (frequency_ratio, h, zeta)))
    for name, arr in (("frequency_ratio", ratio), ("h", hh), ("zeta", zz)):
        if not np.all(np.isfinite(arr)):
            raise InputError("must be finite", field=name, value=arr[~np.isfinite(arr)][0])
    if np.any(ratio <= 0):
        raise InputError("must be positive", field="frequency_ratio",
                         value=ratio[ratio <= 0][0])
    if np.any(zz < 0):
        raise InputError("must be >= 0", field="zeta", value=zz[zz < 0][0])
    if int(steps_per_cycle) < 8:
        raise InputError("must be at least 8", field="steps_per_cycle", value=steps_per_cycle)
    out = np.empty(ratio.size)
    kernels.mathieu_floquet_radius(np.ascontiguousarray(ratio).ravel(),
                                   np.ascontiguousarray(hh).ravel(),
                                   np.ascontiguousarray(zz).ravel(), int(steps_per_cycle), out)
    return out.reshape(ratio.shape)


def mathieu_unstable(frequency_ratio: ArrayLike, h: ArrayLike,
                     zeta: ArrayLike) -> np.ndarray | np.bool_:
    """Damped Mathieu (Ince-Strutt) instability test of upright roll.

    For phi'' + 2 zeta w0 phi' + w0^2 (1 + h cos(we t)) phi = 0: True where the upright
    position is unstable, i.e. a small roll grows (parametric roll), judged by the largest
    Floquet multiplier (:func:`floquet_multiplier`) exceeding 1.

    Parameters
    ----------
    frequency_ratio : array_like
        Encounter over natural roll frequency, we / w0 (> 0). The principal zone is near 2,
        the second near 1. [-]
    h : array_like
        GM variation amplitude over mean GM, GM_a / GM_m. [-]
    zeta : array_like
        Roll damping ratio (>= 0). [-]

    Returns
    -------
    numpy.ndarray of bool
        Broadcast shape of the inputs (a numpy bool for scalar inputs).

    Examples
    --------
    >>> bool(mathieu_unstable(2.0, 0.3, 0.05))   # h > 4 zeta at exact tuning
    True
    >>> bool(mathieu_unstable(2.0, 0.15, 0.05))
    False
    """
    return (floquet_multiplier(frequency_ratio, h, zeta) > 1.0 + FLOQUET_TOLERANCE)[()]


def steady_amplitude(h: ArrayLike, zeta: ArrayLike, r: ArrayLike,
                     phi_v: ArrayLike) -> NDArray[np.float64]:
    """Steady parametric-roll amplitude of the 1-DOF model by first-order averaging.

    For phi'' + 2 zeta w0 phi' + w0^2 (1 + h cos(2 w t)) phi (1 - phi^2 / phi_v^2) = 0,
    with r = w / w0 = we / (2 w0) (methods-reference section 10)::

        a^2 = (4 phi_v^2 / 3) [1 - r^2 + sqrt((h/2)^2 - (2 zeta r)^2)]

    the large-amplitude (stable) branch, and a = 0 where the root is imaginary or the bracket
    negative. Valid for small h and zeta near tuning (r ~ 1). Below the onset zone
    (r < 1, softening restoring) the value is the large-amplitude solution that coexists with
    a stable upright state and is reached only from a large enough disturbance.

    Parameters
    ----------
    h : array_like
        GM variation amplitude over mean GM. [-]
    zeta : array_like
        Linear damping ratio. [-]
    r : array_like
        Roll response over natural frequency, we / (2 w0). [-]
    phi_v : array_like
        Angle of vanishing stability of the cubic restoring. [rad]

    Returns
    -------
    numpy.ndarray
        Roll amplitude, broadcast shape of the inputs. [rad]
    """
    h, zeta, r, phi_v = (np.asarray(a, dtype=np.float64) for a in (h, zeta, r, phi_v))
    root_sq = (0.5 * h) ** 2 - (2.0 * zeta * r) ** 2
    bracket = 1.0 - r**2 + np.sqrt(np.maximum(root_sq, 0.0))
    a_sq = np.where((root_sq >= 0) & (bracket > 0), 4.0 * phi_v**2 / 3.0 * bracket, 0.0)
    return np.sqrt(a_sq)
