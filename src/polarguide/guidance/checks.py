"""Honest inputs: notes for values outside the cube's range, speeds outside the ship's limits and
cubes built for another ship.
"""

from __future__ import annotations



import numpy as np

from polarguide.cube.io import cube_ship_reference
from polarguide.cube.query import CubeGuide, Note, _EPS

__all__ = ["check_inputs", "check_ship"]


# ----------------------------------------------------------------------------------------------
# honesty checks
def check_inputs(guide: CubeGuide, loading, gm_m, hs_m, tp_s, speed_kn=None):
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


def check_ship(guide: CubeGuide, ship=None):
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
    from polarguide.ship.model import Ship, load_ship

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
