"""Unit and angle conversions: the ONE place where knots, degrees and the angle conventions meet.

Conventions (interfaces section 1):

* wave heading ``mu`` [deg]: angle between the ship's course and the direction the waves travel,
  0 = following seas, 90 = beam seas, 180 = head seas (folded to 0..180, the hull is symmetric);
* true course and the true direction the waves come FROM: compass degrees (0 = north, clockwise);
* relative wave bearing [deg]: where the waves come from, seen from the bow, clockwise,
  0 = from ahead (head seas), 180 = from astern;
* screen angle [deg]: direction of the own-ship speed vector on the polar diagram, compass-like
  (0 = up, clockwise), with the waves coming from the top: head seas point up.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import KNOT


def kn_to_ms(speed_kn: ArrayLike) -> np.ndarray:
    """Convert a speed from knots to metres per second.

    Parameters
    ----------
    speed_kn : array_like
        Speed. [kn]

    Returns
    -------
    numpy.ndarray
        Speed. [m s⁻¹]
    """
    return np.asarray(speed_kn, dtype=float) * KNOT


def ms_to_kn(speed_m_s: ArrayLike) -> np.ndarray:
    """Convert a speed from metres per second to knots.

    Parameters
    ----------
    speed_m_s : array_like
        Speed. [m s⁻¹]

    Returns
    -------
    numpy.ndarray
        Speed. [kn]
    """
    return np.asarray(speed_m_s, dtype=float) / KNOT


def wrap180(angle_deg: ArrayLike) -> np.ndarray:
    """Wrap an angle to [-180, 180). [deg]"""
    return (np.asarray(angle_deg, dtype=float) + 180.0) % 360.0 - 180.0


def wrap360(angle_deg: ArrayLike) -> np.ndarray:
    """Wrap an angle to [0, 360). [deg]"""
    return np.asarray(angle_deg, dtype=float) % 360.0


def wave_heading_from_true(course_deg: ArrayLike, wave_from_deg: ArrayLike) -> np.ndarray:
    """Wave heading mu from the ship's true course and the true direction waves come from.

    Parameters
    ----------
    course_deg : array_like
        Ship's true course. [deg]
    wave_from_deg : array_like
        True direction the waves come from. [deg]

    Returns
    -------
    numpy.ndarray
        Wave heading, 0 = following, 180 = head seas, folded to 0..180. [deg]
    """
    return 180.0 - np.abs(wrap180(np.asarray(course_deg) - np.asarray(wave_from_deg)))


def relative_wave_bearing(course_deg: ArrayLike, wave_from_deg: ArrayLike) -> np.ndarray:
    """Bearing of the wave origin relative to the bow, clockwise, 0 = from ahead. [deg]"""
    return wrap360(np.asarray(wave_from_deg) - np.asarray(course_deg))


def screen_angle_from_true(course_deg: ArrayLike, wave_from_deg: ArrayLike) -> np.ndarray:
    """Screen angle of the own-ship speed vector on a polar with the waves coming from the top.

    Parameters
    ----------
    course_deg : array_like
        Ship's true course. [deg]
    wave_from_deg : array_like
        True direction the waves come from. [deg]

    Returns
    -------
    numpy.ndarray
        Screen angle, 0 = up (head seas), clockwise, 0..360. [deg]
    """
    return wrap360(np.asarray(course_deg) - np.asarray(wave_from_deg))


def wave_heading_from_screen(screen_deg: ArrayLike) -> np.ndarray:
    """Wave heading mu (0..180) of a direction drawn at a screen angle. [deg]"""
    return 180.0 - np.abs(wrap180(screen_deg))


def course_from_screen(screen_deg: ArrayLike, wave_from_deg: ArrayLike) -> np.ndarray:
    """True course that points the speed vector at a screen angle. [deg]"""
    return wrap360(np.asarray(screen_deg) + np.asarray(wave_from_deg))


def screen_angles_from_wave_heading(heading_deg: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The two screen angles (starboard half, port half) of a wave heading mu. [deg]

    Returns
    -------
    tuple of numpy.ndarray
        ``(right, left)``: the angle on the right half (0..180) and its mirror (180..360).
    """
    right = 180.0 - np.asarray(heading_deg, dtype=float)
    return right, wrap360(-right)

# ----------------------------------------------------------------------------------------------
# screen geometry for plotting libraries
def screen_to_math_rad(screen_deg: ArrayLike) -> np.ndarray:
    """Screen angle (0 = up, clockwise) [deg] -> plotting angle (0 = +x, anticlockwise) [rad].

    Parameters
    ----------
    screen_deg : array_like
        Screen angle as returned by :func:`polarguide.units.screen_angle_from_true`. [deg]

    Returns
    -------
    numpy.ndarray
        Angle anticlockwise from the +x axis. [rad]
    """
    return np.deg2rad(90.0 - np.asarray(screen_deg, dtype=float))


def polar_xy(speed_kn: ArrayLike, screen_deg: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Cartesian position of a speed vector's tip on the polar (head seas up).

    Parameters
    ----------
    speed_kn : array_like
        Radius: ship speed. [kn]
    screen_deg : array_like
        Screen angle, 0 = up, clockwise. [deg]

    Returns
    -------
    tuple of numpy.ndarray
        ``(x, y)``; ``y`` is the speed component into the waves, ``V cos(alpha)``. [kn]
    """
    th = np.deg2rad(np.asarray(screen_deg, dtype=float))
    v = np.asarray(speed_kn, dtype=float)
    return v * np.sin(th), v * np.cos(th)
