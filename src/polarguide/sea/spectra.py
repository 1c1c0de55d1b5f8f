"""Deep-water waves and their spectra: dispersion, JONSWAP and Bretschneider (Hs and Tp or Tz),
spectral moments and the ratios between peak, mean and zero-crossing periods.
"""

from __future__ import annotations


from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import gamma as _gamma_fn

from polarguide.constants import G
from polarguide.errors import InputError

__all__ = ["wave_number", "wave_length", "wave_period", "wave_omega", "jonswap", "bretschneider", "bretschneider_tz", "wave_spectrum", "spectral_moment", "spectral_period_ratios", "tz_from_tp", "tp_from_tz", "t1_from_tp", "tp_from_t1"]

# JONSWAP peak widths (Hasselmann et al. 1973)
_SIGMA_A = 0.07
_SIGMA_B = 0.09
# Pierson-Moskowitz shape s(x) = x^-5 exp(-_PM_B x^-4), x = omega/omega_p; _PM_B = 5/4 puts the peak at x = 1
_PM_B = 1.25


# ------------------------------------------------------------------------------------------------
# dispersion
def wave_number(omega: ArrayLike) -> np.ndarray:
    """Deep-water wave number ``k = omega^2 / g``.

    Parameters
    ----------
    omega : array_like
        Wave (circular) frequency. [rad s⁻¹]

    Returns
    -------
    numpy.ndarray
        Wave number. [rad m⁻¹]
    """
    omega = np.asarray(omega, dtype=float)
    return omega * omega / G


def wave_length(period_s: ArrayLike) -> np.ndarray:
    """Deep-water wave length of a wave period, ``lambda = g T^2 / (2 pi)``.

    Parameters
    ----------
    period_s : array_like
        Wave period. [s]

    Returns
    -------
    numpy.ndarray
        Wave length. [m]
    """
    period_s = np.asarray(period_s, dtype=float)
    return G * period_s**2 / (2.0 * np.pi)


def wave_period(length_m: ArrayLike) -> np.ndarray:
    """Deep-water wave period of a wave length, ``T = sqrt(2 pi lambda / g)``.

    Parameters
    ----------
    length_m : array_like
        Wave length. [m]

    Returns
    -------
    numpy.ndarray
        Wave period. [s]
    """
    return np.sqrt(2.0 * np.pi * np.asarray(length_m, dtype=float) / G)


def wave_omega(length_m: ArrayLike) -> np.ndarray:
    """Deep-water wave frequency of a wave length, ``omega = sqrt(2 pi g / lambda)``.

    Parameters
    ----------
    length_m : array_like
        Wave length. [m]

    Returns
    -------
    numpy.ndarray
        Wave frequency. [rad s⁻¹]
    """
    return np.sqrt(2.0 * np.pi * G / np.asarray(length_m, dtype=float))


# ------------------------------------------------------------------------------------------------
# spectra
def _pm_shape(omega, omega_p):
    """Unit Pierson-Moskowitz shape ``x^-5 exp(-1.25 x^-4)`` at x = omega/omega_p, 0 at omega <= 0."""
    omega = np.asarray(omega, dtype=float)
    pos = omega > 0
    x = np.where(pos, omega, 1.0) / omega_p
    with np.errstate(over="ignore", under="ignore"):
        s = x**-5 * np.exp(-_PM_B * x**-4)
    return np.where(pos, s, 0.0)


def _peak_factor(omega, omega_p, gamma):
    """JONSWAP peak enhancement ``gamma ** r``."""
    omega = np.asarray(omega, dtype=float)
    sigma = np.where(omega <= omega_p, _SIGMA_A, _SIGMA_B)
    r = np.exp(-((omega - omega_p) ** 2) / (2.0 * sigma**2 * omega_p**2))
    return np.asarray(gamma, dtype=float) ** r


_X_PEAK = np.linspace(0.4, 2.6, 8801)  # gamma**r - 1 is < 1e-11 outside, for sigma 0.07/0.09


def _peak_integrals(gamma, n):
    """``int x^n s(x) (gamma^r(x) - 1) dx``, the peak's excess over Pierson-Moskowitz (array gamma)."""
    gamma = np.asarray(gamma, dtype=float)
    x = _X_PEAK
    s = _pm_shape(x, 1.0) * x**n
    excess = _peak_factor(x, 1.0, gamma[..., None]) - 1.0
    return np.trapezoid(s * excess, x, axis=-1)


def _pm_moment(n):
    """``int_0^inf x^n x^-5 exp(-b x^-4) dx = b^((n-4)/4) Gamma((4-n)/4) / 4`` (n < 4)."""
    return _PM_B ** ((n - 4) / 4.0) * _gamma_fn((4.0 - n) / 4.0) / 4.0


def _jonswap_integral(gamma, n=0):
    """Nondimensional moment ``I_n(gamma) = int x^n s(x) gamma^r(x) dx`` of the unit JONSWAP shape."""
    return _pm_moment(n) + _peak_integrals(gamma, n)


def _check_positive(name, value):
    v = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise InputError("must be finite and > 0", field=name, value=value)
    return v


def jonswap(omega: ArrayLike, hs_m: ArrayLike, tp_s: ArrayLike, gamma: ArrayLike = 3.3,
            normalisation: str = "exact") -> np.ndarray:
    """JONSWAP spectral density, normalised so that ``4 sqrt(m0) = Hs``.

    ``S(omega) = N(gamma) (5/16) Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega_p/omega)^4) gamma^r`` with
    ``r = exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2))``, sigma = 0.07 (omega <= omega_p) or 0.09.

    Parameters
    ----------
    omega : array_like
        Wave frequency. [rad s⁻¹]
    hs_m : array_like
        Significant wave height. [m]
    tp_s : array_like
        Peak period. [s]
    gamma : array_like, default 3.3
        Peak enhancement factor. [-]
    normalisation : {"exact", "dnv"}, default "exact"
        ``"exact"``: ``N = I0(1)/I0(gamma)`` from the numerically integrated zeroth moment of the unit
        shape, so ``4 sqrt(m0) = Hs`` to quadrature precision for any gamma.  ``"dnv"``: the Goda-type
        approximation ``N = 1 - 0.287 ln(gamma)`` of DNV-RP-C205 (about 1 % off in m0 at gamma = 3.3).

    Returns
    -------
    numpy.ndarray
        Spectral density. [m² s rad⁻¹]
    """
    hs = np.asarray(hs_m, dtype=float)
    omega_p = 2.0 * np.pi / np.asarray(tp_s, dtype=float)
    gamma = np.asarray(gamma, dtype=float)
    if normalisation == "exact":
        norm = _pm_moment(0) / _jonswap_integral(gamma, 0)
    elif normalisation == "dnv":
        norm = 1.0 - 0.287 * np.log(gamma)
    else:
        raise InputError("must be 'exact' or 'dnv'", field="normalisation", value=normalisation)
    base = (5.0 / 16.0) * hs**2 / omega_p * _pm_shape(omega, omega_p)
    return norm * base * _peak_factor(omega, omega_p, gamma)


def bretschneider(omega: ArrayLike, hs_m: ArrayLike, tp_s: ArrayLike) -> np.ndarray:
    """Bretschneider (ITTC two-parameter, Pierson-Moskowitz form) spectral density from Hs and Tp.

    ``S(omega) = (5/16) Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega_p/omega)^4)``, ``omega_p = 2 pi/Tp``;
    ``4 sqrt(m0) = Hs`` exactly.  Identical to :func:`bretschneider_tz` with ``Tp = (5 pi/4)^(1/4) Tz``.

    Parameters
    ----------
    omega : array_like
        Wave frequency. [rad s⁻¹]
    hs_m : array_like
        Significant wave height. [m]
    tp_s : array_like
        Peak period. [s]

    Returns
    -------
    numpy.ndarray
        Spectral density. [m² s rad⁻¹]
    """
    hs = np.asarray(hs_m, dtype=float)
    omega_p = 2.0 * np.pi / np.asarray(tp_s, dtype=float)
    return (5.0 / 16.0) * hs**2 / omega_p * _pm_shape(omega, omega_p)


def bretschneider_tz(omega: ArrayLike, hs_m: ArrayLike, tz_s: ArrayLike) -> np.ndarray:
    """Bretschneider spectrum in Hs and zero-crossing period, as used with IACS Rec.34 (methods-reference §7).

    ``S(omega) = Hs^2/(4 pi) (2 pi/Tz)^4 omega^-5 exp(-(1/pi) (2 pi/Tz)^4 omega^-4)``.

    Parameters
    ----------
    omega : array_like
        Wave frequency. [rad s⁻¹]
    hs_m : array_like
        Significant wave height. [m]
    tz_s : array_like
        Zero up-crossing period ``2 pi sqrt(m0/m2)``. [s]

    Returns
    -------
    numpy.ndarray
        Spectral density. [m² s rad⁻¹]
    """
    omega = np.asarray(omega, dtype=float)
    hs = np.asarray(hs_m, dtype=float)
    wz4 = (2.0 * np.pi / np.asarray(tz_s, dtype=float)) ** 4
    pos = omega > 0
    w = np.where(pos, omega, 1.0)
    with np.errstate(over="ignore", under="ignore"):
        s = hs**2 / (4.0 * np.pi) * wz4 * w**-5 * np.exp(-wz4 / (np.pi * w**4))
    return np.where(pos, s, 0.0)


def wave_spectrum(omega: ArrayLike, hs_m: ArrayLike, tp_s: ArrayLike | None = None,
                  spectrum: str = "jonswap", gamma: ArrayLike = 3.3,
                  tz_s: ArrayLike | None = None) -> np.ndarray:
    """Spectral density of a named spectrum from Hs and Tp (or Tz, converted for that spectrum).

    Parameters
    ----------
    omega : array_like
        Wave frequency. [rad s⁻¹]
    hs_m : array_like
        Significant wave height. [m]
    tp_s : array_like, optional
        Peak period. [s]  Exactly one of ``tp_s`` and ``tz_s`` is given.
    spectrum : {"jonswap", "bretschneider"}
        Spectrum family; Bretschneider is the ITTC two-parameter / Pierson-Moskowitz form.
    gamma : array_like, default 3.3
        JONSWAP peak enhancement factor (ignored for Bretschneider). [-]
    tz_s : array_like, optional
        Zero up-crossing period. [s]

    Returns
    -------
    numpy.ndarray
        Spectral density. [m² s rad⁻¹]
    """
    tp = _resolve_tp(tp_s, tz_s, spectrum, gamma)
    if spectrum == "jonswap":
        return jonswap(omega, hs_m, tp, gamma)
    return bretschneider(omega, hs_m, tp)


def spectral_moment(omega: ArrayLike, s: ArrayLike, n: int = 0) -> np.ndarray:
    """Spectral moment ``m_n = int omega^n S(omega) d omega`` by the trapezoidal rule on the given grid.

    Parameters
    ----------
    omega : array_like
        Frequency grid, increasing, last axis. [rad s⁻¹]
    s : array_like
        Spectral density on that grid. [m² s rad⁻¹]
    n : int
        Order of the moment.

    Returns
    -------
    numpy.ndarray
        Moment. [m² (rad s⁻¹)^n]
    """
    omega = np.asarray(omega, dtype=float)
    return np.trapezoid(omega**n * np.asarray(s, dtype=float), omega, axis=-1)


# ------------------------------------------------------------------------------------------------
# period conversions
def spectral_period_ratios(spectrum: str = "jonswap",
                           gamma: ArrayLike = 3.3) -> tuple[np.ndarray, np.ndarray]:
    """Ratios ``Tz/Tp`` and ``T1/Tp`` of a spectrum, from its spectral moments.

    ``Tz = 2 pi sqrt(m0/m2)``, ``T1 = 2 pi m0/m1``.  For Bretschneider (and JONSWAP with gamma = 1)
    they are closed-form: ``Tz/Tp = (4/(5 pi))^(1/4) = 1/1.4077`` and ``T1/Tp = Tz/Tp * pi^(1/4)/Gamma(3/4)``,
    i.e. ``Tp = 1.408 Tz`` and ``T1 = 1.086 Tz``.  For JONSWAP the peak's excess over the
    Pierson-Moskowitz moments is integrated numerically (gamma = 3.3: Tz/Tp = 0.778, T1/Tp = 0.834).

    Parameters
    ----------
    spectrum : {"jonswap", "bretschneider"}
        Spectrum family.
    gamma : array_like, default 3.3
        JONSWAP peak enhancement factor. [-]

    Returns
    -------
    tuple of numpy.ndarray
        ``(tz_over_tp, t1_over_tp)``. [-]
    """
    if spectrum == "bretschneider":
        gamma = 1.0
    elif spectrum != "jonswap":
        raise InputError("must be 'jonswap' or 'bretschneider'", field="spectrum", value=spectrum)
    g = np.asarray(gamma, dtype=float)
    if g.ndim == 0:
        return _ratios_scalar(float(g))
    i0, i1, i2 = (_jonswap_integral(g, n) for n in (0, 1, 2))
    return np.sqrt(i0 / i2), i0 / i1


@lru_cache(maxsize=64)
def _ratios_scalar(gamma):
    if gamma == 1.0:  # closed form, no quadrature
        i0, i1, i2 = _pm_moment(0), _pm_moment(1), _pm_moment(2)
    else:
        i0, i1, i2 = (float(_jonswap_integral(gamma, n)) for n in (0, 1, 2))
    return np.float64(np.sqrt(i0 / i2)), np.float64(i0 / i1)


def tz_from_tp(tp_s: ArrayLike, spectrum: str = "jonswap", gamma: ArrayLike = 3.3) -> np.ndarray:
    """Zero up-crossing period of a spectrum with peak period ``tp_s``. [s]"""
    return np.asarray(tp_s, dtype=float) * spectral_period_ratios(spectrum, gamma)[0]


def tp_from_tz(tz_s: ArrayLike, spectrum: str = "jonswap", gamma: ArrayLike = 3.3) -> np.ndarray:
    """Peak period of a spectrum with zero up-crossing period ``tz_s`` (Bretschneider: 1.408 Tz). [s]"""
    return np.asarray(tz_s, dtype=float) / spectral_period_ratios(spectrum, gamma)[0]


def t1_from_tp(tp_s: ArrayLike, spectrum: str = "jonswap", gamma: ArrayLike = 3.3) -> np.ndarray:
    """Mean period ``T1 = 2 pi m0/m1`` of a spectrum with peak period ``tp_s``. [s]"""
    return np.asarray(tp_s, dtype=float) * spectral_period_ratios(spectrum, gamma)[1]


def tp_from_t1(t1_s: ArrayLike, spectrum: str = "jonswap", gamma: ArrayLike = 3.3) -> np.ndarray:
    """Peak period of a spectrum with mean period ``T1 = 2 pi m0/m1``. [s]"""
    return np.asarray(t1_s, dtype=float) / spectral_period_ratios(spectrum, gamma)[1]


def _resolve_tp(tp_s, tz_s, spectrum, gamma):
    if spectrum not in ("jonswap", "bretschneider"):
        raise InputError("must be 'jonswap' or 'bretschneider'", field="spectrum", value=spectrum)
    if (tp_s is None) == (tz_s is None):
        raise InputError("give exactly one of tp_s and tz_s", field="tp_s/tz_s", value=(tp_s, tz_s))
    if tp_s is not None:
        return _check_positive("tp_s", tp_s)
    return tp_from_tz(_check_positive("tz_s", tz_s), spectrum, gamma)
