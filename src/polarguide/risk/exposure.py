"""Roll statistics over an exposure time from independent realisations.

Each realisation is a simulation of ``warm-up + exposure``; the warm-up is discarded (so the
starting heel and phase do not leak into the statistic, methods-reference 12a.2) and the
realisation's outcome is its largest |roll| within the exposure and whether it capsized (a
capsize at any time counts, and exceeds every angle). Over n realisations with k exceedances of
an angle, p = k / n estimates the probability of exceeding it within the exposure, and the
one-sided Clopper-Pearson bounds (:func:`polarguide.risk.zones.clopper_pearson_upper`) bound it at a
stated confidence without any assumption on the roll process beyond independent realisations.

The most probable maximum is the mode of the distribution of the exposure maximum. For maxima
of Gumbel type the mode is the exp(-1) quantile, and that quantile of the realisations' maxima
is the estimator used here (distribution-free and robust to the few very large maxima of
intermittent parametric roll).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from polarguide.risk.zones import (DEFAULT_CONFIDENCE, DEFAULT_P_LIMIT, clopper_pearson_lower,
                    clopper_pearson_upper)

WARMUP_S = 1800.0
"""Discarded start of every realisation. Roll decays in a few minutes (1/(zeta w0) is 70-170 s
for zeta 0.03-0.05, w0 0.2-0.3 rad/s), but parametric roll needs longer to build up from the
sea's own excitation and, once large, sustains itself for a while: on the demo ship (full load,
GM 1.0 m, Hs 9 m, Tp 14 s, head seas, cos-2s s = 10; 40 realisations of 1 h, measured) the
chance of exceeding 25 deg was 18/40 from rest against 30/40 from a 5 deg heel after a 600 s
warm-up, 30/40 against 32/40 after 1800 s and 34/40 against 32/40 after 3600 s. [s]"""

MPM_QUANTILE = float(np.exp(-1.0))
"""Quantile of the exposure maxima taken as the most probable maximum (Gumbel mode). [-]"""

DEFAULT_THRESHOLDS_DEG = (10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0)
"""Roll angles at which the cube tabulates exceedance probabilities. [deg]"""


def exceedance_counts(max_roll_deg: ArrayLike, capsized: ArrayLike, thresholds_deg: ArrayLike,
                      axis: int = -1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Number of realisations exceeding each angle (capsize exceeds every angle).

    Parameters
    ----------
    max_roll_deg : array_like
        Largest |roll| within the exposure of each realisation; NaN = not simulated. [deg]
    capsized : array_like of bool
        Whether each realisation capsized.
    thresholds_deg : array_like, (n_thr,)
        Roll angles. [deg]
    axis : int
        Realisation axis.

    Returns
    -------
    k : numpy.ndarray of int, shape (..., n_thr)
        Exceedances per angle (realisation axis removed, angles last).
    n : numpy.ndarray of int
        Realisations simulated.
    n_capsize : numpy.ndarray of int
    """
    roll = np.moveaxis(np.asarray(max_roll_deg, float), axis, -1)
    cap = np.moveaxis(np.asarray(capsized, bool), axis, -1)
    done = np.isfinite(roll)
    thr = np.asarray(thresholds_deg, float)
    exceed = (np.where(done, roll, -np.inf)[..., None] > thr) | (cap & done)[..., None]
    return (exceed.sum(axis=-2).astype(np.int64), done.sum(axis=-1).astype(np.int64),
            (cap & done).sum(axis=-1).astype(np.int64))


def most_probable_maximum(max_roll_deg: ArrayLike, axis: int = -1) -> np.ndarray | float:
    """Most probable maximum over the exposure: the exp(-1) quantile of the maxima. [deg]

    NaN entries (not simulated) are ignored.
    """
    roll = np.moveaxis(np.asarray(max_roll_deg, float), axis, -1)
    with np.errstate(invalid="ignore"):
        return np.nanquantile(roll, MPM_QUANTILE, axis=-1) if roll.size else np.nan


def summarise(max_roll_deg: ArrayLike, capsized: ArrayLike,
              thresholds_deg: Sequence[float] = DEFAULT_THRESHOLDS_DEG,
              confidence: float = DEFAULT_CONFIDENCE, capsize_angle_deg: ArrayLike = 90.0,
              quantile: float | None = None) -> dict[str, np.ndarray]:
    """Probabilities within the exposure, their bounds and the most probable maximum.

    Parameters
    ----------
    max_roll_deg : array_like, (..., n_r)
        Exposure maxima of the realisations (NaN = not simulated). [deg]
    capsized : array_like of bool, (..., n_r)
    thresholds_deg : sequence of float
        Angles. [deg]
    confidence : float
        One-sided confidence of the bounds. [-]
    capsize_angle_deg : float or array_like
        Value given to capsized realisations in the most probable maximum (and the quantile);
        a scalar or one per cell (the shape before the realisation axis). [deg]
    quantile : float, optional
        Also return this quantile of the maxima as ``q_deg``. [-]

    Returns
    -------
    dict of numpy.ndarray
        ``n``, ``k`` (..., n_thr), ``p``, ``p_upper``, ``p_lower`` (..., n_thr),
        ``n_capsize``, ``p_capsize``, ``p_capsize_upper``, ``mpm_deg`` (and ``q_deg``).
    """
    roll = np.asarray(max_roll_deg, float)
    cap = np.asarray(capsized, bool)
    k, n, nc = exceedance_counts(roll, cap, thresholds_deg)
    nn = n[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        p = np.where(nn > 0, k / np.maximum(nn, 1), np.nan)
        pc = np.where(n > 0, nc / np.maximum(n, 1), np.nan)
    capped = np.where(cap & np.isfinite(roll),
                      np.asarray(capsize_angle_deg, float)[..., None], roll)
    out = {"n": n, "k": k, "p": p, "p_upper": clopper_pearson_upper(k, nn, confidence),
           "p_lower": clopper_pearson_lower(k, nn, confidence), "n_capsize": nc,
           "p_capsize": pc, "p_capsize_upper": clopper_pearson_upper(nc, n, confidence),
           "mpm_deg": most_probable_maximum(capped)}
    if quantile is not None:
        with np.errstate(invalid="ignore"):
            out["q_deg"] = np.nanquantile(capped, quantile, axis=-1)
    return out


def verdict_unclear(k: ArrayLike, n: ArrayLike, p_limit: float = DEFAULT_P_LIMIT,
                    confidence: float = DEFAULT_CONFIDENCE) -> np.ndarray:
    """True where the confidence interval of p straddles the zone limit.

    The verdict of an angle is clear when the upper bound lies below ``p_limit`` (the zone does
    not apply) or the lower bound reaches it (it applies at that confidence). Adaptive effort
    adds realisations only where some zone angle is unclear.
    """
    lo = clopper_pearson_lower(k, n, confidence)
    hi = clopper_pearson_upper(k, n, confidence)
    return (lo < p_limit) & (hi >= p_limit)


__all__ = ["WARMUP_S", "MPM_QUANTILE", "DEFAULT_THRESHOLDS_DEG", "exceedance_counts",
           "most_probable_maximum", "summarise", "verdict_unclear"]
