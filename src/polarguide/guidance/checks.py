"""Honest inputs: notes for values outside the cube's range, speeds outside the ship's limits and
cubes built for another ship.
"""

from __future__ import annotations

import os

import numpy as np

from polarguide.cube.io import cube_ship_reference
from polarguide.cube.query import _EPS, CubeGuide, Note
from polarguide.ship.model import Ship, load_ship

__all__ = ["check_inputs", "check_ship", "roll_period_beyond_cube"]


# ----------------------------------------------------------------------------------------------
# honesty checks
def check_inputs(guide: CubeGuide, loading: str, gm_m: float | None, hs_m: float | None,
                 tp_s: float | None, speed_kn: float | None = None) -> list[Note]:
    """Warnings about inputs the cube does not cover or the ship cannot do.

    Parameters
    ----------
    guide : CubeGuide
    loading : str
    gm_m, hs_m, tp_s : float or None
        [m], [m], [s]
    speed_kn : float, optional
        Own speed. [kn]

    Returns
    -------
    list of Note
        Out-of-range GM, Hs, Tp (no zone is then assessed), unknown loading, GM <= 0,
        speed outside the cube's speeds, above the service speed or below the minimum speed.
    """
    notes = list(guide.query(loading, gm_m, hs_m, tp_s).notes)
    if gm_m is not None and np.isfinite(gm_m) and gm_m <= 0:
        notes.append(Note("warning", "gm_not_positive",
                          f"GM {gm_m:g} m <= 0: the ship is unstable upright"))
    if speed_kn is not None:
        v0, v1 = float(guide.speed_kn[0]), float(guide.speed_kn[-1])
        if not np.isfinite(speed_kn) or speed_kn < v0 - _EPS or speed_kn > v1 + _EPS:
            notes.append(Note("warning", "speed_out_of_range",
                              f"speed {speed_kn:g} kn is outside the cube ({v0:g}-{v1:g} kn): "
                              f"own ship is not assessed"))
        elif speed_kn > guide.service_speed_kn + _EPS:
            notes.append(Note("info", "speed_above_service",
                              f"speed {speed_kn:g} kn is above the service speed "
                              f"{guide.service_speed_kn:g} kn"))
        if np.isfinite(speed_kn) and speed_kn < guide.minimum_speed_kn - _EPS:
            notes.append(Note("warning", "speed_below_minimum",
                              f"speed {speed_kn:g} kn is below the minimum (steerage) speed "
                              f"{guide.minimum_speed_kn:g} kn"))
    return notes


def check_ship(guide: CubeGuide,
               ship: Ship | str | os.PathLike | None = None) -> list[Note]:
    """Warnings when the cube was built for another ship, or another version of its file.

    Parameters
    ----------
    guide : CubeGuide
    ship : polarguide.ship.model.Ship, str or path, optional
        The ship the bridge expects (a loaded Ship, a ship file or a shipped ship's name). When
        None, the cube's own ``ship_path`` attribute is checked if that file exists.

    Returns
    -------
    list of Note
    """

    notes = []
    a = guide.attrs
    if ship is None:
        ship = cube_ship_reference(a)
        if ship is None:
            return notes
    if not isinstance(ship, Ship):
        try:
            ship = load_ship(ship)
        except Exception as exc:  # a bad ship file must not stop the dashboard
            return [Note("warning", "ship_unreadable", f"cannot check the cube's ship: {exc}")]
    cube_name = str(a.get("ship_name", ""))
    if cube_name and cube_name != ship.name:
        notes.append(Note("warning", "other_ship",
                          f"this cube was built for {cube_name!r}, not for {ship.name!r}: "
                          f"its zones do not apply to this ship"))
    lpp = a.get("lpp_m")
    if lpp is not None and abs(float(lpp) - ship.lpp_m) > 1e-6 * max(1.0, ship.lpp_m):
        notes.append(Note("warning", "other_ship_lpp",
                          f"cube Lpp {float(lpp):g} m differs from the ship's {ship.lpp_m:g} m"))
    sha = str(a.get("ship_sha256", ""))
    if sha and ship.sha256 and sha != ship.sha256 and not notes:
        notes.append(Note("warning", "ship_file_changed",
                          f"the ship file {ship.path} differs from the one the cube was built "
                          f"from (hash {sha[:12]}... vs {ship.sha256[:12]}...): rebuild the cube"))
    return notes


def roll_period_beyond_cube(guide: CubeGuide, loading: str, gm_m: float) -> tuple[float, str]:
    """The natural roll period at a GM outside the cube, for the Circ.1228 screening only.

    Scaled from the nearest GM of the cube by ``TR ~ 1 / sqrt(GM)`` (the roll period
    ``2 pi k / sqrt(g GM)`` at the same radius of gyration ``k``). Within the cube the cube's
    own period is returned.

    Parameters
    ----------
    guide : CubeGuide
    loading : str
    gm_m : float
        [m]

    Returns
    -------
    (roll_period_s, text) : (float, str)
        [s]; ``text`` says where the period comes from ('' within the cube); NaN when the GM
        is not positive or the cube has no period for the loading.
    """
    tr = guide.roll_period_at(loading, gm_m)
    if np.isfinite(tr):
        return float(tr), ""
    if not (np.isfinite(gm_m) and gm_m > 0) or loading not in guide.loadings:
        return float("nan"), ""
    g0, g1 = float(guide.gm_m[0]), float(guide.gm_m[-1])
    ref = g0 if gm_m < g0 else g1
    tr_ref = guide.roll_period_at(loading, ref)
    if not np.isfinite(tr_ref):
        return float("nan"), ""
    tr = float(tr_ref * np.sqrt(ref / gm_m))
    return tr, (f"TR {tr:.1f} s scaled from the cube's GM {ref:g} m (TR {tr_ref:.1f} s) by "
                f"1/sqrt(GM)")
