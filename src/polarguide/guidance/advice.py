"""Recommended course and speed changes from a polar slice.

The smallest course change to port and to starboard and the smallest speed change slower (never
below the minimum/steerage speed) and faster (never above the service speed) that reach a safe
cell, ranked by how far the tip of the speed vector moves on the polar; "no change needed" when
the own-ship cell is safe; never "safe" where there is no data.
"""

from __future__ import annotations


import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from polarguide import units
from polarguide.risk.zones import (CAPSIZE, DANGER, NO_DATA, SAFE, ZONE_NAMES)
from polarguide.cube.query import _EPS, PolarSlice, _roll_txt
from polarguide.rules.circ1228 import CIRC1228_LABELS

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping

__all__ = ["sea_description", "zone_statement", "Option", "Advice", "recommend",
           "HELM_TOLERANCE_DEG", "speed_tolerance_kn"]

HELM_TOLERANCE_DEG = 5.0
"""Course a helmsman (or autopilot) holds in a seaway: a recommended course must stay safe
within +- this much, and smaller course changes are not offered. [deg]"""


def speed_tolerance_kn(pslice: PolarSlice, floor_kn: float = 1.0) -> float:
    """Speed a recommended point must stay safe within: half a speed step of the cube's grid
    (the box then spans one whole step), at least ``floor_kn``. [kn]"""
    v = np.asarray(getattr(pslice, "speed_kn", []), float)
    step = float(np.min(np.diff(v))) if v.size > 1 else 0.0
    return max(floor_kn, 0.5 * step)


def zone_statement(pslice: PolarSlice, speed_kn: float, heading_deg: float,
                   zone: int | None = None) -> str:
    """What sets the zone at a point, in words.

    For probability cubes the chance of the zone's own angle with its bound: in danger (and
    capsize risk) the chance of exceeding the danger angle, otherwise of the caution angle,
    always "at most" (the upper confidence bound) against the limit ``p_limit``; the most
    probable maximum roll follows, named as such (it does not set the zone). For max-roll
    cubes the statistic against the angles.
    """
    t = pslice.thresholds
    v, mu = float(speed_kn), float(heading_deg)
    z = int(pslice.zone_at(v, mu)) if zone is None else int(zone)
    r = float(pslice.value_at(v, mu))
    if z == NO_DATA:
        return "no data: not assessed"
    if pslice.p_upper is None:
        return (f"{_roll_txt(r)} (caution from {t.caution_deg:g}°, danger from "
                f"{t.danger_deg:g}°)")
    angle = t.danger_deg if z in (DANGER, CAPSIZE) else t.caution_deg
    p = pslice.p_upper_at(v, mu, angle)
    if not np.isfinite(p):
        return "no data: not assessed"
    rel = "below" if p < t.p_limit - 1e-12 else "reaching"
    txt = (f"chance of roll > {angle:g}° within {t.exposure_h:g} h at most {100 * p:.3g} % "
           f"({t.confidence:.0%} upper bound; {rel} the {100 * t.p_limit:g} % limit)")
    if z == CAPSIZE:
        txt = "a capsize in a simulated realisation; " + txt
    if np.isfinite(r):
        txt += f"; most probable max roll {r:.1f}° (a typical value, not the zone rule)"
    return txt


def sea_description(course_deg: float, wave_from_deg: float) -> str:
    """The seas in words: "head seas", "bow seas from starboard", ... .

    Parameters
    ----------
    course_deg : float
        Ship's true course. [deg]
    wave_from_deg : float
        True direction the waves come from. [deg]

    Returns
    -------
    str
    """
    mu = float(units.wave_heading_from_true(course_deg, wave_from_deg))
    rel = float(units.relative_wave_bearing(course_deg, wave_from_deg))
    side = ""
    if 1e-6 < rel < 180 - 1e-6:
        side = " from starboard"
    elif 180 + 1e-6 < rel < 360 - 1e-6:
        side = " from port"
    if mu >= 157.5:
        kind = "head seas"
    elif mu >= 112.5:
        kind = "bow seas"
    elif mu > 67.5:
        kind = "beam seas"
    elif mu > 22.5:
        kind = "quartering seas"
    else:
        kind = "following seas"
    if mu > 180 - 1e-6 or mu < 1e-6:
        side = ""
    return kind + side


# ----------------------------------------------------------------------------------------------
# recommendations
@dataclass(frozen=True)
class Option:
    """One way to reach safe water.

    Attributes
    ----------
    kind : str
        ``"port"``, ``"starboard"`` (course change at the same speed), ``"slower"`` or
        ``"faster"`` (speed change on the same course).
    course_deg : float
        New true course. [deg]
    speed_kn : float
        New speed. [kn]
    change : float
        Size of the change: degrees of course or knots of speed (positive). [deg] or [kn]
    heading_deg : float
        New wave heading mu. [deg]
    max_roll_deg : float
        Worst predicted maximum roll in the target cell. [deg]
    distance_kn : float
        How far the tip of the speed vector moves on the polar (the ranking key). [kn]
    screening : tuple of str
        Circ.1228 zones (keys of :data:`CIRC1228_LABELS`) the target still lies in.
    text : str
        The option in words.
    """

    kind: str
    course_deg: float
    speed_kn: float
    change: float
    heading_deg: float
    max_roll_deg: float
    distance_kn: float
    screening: tuple = ()
    text: str = ""


@dataclass
class Advice:
    """What to tell the master about the current course and speed.

    Attributes
    ----------
    status : str
        ``"no_change"`` (own-ship cell safe), ``"change"`` (options found), ``"no_safe_option"``
        or ``"no_data"`` (not assessed).
    zone : int
        Zone of the own-ship cell.
    max_roll_deg : float
        Worst predicted maximum roll in the own-ship cell (NaN = no data). [deg]
    options : list of Option
        Ranked, smallest move of the speed vector first.
    missing : list of str
        Kinds (port, starboard, slower, faster) for which no safe target exists, with reasons.
    text : str
        The advice in words (several lines).
    """

    status: str
    zone: int
    max_roll_deg: float
    options: list = field(default_factory=list)
    missing: list = field(default_factory=list)
    text: str = ""


def _deg(x):
    """A true course or direction as three digits, e.g. ``045°``."""
    return f"{int(round(float(units.wrap360(x)))) % 360:03d}°"


def _speed_candidates(v, lo, hi, step, slower):
    if slower:
        if v <= lo + _EPS:
            return np.array([])
        start = math.ceil(v / step - _EPS) * step - step
        c = np.arange(start, lo - _EPS, -step)
        c = c[(c < v - _EPS) & (c > lo + _EPS)]
        return np.append(c, lo)
    if v >= hi - _EPS:
        return np.array([])
    start = math.floor(v / step + _EPS) * step + step
    c = np.arange(start, hi + _EPS, step)
    c = c[(c > v + _EPS) & (c < hi - _EPS)]
    return np.append(c, hi)


def _safe_box(pslice, courses, speeds, wave_from_deg, course_margin, speed_margin, vlo, vhi):
    """True where the point and its margin box (course +- margin, speed +- margin, the speed box
    kept within the allowed speeds) all lie in safe cells. Exact for margins up to a cell size."""
    courses, speeds = np.broadcast_arrays(np.asarray(courses, float), np.asarray(speeds, float))
    ok = np.ones(courses.shape, bool)
    lo, hi = np.minimum(vlo, speeds), np.maximum(vhi, speeds)
    for dc in ((-course_margin, 0.0, course_margin) if course_margin > 0 else (0.0,)):
        mus = units.wave_heading_from_true(courses + dc, wave_from_deg)
        for dv in ((-speed_margin, 0.0, speed_margin) if speed_margin > 0 else (0.0,)):
            ok &= pslice.zone_at(np.clip(speeds + dv, lo, hi), mus) == SAFE
    return ok


def recommend(pslice: PolarSlice, course_deg: float, speed_kn: float, wave_from_deg: float, *,
              min_speed_kn: float, max_speed_kn: float, course_step_deg: float = 1.0,
              speed_step_kn: float = 0.5, course_margin_deg: float = HELM_TOLERANCE_DEG,
              speed_margin_kn: float | None = None,
              screening: Callable[[float, float], Mapping[str, bool]] | None = None) -> Advice:
    """Smallest course and speed changes that take own ship from caution or danger to safe water.

    Parameters
    ----------
    pslice : PolarSlice
        The polar at the current loading, GM and sea state.
    course_deg : float
        Own true course. [deg]
    speed_kn : float
        Own speed through the water. [kn]
    wave_from_deg : float
        True direction the waves come from. [deg]
    min_speed_kn : float
        Lowest speed a recommendation may use: the minimum (steerage) speed. [kn]
    max_speed_kn : float
        Highest speed a recommendation may use: the service speed. [kn]
    course_step_deg : float
        Resolution of the course search. [deg]
    speed_step_kn : float
        Resolution of the speed search (targets on multiples of it, plus the limits). [kn]
    course_margin_deg, speed_margin_kn : float
        A target counts as safe only if it stays in safe cells when the course is off by up to
        ``course_margin_deg`` (the course a helmsman holds in a seaway, default
        :data:`HELM_TOLERANCE_DEG`) or the speed by up to ``speed_margin_kn`` (default one
        speed step of the cube, :func:`speed_tolerance_kn`): no advice that sits on a zone
        border. Course changes smaller than ``2 * course_margin_deg`` and speed changes
        smaller than ``2 * speed_margin_kn`` are not offered (the ship could not hold them apart
        from the present course and speed). The own ship is reported "close to" a zone in the
        same way. [deg], [kn]
    screening : callable, optional
        ``screening(speed_kn, heading_deg) -> dict of bool`` (e.g. a partial of
        :func:`circ1228_zones`): zones a target still lies in are named in its text.

    Returns
    -------
    Advice
        Only cells whose four corners are all safe count as safe; no data is never safe.
    """
    if speed_margin_kn is None:
        speed_margin_kn = speed_tolerance_kn(pslice)
    min_course_change = 2.0 * course_margin_deg
    min_speed_change = 2.0 * speed_margin_kn
    mu0 = float(units.wave_heading_from_true(course_deg, wave_from_deg))
    z0 = int(pslice.zone_at(speed_kn, mu0))
    r0 = float(pslice.value_at(speed_kn, mu0))
    here = f"{_deg(course_deg)} at {speed_kn:.1f} kn ({sea_description(course_deg, wave_from_deg)})"
    if not pslice.in_range:
        why = "; ".join(n.text for n in pslice.notes if n.level in ("warning", "error"))
        return Advice("no_data", NO_DATA, float("nan"), text=(
            f"NOT ASSESSED: {why or 'GM or sea state outside the cube'}, so no zone is known "
            f"and no advice can be given. Own ship {here}."))
    if z0 == SAFE:
        near = ""
        if not bool(_safe_box(pslice, course_deg, speed_kn, wave_from_deg, course_margin_deg,
                              speed_margin_kn, min_speed_kn, max_speed_kn)):
            near = (f" Close to a zone that is not safe: within {course_margin_deg:g}° of course "
                    f"or {speed_margin_kn:g} kn of speed; keep watch.")
        if pslice.p_upper is None:
            why = (f"{_roll_txt(r0)}, below the caution threshold of "
                   f"{pslice.thresholds.caution_deg:g}°")
        else:
            why = zone_statement(pslice, speed_kn, mu0, z0)
        return Advice("no_change", z0, r0, text=(
            f"No change needed: own ship {here} is in safe water ({why}).{near}"))

    def scr(v, mu):
        if screening is None:
            return ()
        flags = screening(np.asarray([v]), np.asarray([mu]))
        return tuple(k for k, a in flags.items() if bool(np.asarray(a).ravel()[0]))

    options, missing = [], []
    # course changes at the same speed
    deltas = np.arange(course_step_deg, 180.0 + _EPS, course_step_deg)
    deltas = deltas[deltas >= min_course_change - _EPS]
    for kind, sign in (("starboard", +1), ("port", -1)):
        courses = units.wrap360(course_deg + sign * deltas)
        mus = units.wave_heading_from_true(courses, wave_from_deg)
        hit = np.flatnonzero(_safe_box(pslice, courses, speed_kn, wave_from_deg,
                                       course_margin_deg, speed_margin_kn, min_speed_kn,
                                       max_speed_kn))
        if hit.size:
            i = hit[0]
            d, c, mu = float(deltas[i]), float(courses[i]), float(mus[i])
            roll = float(pslice.value_at(speed_kn, mu))
            options.append(Option(kind, c, float(speed_kn), d, mu, roll,
                                  2 * speed_kn * math.sin(math.radians(d) / 2), scr(speed_kn, mu),
                                  f"alter course {d:.0f}° to {kind}, to {_deg(c)} (keep "
                                  f"{speed_kn:.1f} kn): {zone_statement(pslice, speed_kn, mu)}"))
        else:
            missing.append(f"no safe course at {speed_kn:.1f} kn turning to {kind}")
    # speed changes on the same course
    for kind in ("slower", "faster"):
        cands = _speed_candidates(float(speed_kn), min_speed_kn, max_speed_kn, speed_step_kn,
                                  kind == "slower")
        cands = cands[np.abs(cands - float(speed_kn)) >= min_speed_change - _EPS]
        if cands.size == 0:
            lim = (f"minimum (steerage) speed {min_speed_kn:g} kn" if kind == "slower"
                   else f"service speed {max_speed_kn:g} kn")
            missing.append(f"cannot go {kind}: already at the {lim}")
            continue
        hit = np.flatnonzero(_safe_box(pslice, course_deg, cands, wave_from_deg,
                                       course_margin_deg, speed_margin_kn, min_speed_kn,
                                       max_speed_kn))
        if hit.size:
            v = float(cands[hit[0]])
            roll = float(pslice.value_at(v, mu0))
            verb = "reduce" if kind == "slower" else "increase"
            options.append(Option(kind, float(units.wrap360(course_deg)), v, abs(v - speed_kn),
                                  mu0, roll, abs(v - speed_kn), scr(v, mu0),
                                  f"{verb} speed to {v:.1f} kn (keep course {_deg(course_deg)}):"
                                  f" {zone_statement(pslice, v, mu0)}"))
        else:
            rng = (f"down to the minimum (steerage) speed {min_speed_kn:g} kn" if kind == "slower"
                   else f"up to the service speed {max_speed_kn:g} kn")
            missing.append(f"no safe speed {rng} on this course")
    options.sort(key=lambda o: (o.distance_kn, o.change))
    if z0 == NO_DATA:
        head = (f"NOT ASSESSED: own ship {here} lies outside the cube's speed or heading range. ")
    else:
        head = (f"{ZONE_NAMES[z0].upper()}: own ship {here}, "
                f"{zone_statement(pslice, speed_kn, mu0, z0)}. ")
    lines = []
    for n, o in enumerate(options, 1):
        extra = ""
        if o.screening:
            extra = " - still inside the Circ.1228 zone " + "; ".join(
                CIRC1228_LABELS[k] for k in o.screening)
        lines.append(f"{n}. {o.text}{extra}")
    margin = (f"Each stays safe within ±{course_margin_deg:g}° of course and "
              f"±{speed_margin_kn:g} kn of speed; changes smaller than {min_course_change:g}° "
              f"or {min_speed_change:g} kn are not offered.")
    if options:
        text = (head.rstrip() + "\nSmallest changes to safe water, smallest first. " + margin
                + "\n" + "\n".join(lines))
        status = "change"
    else:
        text = head + "No safe course or speed found within the ship's speed limits."
        status = "no_safe_option"
    if missing:
        text += "\n(" + "; ".join(missing) + ")"
    return Advice(status, z0, r0, options, missing, text)
