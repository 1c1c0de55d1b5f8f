"""Immersed-section integrals of a hull's stations over heel x local water level.

:func:`sectional_table` integrates every station's section polygon (the compiled kernel of
:mod:`polarguide.ship._section_kernel`) at the given heels and levels; :func:`section_tables`
lays it on uniform axes (0..180 deg heel, a level range that covers every section at every
heel) for the compiled 3-DOF and hp kernels, once per hull; :func:`sections_at` interpolates in
that table with plain numpy. :func:`midship_coefficient` is the upright midship section's area
coefficient.

Axes as :mod:`polarguide.ship.hydrostatics`: x forward from the AP, y to port, z up from the
keel; heel positive starboard down. A station's level is the height of the local water surface
above its keel point on the earth vertical; S_xi is the immersed area's horizontal moment about
the keel point in the heeled waterline frame and S_w its earth-vertical moment, so that
``A(-phi) = A(phi)``, ``S_xi(-phi) = -S_xi(phi)``, ``S_w(-phi) = S_w(phi)``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.ship import _section_kernel as K
from polarguide.ship.hull import Hull
from polarguide.ship.hydrostatics import hull_reference_x, station_weights

#: Heel step of the sectional tables (axis 0..180 deg). [deg]
HEEL_STEP_DEG = 1.0
#: Water-level step of the sectional tables. [m]
LEVEL_STEP_M = 0.5
#: Largest heel of the sectional tables (odd symmetry gives the negative side). [deg]
HEEL_MAX_DEG = 180.0
#: |S_xi| at zero heel accepted as rounding for a symmetric hull, relative to the section area
#: times the breadth scale. [-]
_ZERO_HEEL_TOL = 1e-9


def sectional_table(hull: Hull, heel_deg: ArrayLike, level_m: ArrayLike) -> np.ndarray:
    """Immersed-section integrals of every station over heel x local water level.

    The input of the 3-DOF model, which integrates buoyancy and Froude-Krylov forces station by
    station on the instantaneous wave profile (as the classic US Coast Guard following-sea
    capsize simulation did) by interpolating in this table.

    Parameters
    ----------
    hull : Hull
    heel_deg : array_like
        Heels. [deg]
    level_m : array_like
        Height of the local water surface above the keel on the earth vertical through the
        section's keel point. [m]

    Returns
    -------
    numpy.ndarray
        Shape (n_stations, n_heel, n_level, 4): immersed area [m²], its horizontal moment about
        the keel point in the heeled frame S_xi [m³], its earth-vertical moment S_w [m³], and the
        waterline length [m].
    """
    heel = np.deg2rad(np.asarray(heel_deg, float))
    lev = np.asarray(level_m, float)
    hh, ll = np.meshgrid(heel, lev, indexing="ij")
    n = hh.size
    out = np.empty((n, hull.n_stations, 4))
    K.station_integrals(hull.poly_y, hull.poly_z, hull.x, np.ascontiguousarray(hh.ravel()),
                        np.ascontiguousarray(ll.ravel()), np.zeros(n),
                        np.zeros((n, hull.n_stations)), hull_reference_x(hull), out)
    return out.reshape(heel.size, lev.size, hull.n_stations, 4).transpose(2, 0, 1, 3).copy()


@dataclass(frozen=True, eq=False)
class SectionTables:
    """Sectional table of one hull on uniform axes, ready for the kernels.

    Attributes
    ----------
    table : numpy.ndarray
        float64[n_stations, n_heel, n_level, 3], read-only: immersed area [m2], S_xi [m3],
        S_w [m3] (see :func:`sectional_table`).
    heel_step_rad : float
        Heel nodes ``i * heel_step_rad``, i = 0..n_heel-1, from 0 to 180 deg. [rad]
    level_first_m, level_step_m : float
        Level nodes ``level_first_m + j * level_step_m``; the range covers every section at
        every heel (beyond it the values are constant, so clamping is exact). [m]
    x_m, weights_m : numpy.ndarray
        Station positions from the AP and trapezoid weights. [m]
    x_ref_m : float
        Reference position of drafts (midship). [m]
    hull : Hull
    """

    table: np.ndarray
    heel_step_rad: float
    level_first_m: float
    level_step_m: float
    x_m: np.ndarray
    weights_m: np.ndarray
    x_ref_m: float
    hull: Hull

    @property
    def n_heel(self) -> int:
        return self.table.shape[1]

    @property
    def n_level(self) -> int:
        return self.table.shape[2]

    @property
    def level_axis_m(self) -> np.ndarray:
        """Level nodes. [m]"""
        return self.level_first_m + self.level_step_m * np.arange(self.n_level)

    @property
    def heel_axis_rad(self) -> np.ndarray:
        """Heel nodes. [rad]"""
        return self.heel_step_rad * np.arange(self.n_heel)


@functools.lru_cache(maxsize=4)
def section_tables(hull: Hull, heel_step_deg: float = HEEL_STEP_DEG,
                   level_step_m: float = LEVEL_STEP_M) -> SectionTables:
    """Build (once per hull, cached) the sectional table for the 3-DOF kernels.

    Heel runs 0..180 deg; the level axis is symmetric about 0 and reaches beyond the largest
    distance of any section vertex from its keel point, since a heeled section extends below its
    keel point (at 90 deg heel down to -B/2) and a capsized one down to -depth. Levels are
    multiples of ``level_step_m``, so a rest draft that is such a multiple lies on a node.

    Parameters
    ----------
    hull : Hull
    heel_step_deg : float
        Heel step; must divide 180. [deg]
    level_step_m : float
        Level step. [m]

    Returns
    -------
    SectionTables
    """
    n_heel_int = HEEL_MAX_DEG / heel_step_deg
    if not (heel_step_deg > 0 and abs(n_heel_int - round(n_heel_int)) < 1e-9):
        raise InputError("must be positive and divide 180", field="heel_step_deg",
                         value=heel_step_deg)
    if not level_step_m > 0:
        raise InputError("must be positive", field="level_step_m", value=level_step_m)
    heel_deg = heel_step_deg * np.arange(int(round(n_heel_int)) + 1)
    reach = float(np.max(np.hypot(hull.poly_y, hull.poly_z)))
    n_half = int(math.ceil(reach / level_step_m)) + 1
    levels = level_step_m * np.arange(-n_half, n_half + 1)
    raw = sectional_table(hull, heel_deg, levels)
    table = np.ascontiguousarray(raw[..., :3])
    scale = np.maximum(np.max(np.abs(table[..., 0]), axis=(1, 2)), 1e-12) * max(reach, 1.0)
    if np.max(np.abs(table[:, 0, :, 1]) / scale[:, None]) > _ZERO_HEEL_TOL:
        raise InputError("S_xi at zero heel is not zero: the hull is not symmetric",
                         field="hull", value=float(np.max(np.abs(table[:, 0, :, 1]))))
    table[:, 0, :, 1] = 0.0
    table.setflags(write=False)
    x = np.array(hull.x, dtype=np.float64)
    w = station_weights(x)
    x.setflags(write=False)
    w.setflags(write=False)
    return SectionTables(table=table, heel_step_rad=math.radians(heel_step_deg),
                         level_first_m=float(levels[0]), level_step_m=float(level_step_m),
                         x_m=x, weights_m=w, x_ref_m=float(hull_reference_x(hull)), hull=hull)


def sections_at(tables: SectionTables, heel_rad: float, level_m: ArrayLike) -> np.ndarray:
    """Bilinear interpolation of the sectional table at one heel and per-station levels.

    Plain numpy, written independently of the compiled kernel (used by the model setup and the
    scipy reference).

    Parameters
    ----------
    tables : SectionTables
    heel_rad : float
        Heel (either sign; odd symmetry for S_xi). [rad]
    level_m : array_like
        Local level above each station's keel point, shape (n_stations,). [m]

    Returns
    -------
    numpy.ndarray
        (n_stations, 3): area [m2], S_xi [m3], S_w [m3].
    """
    tab = tables.table
    n_st, n_heel, n_lev, _ = tab.shape
    xh = abs(float(heel_rad)) / tables.heel_step_rad
    i = min(int(np.floor(xh)), n_heel - 2)
    u = min(xh - i, 1.0)
    y = (np.asarray(level_m, float) - tables.level_first_m) / tables.level_step_m
    y = np.clip(y, 0.0, n_lev - 1.0)
    j = np.minimum(np.floor(y).astype(np.int64), n_lev - 2)
    v = (y - j)[:, None]
    s = np.arange(n_st)
    lo = tab[s, i, j] * (1.0 - v) + tab[s, i, j + 1] * v
    hi = tab[s, i + 1, j] * (1.0 - v) + tab[s, i + 1, j + 1] * v
    out = lo * (1.0 - u) + hi * u
    if heel_rad < 0:
        out[:, 1] = -out[:, 1]
    return out


def midship_coefficient(hull: Hull, lpp_m: float, breadth_m: float, draft_m: float) -> float:
    """Midship-section coefficient C_m = A_M / (B d) at a midship draft (upright). [-]

    The immersed section area is interpolated linearly in x between the stations either side of
    Lpp/2.
    """
    xm = lpp_m / 2.0
    j = int(np.clip(np.searchsorted(hull.x, xm) - 1, 0, hull.n_stations - 2))
    areas = sectional_table(hull, [0.0], [draft_m])[j:j + 2, 0, 0, 0]
    t = float(np.clip((xm - hull.x[j]) / (hull.x[j + 1] - hull.x[j]), 0.0, 1.0))
    return float(((1 - t) * areas[0] + t * areas[1]) / (breadth_m * draft_m))
