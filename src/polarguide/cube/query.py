"""Cube queries: the polar at any loading, GM, Hs and Tp, its zones and cells.

Between grid GMs and Tps the resonance moves (the roll period changes with GM, the encounter
period with Tp), so the value at a node is the worst over the neighbouring grid polars, each
read at the same speed and at the speed with the same tuning ratio TE/TR; linear in Hs; exact
at grid points; no extrapolation outside the cube (every cell is *no data* and a note says so).
A polar cell takes the worst zone of its four corners.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from polarguide import units
from polarguide.constants import KNOT, G
from polarguide.cube.io import DIMS, cube_ship_reference, open_cube, resolve_cube_path
from polarguide.errors import CubeFileError
from polarguide.risk import zones
from polarguide.risk.zones import (
    CAPSIZE,
    CAUTION,
    DANGER,
    NO_DATA,
    SAFE,
    Thresholds,
    classify,
    classify_probability,
    threshold_index,
)
from polarguide.ship.model import Ship, load_ship

__all__ = ["Note", "CubeGuide", "PolarSlice", "load_guide", "worst_zone", "INTERPOLATION_TEXT", "node_zones", "cell_zones", "INTERPOLATION_RULES", "loading_roll_limits", "thresholds_for_loading", "cube_thresholds", "legend_entries"]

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


def worst_zone(*zones: ArrayLike) -> np.ndarray:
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


def node_zones(max_roll_deg: ArrayLike, p_capsize: ArrayLike,
               thresholds: Thresholds = Thresholds(), *, p_upper: ArrayLike | None = None,
               threshold_deg: ArrayLike | None = None) -> np.ndarray:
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


def cell_zones(node_z: ArrayLike) -> np.ndarray:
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


def legend_entries(thresholds: Thresholds = Thresholds(),
                   probability: bool = False) -> list[tuple[int, str]]:
    """(zone, text) for the legends of the screen and the sheets: the words of
    :func:`polarguide.risk.zones.legend_entries` for maximum-roll cubes, the probability rule's
    for cubes with exceedance probabilities."""
    if not probability:
        return zones.legend_entries(thresholds)
    t = thresholds
    lim = f"{100 * t.p_limit:g} %"
    within = f"within {t.exposure_h:g} h"
    return [
        (SAFE, f"safe: chance of roll > {t.caution_deg:g} deg {within} below {lim} "
               f"({t.confidence:.0%} confidence)"),
        (CAUTION, f"caution: chance of roll > {t.caution_deg:g} deg {within} may be {lim} or "
                  f"more"),
        (DANGER, f"danger: chance of roll > {t.danger_deg:g} deg {within} may be {lim} or more"),
        (CAPSIZE, "capsize risk: capsize in a simulated realisation"),
        (NO_DATA, "no data (outside the cube): not assessed"),
    ]


def cube_thresholds(attrs: Mapping, caution_deg: float | None = None,
                    danger_deg: float | None = None) -> Thresholds:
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


def loading_roll_limits(attrs: Mapping,
                        ship: Ship | str | os.PathLike | None = None) -> dict[str, float]:
    """Roll limit (``max_roll_deg`` of a ship file's ``[[loading]]``) per loading name. [deg]

    From the cube's ``max_roll_deg_by_loading`` attribute (a JSON object), else from the ship
    (a Ship, a ship file or name; by default the cube's ``ship_path`` if it exists). Loadings
    without a limit are left out; an unreadable source gives an empty dict.
    """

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
        if ship is None:
            ship = cube_ship_reference(attrs)
            if ship is None:
                return {}
        if not isinstance(ship, Ship):
            ship = load_ship(ship)
        for ld in ship.loadings:
            lim = getattr(ld, "max_roll_deg", None)
            if lim is not None:
                out[ld.name] = float(lim)
    except Exception:  # a bad ship file must not stop the guidance; check_ship reports it
        return {}
    return out


def thresholds_for_loading(base: Thresholds, loading: str,
                           limits: Mapping[str, float] | None) -> Thresholds:
    """``base`` with the danger angle set to the loading's roll limit, when it has one.

    The caution angle is kept when it stays below the limit, else set to 60 % of it.
    """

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
    def node_zones(self) -> np.ndarray:
        """Zone at each grid node, shape (n_speed, n_heading) (:func:`node_zones`)."""
        return node_zones(self.max_roll_deg, self.p_capsize, self.thresholds,
                          p_upper=self.p_upper, threshold_deg=self.threshold_deg)

    def cell_zones(self) -> np.ndarray:
        """Zone of each cell (:func:`cell_zones`), shape (n_speed - 1, n_heading - 1)."""
        return cell_zones(self.node_zones)

    def cell_values(self) -> tuple[np.ndarray, np.ndarray]:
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

    def zone_at(self, speed_kn: ArrayLike, heading_deg: ArrayLike) -> np.ndarray:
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

    def value_at(self, speed_kn: ArrayLike, heading_deg: ArrayLike) -> np.ndarray:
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


    def p_upper_at(self, speed_kn: float, heading_deg: float, angle_deg: float) -> float:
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


def _roll_txt(r):
    return "no data" if not np.isfinite(r) else f"max roll {r:.1f}°"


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

    def thresholds(self, loading: str | None = None, caution_deg: float | None = None,
                   danger_deg: float | None = None) -> Thresholds:
        """The zone rule of this cube: its exposure, confidence and probability limit, the given
        angles, and by default the loading's roll limit as the danger angle. [deg]"""
        t = cube_thresholds(self.attrs, caution_deg, danger_deg)
        if danger_deg is None and loading is not None:
            t = thresholds_for_loading(t, loading, self.roll_limits)
        return t

    # -- ranges ---------------------------------------------------------------------------
    def ranges(self) -> dict[str, tuple[float, float]]:
        """(min, max) of each numeric coordinate, e.g. ``{"gm_m": (1.0, 2.5), ...}``."""
        return {n: (float(g[0]), float(g[-1])) for n, g in (
            ("gm_m", self.gm_m), ("hs_m", self.hs_m), ("tp_s", self.tp_s),
            ("speed_kn", self.speed_kn), ("heading_deg", self.heading_deg))}

    def speed_limits(self) -> tuple[float, float]:
        """Speeds the recommendations may use: ``(lowest, highest)``. [kn]

        Never below the ship's minimum (steerage) speed nor the cube's lowest speed, never above
        the service speed nor the cube's highest speed.
        """
        lo = max(self.minimum_speed_kn, float(self.speed_kn[0]))
        hi = min(self.service_speed_kn, float(self.speed_kn[-1]))
        return lo, hi

    def gm_series(self, loading: str, gms_m: ArrayLike, hs_m: float,
                  tp_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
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

    def roll_period_at(self, loading: str, gm_m: float) -> float:
        """Natural roll period, linear in GM (NaN outside the cube). [s]"""
        if loading not in self.loadings:
            return float("nan")
        b = _bracket(self.gm_m, gm_m)
        if b is None:
            return float("nan")
        li = self.loadings.index(loading)
        return float(sum(w * self.roll_period[li, i] for i, w in b))

    # -- queries --------------------------------------------------------------------------
    def query(self, loading: str, gm_m: float, hs_m: float, tp_s: float,
              thresholds: Thresholds = Thresholds()) -> PolarSlice:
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


def load_guide(path_or_name: str | os.PathLike = "demo") -> CubeGuide:
    """Open a cube (a path or a shipped cube's name) as a :class:`CubeGuide`, cached per file.

    The cache is keyed on the file's path, modification time and size, so that many browser
    sessions share one copy and a rebuilt cube is picked up.

    Raises
    ------
    polarguide.errors.CubeFileError
        Missing, corrupt or not a cube.
    """

    path = resolve_cube_path(path_or_name)
    try:
        st = os.stat(path)
    except OSError as exc:
        raise CubeFileError(f"cannot read the cube ({exc.strerror})", source=str(path)) from None
    return _load_cached(str(Path(path).resolve()), st.st_mtime, st.st_size)
