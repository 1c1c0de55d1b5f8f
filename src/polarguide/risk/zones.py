"""One zone classification, thresholds and palettes for the dashboard and the printed sheets.

Zones follow bridge alert practice (IMO MSC.302(87) priorities, MSC.191(79) §5.5): red is used
only for danger; colour is always paired with a second cue (a hatch pattern and a text label);
day, dusk and night palettes follow the IHO S-52 idea (light background by day, dark and dim at
night). Missing data (outside the cube, NaN) is its own zone and is never drawn as safe.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.stats import beta

from polarguide.constants import const

SAFE, CAUTION, DANGER, CAPSIZE, NO_DATA = 0, 1, 2, 3, 4
ZONE_NAMES = {SAFE: "safe", CAUTION: "caution", DANGER: "danger", CAPSIZE: "capsize risk",
              NO_DATA: "no data"}

DEFAULT_CAUTION_DEG = 15.0
DEFAULT_DANGER_DEG = 25.0

DEFAULT_EXPOSURE_H = const("EXPOSURE_H")
"""Exposure time of the zone statements: one hour, the exposure of the short-term failure
rates of the IMO second generation criteria (MSC.1/Circ.1627: 3600 s, recalled, not verified
against the text: ``EXPOSURE_H`` in :data:`polarguide.constants.REGISTRY`) and the interval at which a bridge watch re-assesses course, speed and the
sea. A sea state lasts about 3 h and a watch 4 h: the zones speak of the next hour, and the
cube's grid file may set ``exposure_h = 3`` where the build time allows (README, "Zones"). [h]"""

DEFAULT_CONFIDENCE = 0.90
"""One-sided confidence of the Clopper-Pearson upper bound that the zones use. [-]"""

DEFAULT_P_LIMIT = 0.10
"""A zone applies when the chance of exceeding its angle within the exposure may be this or more
(its upper confidence bound is at least this). [-]"""


@dataclass(frozen=True)
class Thresholds:
    """The zone rule: roll angles, exposure time, probability limit and confidence.

    Attributes
    ----------
    caution_deg, danger_deg : float
        Roll angles of the caution and danger zones. [deg]
    capsize_p : float
        Capsize risk where the estimated capsize probability exceeds this. [-]
    exposure_h : float
        Exposure time of the probabilities. [h]
    confidence : float
        One-sided confidence of the upper bound. [-]
    p_limit : float
        Probability limit of the caution and danger zones. [-]
    """

    caution_deg: float = DEFAULT_CAUTION_DEG
    danger_deg: float = DEFAULT_DANGER_DEG
    capsize_p: float = 0.0
    exposure_h: float = DEFAULT_EXPOSURE_H
    confidence: float = DEFAULT_CONFIDENCE
    p_limit: float = DEFAULT_P_LIMIT

    def __post_init__(self):
        if not (0 < self.caution_deg < self.danger_deg):
            raise ValueError(f"thresholds must satisfy 0 < caution < danger, got "
                             f"caution={self.caution_deg}, danger={self.danger_deg}")
        if not 0 < self.confidence < 1:
            raise ValueError(f"confidence must lie in (0, 1), got {self.confidence}")
        if not 0 < self.p_limit < 1:
            raise ValueError(f"p_limit must lie in (0, 1), got {self.p_limit}")
        if not self.exposure_h > 0:
            raise ValueError(f"exposure_h must be > 0, got {self.exposure_h}")


ZoneRule = Thresholds
"""The same class under the name the probability zones use."""


def clopper_pearson_upper(k: ArrayLike, n: ArrayLike,
                          confidence: float = DEFAULT_CONFIDENCE) -> np.ndarray:
    """One-sided Clopper-Pearson upper confidence bound of a binomial probability.

    ``p_u`` with ``P(X <= k | n, p_u) = 1 - confidence``: the beta quantile
    ``B(confidence; k + 1, n - k)``, 1 when ``k = n``. With no event it is
    ``1 - (1 - confidence)^(1/n)``.

    Parameters
    ----------
    k : array_like of int
        Number of realisations with the event. [-]
    n : array_like of int
        Number of realisations (0: no data, NaN). [-]
    confidence : float
        One-sided confidence level. [-]

    Returns
    -------
    numpy.ndarray
        Upper bound. [-]
    """

    k, n = np.broadcast_arrays(np.asarray(k, float), np.asarray(n, float))
    out = np.full(k.shape, np.nan)
    ok = n > 0
    full = ok & (k >= n)
    part = ok & ~full
    out[full] = 1.0
    out[part] = beta.ppf(confidence, k[part] + 1.0, n[part] - k[part])
    return out


def clopper_pearson_lower(k: ArrayLike, n: ArrayLike,
                          confidence: float = DEFAULT_CONFIDENCE) -> np.ndarray:
    """One-sided Clopper-Pearson lower confidence bound (0 when ``k = 0``). [-]"""

    k, n = np.broadcast_arrays(np.asarray(k, float), np.asarray(n, float))
    out = np.full(k.shape, np.nan)
    ok = n > 0
    none = ok & (k <= 0)
    part = ok & ~none
    out[none] = 0.0
    out[part] = beta.ppf(1.0 - confidence, k[part], n[part] - k[part] + 1.0)
    return out


def realizations_for_clear_safe(p_limit: float = DEFAULT_P_LIMIT,
                                confidence: float = DEFAULT_CONFIDENCE) -> int:
    """Fewest event-free realisations whose upper bound falls below ``p_limit``. [-]"""
    return int(np.floor(np.log(1.0 - confidence) / np.log(1.0 - p_limit))) + 1


def threshold_index(threshold_axis_deg: ArrayLike, angle_deg: float) -> int:
    """Index of the largest tabulated threshold at or below an angle (the conservative choice).

    Exceeding a lower angle is at least as likely, so the probability there bounds the wanted
    one from above. Raises ValueError when the angle lies below every tabulated threshold.
    """
    thr = np.asarray(threshold_axis_deg, float)
    i = np.nonzero(thr <= float(angle_deg) + 1e-9)[0]
    if i.size == 0:
        raise ValueError(f"roll angle {angle_deg:g} deg lies below the cube's lowest threshold "
                         f"{thr.min():g} deg: no probability is tabulated for it")
    return int(i[-1])


def classify_probability(p_upper_caution: ArrayLike, p_upper_danger: ArrayLike,
                         p_capsize: ArrayLike | None = None,
                         thresholds: Thresholds = Thresholds()) -> np.ndarray:
    """Zones from exceedance probabilities within the exposure (THE zone rule of the cube).

    A cell is in the danger zone when the one-sided upper confidence bound of the probability
    that roll exceeds the danger angle within the exposure is ``p_limit`` or more; caution
    likewise with the caution angle; capsize risk where the estimated capsize probability
    exceeds ``capsize_p`` (a capsize seen in a realisation). So a cell is shown safe only when,
    at the stated confidence, the chance of exceeding the caution angle is below ``p_limit``.

    Parameters
    ----------
    p_upper_caution, p_upper_danger : array_like
        Upper bounds of P(roll > caution / danger angle within the exposure); NaN = no data. [-]
    p_capsize : array_like, optional
        Estimated probability of capsize within the exposure. [-]
    thresholds : Thresholds

    Returns
    -------
    numpy.ndarray of int8
    """
    pc = np.asarray(p_upper_caution, float)
    pd = np.broadcast_to(np.asarray(p_upper_danger, float), pc.shape)
    z = np.full(pc.shape, SAFE, dtype=np.int8)
    lim = thresholds.p_limit - 1e-12
    z[pc >= lim] = CAUTION
    z[pd >= lim] = DANGER
    missing = np.isnan(pc) | np.isnan(pd)
    if p_capsize is not None:
        p = np.broadcast_to(np.asarray(p_capsize, float), pc.shape)
        z[p > thresholds.capsize_p] = CAPSIZE
        missing |= np.isnan(p)
    z[missing] = NO_DATA
    return z


def zone_definition_text(thresholds: Thresholds = Thresholds()) -> str:
    """The zone rule in words, as the screen, the sheets and the cube's attributes write it."""
    t = thresholds
    chance = f"at least a {t.p_limit:.0%} chance ({t.confidence:.0%} confidence)"
    return (f"danger: roll beyond {t.danger_deg:g} deg within {t.exposure_h:g} h with {chance}; "
            f"caution: roll beyond {t.caution_deg:g} deg within {t.exposure_h:g} h with {chance}; "
            f"capsize risk: a capsize in a simulated realisation; safe: neither, i.e. the "
            f"{t.confidence:.0%} upper confidence bound of the chance of exceeding "
            f"{t.caution_deg:g} deg within {t.exposure_h:g} h is below {t.p_limit:.0%}; "
            f"no data: outside the cube, not assessed")


def classify(max_roll_deg: ArrayLike, p_capsize: ArrayLike | None = None,
             thresholds: Thresholds = Thresholds()) -> np.ndarray:
    """Zone of each cell from its predicted maximum roll and capsize probability.

    Parameters
    ----------
    max_roll_deg : array_like
        Predicted maximum roll (NaN where there is no data). [deg]
    p_capsize : array_like, optional
        Probability of capsize in the exposure (NaN where there is no data). [-]
    thresholds : Thresholds

    Returns
    -------
    numpy.ndarray of int
        SAFE, CAUTION, DANGER, CAPSIZE or NO_DATA per cell.
    """
    roll = np.asarray(max_roll_deg, float)
    z = np.full(roll.shape, SAFE, dtype=np.int8)
    z[roll >= thresholds.caution_deg] = CAUTION
    z[roll >= thresholds.danger_deg] = DANGER
    if p_capsize is not None:
        p = np.broadcast_to(np.asarray(p_capsize, float), roll.shape)
        z[p > thresholds.capsize_p] = CAPSIZE
        z[np.isnan(p)] = NO_DATA
    z[np.isnan(roll)] = NO_DATA
    return z


@dataclass(frozen=True)
class Palette:
    """Colours of one display mode; ``zone`` maps zone -> fill colour, ``hatch`` -> pattern."""

    name: str
    background: str
    foreground: str
    grid: str
    zone: dict = field(default_factory=dict)


# Hatch patterns (Bokeh names; the sheets map them to matplotlib hatches): the second cue.
HATCH = {SAFE: "", CAUTION: "/", DANGER: "x", CAPSIZE: "*", NO_DATA: "."}
MPL_HATCH = {SAFE: "", CAUTION: "///", DANGER: "xxx", CAPSIZE: "**", NO_DATA: ".."}
LABEL = {SAFE: "", CAUTION: "C", DANGER: "D", CAPSIZE: "X", NO_DATA: "?"}

PALETTES = {
    "day": Palette("day", background="#ffffff", foreground="#111111", grid="#888888", zone={
        SAFE: "#d9ead3", CAUTION: "#ffd966", DANGER: "#e06666", CAPSIZE: "#990000",
        NO_DATA: "#bfbfbf"}),
    "dusk": Palette("dusk", background="#101010", foreground="#b0b0b0", grid="#505050", zone={
        SAFE: "#2f4030", CAUTION: "#8a6d1e", DANGER: "#8f2a2a", CAPSIZE: "#5c0000",
        NO_DATA: "#3a3a3a"}),
    "night": Palette("night", background="#000000", foreground="#6a6a6a", grid="#2a2a2a", zone={
        SAFE: "#0f1a10", CAUTION: "#4a3a08", DANGER: "#5a0000", CAPSIZE: "#330000",
        NO_DATA: "#1a1a1a"}),
    # black-and-white printer: greys plus hatching carry the zones
    "print-mono": Palette("print-mono", background="#ffffff", foreground="#000000", grid="#777777",
                          zone={SAFE: "#ffffff", CAUTION: "#e0e0e0", DANGER: "#a0a0a0",
                                CAPSIZE: "#505050", NO_DATA: "#ffffff"}),
}
PALETTES["print"] = PALETTES["day"]


def zone_colors(zones: ArrayLike, palette: str = "day") -> np.ndarray:
    """Fill colours of an array of zones."""
    pal = PALETTES[palette].zone
    return np.vectorize(pal.get, otypes=[object])(np.asarray(zones))


def legend_entries(thresholds: Thresholds = Thresholds()) -> list[tuple[int, str]]:
    """(zone, label text) for legends, thresholds written out in words."""
    return [
        (SAFE, f"safe: max roll below {thresholds.caution_deg:g} deg"),
        (CAUTION, f"caution: max roll {thresholds.caution_deg:g}-{thresholds.danger_deg:g} deg"),
        (DANGER, f"danger: max roll {thresholds.danger_deg:g} deg or more"),
        (CAPSIZE, "capsize risk: capsize in a simulated realisation"),
        (NO_DATA, "no data (outside the cube): not assessed"),
    ]
