"""Roll period from the measured roll, and the GM it implies.

The dominant roll period comes from a Welch spectral estimate of the last minutes of roll (Hann
segments, 50 % overlap), refined by the centroid of the spectrum over the half-power band of the
peak. Its uncertainty combines

* the statistical scatter of the Welch estimate: each spectral ordinate of a Welch average over
  ``K`` (effective) segments has a relative standard deviation ``1/sqrt(K)`` (chi-square with
  ``2K`` degrees of freedom), propagated to the centroid frequency; and
* the frequency resolution of the segments (``df / sqrt(12)``).

The GM implied by the period comes from two relations:

* the IMO rolling-period relation ``T = 2 C B / sqrt(GM)`` with
  ``C = 0.373 + 0.023 (B/d) - 0.043 (L_wl/100)`` (:func:`gm_from_period_imo`; constants below,
  tagged RECALLED in the methods reference), and
* the ship's own natural-period model of :mod:`polarguide.hydro.damping` / :mod:`polarguide.roll.simulate`:
  ``T = 2 pi sqrt((Delta kxx^2 + A44) / (Delta g GM))`` with the package's added inertia
  (:func:`gm_from_period_model`).

A GM estimate from rolling at sea is only meaningful when the ship rolls at its natural period:
the result carries ``quality`` flags when the roll peak sits at the pitch/heave (encounter)
frequency (forced, synchronous roll) or at half of it (parametric roll), when the record is too
short, or when the roll is too small against the sensor noise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal

from polarguide.constants import G, recalled_note
from polarguide.hydro import damping
from polarguide.hydro.damping import imo_roll_coefficient
from polarguide.risk.zones import DEFAULT_DANGER_DEG
from polarguide.ship import hydrostatics as H

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

IMO_GM_CONSTANTS = ("IMO_ROLL_C0", "IMO_ROLL_C_BD", "IMO_ROLL_C_L")
"""The registered constants of the IMO rolling-period relation the implied GM uses."""

IMO_GM_STATUS = recalled_note(IMO_GM_CONSTANTS, "GM from the IMO rolling-period relation")
"""Status line shown beside the IMO GM from the roll period ("" once every constant is
verified)."""

DEFAULT_WINDOW_S = 600.0
"""Roll record used for the period estimate (the last ten minutes). [s]"""
SEGMENT_S = 200.0
"""Welch segment length (about 7 periods of a 28 s roll). [s]"""
MIN_RECORD_PERIODS = 6.0
"""Fewer roll periods than this in the record: the estimate is flagged 'short record'."""
MIN_ROLL_SD_DEG = 0.05
"""Roll standard deviation below this: flagged 'small roll' (sensor noise dominates). [deg]"""
MIN_PEAK_PROMINENCE = 10.0
"""The natural roll peak must stand this many times above the median spectral ordinate of the
searched band, else it is flagged 'weak peak' (a noise peak could be taken for it). [-]"""
PERIOD_BAND = (4.0, 60.0)
"""Roll periods searched. [s]"""
UNCERTAINTY_FACTOR = 2.0
"""Factor on the propagated Welch scatter, calibrated so that about 95 % of the estimates from
600 s records of a white-noise-driven linear oscillator (T 25 s, damping ratio 0.05; seeds
0-29) fall within two standard uncertainties (without it, 87 %). On other records (seeds
1000-1059, tests/test_monitor_spectral.py) the stated uncertainty is conservative. [-]"""
COVERAGE_K = 2.0
"""Coverage factor of the disagreement test (about 95 %). [-]"""


def gm_from_period_imo(period_s: ArrayLike, breadth_m: float, draft_m: float,
                       lwl_m: float) -> np.ndarray:
    """GM from the roll period by the IMO relation, ``GM = (2 C B / T)^2``. [m]

    Parameters
    ----------
    period_s : array_like
        Roll period. [s]
    breadth_m, draft_m, lwl_m : float
        Moulded breadth, mean draft and waterline length. [m]
    """
    c = imo_roll_coefficient(breadth_m, draft_m, lwl_m)
    return (2.0 * c * breadth_m / np.asarray(period_s, float)) ** 2


def gm_from_period_model(period_s: ArrayLike, inertia_kgm2: float,
                         mass_kg: float) -> np.ndarray:
    """GM from the roll period by the natural-period model, ``GM = 4 pi^2 I / (Delta g T^2)``. [m]

    Parameters
    ----------
    period_s : array_like
        Roll period (taken as the undamped natural period; the damped period of a ship with a
        damping ratio of 0.05-0.1 is 0.1-0.5 % longer). [s]
    inertia_kgm2 : float
        Roll inertia with added inertia. [kg m²]
    mass_kg : float
        Displacement. [kg]
    """
    return 4.0 * math.pi ** 2 * inertia_kgm2 / (mass_kg * G * np.asarray(period_s, float) ** 2)


@dataclass(frozen=True)
class PeriodEstimate:
    """Dominant roll period of a record with its standard uncertainty.

    Attributes
    ----------
    period_s, period_sd_s : float
        Period of the spectral peak (half-power centroid) and its standard uncertainty. [s]
    peak_period_s : float
        Period of the interpolated spectral maximum. [s]
    roll_sd_deg : float
        Standard deviation of the roll in the record. [deg]
    record_s : float
        Length of the record used. [s]
    n_segments : float
        Effective number of averaged Welch segments. [-]
    quality : list of str
        Reasons the period may not be the natural period (empty when none).
    """

    period_s: float
    period_sd_s: float
    peak_period_s: float
    roll_sd_deg: float
    record_s: float
    n_segments: float
    quality: list = field(default_factory=list)


def _uniform(t_s, x, fs_hz):
    t = np.asarray(t_s, float)
    x = np.asarray(x, float)
    ok = np.isfinite(t) & np.isfinite(x)
    t, x = t[ok], x[ok]
    if t.size < 4:
        return None
    tt = np.arange(t[0], t[-1], 1.0 / fs_hz)
    return np.interp(tt, t, x)


def welch_peak(x: ArrayLike, fs_hz: float, segment_s: float = SEGMENT_S,
               band_s: tuple[float, float] = PERIOD_BAND,
               exclude_hz: Sequence[tuple[float, float]] = ()
               ) -> tuple[np.ndarray, np.ndarray, float, float, float, float]:
    """Welch spectrum and its dominant peak: (f, psd, f_centroid, f_sd, f_peak, k_eff).

    ``exclude_hz``: frequency intervals ``(lo, hi)`` [Hz] left out of the peak search (the
    encounter band, where roll is forced).
    """
    n = x.size
    nper = int(min(n, round(segment_s * fs_hz)))
    nfft = max(nper, int(2 ** math.ceil(math.log2(nper))) * 4)
    f, p = signal.welch(x, fs=fs_hz, window="hann", nperseg=nper, noverlap=nper // 2,
                        nfft=nfft, detrend="constant")
    k_seg = max(1, (n - nper) // (nper - nper // 2) + 1)
    # effective independent segments of 50 %-overlapped Hann segments (Welch 1967): ~ 0.95 K
    k_eff = 1.0 if k_seg == 1 else 0.95 * k_seg
    lo, hi = 1.0 / band_s[1], 1.0 / band_s[0]
    mask = (f >= lo) & (f <= hi)
    for a, b in exclude_hz:
        mask &= ~((f >= a) & (f <= b))
    sel = np.nonzero(mask)[0]
    if sel.size < 3 or not np.any(p[sel] > 0):
        return f, p, math.nan, math.nan, math.nan, k_eff
    j = sel[int(np.argmax(p[sel]))]
    # parabolic interpolation of the maximum on log(psd)
    f_peak = f[j]
    if 0 < j < f.size - 1 and p[j - 1] > 0 and p[j + 1] > 0:
        a, b, c = np.log(p[j - 1]), np.log(p[j]), np.log(p[j + 1])
        den = a - 2 * b + c
        if den < 0:
            f_peak = f[j] + 0.5 * (a - c) / den * (f[1] - f[0])
    # half-power band around the peak
    half = 0.5 * p[j]
    a_ = j
    while a_ > sel[0] and mask[a_ - 1] and p[a_ - 1] >= half:
        a_ -= 1
    b_ = j
    while b_ < sel[-1] and mask[b_ + 1] and p[b_ + 1] >= half:
        b_ += 1
    # a peak whose half-power band runs into an excluded band or the search limits is the skirt
    # of another peak, not an isolated resonance
    isolated = (a_ > sel[0] and mask[a_ - 1] and b_ < sel[-1] and mask[b_ + 1])
    ff, pp = f[a_:b_ + 1], p[a_:b_ + 1]
    fc = float(np.sum(ff * pp) / np.sum(pp))
    # propagate the chi-square scatter of each ordinate (rel. sd 1/sqrt(K)) to the centroid;
    # ordinates closer than the Hann main lobe (about 2 bins of the segment) are correlated:
    # count one independent ordinate per segment bin
    df_seg = fs_hz / nper
    w = (ff - fc) * pp / np.sum(pp)
    corr = max(1.0, df_seg / (f[1] - f[0]))
    var_stat = UNCERTAINTY_FACTOR ** 2 * np.sum(w ** 2) * corr / k_eff
    if not isolated:
        k_eff = -k_eff      # sign carries "not isolated" to the caller
    return f, p, fc, float(math.sqrt(var_stat)), float(f_peak), k_eff


FORCED_BAND = (0.8, 1.25)
"""Roll frequencies within this factor of the encounter (pitch/heave) frequency are taken as
forced roll and left out of the natural-period search. [-]"""


def encounter_peak_hz(t_s: ArrayLike, x: ArrayLike, *, window_s: float = DEFAULT_WINDOW_S,
                      fs_hz: float = 2.0) -> tuple[float, float]:
    """Spectral peak of pitch or heave (the dominant encounter frequency) and its prominence.

    Returns
    -------
    (float, float)
        Peak frequency [Hz] and the peak over the median spectral ordinate of the band [-]
        (NaN, 0 without a usable record).
    """
    t = np.asarray(t_s, float)
    if t.size == 0:
        return math.nan, 0.0
    keep = t >= t[-1] - window_s
    y = _uniform(t[keep], np.asarray(x, float)[keep], fs_hz)
    if y is None or y.size < 16 or np.std(y) == 0:
        return math.nan, 0.0
    f, p, _, _, fpk, _ = welch_peak(y, fs_hz, band_s=(3.0, 40.0))
    band = (f >= 1 / 40.0) & (f <= 1 / 3.0)
    med = float(np.median(p[band])) if band.any() else 0.0
    return fpk, (float(p[band].max()) / med if med > 0 else 0.0)


def roll_period(t_s: ArrayLike, roll_rad: ArrayLike, *, window_s: float = DEFAULT_WINDOW_S,
                fs_hz: float = 2.0, pitch_rad: ArrayLike | None = None,
                heave_m: ArrayLike | None = None) -> PeriodEstimate:
    """Natural roll period from the last ``window_s`` of a roll record, with its uncertainty.

    At sea a large ship's roll is often dominated by the roll forced at the encounter frequency
    (its natural period lies above the wave periods). When pitch or heave is given, the band of
    the encounter frequency (:data:`FORCED_BAND`) is left out of the search, so that the
    (lightly damped, narrow) natural roll peak is found beside it.

    Parameters
    ----------
    t_s : array_like
        Sample times (need not be uniform; resampled at ``fs_hz``). [s]
    roll_rad : array_like
        Roll angle. [rad]
    window_s : float
        Length of the record used, counted back from its last sample. [s]
    fs_hz : float
        Resampling rate. [Hz]
    pitch_rad, heave_m : array_like, optional
        Pitch [rad] and heave [m] on the same times (pitch preferred).

    Returns
    -------
    PeriodEstimate
        NaN period when the record holds no usable roll; ``quality`` flags: ``no data``,
        ``no peak``, ``no clear natural roll peak``, ``short record``, ``small roll``,
        ``weak peak``, ``parametric (roll at twice the
        encounter period)``, ``forced roll dominates``.
    """
    t = np.asarray(t_s, float)
    if t.size == 0:
        return PeriodEstimate(math.nan, math.nan, math.nan, math.nan, 0.0, 0.0, ["no data"])
    keep = t >= t[-1] - window_s
    x = _uniform(t[keep], np.asarray(roll_rad, float)[keep], fs_hz)
    if x is None or x.size < 16:
        return PeriodEstimate(math.nan, math.nan, math.nan, math.nan, 0.0, 0.0, ["no data"])
    record = x.size / fs_hz
    sd_deg = float(np.degrees(np.std(x)))
    fe, prom = math.nan, 0.0
    for other in (pitch_rad, heave_m):   # the more prominent peak (pitch is tiny in beam seas)
        if other is not None:
            f1, p1 = encounter_peak_hz(t, other, window_s=window_s, fs_hz=fs_hz)
            if np.isfinite(f1) and p1 > prom:
                fe, prom = f1, p1
    exclude = [(FORCED_BAND[0] * fe, FORCED_BAND[1] * fe)] if np.isfinite(fe) else []
    f, p, fc, fsd, fpk, k_eff = welch_peak(x, fs_hz, exclude_hz=exclude)
    quality = []
    if not np.isfinite(fc) or fc <= 0:
        return PeriodEstimate(math.nan, math.nan, math.nan, sd_deg, record, abs(k_eff),
                              ["no peak"])
    if k_eff < 0:
        quality.append("no clear natural roll peak")
        k_eff = -k_eff
    period = 1.0 / fc
    period_sd = fsd / fc ** 2
    if record < MIN_RECORD_PERIODS * period:
        quality.append("short record")
    if sd_deg < MIN_ROLL_SD_DEG:
        quality.append("small roll")
    lo, hi = 1.0 / PERIOD_BAND[1], 1.0 / PERIOD_BAND[0]
    band = (f >= lo) & (f <= hi)
    j = int(np.argmin(np.abs(f - fc)))
    med = float(np.median(p[band])) if band.any() else 0.0
    if med > 0 and p[j] < MIN_PEAK_PROMINENCE * med:
        quality.append("weak peak")
    if np.isfinite(fe):
        if abs(fe / fc - 2.0) < 0.3:
            quality.append("parametric (roll at twice the encounter period)")
        band = (f >= exclude[0][0]) & (f <= exclude[0][1])
        j = int(np.argmin(np.abs(f - fc)))
        if band.any() and p[band].max() > 20.0 * p[j]:
            quality.append("forced roll dominates")
    return PeriodEstimate(float(period), float(period_sd), float(1.0 / fpk) if fpk > 0 else
                          math.nan, sd_deg, float(record), float(k_eff), quality)


@dataclass(frozen=True)
class GMCheck:
    """GM implied by a roll period, beside the GM the master entered.

    Attributes
    ----------
    period_s, period_sd_s : float
        Roll period and its standard uncertainty. [s]
    gm_entered_m : float
        The loading's GM (as entered). [m]
    gm_imo_m, gm_imo_sd_m : float
        GM by the IMO relation and its standard uncertainty (period only). [m]
    gm_model_m, gm_model_sd_m : float
        GM by the ship's natural-period model and its standard uncertainty (period only). [m]
    disagree : bool
        The model GM differs from the entered GM by more than ``COVERAGE_K`` standard
        uncertainties (and the estimate has no quality flag).
    message : str
        One line for the bridge.
    quality : list of str
    """

    period_s: float
    period_sd_s: float
    gm_entered_m: float
    gm_imo_m: float
    gm_imo_sd_m: float
    gm_model_m: float
    gm_model_sd_m: float
    disagree: bool
    message: str
    quality: list = field(default_factory=list)


@dataclass(frozen=True)
class ShipRollData:
    """What the GM check needs of one loading (SI)."""

    name: str
    gm_m: float
    mass_kg: float
    inertia_kgm2: float
    breadth_m: float
    draft_m: float
    lwl_m: float
    natural_period_s: float
    danger_deg: float = 25.0

    @classmethod
    def from_ship(cls, ship: Ship, loading: str, gm_m: float | None = None) -> "ShipRollData":
        """From a ship file's loading: upright hydrostatics, ``kxx`` and the added roll inertia
        the roll models use (:func:`polarguide.roll.simulate.roll_parameters`): the loading's cached
        BEM value when there is one, else :func:`polarguide.hydro.damping.added_roll_inertia`."""

        st = H.resolve_loading(ship, loading, gm_m)
        ld = ship.loading(loading)
        mass = st.volume_m3 * ship.density_t_m3 * 1e3
        gm = float(st.gm_m)
        rad = None
        try:
            from polarguide.hydro.bem import (
                ship_roll_radiation,  # imported on use: capytaine is optional
            )

            rad = ship_roll_radiation(ship, loading, mass, ld.kxx_m, gm, st.kg_m)
        except ImportError:          # pragma: no cover - older installs without the module
            pass
        a44 = float(rad.a44_kg_m2) if rad is not None else \
            float(damping.added_roll_inertia(mass, ld.kxx_m))
        draft = float(st.upright.draft_m)
        hb = ship.hull.half_breadth_at(draft)
        lwl = float(np.ptp(ship.hull.x[hb > 0])) if np.any(hb > 0) else ship.lpp_m
        danger = getattr(ld, "max_roll_deg", None) or DEFAULT_DANGER_DEG
        return cls(name=loading, gm_m=gm, mass_kg=mass, inertia_kgm2=mass * ld.kxx_m ** 2 + a44,
                   breadth_m=ship.breadth_m, draft_m=draft, lwl_m=lwl,
                   natural_period_s=float(damping.natural_roll_period(mass, gm, ld.kxx_m, a44)),
                   danger_deg=float(danger))


def gm_check(est: PeriodEstimate, ship: ShipRollData) -> GMCheck:
    """GM from a period estimate by both relations, and whether it disagrees with the entered GM.

    The uncertainties propagate the period's only: ``sd(GM)/GM = 2 sd(T)/T``; the relations'
    own errors are not included (the IMO relation is an empirical fit for general cargo ships,
    see :func:`polarguide.hydro.damping.imo_roll_period`, and runs short for container ships).
    """
    t, tsd = est.period_s, est.period_sd_s
    if not np.isfinite(t):
        return GMCheck(t, tsd, ship.gm_m, math.nan, math.nan, math.nan, math.nan, False,
                       "no roll period yet", list(est.quality))
    rel = 2.0 * tsd / t
    g_imo = float(gm_from_period_imo(t, ship.breadth_m, ship.draft_m, ship.lwl_m))
    g_mod = float(gm_from_period_model(t, ship.inertia_kgm2, ship.mass_kg))
    sd_mod = g_mod * rel
    usable = not est.quality
    disagree = bool(usable and abs(g_mod - ship.gm_m) > COVERAGE_K * sd_mod)
    if not usable:
        msg = (f"roll period {t:.1f} s: GM not judged ({'; '.join(est.quality)})")
    elif disagree:
        msg = (f"CHECK GM: roll period {t:.1f} +/- {tsd:.1f} s implies GM {g_mod:.2f} +/- "
               f"{sd_mod:.2f} m, entered {ship.gm_m:.2f} m")
    else:
        msg = (f"roll period {t:.1f} +/- {tsd:.1f} s implies GM {g_mod:.2f} +/- {sd_mod:.2f} m, "
               f"consistent with the entered {ship.gm_m:.2f} m")
    return GMCheck(t, tsd, ship.gm_m, g_imo, g_imo * rel, g_mod, sd_mod, disagree, msg,
                   list(est.quality))
