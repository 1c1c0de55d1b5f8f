"""Loading-office what-ifs: the smallest GM within the cube that makes a course and speed safe.
"""

from __future__ import annotations


from dataclasses import dataclass

import numpy as np

from polarguide.risk.zones import (SAFE, Thresholds)
from polarguide.cube.query import CubeGuide, _EPS, _zone_in_cells, cell_zones, node_zones

__all__ = ["GmAdvice", "minimum_safe_gm", "LOADABLE_GM_WIDTH_M"]

LOADABLE_GM_WIDTH_M = 0.05
"""Narrowest GM interval offered as a target: a loading can be planned to about this GM, so a
safe interval narrower than it (e.g. one grid GM whose neighbours read worse by the
interpolation rule) is not a target. [m]"""


# ----------------------------------------------------------------------------------------------
# loading-office what-if
@dataclass
class GmAdvice:
    """The smallest GM in the cube that makes a course and speed safe.

    Attributes
    ----------
    gm_m : float or None
        Smallest GM of a loadable safe interval; None when there is none. [m]
    safe_intervals : list of (float, float)
        Loadable GM intervals (on the search grid, at least :data:`LOADABLE_GM_WIDTH_M`
        wide) where the point is safe. [m]
    isolated_m : list of float
        GMs that read safe alone (narrower than a loadable interval): not targets. [m]
    text : str
    """

    gm_m: float | None
    safe_intervals: list
    text: str
    isolated_m: list = None


def minimum_safe_gm(guide: CubeGuide, loading: str, hs_m: float, tp_s: float, speed_kn: float,
                    heading_deg: float, thresholds: Thresholds = Thresholds(),
                    step_m: float = 0.01) -> GmAdvice:
    """Smallest GM within the cube for which the given speed and wave heading are safe.

    Parameters
    ----------
    guide : CubeGuide
    loading : str
    hs_m, tp_s : float
        Sea state. [m], [s]
    speed_kn : float
        Ship speed. [kn]
    heading_deg : float
        Wave heading mu, 0 = following, 180 = head seas. [deg]
    thresholds : Thresholds
    step_m : float
        Resolution of the GM search (grid GMs are always included). [m]

    Returns
    -------
    GmAdvice
        The GM is found by querying the cube (linear in GM) on a grid of GMs; safety may not be
        monotonic in GM (the resonance moves with the roll period), so the safe intervals are
        listed too.
    """
    g0, g1 = float(guide.gm_m[0]), float(guide.gm_m[-1])
    n = int(min(2000, max(2, round((g1 - g0) / step_m) + 1)))
    gms = np.unique(np.concatenate([np.linspace(g0, g1, n), guide.gm_m]))
    base = guide.query(loading, gms[0], hs_m, tp_s, thresholds)
    if not base.in_range:
        return GmAdvice(None, [], "Smallest safe GM not assessed: " + "; ".join(
            nt.text for nt in base.notes))
    roll, pcap, pu = guide.gm_series(loading, gms, hs_m, tp_s)
    nz = node_zones(roll, pcap, thresholds, p_upper=pu,
                    threshold_deg=guide.threshold_deg)         # (n_gm, n_speed, n_heading)
    cz = cell_zones(nz)
    safe = _zone_in_cells(cz, guide.speed_kn, guide.heading_deg, speed_kn, heading_deg) == SAFE
    intervals = []
    i = 0
    while i < gms.size:
        if safe[i]:
            j = i
            while j + 1 < gms.size and safe[j + 1]:
                j += 1
            intervals.append((float(gms[i]), float(gms[j])))
            i = j + 1
        else:
            i += 1
    isolated = [0.5 * (a + b) for a, b in intervals if b - a < LOADABLE_GM_WIDTH_M - _EPS]
    intervals = [(a, b) for a, b in intervals if b - a >= LOADABLE_GM_WIDTH_M - _EPS]
    where = f"{speed_kn:.1f} kn at wave heading {heading_deg:.0f}° (180° = head seas)"
    iso = ""
    if isolated:
        iso = (" GM " + ", ".join(f"{g:.2f}" for g in isolated) + " m read safe alone, but "
               f"the GMs around them do not (narrower than {LOADABLE_GM_WIDTH_M:g} m): not a "
               f"GM a loading can be planned to.")
    if not intervals:
        return GmAdvice(None, [], f"No loadable GM within the cube ({g0:g}-{g1:g} m) makes "
                                  f"{where} safe at Hs {hs_m:g} m, Tp {tp_s:g} s." + iso,
                        isolated)
    gm = intervals[0][0]
    if len(intervals) == 1 and intervals[0][1] >= g1 - _EPS:
        tail = f"safe at every GM from {gm:.2f} m to {g1:g} m in the cube"
    else:
        tail = "safe only for GM in " + ", ".join(f"{a:.2f}-{b:.2f} m" for a, b in intervals)
    return GmAdvice(gm, intervals, f"Smallest GM in the cube that makes {where} safe: "
                                   f"{gm:.2f} m ({tail})." + iso, isolated)
