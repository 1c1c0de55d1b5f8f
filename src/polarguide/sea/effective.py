"""Grim's effective wave: the wave of length L that best fits the surface along the hull, its
amplitude ratio per component and its standard deviation in a spectrum.
"""

from __future__ import annotations



import numpy as np
from numpy.typing import ArrayLike

from polarguide.sea.spectra import _resolve_tp, bretschneider, jonswap, wave_number

__all__ = ["effective_wave_ratio", "rho", "effective_wave_std"]


# ------------------------------------------------------------------------------------------------
# Grim's effective wave
def effective_wave_ratio(omega: ArrayLike, lpp_m: ArrayLike,
                         heading_rad: ArrayLike = np.pi) -> np.ndarray:
    """Grim's effective wave amplitude ratio ``rho = zeta_eff / zeta_a`` (methods-reference §8).

    ``rho = 2 x sin(x) / (pi^2 - x^2)`` with ``x = k |cos mu| L / 2`` (k = omega^2/g), the least-squares
    amplitude of ``cos(2 pi xi / L)`` (crest amidships) fitted to a unit wave over the hull.  Written as
    ``2x/(x + pi) * sinc((x - pi)/pi)``, which is the same function without the 0/0 at x = pi.
    Limits: rho = 1 at x = pi, i.e. a wave length ``lambda = L |cos mu|`` (lambda = L in head or
    following seas); rho -> 0 as omega -> 0.

    Parameters
    ----------
    omega : array_like
        Wave frequency. [rad s⁻¹]
    lpp_m : array_like
        Ship length (the fitting length L). [m]
    heading_rad : array_like, default pi
        Wave heading; only ``|cos mu|`` enters. [rad]

    Returns
    -------
    numpy.ndarray
        Amplitude ratio (negative where the hull spans an odd mix of crest and trough). [-]
    """
    x = wave_number(omega) * np.abs(np.cos(heading_rad)) * np.asarray(lpp_m, dtype=float) / 2.0
    return _rho_of_x(x)


def _rho_of_x(x):
    """``2x sin(x)/(pi^2 - x^2)`` as ``2x/(x+pi) * sin(d)/d``, d = x - pi (x >= 0, no 0/0 at pi)."""
    d = x - np.pi
    small = np.abs(d) < 1e-6
    ds = np.where(small, 1.0, d)
    return 2.0 * x / (x + np.pi) * np.where(small, 1.0 - d * d / 6.0, np.sin(ds) / ds)


rho = effective_wave_ratio
"""Alias of :func:`effective_wave_ratio` (the rho(omega) of methods-reference §8)."""


def effective_wave_std(lpp_m: ArrayLike, hs_m: ArrayLike, tp_s: ArrayLike | None = None, *,
                       tz_s: ArrayLike | None = None, spectrum: str = "jonswap",
                       gamma: ArrayLike = 3.3, heading_rad: ArrayLike = np.pi,
                       n_omega: int = 6000) -> np.ndarray:
    """Standard deviation of Grim's effective wave, ``sigma_eff = sqrt(int rho^2 S d omega)``.

    Parameters
    ----------
    lpp_m : array_like
        Ship length. [m]
    hs_m : array_like
        Significant wave height. [m]
    tp_s : array_like, optional
        Peak period. [s]  Exactly one of ``tp_s`` and ``tz_s``.
    tz_s : array_like, optional
        Zero up-crossing period, converted with the spectrum's own ratio. [s]
    spectrum : {"jonswap", "bretschneider"}
        Spectrum family (SGISC uses Bretschneider with Tz).
    gamma : array_like, default 3.3
        JONSWAP peak enhancement factor. [-]
    heading_rad : array_like, default pi
        Wave heading; only ``|cos mu|`` enters. [rad]
    n_omega : int
        Points of the quadrature grid, 0.05 to 12 times the peak frequency.

    Returns
    -------
    numpy.ndarray
        Standard deviation of the effective wave amplitude. [m]
    """
    tp = _resolve_tp(tp_s, tz_s, spectrum, gamma)
    lpp, hs, tp, mu = np.broadcast_arrays(np.asarray(lpp_m, float), np.asarray(hs_m, float),
                                          tp, np.asarray(heading_rad, float))
    omega_p = 2.0 * np.pi / tp
    # rho^2 S falls as omega^-9 above the peak and as exp(-omega^-4) below: 0.05..12 omega_p is ample
    omega = omega_p[..., None] * np.linspace(0.05, 12.0, n_omega)
    s = (jonswap(omega, hs[..., None], tp[..., None], gamma) if spectrum == "jonswap"
         else bretschneider(omega, hs[..., None], tp[..., None]))
    r = effective_wave_ratio(omega, lpp[..., None], mu[..., None])
    return np.sqrt(np.trapezoid(r**2 * s, omega, axis=-1))
