"""Hull geometry: stations as closed section polygons, deck closure, station interpolation.

Each station is given as half-breadth points (y >= 0, z) from the keel at the centre plane up to the
deck edge. The closed section polygon runs up the port side, across the deck (at the highest
point) and down the starboard side; a first point with y > 0 (flat keel or transom) closes the
bottom with a straight line. Polygons are stored padded to a common vertex count so that the
hydrostatic kernels can loop over plain arrays (zero-length padding edges integrate to zero).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True, eq=False)
class Hull:
    """Hull as stations of closed section polygons.

    Attributes
    ----------
    x : numpy.ndarray
        Station positions from the AP, increasing. [m]
    half_y, half_z : tuple of numpy.ndarray
        Half-breadth points of each station, keel to deck edge. [m]
    poly_y, poly_z : numpy.ndarray
        Closed section polygons (counter-clockwise seen from aft with y to port), padded by
        repeating the first vertex, shape (n_stations, n_vertices). [m]
    """

    x: np.ndarray
    half_y: tuple
    half_z: tuple
    poly_y: np.ndarray
    poly_z: np.ndarray
    depth_m: float
    x_mid_m: float | None = None
    """Midship (Lpp/2) where drafts are measured; midway between end stations if None. [m]"""

    @classmethod
    def from_stations(cls, stations: Sequence[tuple[float, ArrayLike, ArrayLike]], depth_m: float,
                      x_mid_m: float | None = None) -> "Hull":
        """Build a hull from ``[(x, y_array, z_array), ...]`` (aft to fore, keel to deck)."""
        xs = np.array([s[0] for s in stations], dtype=float)
        hy = tuple(np.asarray(s[1], dtype=float) for s in stations)
        hz = tuple(np.asarray(s[2], dtype=float) for s in stations)
        polys = [section_polygon(y, z) for y, z in zip(hy, hz)]
        nv = max(len(p[0]) for p in polys)
        py = np.empty((len(polys), nv))
        pz = np.empty((len(polys), nv))
        for i, (y, z) in enumerate(polys):
            py[i, : len(y)] = y
            pz[i, : len(z)] = z
            py[i, len(y):] = y[0]
            pz[i, len(z):] = z[0]
        return cls(x=xs, half_y=hy, half_z=hz, poly_y=py, poly_z=pz, depth_m=float(depth_m),
                   x_mid_m=None if x_mid_m is None else float(x_mid_m))

    @property
    def n_stations(self) -> int:
        return len(self.x)

    @property
    def x_aft(self) -> float:
        return float(self.x[0])

    @property
    def x_fwd(self) -> float:
        return float(self.x[-1])

    def deck_edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Deck-edge half-breadth and height of each station. [m]"""
        y = np.array([hy[-1] for hy in self.half_y])
        z = np.array([hz[-1] for hz in self.half_z])
        return y, z

    def half_breadth_at(self, z_m: float) -> np.ndarray:
        """Maximum half-breadth of each station at or below a height (upright). [m]"""
        out = np.zeros(self.n_stations)
        for i, (y, z) in enumerate(zip(self.half_y, self.half_z)):
            if z_m < z[0]:
                continue
            out[i] = np.interp(min(z_m, z[-1]), z, y)
        return out

    def refined(self, n_stations: int, n_points: int = 41) -> "Hull":
        """A hull with ``n_stations`` evenly spaced stations interpolated from this one.

        Each station contour is resampled at ``n_points`` values of a shape parameter (the flat
        bottom, if any, maps to 0..0.1 by half-breadth and the rest of the contour to 0.1..1 by
        height) so that corners of neighbouring stations meet corners, and the resampled points
        are interpolated linearly in x between neighbouring stations.
        """
        res = [resample_section(y, z, n_points) for y, z in zip(self.half_y, self.half_z)]
        ry = np.array([r[0] for r in res])
        rz = np.array([r[1] for r in res])
        xn = np.linspace(self.x[0], self.x[-1], n_stations)
        stations = []
        for xv in xn:
            j = int(np.clip(np.searchsorted(self.x, xv) - 1, 0, self.n_stations - 2))
            t = (xv - self.x[j]) / (self.x[j + 1] - self.x[j])
            y = (1 - t) * ry[j] + t * ry[j + 1]
            z = np.maximum.accumulate((1 - t) * rz[j] + t * rz[j + 1])
            stations.append((xv, y, z))
        return Hull.from_stations(stations, self.depth_m, self.x_mid_m)


def section_polygon(half_y: ArrayLike, half_z: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Closed section polygon from half-breadth points (keel to deck edge). [m]

    Returns
    -------
    tuple of numpy.ndarray
        ``(y, z)`` vertices, counter-clockwise with y to port: up the port side, across the deck
        at the highest point, down the starboard side. The closing edge back to the first vertex
        is the bottom (zero length when the first point is on the centre plane).
    """
    y = np.asarray(half_y, dtype=float)
    z = np.asarray(half_z, dtype=float)
    top = z.max()
    port_y, port_z = y, z.copy()
    port_z[-1] = top
    py = np.concatenate([port_y, -port_y[::-1]])
    pz = np.concatenate([port_z, port_z[::-1]])
    if y[0] == 0.0:
        py, pz = py[:-1], pz[:-1]  # keel point is shared by both sides
    return py, pz


BOTTOM_PARAMETER = 0.1
"""Share of the section shape parameter given to the flat bottom in :func:`resample_section`."""


def resample_section(half_y: ArrayLike, half_z: ArrayLike,
                     n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Resample a half-section contour at equal steps of a corner-preserving shape parameter. [m]

    Points on the flat bottom (at the lowest height) take the parameter
    ``BOTTOM_PARAMETER * y / y_bottom``; points above take ``BOTTOM_PARAMETER + (1 -
    BOTTOM_PARAMETER) * (z - z_keel) / (z_top - z_keel)``.
    """
    y = np.asarray(half_y, dtype=float)
    z = np.asarray(half_z, dtype=float)
    z0, z1 = z[0], z[-1]
    if z1 <= z0:
        return resample_girth(y, z, n_points)
    bottom = z <= z0 + 1e-9
    yb = y[bottom].max()
    par = np.where(bottom, BOTTOM_PARAMETER * (y / yb if yb > 0 else 0.0),
                   BOTTOM_PARAMETER + (1 - BOTTOM_PARAMETER) * (z - z0) / (z1 - z0))
    par = np.maximum.accumulate(par)
    t = np.linspace(0.0, 1.0, n_points)
    if yb <= 0:  # no flat bottom: the keel point carries the whole bottom band
        par[0] = 0.0
    return np.interp(t, par, y), np.interp(t, par, z)


def resample_girth(half_y: ArrayLike, half_z: ArrayLike,
                   n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Resample a half-section contour at equal fractions of its girth. [m]"""
    y = np.asarray(half_y, dtype=float)
    z = np.asarray(half_z, dtype=float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    if s[-1] <= 0:
        return np.full(n_points, y[0]), np.full(n_points, z[0])
    t = np.linspace(0.0, s[-1], n_points)
    return np.interp(t, s, y), np.interp(t, s, z)


def box_hull(length_m: float, breadth_m: float, depth_m: float, n_stations: int = 3) -> Hull:
    """A rectangular box barge (x from 0 to length). Used in tests and examples."""
    st = [(x, np.array([0.0, breadth_m / 2, breadth_m / 2]), np.array([0.0, 0.0, depth_m]))
          for x in np.linspace(0.0, length_m, n_stations)]
    return Hull.from_stations(st, depth_m, length_m / 2)
