"""Encounter frequency and period of a wave met by a ship under way (deep water; heading 180 deg
= head seas).

Conventions (interfaces section 1): SI units; wave heading ``mu`` [rad] is the angle between the ship's
course and the direction the waves travel, 0 = following seas, pi/2 = beam seas, pi = head seas.
"""

from __future__ import annotations



import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import G

__all__ = ["encounter_frequency", "encounter_frequency_signed", "encounter_period"]


# ------------------------------------------------------------------------------------------------
# encounter
def encounter_frequency_signed(omega: ArrayLike, speed_m_s: ArrayLike,
                               heading_rad: ArrayLike) -> np.ndarray:
    """Signed encounter frequency ``omega - omega^2 U cos(mu) / g`` (deep water).

    Negative in following seas when the ship overtakes the waves (``U cos mu`` above the phase
    speed ``g/omega``): the crests then move aft along the hull.

    Parameters
    ----------
    omega : array_like
        Wave frequency. [rad s⁻¹]
    speed_m_s : array_like
        Ship speed. [m s⁻¹]
    heading_rad : array_like
        Wave heading, 0 = following, pi = head seas. [rad]

    Returns
    -------
    numpy.ndarray
        Signed encounter frequency. [rad s⁻¹]
    """
    omega = np.asarray(omega, dtype=float)
    return omega - omega**2 * np.asarray(speed_m_s, dtype=float) * np.cos(heading_rad) / G


def encounter_frequency(omega: ArrayLike, speed_m_s: ArrayLike,
                        heading_rad: ArrayLike) -> np.ndarray:
    """Encounter frequency ``|omega - omega^2 U cos(mu) / g|`` (deep water, heading 0 = following).

    Head seas (mu = pi) raise the frequency, following seas lower it.

    Parameters
    ----------
    omega : array_like
        Wave frequency. [rad s⁻¹]
    speed_m_s : array_like
        Ship speed. [m s⁻¹]
    heading_rad : array_like
        Wave heading, 0 = following, pi = head seas. [rad]

    Returns
    -------
    numpy.ndarray
        Encounter frequency. [rad s⁻¹]
    """
    return np.abs(encounter_frequency_signed(omega, speed_m_s, heading_rad))


def encounter_period(period_s: ArrayLike, speed_m_s: ArrayLike,
                     heading_rad: ArrayLike) -> np.ndarray:
    """Encounter period of a regular wave of period ``period_s`` (inf when the ship rides the wave). [s]"""
    omega = 2.0 * np.pi / np.asarray(period_s, dtype=float)
    we = encounter_frequency(omega, speed_m_s, heading_rad)
    with np.errstate(divide="ignore"):
        return np.where(we > 0, 2.0 * np.pi / np.where(we > 0, we, 1.0), np.inf)
