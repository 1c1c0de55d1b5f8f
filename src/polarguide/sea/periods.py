"""Wave periods: peak, mean (Tm01) and zero-crossing (Tm02) periods and their conversion to the
cube's peak period for the spectrum used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from polarguide.sea import spectra

__all__ = ["PERIOD_KINDS", "WavePeriod", "wave_period"]


PERIOD_KINDS = {
    "tp": "Tp: peak period, from a forecast",
    "tz": "Tz: mean (zero-crossing) period, observed from the bridge",
    "t1": "T1 (Tm01): mean period, from a forecast",
}
"""The wave periods the dashboard accepts, in words. An observer timing the waves from the bridge
sees about the mean zero-crossing period Tz; forecasts give the peak period Tp, some also the
mean period Tm01 = T1."""


@dataclass(frozen=True)
class WavePeriod:
    """A wave period as entered, and the periods the guidance uses.

    Attributes
    ----------
    kind : str
        Key of :data:`PERIOD_KINDS`.
    entered_s : float
        The period as entered. [s]
    tp_s : float
        Peak period: the cube is read at it. [s]
    tw_s : float
        Wave period TW of the Circ.1228 screening: the mean zero-crossing period Tz, the period
        an observer on the bridge times (the circular's guidance is written for observed waves;
        its wave length 1.56 TW^2 is that of a regular wave of that period). [s]
    text : str
        The conversion in words, for the screen.
    """

    kind: str
    entered_s: float
    tp_s: float
    tw_s: float
    text: str


def wave_period(period_s: float, kind: str = "tp", spectrum: str = "jonswap",
                gamma: float = 3.3) -> WavePeriod:
    """Convert an entered wave period to the cube's Tp and the Circ.1228 TW, explicitly.

    Parameters
    ----------
    period_s : float
        The period entered (NaN: missing). [s]
    kind : {"tp", "tz", "t1"}
        What it is (:data:`PERIOD_KINDS`).
    spectrum : {"jonswap", "bretschneider"}
        The cube's spectrum (its ratio Tz/Tp, T1/Tp). [-]
    gamma : float
        JONSWAP peak enhancement. [-]

    Returns
    -------
    WavePeriod

    Raises
    ------
    ValueError
        Unknown kind.
    """
    if kind not in PERIOD_KINDS:
        raise ValueError(f"wave period kind must be one of {sorted(PERIOD_KINDS)}, got {kind!r}")
    x = float(period_s) if period_s is not None else float("nan")
    spec = "bretschneider" if str(spectrum).lower().startswith("bret") else "jonswap"
    rz, r1 = (float(v) for v in spectra.spectral_period_ratios(spec, gamma))
    name = "JONSWAP gamma %g" % gamma if spec == "jonswap" else "Bretschneider"
    if not np.isfinite(x) or x <= 0:
        return WavePeriod(kind, x, float("nan"), float("nan"), "wave period missing")
    if kind == "tp":
        tp = x
        text = (f"Tp {tp:.1f} s (peak period) entered; Circ.1228 TW = Tz = {rz:.3f} Tp = "
                f"{rz * tp:.1f} s ({name})")
    elif kind == "tz":
        tp = x / rz
        text = (f"observed mean period Tz {x:.1f} s -> Tp = Tz / {rz:.3f} = {tp:.1f} s ({name}); "
                f"Circ.1228 TW = Tz = {x:.1f} s")
    else:
        tp = x / r1
        text = (f"mean period T1 {x:.1f} s -> Tp = T1 / {r1:.3f} = {tp:.1f} s ({name}); "
                f"Circ.1228 TW = Tz = {rz * tp:.1f} s")
    return WavePeriod(kind, x, float(tp), float(rz * tp), text)
