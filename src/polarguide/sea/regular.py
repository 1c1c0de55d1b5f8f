"""A regular wave met by a ship under way: its elevation along the hull over time.
"""

from __future__ import annotations


from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.sea.encounter import encounter_frequency_signed
from polarguide.sea.spectra import _check_positive, wave_length, wave_period

__all__ = ["RegularWave", "regular_wave"]


# ------------------------------------------------------------------------------------------------
# regular waves
@dataclass(frozen=True)
class RegularWave:
    """A regular deep-water wave as seen from a ship sailing through it.

    In the ship frame (x from AP, forward) the elevation is
    ``eta(x, t) = (H/2) cos(k (x - x0) cos mu - omega_e,s t)``: a crest at ``x0`` at t = 0.

    Attributes
    ----------
    height_m, length_m, period_s, omega, k : float
        Wave height [m], length [m], period [s], frequency [rad s⁻¹], wave number [rad m⁻¹].
    speed_m_s, heading_rad : float
        Ship speed [m s⁻¹] and wave heading [rad].
    omega_e_signed, omega_e, encounter_period_s : float
        Signed and absolute encounter frequency [rad s⁻¹] and encounter period [s] (inf if 0).
    apparent_length_m : float
        Crest spacing along the hull ``lambda / |cos mu|`` (inf in beam seas). [m]
    crest_speed_m_s : float
        Speed of the crests along the hull, ``omega_e,s / (k cos mu)``: negative = towards the stern
        (head seas, or the ship overtaking following waves); NaN in beam seas. [m s⁻¹]
    crest_x0_m : float
        Crest position at t = 0, from AP. [m]
    """

    height_m: float
    length_m: float
    period_s: float
    omega: float
    k: float
    speed_m_s: float
    heading_rad: float
    omega_e_signed: float
    omega_e: float
    encounter_period_s: float
    apparent_length_m: float
    crest_speed_m_s: float
    crest_x0_m: float

    def crest_position(self, t_s: ArrayLike) -> np.ndarray:
        """Crest position along the hull, from AP, modulo the apparent length (NaN in beam seas). [m]

        Parameters
        ----------
        t_s : array_like
            Time. [s]
        """
        t = np.asarray(t_s, dtype=float)
        if not np.isfinite(self.apparent_length_m):
            return np.full_like(t, np.nan)
        return np.mod(self.crest_x0_m + self.crest_speed_m_s * t, self.apparent_length_m)

    def elevation(self, x_m: ArrayLike, t_s: ArrayLike) -> np.ndarray:
        """Elevation at ship-fixed points (x from AP) and times, broadcast together. [m]"""
        x = np.asarray(x_m, dtype=float)
        t = np.asarray(t_s, dtype=float)
        phase = self.k * (x - self.crest_x0_m) * np.cos(self.heading_rad) - self.omega_e_signed * t
        return 0.5 * self.height_m * np.cos(phase)


def regular_wave(height_m: float, speed_m_s: float, heading_rad: float, *,
                 length_m: float | None = None, period_s: float | None = None,
                 crest_x0_m: float = 0.0) -> RegularWave:
    """A regular wave given by its length or its period, with its encounter and crest kinematics.

    Parameters
    ----------
    height_m : float
        Wave height (crest to trough). [m]
    speed_m_s : float
        Ship speed. [m s⁻¹]
    heading_rad : float
        Wave heading, 0 = following, pi = head seas. [rad]
    length_m : float, optional
        Wave length. [m]  Exactly one of ``length_m`` and ``period_s``.
    period_s : float, optional
        Wave period. [s]
    crest_x0_m : float, default 0
        Position of a crest at t = 0, from AP. [m]

    Returns
    -------
    RegularWave
    """
    if (length_m is None) == (period_s is None):
        raise InputError("give exactly one of length_m and period_s", field="length_m/period_s",
                         value=(length_m, period_s))
    if length_m is not None:
        length = float(_check_positive("length_m", length_m))
        period = float(wave_period(length))
    else:
        period = float(_check_positive("period_s", period_s))
        length = float(wave_length(period))
    omega = 2.0 * np.pi / period
    k = 2.0 * np.pi / length
    wes = float(encounter_frequency_signed(omega, speed_m_s, heading_rad))
    cmu = float(np.cos(heading_rad))
    beam = abs(cmu) < 1e-12
    return RegularWave(
        height_m=float(height_m), length_m=length, period_s=period, omega=omega, k=k,
        speed_m_s=float(speed_m_s), heading_rad=float(heading_rad), omega_e_signed=wes,
        omega_e=abs(wes), encounter_period_s=2.0 * np.pi / abs(wes) if wes != 0 else np.inf,
        apparent_length_m=np.inf if beam else length / abs(cmu),
        crest_speed_m_s=np.nan if beam else wes / (k * cmu), crest_x0_m=float(crest_x0_m))
