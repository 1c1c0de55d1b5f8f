"""ABS susceptibility to parametric roll (ABS Guide 2004, as recalled): the damped Mathieu test at
wave length Lpp over the speed range in head and following seas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from polarguide.constants import KNOT, G
from polarguide.roll import mathieu_unstable
from polarguide.rules.stability import (
    ABS_CREST_STEPS,
    ABS_DESIGN_WAVE_STEEPNESS,
    ABS_SPEED_STEP_KN,
    MATHIEU_ROLL_AMPLITUDE_DEG,
    _state,
    gm_on_waves,
    roll_properties,
)
from polarguide.sea.encounter import encounter_frequency

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

__all__ = []


# ----------------------------------------------------------------------------------------------
# ABS susceptibility

@dataclass(frozen=True)
class ABSResult:
    """ABS susceptibility (damped Mathieu test at wave length Lpp) of one loading."""

    susceptible: bool
    wave_length_m: float
    wave_height_m: float
    gm_m: float
    gm_mean_m: float
    gm_amplitude_m: float
    h: float
    natural_period_s: float
    speed_kn: np.ndarray
    zeta: np.ndarray
    frequency_ratio_head: np.ndarray
    frequency_ratio_following: np.ndarray
    unstable_head: np.ndarray
    unstable_following: np.ndarray

    def to_dict(self) -> dict:
        """Summary dict (the ``abs`` object of ``polarguide check --json``), speeds in knots."""
        v = self.speed_kn
        return {
            "susceptible": self.susceptible, "wave_length_m": self.wave_length_m,
            "wave_height_m": self.wave_height_m, "gm_m": self.gm_m,
            "gm_mean_m": self.gm_mean_m, "gm_amplitude_m": self.gm_amplitude_m,
            "h": self.h, "natural_period_s": self.natural_period_s,
            "zeta_min": float(np.min(self.zeta)), "zeta_max": float(np.max(self.zeta)),
            "unstable_speeds_kn": {"head": v[self.unstable_head].tolist(),
                                   "following": v[self.unstable_following].tolist()},
            "speed_step_kn": ABS_SPEED_STEP_KN,
        }


def abs_susceptibility(ship: Ship, loading: str, *, gm_m: float | None = None,
                       wave_height_m: float | None = None) -> ABSResult:
    """ABS susceptibility criterion: damped Mathieu instability at wave length Lpp.

    GM_m (mean) and GM_a (half the range) of the GM on the wave over crest positions give
    ``h = GM_a / GM_m`` and ``w_m = w_phi sqrt(GM_m / GM)``; for speeds 0..V_S (step
    ``ABS_SPEED_STEP_KN``) in head and following seas the encounter frequency and the damping
    at that speed enter :func:`polarguide.roll.mathieu_unstable`. Susceptible if unstable at
    any speed, or if GM_m <= 0.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    wave_height_m : float, optional
        Design wave height; ``ABS_DESIGN_WAVE_STEEPNESS * Lpp`` by default. [m]

    Returns
    -------
    ABSResult
    """

    st = _state(ship, loading, gm_m)
    L = ship.lpp_m
    hw = ABS_DESIGN_WAVE_STEEPNESS * L if wave_height_m is None else float(wave_height_m)
    gmw = gm_on_waves(ship, st, L, hw, ABS_CREST_STEPS)[0]
    gm_mean = float(gmw.mean())
    gm_amp = 0.5 * float(gmw.max() - gmw.min())
    n_v = int(math.floor(ship.service_speed_kn / ABS_SPEED_STEP_KN + 1e-9)) + 1
    v_kn = np.arange(n_v) * ABS_SPEED_STEP_KN
    if v_kn[-1] < ship.service_speed_kn - 1e-9:
        v_kn = np.append(v_kn, ship.service_speed_kn)
    v = v_kn * KNOT
    amp = math.radians(MATHIEU_ROLL_AMPLITUDE_DEG)
    props = [roll_properties(ship, st, float(s), roll_amplitude_rad=amp) for s in v]
    zeta = np.array([p.zeta for p in props])
    t_phi = props[0].natural_period_s
    omega = math.sqrt(G * 2.0 * math.pi / L)
    we_head = encounter_frequency(omega, v, math.pi)
    we_foll = encounter_frequency(omega, v, 0.0)
    if gm_mean <= 0 or st.gm_m <= 0:
        nan = np.full(v.size, np.nan)
        true = np.ones(v.size, bool)
        return ABSResult(True, L, hw, st.gm_m, gm_mean, gm_amp, math.inf, t_phi, v_kn, zeta,
                         nan, nan, true, true)
    w_m = 2.0 * math.pi / t_phi * math.sqrt(gm_mean / st.gm_m)
    h = gm_amp / gm_mean
    r_head = we_head / w_m
    r_foll = we_foll / w_m
    # encounter frequency 0 (riding the wave): no parametric excitation, stable if GM_min > 0
    ok = r_foll > 1e-6
    u_head = np.asarray(mathieu_unstable(r_head, h, zeta), bool)
    u_foll = np.zeros(v.size, bool)
    if ok.any():
        u_foll[ok] = np.asarray(mathieu_unstable(r_foll[ok], h, zeta[ok]), bool)
    u_foll[~ok] = gmw.min() <= 0
    return ABSResult(bool(u_head.any() or u_foll.any()), L, hw, st.gm_m, gm_mean, gm_amp, h,
                     t_phi, v_kn, zeta, r_head, r_foll, u_head, u_foll)
