"""IMO MSC.1/Circ.1228 encounter-period screening: the synchronous and parametric roll bands of
the encounter period against the natural roll period, and the resonance speed lines.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from polarguide import units
from polarguide.constants import KNOT, G, const, recalled_note
from polarguide.sea.encounter import encounter_period

_EPS = 1e-9

USED_CONSTANTS = ("CIRC1228_PARAMETRIC_RATIO", "CIRC1228_SYNCHRONOUS_RATIO", "CIRC1228_TOLERANCE",
                  "CIRC1228_HIGH_WAVES_TE_TW", "CIRC1228_HIGH_WAVES_LENGTH_L",
                  "CIRC1228_HIGH_WAVES_HS_L", "CIRC1228_SURF_RIDING")
"""The registered constants of the screening (:data:`polarguide.constants.REGISTRY`)."""

STATUS_NOTE = recalled_note(USED_CONSTANTS, "Circ.1228 screening")
"""Shown with the screening wherever it is drawn ("" once every value is verified)."""

_PARAMETRIC, _SYNCHRONOUS = const("CIRC1228_PARAMETRIC_RATIO"), const("CIRC1228_SYNCHRONOUS_RATIO")
_HW_TE_TW = const("CIRC1228_HIGH_WAVES_TE_TW")
_HW_LENGTH, _HW_HS = const("CIRC1228_HIGH_WAVES_LENGTH_L"), const("CIRC1228_HIGH_WAVES_HS_L")
_SURF = const("CIRC1228_SURF_RIDING")

__all__ = ["encounter_period_s", "circ1228_zones", "circ1228_bands", "resonance_line_kn", "CIRC1228_LABELS", "DEFAULT_TOLERANCE"]

DEFAULT_TOLERANCE = const("CIRC1228_TOLERANCE")
"""Relative tolerance on "TE nearly equal to TR (or TR/2)" of Circ.1228: a product choice. [-]"""


# ----------------------------------------------------------------------------------------------
# IMO MSC.1/Circ.1228 screening
CIRC1228_LABELS = {
    "parametric": "TE near TR/2 (principal parametric roll)",
    "synchronous": "TE near TR (synchronous roll, fundamental parametric roll)",
    "high_waves": "successive high waves (1.8 <= TE/TW <= 3.0)",
    "surf_riding": "surf-riding / broaching (V > 1.8 sqrt(L) / cos(180 - alpha))",
}


def encounter_period_s(tw_s: ArrayLike, speed_kn: ArrayLike, heading_deg: ArrayLike) -> np.ndarray:
    """Exact deep-water encounter period of a regular wave, via :mod:`polarguide.sea.encounter`.

    Parameters
    ----------
    tw_s : array_like
        Wave period. [s]
    speed_kn : array_like
        Ship speed. [kn]
    heading_deg : array_like
        Wave heading mu, 0 = following, 180 = head seas. [deg]

    Returns
    -------
    numpy.ndarray
        Encounter period, inf when the ship rides with the wave. [s]
    """

    return encounter_period(tw_s, units.kn_to_ms(speed_kn), np.deg2rad(heading_deg))


def circ1228_zones(tw_s: float, speed_kn: ArrayLike, heading_deg: ArrayLike, roll_period_s: float,
                   lpp_m: float, hs_m: float,
                   tolerance: float = DEFAULT_TOLERANCE) -> dict[str, np.ndarray]:
    """IMO MSC.1/Circ.1228 screening zones at points of the polar.

    Parameters
    ----------
    tw_s : float
        Wave period TW: the dashboard uses the mean zero-crossing period Tz, the period an
        observer times (:func:`wave_period`). [s]
    speed_kn : array_like
        Ship speed V. [kn]
    heading_deg : array_like
        Wave heading mu, 0 = following, 180 = head seas (Circ.1228's alpha = 180 - mu). [deg]
    roll_period_s : float
        Natural roll period TR (NaN: the TR zones are not evaluated, all False). [s]
    lpp_m : float
        Length between perpendiculars L. [m]
    hs_m : float
        Significant wave height. [m]
    tolerance : float
        Relative tolerance epsilon of "TE nearly equal to k TR": the zone is
        ``|TE / (k TR) - 1| <= epsilon``. A product choice; IMO gives no number. [-]

    Returns
    -------
    dict of str -> numpy.ndarray of bool
        Keys of :data:`CIRC1228_LABELS`:

        * ``parametric``: ``|TE / (TR/2) - 1| <= tolerance``;
        * ``synchronous``: ``|TE / TR - 1| <= tolerance``;
        * ``high_waves``: ``1.8 <= TE/TW <= 3.0``, only when the wave length
          ``lambda = g TW^2 / (2 pi) > 0.8 L`` and ``Hs > 0.04 L``;
        * ``surf_riding``: ``mu < 45`` (i.e. ``135 < alpha < 225``) and
          ``V cos(mu) > 1.8 sqrt(L)`` (V in kn, L in m).

        TE is the exact deep-water encounter period (:func:`encounter_period_s`).
    """
    v, mu = np.broadcast_arrays(np.asarray(speed_kn, float), np.asarray(heading_deg, float))
    te = encounter_period_s(tw_s, v, mu)
    out = {}
    with np.errstate(invalid="ignore"):
        for key, k in (("parametric", _PARAMETRIC), ("synchronous", _SYNCHRONOUS)):
            if roll_period_s is None or not np.isfinite(roll_period_s):
                out[key] = np.zeros(v.shape, bool)
            else:
                out[key] = np.abs(te / (k * roll_period_s) - 1.0) <= tolerance + _EPS
        lam = G * tw_s**2 / (2 * np.pi)
        if lam > _HW_LENGTH * lpp_m and hs_m > _HW_HS * lpp_m:
            ratio = te / tw_s
            out["high_waves"] = (ratio >= _HW_TE_TW[0] - _EPS) & (ratio <= _HW_TE_TW[1] + _EPS)
        else:
            out["high_waves"] = np.zeros(v.shape, bool)
        out["surf_riding"] = (mu < 45.0) & (v * np.cos(np.deg2rad(mu)) > _SURF * math.sqrt(lpp_m))
    return out


def _te_band_y(tw_s, te_lo_s, te_hi_s):
    """Ranges of ``y = V cos(alpha)`` [kn] (speed component into the waves) where
    te_lo <= TE <= te_hi, exact deep water; two branches (waves overtaking / ship overtaking)."""
    w = 2 * np.pi / tw_s
    c_kn = G / w / KNOT                                    # phase speed [kn]
    bands = []
    # signed we = w (1 + y_ms w / g)  ->  y = c (we / w - 1)
    r_lo, r_hi = tw_s / te_hi_s, tw_s / te_lo_s            # we / w range (positive branch)
    bands.append((c_kn * (r_lo - 1), c_kn * (r_hi - 1)))
    bands.append((c_kn * (-r_hi - 1), c_kn * (-r_lo - 1)))  # negative branch
    return bands


def circ1228_bands(tw_s: float, roll_period_s: float, lpp_m: float, hs_m: float,
                   tolerance: float = DEFAULT_TOLERANCE) -> list[dict]:
    """The Circ.1228 zones as regions of the polar's plane, for drawing.

    On the polar (head seas up) ``y = V cos(alpha) = -V cos(mu)`` [kn]; every encounter-period
    condition is a horizontal band in ``y`` (exact deep-water TE).

    Parameters
    ----------
    tw_s, roll_period_s, lpp_m, hs_m, tolerance
        As in :func:`circ1228_zones`. [s], [s], [m], [m], [-]

    Returns
    -------
    list of dict
        One per region: ``key`` (of :data:`CIRC1228_LABELS`), ``y_lo``, ``y_hi`` [kn] and
        ``cone`` (True for surf-riding: also ``|x| <= -y``, i.e. ``mu < 45``). Zones that do not
        apply (no TR, short or low waves) are left out.
    """
    out = []
    if roll_period_s is not None and np.isfinite(roll_period_s):
        for key, k in (("parametric", _PARAMETRIC), ("synchronous", _SYNCHRONOUS)):
            lo, hi = k * roll_period_s * (1 - tolerance), k * roll_period_s * (1 + tolerance)
            for y0, y1 in _te_band_y(tw_s, max(lo, 1e-6), hi):
                out.append({"key": key, "y_lo": y0, "y_hi": y1, "cone": False})
    lam = G * tw_s**2 / (2 * np.pi)
    if lam > _HW_LENGTH * lpp_m and hs_m > _HW_HS * lpp_m:
        for y0, y1 in _te_band_y(tw_s, _HW_TE_TW[0] * tw_s, _HW_TE_TW[1] * tw_s):
            out.append({"key": "high_waves", "y_lo": y0, "y_hi": y1, "cone": False})
    out.append({"key": "surf_riding", "y_lo": -np.inf, "y_hi": -_SURF * math.sqrt(lpp_m),
                "cone": True})
    return out


def resonance_line_kn(tw_s: float, roll_period_s: float, k: float = 0.5,
                      form: str = "exact") -> float:
    """Speed component into the waves ``V cos(alpha)`` where TE = k TR (positive branch).

    Parameters
    ----------
    tw_s : float
        Wave period. [s]
    roll_period_s : float
        Natural roll period TR. [s]
    k : float
        0.5 for principal parametric roll, 1 for synchronous roll. [-]
    form : {"exact", "circ1228"}
        ``"exact"``: deep water, ``(g TW / 2 pi)(TW / (k TR) - 1)``; ``"circ1228"``: the
        circular's rounded form ``3 TW (TW / (k TR) - 1)`` (for reproducing its figures).

    Returns
    -------
    float
        ``V cos(alpha)``; negative = following or quartering seas. [kn]
    """
    if form == "circ1228":
        return 3.0 * tw_s * (tw_s / (k * roll_period_s) - 1.0)
    if form != "exact":
        raise ValueError(f"form must be 'exact' or 'circ1228', got {form!r}")
    return G * tw_s / (2 * np.pi) / KNOT * (tw_s / (k * roll_period_s) - 1.0)
