"""Operator guidance from a cube: what the bridge dashboard shows, in pure Python and numpy.

No Panel or Bokeh here; the dashboard only draws what these functions return.

What it does
------------
* **Query** a cube (:class:`CubeGuide`) at one loading, GM, Hs and Tp. Between grid GMs and Tps
  the resonance moves (the roll period changes with GM, the encounter period with Tp), so the
  value at a node is the **worst over the neighbouring grid polars, each read at the same speed
  and at the speed with the same tuning ratio TE/TR** (exact deep-water encounter period of the
  Tp wave); linear in Hs; exact at grid points; a grid point with no data makes the result no
  data (:data:`INTERPOLATION_RULES`; ``benchmarks/bench_interpolation.py`` measures it). Hs below
  the cube's lowest height is assessed at that height (roll can only be smaller), with a note.
  Outside the cube's range otherwise nothing is extrapolated: every cell is *no data* and a
  warning says so.
* **Zones** (:func:`node_zones`, used by the dashboard, "print this view" and the sheets): cubes
  with exceedance probabilities by :func:`polarguide.risk.zones.classify_probability` on their upper
  confidence bounds, older cubes by :func:`polarguide.risk.zones.classify` on the maximum roll.
* **Cells** of the polar: between neighbouring grid speeds and grid headings. A cell takes the
  **worst zone of its four corners** (conservative: a cell is safe only if every corner is safe;
  a corner without data makes the cell *no data* unless another corner is already danger or
  capsize risk). A point on a cell border takes the worst of the cells that touch it.
* **Screening** by IMO MSC.1/Circ.1228 (:func:`circ1228_zones`) with the exact deep-water
  encounter period, the tolerance on "nearly equal" being a product parameter (IMO gives none).
* **Recommendations** (:func:`recommend`): the smallest course change to port and to starboard,
  and the smallest speed change slower (never below the minimum/steerage speed) and faster
  (never above the service speed), that reach a safe cell; ranked by how far the tip of the speed
  vector moves on the polar, with a margin (5 deg of course, 0.5 kn of speed by default) so that
  no advice sits on a zone border; "no change needed" when the own-ship cell is safe; never
  "safe" where there is no data.
* **What-if**: the smallest GM within the cube that makes the current course and speed safe
  (:func:`minimum_safe_gm`).
* **Honesty**: out-of-range inputs, speeds outside the ship's limits and cubes built for another
  ship give :class:`Note` warnings (:func:`check_inputs`, :func:`check_ship`).

Angles
------
All conversions between true course, the true direction the waves come from, the wave heading
``mu`` (0 = following, 180 = head seas) and the screen angle (0 = up = head seas, clockwise) go
through :mod:`polarguide.units`. Circ.1228 uses ``alpha = 180 - mu`` (0 = head sea); the formulas
below are written in ``mu``. Two display helpers are added here: :func:`screen_to_math_rad` (screen
angle to the anticlockwise-from-+x angle plotting libraries use) and :func:`polar_xy`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from polarguide import units
from polarguide.constants import G, KNOT
from polarguide.cube.io import DIMS, open_cube
from polarguide.errors import CubeFileError
from polarguide.risk.zones import (CAPSIZE, CAUTION, DANGER, NO_DATA, SAFE, ZONE_NAMES, Thresholds,
                    classify, classify_probability, threshold_index)

__all__ = [
    "Note", "CubeGuide", "PolarSlice", "load_guide", "worst_zone", "screen_to_math_rad",
    "polar_xy", "sea_description", "encounter_period_s", "circ1228_zones", "circ1228_bands",
    "resonance_line_kn", "CIRC1228_LABELS", "Option", "Advice", "recommend", "GmAdvice",
    "minimum_safe_gm", "check_inputs", "check_ship", "DEFAULT_TOLERANCE",
    "INTERPOLATION_TEXT", "node_zones", "cell_zones", "INTERPOLATION_RULES",
    "loading_roll_limits", "thresholds_for_loading", "cube_thresholds", "PERIOD_KINDS",
    "WavePeriod", "wave_period", "legend_entries",
]

DEFAULT_TOLERANCE = 0.10
"""Relative tolerance on "TE nearly equal to TR (or TR/2)" of Circ.1228: a product choice. [-]"""

INTERPOLATION_RULES = ("tuning", "linear")
"""``"tuning"`` (the default): between grid GMs and Tps each neighbouring grid polar is read both
at the same speed and at the speed where it has the same tuning ratio TE/TR (exact deep-water
encounter period of the Tp wave over the natural roll period), and the worst of all these is
taken; linear in Hs. ``"linear"``: linear in GM, Hs and Tp (kept for comparison)."""

INTERPOLATION_TEXT = ("between grid GMs and Tps: the worst of the neighbouring grid polars, each "
                      "read at the same speed and at the speed with the same tuning ratio TE/TR "
                      "(the resonance moves with GM and Tp and is not smeared); linear in Hs; "
                      "Hs below the cube's lowest height is assessed at that height; each polar "
                      "cell shows the worst of its four grid corners (speed x heading); no "
                      "extrapolation")

_EPS = 1e-9

# severity order for combining zones: no data is worse than caution (it may hide danger) but a
# known danger or capsize risk is reported as such
_BY_RANK = np.array([SAFE, CAUTION, NO_DATA, DANGER, CAPSIZE])
_RANK = np.zeros(int(_BY_RANK.max()) + 1, dtype=int)
_RANK[_BY_RANK] = np.arange(_BY_RANK.size)


def worst_zone(*zones):
    """Element-wise worst of several zone arrays (capsize > danger > no data > caution > safe).

    Parameters
    ----------
    *zones : array_like of int
        Zone arrays of :mod:`polarguide.risk.zones` (broadcast together).

    Returns
    -------
    numpy.ndarray of int8
    """
    ranks = np.max(np.stack(np.broadcast_arrays(*[_RANK[np.asarray(z, int)] for z in zones])),
                   axis=0)
    return _BY_RANK[ranks].astype(np.int8)


def node_zones(max_roll_deg, p_capsize, thresholds: Thresholds = Thresholds(), *,
               p_upper=None, threshold_deg=None):
    """THE zone of each grid node, for the dashboard, "print this view" and the sheets alike.

    Cubes with exceedance probabilities (``p_exceed_upper``) are classified by
    :func:`polarguide.risk.zones.classify_probability` on the upper bounds at the largest tabulated
    threshold at or below the caution and danger angles (:func:`polarguide.risk.zones.
    threshold_index`, conservative); older cubes by :func:`polarguide.risk.zones.classify` on their
    maximum-roll statistic.

    Parameters
    ----------
    max_roll_deg : array_like, shape (..., n_speed, n_heading)
        Maximum-roll statistic; NaN = no data. [deg]
    p_capsize : array_like, same shape
        Capsize probability; NaN = no data. [-]
    thresholds : Thresholds
    p_upper : array_like, shape (..., n_speed, n_heading, n_threshold), optional
        Upper confidence bounds of P(roll > threshold within the exposure). [-]
    threshold_deg : array_like, shape (n_threshold,), optional
        The cube's threshold axis. [deg]

    Returns
    -------
    numpy.ndarray of int8
        NO_DATA everywhere when an angle lies below the cube's lowest threshold (no probability
        is tabulated for it, and a higher one would not be conservative).
    """
    if p_upper is None:
        return classify(max_roll_deg, p_capsize, thresholds)
    pu = np.asarray(p_upper, float)
    try:
        ic = threshold_index(threshold_deg, thresholds.caution_deg)
        idg = threshold_index(threshold_deg, thresholds.danger_deg)
    except ValueError:
        return np.full(pu.shape[:-1], NO_DATA, dtype=np.int8)
    return classify_probability(pu[..., ic], pu[..., idg], p_capsize, thresholds)


def cell_zones(node_z):
    """THE cell rule: a polar cell between neighbouring grid speeds and headings takes the
    worst zone of its four corners (conservative; no data is never safe).

    Parameters
    ----------
    node_z : array_like of int, shape (..., n_speed, n_heading)

    Returns
    -------
    numpy.ndarray of int8, shape (..., n_speed - 1, n_heading - 1)
    """
    z = np.asarray(node_z)
    return worst_zone(z[..., :-1, :-1], z[..., 1:, :-1], z[..., :-1, 1:], z[..., 1:, 1:])


def legend_entries(thresholds: Thresholds = Thresholds(), probability=False):
    """(zone, text) for the legends of the screen and the sheets: the words of
    :func:`polarguide.risk.zones.legend_entries` for maximum-roll cubes, the probability rule's
    for cubes with exceedance probabilities."""
    from polarguide.risk import zones
    if not probability:
        return zones.legend_entries(thresholds)
    t = thresholds
    lim = f"{100 * t.p_limit:g} %"
    within = f"within {t.exposure_h:g} h"
    return [
        (SAFE, f"chance of roll > {t.caution_deg:g} deg {within} below {lim} "
               f"({t.confidence:.0%} confidence)"),
        (CAUTION, f"caution: chance of roll > {t.caution_deg:g} deg {within} may be {lim} or "
                  f"more"),
        (DANGER, f"danger: chance of roll > {t.danger_deg:g} deg {within} may be {lim} or more"),
        (CAPSIZE, "capsize risk: capsize in a simulated realisation"),
        (NO_DATA, "no data (outside the cube): not assessed"),
    ]


def cube_thresholds(attrs, caution_deg=None, danger_deg=None) -> Thresholds:
    """Thresholds with the exposure, confidence and probability limit a cube was built with.

    Parameters
    ----------
    attrs : dict
        Cube attributes (``exposure_s`` [s], ``confidence``, ``p_limit``; absent in old cubes).
    caution_deg, danger_deg : float, optional
        Angles (default :mod:`polarguide.risk.zones`'). [deg]
    """
    kw = {}
    if caution_deg is not None:
        kw["caution_deg"] = float(caution_deg)
    if danger_deg is not None:
        kw["danger_deg"] = float(danger_deg)
    try:
        if "exposure_s" in attrs:
            kw["exposure_h"] = float(attrs["exposure_s"]) / 3600.0
        if "confidence" in attrs:
            kw["confidence"] = float(attrs["confidence"])
        if "p_limit" in attrs:
            kw["p_limit"] = float(attrs["p_limit"])
        return Thresholds(**kw)
    except (TypeError, ValueError):
        return Thresholds(**{k: v for k, v in kw.items() if k.endswith("_deg")})


def loading_roll_limits(attrs, ship=None) -> dict:
    """Roll limit (``max_roll_deg`` of a ship file's ``[[loading]]``) per loading name. [deg]

    From the cube's ``max_roll_deg_by_loading`` attribute (a JSON object), else from the ship
    (a Ship, a ship file or name; by default the cube's ``ship_path`` if it exists). Loadings
    without a limit are left out; an unreadable source gives an empty dict.
    """
    import json

    raw = attrs.get("max_roll_deg_by_loading")
    out = {}
    if raw:
        try:
            d = json.loads(raw) if isinstance(raw, str) else dict(raw)
            out = {str(k): float(v) for k, v in d.items()
                   if v is not None and np.isfinite(float(v)) and 0 < float(v) < 90}
        except (TypeError, ValueError):
            out = {}
        return out
    try:
        from polarguide.ship.model import Ship, load_ship

        if ship is None:
            path = attrs.get("ship_path")
            if not path or not Path(str(path)).exists():
                return {}
            ship = path
        if not isinstance(ship, Ship):
            ship = load_ship(ship)
        for ld in ship.loadings:
            lim = getattr(ld, "max_roll_deg", None)
            if lim is not None:
                out[ld.name] = float(lim)
    except Exception:  # a bad ship file must not stop the guidance; check_ship reports it
        return {}
    return out


def thresholds_for_loading(base: Thresholds, loading, limits) -> Thresholds:
    """``base`` with the danger angle set to the loading's roll limit, when it has one.

    The caution angle is kept when it stays below the limit, else set to 60 % of it.
    """
    from dataclasses import replace

    lim = limits.get(loading) if limits else None
    if lim is None:
        return base
    caution = base.caution_deg if base.caution_deg < lim else round(0.6 * lim, 1)
    return replace(base, caution_deg=caution, danger_deg=float(lim))


@dataclass(frozen=True)
class Note:
    """A message for the status pane.

    Attributes
    ----------
    level : str
        ``"error"`` (nothing can be assessed), ``"warning"`` or ``"info"``.
    code : str
        Stable identifier, e.g. ``"gm_out_of_range"``.
    text : str
        The message, in words, with units.
    """

    level: str
    code: str
    text: str


# ----------------------------------------------------------------------------------------------
# angles (display helpers; domain conversions are in polarguide.units)
def screen_to_math_rad(screen_deg):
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


def polar_xy(speed_kn, screen_deg):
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


def sea_description(course_deg, wave_from_deg):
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
# interpolation
def _bracket(grid, x):
    """Linear-interpolation corners of x in a strictly increasing grid.

    Returns ``[(index, weight), ...]`` (one or two entries, weights > 0) or None outside the grid.
    """
    grid = np.asarray(grid, dtype=float)
    if x is None or not np.isfinite(x):
        return None
    tol = _EPS * max(1.0, abs(float(grid[-1])))
    if x < grid[0] - tol or x > grid[-1] + tol:
        return None
    if grid.size == 1:
        return [(0, 1.0)]
    x = min(max(float(x), float(grid[0])), float(grid[-1]))
    i = int(np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2))
    w = (x - grid[i]) / (grid[i + 1] - grid[i])
    if w <= tol:
        return [(i, 1.0)]
    if w >= 1 - tol:
        return [(i + 1, 1.0)]
    return [(i, 1.0 - w), (i + 1, w)]


def _cell_index_ranges(grid, x):
    """Cells (lowest, highest index) whose closed intervals hold x, and whether x is inside."""
    x = np.asarray(x, dtype=float)
    n = grid.size
    lo = np.searchsorted(grid, x, side="left") - 1
    hi = np.searchsorted(grid, x, side="right") - 1
    inside = (x >= grid[0] - _EPS) & (x <= grid[-1] + _EPS) & np.isfinite(x)
    return np.clip(lo, 0, n - 2), np.clip(hi, 0, n - 2), inside


def _zone_in_cells(cell_zones, speed_grid, heading_grid, speed_kn, heading_deg):
    """Zone of the cell(s) holding each point; ``cell_zones`` may have leading dimensions."""
    v, mu = np.broadcast_arrays(np.asarray(speed_kn, float), np.asarray(heading_deg, float))
    s0, s1, sin = _cell_index_ranges(speed_grid, v)
    h0, h1, hin = _cell_index_ranges(heading_grid, mu)
    cz = cell_zones
    z = worst_zone(cz[..., s0, h0], cz[..., s1, h0], cz[..., s0, h1], cz[..., s1, h1])
    return np.where(sin & hin, z, NO_DATA).astype(np.int8)


@dataclass
class PolarSlice:
    """The cube at one loading, GM, Hs and Tp, over speed x wave heading.

    Attributes
    ----------
    loading : str
    gm_m, hs_m, tp_s : float
        Where the cube was queried. [m], [m], [s]
    speed_kn : numpy.ndarray, shape (n_speed,)
        Grid speeds. [kn]
    heading_deg : numpy.ndarray, shape (n_heading,)
        Grid wave headings, 0 = following, 180 = head seas. [deg]
    max_roll_deg : numpy.ndarray, shape (n_speed, n_heading)
        Interpolated maximum roll at the grid nodes; NaN = no data. [deg]
    p_capsize : numpy.ndarray, shape (n_speed, n_heading)
        Interpolated capsize fraction at the grid nodes; NaN = no data. [-]
    roll_period_s : float
        Natural roll period, linear in GM; NaN outside the GM range. [s]
    in_range : bool
        False when GM, Hs or Tp (or the loading) lies outside the cube, or the caution angle
        below the cube's lowest tabulated threshold: all cells are no data.
    thresholds : polarguide.risk.zones.Thresholds
    notes : list of Note
    p_upper : numpy.ndarray, shape (n_speed, n_heading, n_threshold), optional
        Upper confidence bounds of the exceedance probabilities (cubes that have them). [-]
    threshold_deg : numpy.ndarray, optional
        Their threshold axis. [deg]
    """

    loading: str
    gm_m: float
    hs_m: float
    tp_s: float
    speed_kn: np.ndarray
    heading_deg: np.ndarray
    max_roll_deg: np.ndarray
    p_capsize: np.ndarray
    roll_period_s: float
    in_range: bool
    thresholds: Thresholds = field(default_factory=Thresholds)
    notes: list = field(default_factory=list)
    p_upper: np.ndarray | None = None
    threshold_deg: np.ndarray | None = None

    @property
    def node_zones(self):
        """Zone at each grid node, shape (n_speed, n_heading) (:func:`node_zones`)."""
        return node_zones(self.max_roll_deg, self.p_capsize, self.thresholds,
                          p_upper=self.p_upper, threshold_deg=self.threshold_deg)

    def cell_zones(self):
        """Zone of each cell (:func:`cell_zones`), shape (n_speed - 1, n_heading - 1)."""
        return cell_zones(self.node_zones)

    def cell_values(self):
        """Worst maximum roll and capsize fraction of each cell's corners (NaN if all missing).

        Returns
        -------
        tuple of numpy.ndarray
            ``(max_roll_deg, p_capsize)``, shape (n_speed - 1, n_heading - 1). [deg], [-]
        """
        def corner_max(a):
            st = np.stack([a[:-1, :-1], a[1:, :-1], a[:-1, 1:], a[1:, 1:]])
            with np.errstate(invalid="ignore"):
                out = np.where(np.all(np.isnan(st), axis=0), np.nan,
                               np.nanmax(np.where(np.isnan(st), -np.inf, st), axis=0))
            return out
        return corner_max(self.max_roll_deg), corner_max(self.p_capsize)

    def zone_at(self, speed_kn, heading_deg):
        """Zone of the cell holding each point (the worst cell when it lies on a border).

        Parameters
        ----------
        speed_kn : array_like
            Ship speed. [kn]
        heading_deg : array_like
            Wave heading mu, 0 = following, 180 = head seas (folded to 0..180). [deg]

        Returns
        -------
        numpy.ndarray of int8
            NO_DATA outside the cube's speed or heading range.
        """
        return _zone_in_cells(self.cell_zones(), self.speed_kn, self.heading_deg, speed_kn,
                              heading_deg)

    def value_at(self, speed_kn, heading_deg):
        """Worst maximum roll over the cell(s) holding each point (NaN = no data). [deg]"""
        v, mu = np.broadcast_arrays(np.asarray(speed_kn, float), np.asarray(heading_deg, float))
        roll, _ = self.cell_values()
        s0, s1, sin = _cell_index_ranges(self.speed_kn, v)
        h0, h1, hin = _cell_index_ranges(self.heading_deg, mu)
        st = np.stack([roll[s0, h0], roll[s1, h0], roll[s0, h1], roll[s1, h1]])
        with np.errstate(invalid="ignore"):
            out = np.where(np.all(np.isnan(st), axis=0), np.nan,
                           np.nanmax(np.where(np.isnan(st), -np.inf, st), axis=0))
        return np.where(sin & hin, out, np.nan)


    def p_upper_at(self, speed_kn, heading_deg, angle_deg):
        """Worst upper confidence bound of P(roll > angle within the exposure) over the corners
        of the cell(s) holding a point, at the largest tabulated threshold <= the angle; NaN
        for cubes without probabilities or no data. [-]"""
        if self.p_upper is None:
            return float("nan")
        try:
            k = threshold_index(self.threshold_deg, angle_deg)
        except ValueError:
            return float("nan")
        a = self.p_upper[..., k]
        v, mu = float(speed_kn), float(heading_deg)
        s0, s1, sin = _cell_index_ranges(self.speed_kn, v)
        h0, h1, hin = _cell_index_ranges(self.heading_deg, mu)
        if not (bool(sin) and bool(hin)):
            return float("nan")
        block = a[int(s0):int(s1) + 2, int(h0):int(h1) + 2]
        return float(np.max(block)) if not np.isnan(block).any() else float("nan")


def _state_txt(pslice, speed_kn, heading_deg):
    """What the cube says at a point, in words: the maximum roll statistic, and for
    probability cubes the chance of exceeding the caution angle (upper bound)."""
    r = float(pslice.value_at(speed_kn, heading_deg))
    if pslice.p_upper is None:
        return _roll_txt(r)
    t = pslice.thresholds
    p = pslice.p_upper_at(speed_kn, heading_deg, t.caution_deg)
    if not np.isfinite(p):
        return "no data"
    mpm = "" if not np.isfinite(r) else f", most probable max roll {r:.1f}°"
    return (f"chance of roll > {t.caution_deg:g}° within {t.exposure_h:g} h at most "
            f"{100 * p:.3g} % "
            f"({t.confidence:.0%} confidence){mpm}")


class CubeGuide:
    """A cube held as numpy arrays for fast queries at any GM, Hs and Tp.

    Parameters
    ----------
    ds : xarray.Dataset
        A cube as returned by :func:`polarguide.cube.io.open_cube`.

    Raises
    ------
    polarguide.errors.CubeFileError
        If the cube has fewer than two speeds or headings (no polar cells can be drawn).
    """

    def __init__(self, ds):
        self.ds = ds
        src = ds.attrs.get("source_path", "cube")
        ds = ds.transpose(*DIMS, ...)
        self.loadings = [str(v) for v in ds["loading"].values]
        self.gm_m = np.asarray(ds["gm_m"].values, float)
        self.hs_m = np.asarray(ds["hs_m"].values, float)
        self.tp_s = np.asarray(ds["tp_s"].values, float)
        self.speed_kn = np.asarray(ds["speed_kn"].values, float)
        self.heading_deg = np.asarray(ds["heading_deg"].values, float)
        for name, grid in (("speed_kn", self.speed_kn), ("heading_deg", self.heading_deg)):
            if grid.size < 2:
                raise CubeFileError("a polar needs at least two grid values", source=str(src),
                                    field=name, value=grid.tolist())
        if self.heading_deg[0] < -_EPS or self.heading_deg[-1] > 180 + _EPS:
            raise CubeFileError("wave headings must lie in 0..180 deg", source=str(src),
                                field="heading_deg", value=self.heading_deg.tolist())
        self.max_roll = np.asarray(ds["max_roll_deg"].transpose(*DIMS).values, float)
        self.p_capsize = np.asarray(ds["p_capsize"].transpose(*DIMS).values, float)
        self.roll_period = np.asarray(
            ds["natural_roll_period_s"].transpose("loading", "gm_m").values, float)
        self.statistic = ds["max_roll_deg"].attrs.get(
            "statistic", ds["max_roll_deg"].attrs.get("long_name", "maximum roll angle"))
        self.p_upper = None
        self.threshold_deg = None
        if "p_exceed_upper" in ds and "threshold_deg" in ds.coords:
            self.p_upper = np.asarray(
                ds["p_exceed_upper"].transpose(*DIMS, "threshold_deg").values, float)
            self.threshold_deg = np.asarray(ds["threshold_deg"].values, float)
        self.layout = "probability" if self.p_upper is not None else "max_roll"
        self.interpolation = "tuning"
        a = ds.attrs
        self.attrs = dict(a)
        self.ship_name = str(a.get("ship_name", "unknown ship"))
        self.lpp_m = float(a["lpp_m"]) if "lpp_m" in a else float("nan")
        self.service_speed_kn = float(a.get("service_speed_kn", self.speed_kn[-1]))
        self.minimum_speed_kn = float(a.get("minimum_speed_kn", 0.0))
        self.source_path = str(src)
        self.roll_limits = loading_roll_limits(self.attrs)

    def thresholds(self, loading=None, caution_deg=None, danger_deg=None) -> Thresholds:
        """The zone rule of this cube: its exposure, confidence and probability limit, the given
        angles, and by default the loading's roll limit as the danger angle. [deg]"""
        t = cube_thresholds(self.attrs, caution_deg, danger_deg)
        if danger_deg is None and loading is not None:
            t = thresholds_for_loading(t, loading, self.roll_limits)
        return t

    # -- ranges ---------------------------------------------------------------------------
    def ranges(self):
        """(min, max) of each numeric coordinate, e.g. ``{"gm_m": (1.0, 2.5), ...}``."""
        return {n: (float(g[0]), float(g[-1])) for n, g in (
            ("gm_m", self.gm_m), ("hs_m", self.hs_m), ("tp_s", self.tp_s),
            ("speed_kn", self.speed_kn), ("heading_deg", self.heading_deg))}

    def speed_limits(self):
        """Speeds the recommendations may use: ``(lowest, highest)``. [kn]

        Never below the ship's minimum (steerage) speed nor the cube's lowest speed, never above
        the service speed nor the cube's highest speed.
        """
        lo = max(self.minimum_speed_kn, float(self.speed_kn[0]))
        hi = min(self.service_speed_kn, float(self.speed_kn[-1]))
        return lo, hi

    def gm_series(self, loading, gms_m, hs_m, tp_s):
        """Node values at many GMs for one sea state (the query's interpolation), vectorised.

        Parameters
        ----------
        loading : str
        gms_m : array_like, shape (n,)
            GMs inside the cube's range. [m]
        hs_m, tp_s : float
            Sea state inside the cube's range (Hs below it: at the lowest height). [m], [s]

        Returns
        -------
        tuple of numpy.ndarray
            ``(max_roll_deg, p_capsize)``, shape (n, n_speed, n_heading), and, for cubes with
            probabilities, ``p_upper`` of shape (n, n_speed, n_heading, n_threshold) as a third
            item (None otherwise). [deg], [-], [-]
        """
        li = self.loadings.index(loading)
        bh = _bracket(self.hs_m, max(float(hs_m), float(self.hs_m[0])))
        bt = _bracket(self.tp_s, tp_s)
        if bh is None or bt is None:
            raise ValueError("sea state outside the cube")
        gms = np.asarray(gms_m, float)
        out = [self._node_values(li, float(g), bh, float(tp_s), bt) for g in gms]
        roll = np.stack([o[0] for o in out])
        pcap = np.stack([o[1] for o in out])
        pu = None if self.p_upper is None else np.stack([o[2] for o in out])
        return roll, pcap, pu

    def _node_values(self, li, gm_m, bh, tp_s, bt):
        """Node values at one GM and Tp (brackets ``bh`` in Hs, ``bt`` in Tp given).

        The rule of :data:`INTERPOLATION_RULES`: at grid GMs and Tps the grid values exactly;
        between them (``"tuning"``) the worst over the neighbouring (GM, Tp) grid polars, each
        read at the same speed and at the speed of the same tuning ratio TE/TR, each linear in
        Hs; NaN (no data) propagates.
        """
        bg = _bracket(self.gm_m, gm_m)
        arrays = [self.max_roll, self.p_capsize] + ([self.p_upper] if self.p_upper is not None
                                                   else [])

        def hs_mix(a, ig, it):
            return sum(wh * a[li, ig, ih, it] for ih, wh in bh)

        if self.interpolation == "linear" or (len(bg) == 1 and len(bt) == 1):
            res = [sum(wg * wt * hs_mix(a, ig, it) for ig, wg in bg for it, wt in bt)
                   for a in arrays]
            return res + [None] * (3 - len(res))
        tr = self.roll_period_at(self.loadings[li], gm_m)
        res = [None] * len(arrays)
        for ig, _ in bg:
            for it, _ in bt:
                vals = [hs_mix(a, ig, it) for a in arrays]
                v2 = self._tuning_matched(vals, tp_s, tr, float(self.tp_s[it]),
                                          float(self.roll_period[li, ig]))
                for k, (a, b) in enumerate(zip(vals, v2)):
                    m = a if b is None else np.maximum(a, np.where(np.isnan(b), a, b))
                    res[k] = m if res[k] is None else np.maximum(res[k], m)
        return res + [None] * (3 - len(res))

    def _tuning_matched(self, vals, tp_s, tr_s, tp_node_s, tr_node_s):
        """Grid-polar values read where the node has the target's tuning ratio TE/TR.

        For each polar node (speed v, heading mu) of the target (Tp ``tp_s``, roll period
        ``tr_s``) the speed v' at which the neighbouring grid polar (``tp_node_s``,
        ``tr_node_s``) has the same signed encounter frequency scaled by the roll periods,
        ``we' = we * TR / TR'`` (exact deep water, the Tp wave), is found and the grid polar is
        interpolated there in speed. NaN where no such speed lies in the cube's speed range
        (e.g. near beam seas, where TE does not depend on speed).
        """
        if not (np.isfinite(tr_s) and np.isfinite(tr_node_s) and tp_s > 0):
            return [None] * len(vals)
        sp, hd = self.speed_kn, self.heading_deg
        u = units.kn_to_ms(sp)[:, None]
        c = np.cos(np.deg2rad(hd))[None, :]
        w, wn = 2 * np.pi / tp_s, 2 * np.pi / tp_node_s
        we = w - w**2 * u * c / G                                     # signed, (ns, nh)
        we_n = we * tr_s / tr_node_s
        with np.errstate(divide="ignore", invalid="ignore"):
            u2 = (wn - we_n) * G / (wn**2 * c)
        v2 = u2 / KNOT
        ok = (np.abs(c) > 0.05) & np.isfinite(v2) & (v2 >= sp[0] - _EPS) & (v2 <= sp[-1] + _EPS)
        v2 = np.clip(np.where(ok, v2, sp[0]), sp[0], sp[-1])
        i = np.clip(np.searchsorted(sp, v2, side="right") - 1, 0, sp.size - 2)
        f = (v2 - sp[i]) / (sp[i + 1] - sp[i])
        j = np.broadcast_to(np.arange(hd.size)[None, :], v2.shape)
        out = []
        for a in vals:
            lo, hi = a[i, j], a[i + 1, j]
            ff = f if a.ndim == 2 else f[..., None]
            okk = ok if a.ndim == 2 else ok[..., None]
            with np.errstate(invalid="ignore"):
                val = np.where(ff <= _EPS, lo, np.where(ff >= 1 - _EPS, hi, (1 - ff) * lo + ff * hi))
            out.append(np.where(okk, val, np.nan))
        return out

    def roll_period_at(self, loading, gm_m):
        """Natural roll period, linear in GM (NaN outside the cube). [s]"""
        if loading not in self.loadings:
            return float("nan")
        b = _bracket(self.gm_m, gm_m)
        if b is None:
            return float("nan")
        li = self.loadings.index(loading)
        return float(sum(w * self.roll_period[li, i] for i, w in b))

    # -- queries --------------------------------------------------------------------------
    def query(self, loading, gm_m, hs_m, tp_s, thresholds: Thresholds = Thresholds()):
        """The polar at one loading, GM, Hs and Tp (linear in GM, Hs and Tp).

        Parameters
        ----------
        loading : str
            Loading name (a value of the cube's ``loading`` coordinate).
        gm_m : float
            GM, free-surface corrected. [m]
        hs_m : float
            Significant wave height. [m]
        tp_s : float
            Peak period. [s]
        thresholds : Thresholds
            Zone thresholds. [deg]

        Returns
        -------
        PolarSlice
            All NaN (no data) when any input lies outside the cube; ``notes`` say which.
        """
        notes = []
        shape = (self.speed_kn.size, self.heading_deg.size)
        ok = False
        if loading not in self.loadings:
            notes.append(Note("error", "unknown_loading",
                              f"loading {loading!r} is not in the cube (it has "
                              f"{', '.join(repr(s) for s in self.loadings)}): nothing assessed"))
        else:
            li = self.loadings.index(loading)
            bs = []
            for name, grid, val, unit in (("gm_m", self.gm_m, gm_m, "m"),
                                          ("hs_m", self.hs_m, hs_m, "m"),
                                          ("tp_s", self.tp_s, tp_s, "s")):
                label = {"gm_m": "GM", "hs_m": "Hs", "tp_s": "Tp"}[name]
                if (name == "hs_m" and val is not None and np.isfinite(val)
                        and 0 < val < grid[0]):
                    notes.append(Note("info", "hs_below_cube",
                                      f"Hs {val:g} m is below the cube's lowest height "
                                      f"{grid[0]:g} m: assessed at {grid[0]:g} m (roll can only "
                                      f"be smaller in a lower sea)"))
                    val = float(grid[0])
                b = _bracket(grid, val)
                if b is None:
                    what = (f"{label} is missing" if val is None or not np.isfinite(val) else
                            f"{label} {val:g} {unit} is outside the cube")
                    notes.append(Note("warning", f"{name}_out_of_range",
                                      f"{what} (cube: {grid[0]:g}-{grid[-1]:g} {unit}): no zone "
                                      f"is assessed, every cell shows no data"))
                bs.append(b)
            ok = all(b is not None for b in bs)
        pu = None
        if not ok:
            roll = np.full(shape, np.nan)
            pcap = np.full(shape, np.nan)
            if self.p_upper is not None:
                pu = np.full(shape + (self.threshold_deg.size,), np.nan)
        else:
            roll, pcap, pu = self._node_values(li, float(gm_m), bs[1], float(tp_s), bs[2])
        if self.p_upper is not None:
            try:
                threshold_index(self.threshold_deg, thresholds.caution_deg)
            except ValueError:
                ok = False                    # outside the cube's threshold range
                notes.append(Note("warning", "threshold_below_cube",
                                  f"caution angle {thresholds.caution_deg:g} deg lies below the "
                                  f"cube's lowest tabulated roll angle "
                                  f"{self.threshold_deg.min():g} deg: no zone is assessed"))
        tr = self.roll_period_at(loading, gm_m)
        return PolarSlice(loading=loading, gm_m=_f(gm_m), hs_m=_f(hs_m), tp_s=_f(tp_s),
                          speed_kn=self.speed_kn, heading_deg=self.heading_deg,
                          max_roll_deg=roll, p_capsize=pcap, roll_period_s=tr,
                          in_range=ok, thresholds=thresholds, notes=notes, p_upper=pu,
                          threshold_deg=self.threshold_deg)


def _f(x):
    return float("nan") if x is None else float(x)


@lru_cache(maxsize=8)
def _load_cached(path: str, mtime: float, size: int) -> CubeGuide:
    return CubeGuide(open_cube(path))


def load_guide(path_or_name="demo") -> CubeGuide:
    """Open a cube (a path or a shipped cube's name) as a :class:`CubeGuide`, cached per file.

    The cache is keyed on the file's path, modification time and size, so that many browser
    sessions share one copy and a rebuilt cube is picked up.

    Raises
    ------
    polarguide.errors.CubeFileError
        Missing, corrupt or not a cube.
    """
    from polarguide.cube.io import resolve_cube_path

    path = resolve_cube_path(path_or_name)
    try:
        st = os.stat(path)
    except OSError as exc:
        raise CubeFileError(f"cannot read the cube ({exc.strerror})", source=str(path)) from None
    return _load_cached(str(Path(path).resolve()), st.st_mtime, st.st_size)


# ----------------------------------------------------------------------------------------------
# IMO MSC.1/Circ.1228 screening
CIRC1228_LABELS = {
    "parametric": "TE near TR/2 (principal parametric roll)",
    "synchronous": "TE near TR (synchronous roll, fundamental parametric roll)",
    "high_waves": "successive high waves (1.8 <= TE/TW <= 3.0)",
    "surf_riding": "surf-riding / broaching (V > 1.8 sqrt(L) / cos(180 - alpha))",
}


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


def wave_period(period_s, kind="tp", spectrum="jonswap", gamma=3.3) -> WavePeriod:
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
    from polarguide.sea import waves
    if kind not in PERIOD_KINDS:
        raise ValueError(f"wave period kind must be one of {sorted(PERIOD_KINDS)}, got {kind!r}")
    x = float(period_s) if period_s is not None else float("nan")
    spec = "bretschneider" if str(spectrum).lower().startswith("bret") else "jonswap"
    rz, r1 = (float(v) for v in waves.spectral_period_ratios(spec, gamma))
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


def encounter_period_s(tw_s, speed_kn, heading_deg):
    """Exact deep-water encounter period of a regular wave, via :mod:`polarguide.sea.waves`.

    Parameters
    ----------
    tw_s : array_like
        Wave period. [s]
    speed_kn : array_like
        Ship speed. [kn]
    heading_deg : array_like
        Wave heading mu, 0 = following, 180 = head seas. [deg]

    Returns
    -------
    numpy.ndarray
        Encounter period, inf when the ship rides with the wave. [s]
    """
    from polarguide.sea.waves import encounter_period

    return encounter_period(tw_s, units.kn_to_ms(speed_kn), np.deg2rad(heading_deg))


def circ1228_zones(tw_s, speed_kn, heading_deg, roll_period_s, lpp_m, hs_m,
                   tolerance=DEFAULT_TOLERANCE):
    """IMO MSC.1/Circ.1228 screening zones at points of the polar.

    Parameters
    ----------
    tw_s : float
        Wave period TW: the dashboard uses the mean zero-crossing period Tz, the period an
        observer times (:func:`wave_period`). [s]
    speed_kn : array_like
        Ship speed V. [kn]
    heading_deg : array_like
        Wave heading mu, 0 = following, 180 = head seas (Circ.1228's alpha = 180 - mu). [deg]
    roll_period_s : float
        Natural roll period TR (NaN: the TR zones are not evaluated, all False). [s]
    lpp_m : float
        Length between perpendiculars L. [m]
    hs_m : float
        Significant wave height. [m]
    tolerance : float
        Relative tolerance epsilon of "TE nearly equal to k TR": the zone is
        ``|TE / (k TR) - 1| <= epsilon``. A product choice; IMO gives no number. [-]

    Returns
    -------
    dict of str -> numpy.ndarray of bool
        Keys of :data:`CIRC1228_LABELS`:

        * ``parametric``: ``|TE / (TR/2) - 1| <= tolerance``;
        * ``synchronous``: ``|TE / TR - 1| <= tolerance``;
        * ``high_waves``: ``1.8 <= TE/TW <= 3.0``, only when the wave length
          ``lambda = g TW^2 / (2 pi) > 0.8 L`` and ``Hs > 0.04 L``;
        * ``surf_riding``: ``mu < 45`` (i.e. ``135 < alpha < 225``) and
          ``V cos(mu) > 1.8 sqrt(L)`` (V in kn, L in m).

        TE is the exact deep-water encounter period (:func:`encounter_period_s`).
    """
    v, mu = np.broadcast_arrays(np.asarray(speed_kn, float), np.asarray(heading_deg, float))
    te = encounter_period_s(tw_s, v, mu)
    out = {}
    with np.errstate(invalid="ignore"):
        for key, k in (("parametric", 0.5), ("synchronous", 1.0)):
            if roll_period_s is None or not np.isfinite(roll_period_s):
                out[key] = np.zeros(v.shape, bool)
            else:
                out[key] = np.abs(te / (k * roll_period_s) - 1.0) <= tolerance + _EPS
        lam = G * tw_s**2 / (2 * np.pi)
        if lam > 0.8 * lpp_m and hs_m > 0.04 * lpp_m:
            ratio = te / tw_s
            out["high_waves"] = (ratio >= 1.8 - _EPS) & (ratio <= 3.0 + _EPS)
        else:
            out["high_waves"] = np.zeros(v.shape, bool)
        out["surf_riding"] = (mu < 45.0) & (v * np.cos(np.deg2rad(mu)) > 1.8 * math.sqrt(lpp_m))
    return out


def _te_band_y(tw_s, te_lo_s, te_hi_s):
    """Ranges of ``y = V cos(alpha)`` [kn] (speed component into the waves) where
    te_lo <= TE <= te_hi, exact deep water; two branches (waves overtaking / ship overtaking)."""
    w = 2 * np.pi / tw_s
    c_kn = G / w / KNOT                                    # phase speed [kn]
    bands = []
    # signed we = w (1 + y_ms w / g)  ->  y = c (we / w - 1)
    r_lo, r_hi = tw_s / te_hi_s, tw_s / te_lo_s            # we / w range (positive branch)
    bands.append((c_kn * (r_lo - 1), c_kn * (r_hi - 1)))
    bands.append((c_kn * (-r_hi - 1), c_kn * (-r_lo - 1)))  # negative branch
    return bands


def circ1228_bands(tw_s, roll_period_s, lpp_m, hs_m, tolerance=DEFAULT_TOLERANCE):
    """The Circ.1228 zones as regions of the polar's plane, for drawing.

    On the polar (head seas up) ``y = V cos(alpha) = -V cos(mu)`` [kn]; every encounter-period
    condition is a horizontal band in ``y`` (exact deep-water TE).

    Parameters
    ----------
    tw_s, roll_period_s, lpp_m, hs_m, tolerance
        As in :func:`circ1228_zones`. [s], [s], [m], [m], [-]

    Returns
    -------
    list of dict
        One per region: ``key`` (of :data:`CIRC1228_LABELS`), ``y_lo``, ``y_hi`` [kn] and
        ``cone`` (True for surf-riding: also ``|x| <= -y``, i.e. ``mu < 45``). Zones that do not
        apply (no TR, short or low waves) are left out.
    """
    out = []
    if roll_period_s is not None and np.isfinite(roll_period_s):
        for key, k in (("parametric", 0.5), ("synchronous", 1.0)):
            lo, hi = k * roll_period_s * (1 - tolerance), k * roll_period_s * (1 + tolerance)
            for y0, y1 in _te_band_y(tw_s, max(lo, 1e-6), hi):
                out.append({"key": key, "y_lo": y0, "y_hi": y1, "cone": False})
    lam = G * tw_s**2 / (2 * np.pi)
    if lam > 0.8 * lpp_m and hs_m > 0.04 * lpp_m:
        for y0, y1 in _te_band_y(tw_s, 1.8 * tw_s, 3.0 * tw_s):
            out.append({"key": "high_waves", "y_lo": y0, "y_hi": y1, "cone": False})
    out.append({"key": "surf_riding", "y_lo": -np.inf, "y_hi": -1.8 * math.sqrt(lpp_m),
                "cone": True})
    return out


def resonance_line_kn(tw_s, roll_period_s, k=0.5, form="exact"):
    """Speed component into the waves ``V cos(alpha)`` where TE = k TR (positive branch).

    Parameters
    ----------
    tw_s : float
        Wave period. [s]
    roll_period_s : float
        Natural roll period TR. [s]
    k : float
        0.5 for principal parametric roll, 1 for synchronous roll. [-]
    form : {"exact", "circ1228"}
        ``"exact"``: deep water, ``(g TW / 2 pi)(TW / (k TR) - 1)``; ``"circ1228"``: the
        circular's rounded form ``3 TW (TW / (k TR) - 1)`` (for reproducing its figures).

    Returns
    -------
    float
        ``V cos(alpha)``; negative = following or quartering seas. [kn]
    """
    if form == "circ1228":
        return 3.0 * tw_s * (tw_s / (k * roll_period_s) - 1.0)
    if form != "exact":
        raise ValueError(f"form must be 'exact' or 'circ1228', got {form!r}")
    return G * tw_s / (2 * np.pi) / KNOT * (tw_s / (k * roll_period_s) - 1.0)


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


def _roll_txt(r):
    return "no data" if not np.isfinite(r) else f"max roll {r:.1f}°"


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


def recommend(pslice: PolarSlice, course_deg, speed_kn, wave_from_deg, *, min_speed_kn,
              max_speed_kn, course_step_deg=1.0, speed_step_kn=0.5, course_margin_deg=5.0,
              speed_margin_kn=0.5, screening=None):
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
        ``course_margin_deg`` or the speed by up to ``speed_margin_kn`` (no advice that sits on
        a zone border); the own ship is reported "close to" a zone in the same way. [deg], [kn]
    screening : callable, optional
        ``screening(speed_kn, heading_deg) -> dict of bool`` (e.g. a partial of
        :func:`circ1228_zones`): zones a target still lies in are named in its text.

    Returns
    -------
    Advice
        Only cells whose four corners are all safe count as safe; no data is never safe.
    """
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
            why = (f"{_state_txt(pslice, speed_kn, mu0)}; safe means below "
                   f"{100 * pslice.thresholds.p_limit:g} %")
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
                                  f"{speed_kn:.1f} kn): {_state_txt(pslice, speed_kn, mu)}"))
        else:
            missing.append(f"no safe course at {speed_kn:.1f} kn turning to {kind}")
    # speed changes on the same course
    for kind in ("slower", "faster"):
        cands = _speed_candidates(float(speed_kn), min_speed_kn, max_speed_kn, speed_step_kn,
                                  kind == "slower")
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
                                  f" {_state_txt(pslice, v, mu0)}"))
        else:
            rng = (f"down to the minimum (steerage) speed {min_speed_kn:g} kn" if kind == "slower"
                   else f"up to the service speed {max_speed_kn:g} kn")
            missing.append(f"no safe speed {rng} on this course")
    options.sort(key=lambda o: (o.distance_kn, o.change))
    if z0 == NO_DATA:
        head = (f"NOT ASSESSED: own ship {here} lies outside the cube's speed or heading range. ")
    else:
        head = (f"{ZONE_NAMES[z0].upper()}: own ship {here}, {_state_txt(pslice, speed_kn, mu0)} "
                f"(caution from {pslice.thresholds.caution_deg:g}°, danger from "
                f"{pslice.thresholds.danger_deg:g}°). ")
    lines = []
    for n, o in enumerate(options, 1):
        extra = ""
        if o.screening:
            extra = " - still inside the Circ.1228 zone " + "; ".join(
                CIRC1228_LABELS[k] for k in o.screening)
        lines.append(f"{n}. {o.text}{extra}")
    if options:
        text = head + "Smallest changes to safe water, smallest first:\n" + "\n".join(lines)
        status = "change"
    else:
        text = head + "No safe course or speed found within the ship's speed limits."
        status = "no_safe_option"
    if missing:
        text += "\n(" + "; ".join(missing) + ")"
    return Advice(status, z0, r0, options, missing, text)


# ----------------------------------------------------------------------------------------------
# loading-office what-if
@dataclass
class GmAdvice:
    """The smallest GM in the cube that makes a course and speed safe.

    Attributes
    ----------
    gm_m : float or None
        Smallest safe GM found; None when no GM in the cube makes the point safe. [m]
    safe_intervals : list of (float, float)
        GM intervals (on the search grid) where the point is safe. [m]
    text : str
    """

    gm_m: float | None
    safe_intervals: list
    text: str


def minimum_safe_gm(guide: CubeGuide, loading, hs_m, tp_s, speed_kn, heading_deg,
                    thresholds: Thresholds = Thresholds(), step_m=0.01):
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
    where = f"{speed_kn:.1f} kn at wave heading {heading_deg:.0f}°"
    if not intervals:
        return GmAdvice(None, [], f"No GM within the cube ({g0:g}-{g1:g} m) makes {where} safe "
                                  f"at Hs {hs_m:g} m, Tp {tp_s:g} s.")
    gm = intervals[0][0]
    if len(intervals) == 1 and intervals[0][1] >= g1 - _EPS:
        tail = f"safe at every GM from {gm:.2f} m to {g1:g} m in the cube"
    else:
        tail = "safe only for GM in " + ", ".join(f"{a:.2f}-{b:.2f} m" for a, b in intervals)
    return GmAdvice(gm, intervals, f"Smallest GM in the cube that makes {where} safe: "
                                   f"{gm:.2f} m ({tail}).")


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
        path = a.get("ship_path")
        if not path or not Path(str(path)).exists():
            return notes
        ship = path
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
