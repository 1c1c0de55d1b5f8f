"""GM in waves of a ship in beam and oblique regular seas, from its own sections.

The ship is the demo ship unless ``--ship`` names another.

The cube's model "hp" takes its restoring arm from sectional sums at one water LEVEL per station,
the elevation on the centreline: the surface is flat across each section. In beam and oblique
seas the wave varies across the 40 m beam (a quarter of the wave length at T 10 s). This script
integrates the pressure on every section's contour, clipped where the contour rises above the
surface, with the hull held at a heel of +-PHI and heave and pitch as hp predicts them
(:func:`polarguide.roll.heavepitch.regular_relative_series`, the linear response with the BEM
coefficients), over one encounter period, and reads the GM in waves as the odd part in heel of the
roll moment about G:

    GM(t) = [M(+phi, t) - M(-phi, t)] / (2 rho g V0 sin phi)

The pressure models ("modes"; x along the hull, Y horizontal across it, Z' height above the
calm surface, zeta(x, Y, t) the incident wave elevation, a its amplitude, k its wave number):

* ``centreline``: p = rho g (zeta(x, 0, t) - Z'), wet below zeta(x, 0, t): hydrostatic to a level
  flat across the section, the centreline elevation (what the hp tables sum);
* ``surface``: p = rho g (zeta(x, Y, t) - Z'), wet below zeta(x, Y, t): hydrostatic to the true
  (sloped and curved) surface across the section;
* ``fk``: p = rho g (-Z' + a exp(k Z') cos(...)), wet below zeta(x, Y, t): calm hydrostatics plus
  the linear Froude-Krylov pressure of the incident wave, decaying with depth, not stretched
  (extrapolated above Z' = 0): xdyn's "non-linear hydrostatic" + "non-linear Froude-Krylov" with
  its stretching delta 1, on the hull's sections instead of its mesh;
* ``fk_centreline``: as ``fk`` with the wave's transverse phase dropped (zeta and the pressure
  of the centreline across the section): the depth decay alone;
* ``surface_plane``, ``surface_quadratic``: as ``surface`` with the surface across each section
  by its Taylor series about the centreline to the slope (a plane per section) or to the
  curvature: what a table with a transverse slope (and curvature) per station would hold;
* ``surface_plane_mean``: the centreline level with one transverse slope for the whole hull at
  each instant, the mean of the stations' slopes weighted by their waterline breadth cubed
  (their share of the waterplane's transverse inertia): what one more table axis would hold;
* ``fk_wheeler``: as ``fk`` with Wheeler's stretching (the decay ``exp(k (Z' - zeta))`` counted
  from the local surface, so that p = 0 on it): the sensitivity to the stretching;
* ``hp_slope`` (reported as "hp (slope, this model)"): the centreline level plus one plane of
  slope s(t) across every section, ``zeta(x, 0, t) + s(t) Y``, hydrostatic to it, with s(t) the
  package's own series :func:`polarguide.roll.heavepitch.regular_transverse_slope` (the root mean
  square over the stations of the slope averaged over the waterline breadth, weights w b^3, by
  the four level shapes): the surface at which the hp model reads its GZ tables. Under such a
  plane the odd part in heel is sqrt(1 + s^2) (GZ0(phi - atan s) + GZ0(phi + atan s)) / 2, hp's
  arm; the sign of s does not matter (the hull is symmetric), and s >= 0 is used. The series is
  evaluated at t = phase / omega_e with the crest at x_ref at t = 0, the wave of
  ``regular_surface``; in beam seas it is checked against ``a k sinc(k B / 2) |sin(phase)|``
  (B the largest rest waterline breadth, the one ``heavepitch.slope_transfer`` averages over).

Strips: every station of the ship's hull (the stations the tables use), trapezoid weights in x.
The pressure's y and z components on a hull given by sections are exactly the section contour's
normal times its length element, so the roll moment of the strips is that of the hull surface
(the sections' planes kept upright in pitch, as in the tables). Each polygon edge is cut into
pieces of at most ``PIECE_M``; the wet part of a piece ends where the linear interpolant of
(surface - height) crosses zero; 3-point Gauss-Legendre on the wet part.

The hull is rotated about G with G fixed horizontally (xdyn's runs block sway at G); ``--about K``
rotates it about the keel point instead (a flat level makes the two the same). Heel sinkage and
trim: the calm-water free-floating levels at |phi| (:func:`polarguide.ship.hydrostatics.balance`).

The free-surface correction (hypothesis H-c): GM with the loading's FSC as hp's constant weight
moment ``m g FSC sin(phi)`` (the cube) against a rise of the solid KG (xdyn), on the same
integrals: the two differ by ``FSC (V(t) / V0 - 1)``, V(t) the immersed volume.

A Mathieu check (``mathieu_unstable``) with each mode's mean and first-harmonic GM, hp's roll
inertia and the ship's linear roll damping at the mean GM tells whether the 2:1 band moves. For
a run other than the demo ship's default one the report gives, per case, the verdict of the
centreline, hp_slope (also on the levels of hp's tables, fitted by c0..c3) and fk modes, the
first harmonic that would make the case unstable, the same with hp's heave and pitch times
:data:`MOTION_SCALES`, the steady roll of xdyn and hp from ``results/<ship>/report.json``
(``validate_ship.py``) where it has the case, and a diagnosis: whether the true-surface
Froude-Krylov GM in waves is unstable where hp's is not (a restoring difference) or gives the
same verdict (the difference then lies in the dynamics).

Usage::

    NUMBA_NUM_THREADS=1 python validation/beam_sea_gm.py          # about 1 min on one core
    NUMBA_NUM_THREADS=1 python validation/beam_sea_gm.py --check  # the closed-form checks only
    NUMBA_NUM_THREADS=1 python validation/beam_sea_gm.py --report-only   # rewrite the .md
    # flare100 at the cases of results/flare100/report.md (one command line, about 15 s):
    NUMBA_NUM_THREADS=1 python validation/beam_sea_gm.py --ship validation/ships/flare100/flare100.toml
        --loading design --wave-height 3.33
        --cases 90:6.56,90:7.45,60:6.56,60:7.45,60:8.35,120:6.56,120:7.45

``--ship`` takes a ship file or a shipped ship's name (default ``demo``), ``--loading`` its
loading (default "full load"), ``--wave-height`` the wave height [m] (default 8), ``--cases``
heading:period pairs [deg:s] (wave period at 0 kn; default the demo set and the head-sea
control). The figures quoted from the comparison with xdyn (:data:`QUOTED`) belong to the demo
ship, loading "full load", H 8 m, and are shown only for it.

Outputs: ``results/beam_sea_gm.md`` and ``results/beam_sea_gm.json`` for the demo ship,
``results/beam_sea_gm_<ship>.md`` and ``.json`` for another ship (``<ship>``: the ship file's
stem).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
#: Heel at which the roll moment is read, +- (as the xdyn runs with roll held). [deg]
PHI_DEG = 2.0
#: Phases per encounter period. [-]
N_PHASE = 48
#: Longest piece of a polygon edge. [m]
PIECE_M = 0.5
#: Wave height of the cases. [m]
HEIGHT_M = 8.0
#: The cases: (label, heading [deg], wave period [s] at 0 kn); the head-sea control has a wave
#: of length Lpp met at an encounter period of 12 s (``HEAD_CONTROL``).
CASES = (("90/10", 90.0, 10.0), ("90/12", 90.0, 12.0), ("60/10", 60.0, 10.0),
         ("60/12", 60.0, 12.0), ("120/10", 120.0, 10.0), ("120/12", 120.0, 12.0))
HEAD_CONTROL = ("180/Lpp/Te12", 180.0, 12.0)
#: Cases of the sensitivity runs (rotation axis, heave scale, the tables' fitted levels).
SENSITIVITY = ("90/10", "60/12", "120/12", "180/Lpp/Te12")
MODES = ("centreline", "surface", "fk", "fk_centreline", "fk_wheeler", "surface_plane",
         "surface_quadratic", "surface_plane_mean", "hp_slope")
#: Names of the modes in the report's tables where they differ from the mode's key.
DISPLAY = {"hp_slope": "hp (slope, this model)"}
#: Modes of the Mathieu check (besides the quoted figures) and of the per-case verdicts.
MATHIEU_MODES = ("centreline", "fk", "fk_wheeler", "hp_slope")
VERDICT_MODES = ("centreline", "hp_slope", "fk")
#: Mathieu rows of ``hp_slope`` on the tables' fitted levels (runs other than the demo set).
FITTED = "hp_slope (fitted levels)"
#: Scales of hp's heave and pitch of the verdict's sensitivity (runs other than the demo set).
MOTION_SCALES = (0.5, 0.0)


def scaled(mode: str, scale: float) -> str:
    """Name of a Mathieu row of ``mode`` with hp's heave and pitch times ``scale``."""
    return f"{mode}, heave and pitch x {scale:g}"
#: The figures quoted by the comparison with xdyn (roll held at +-2 deg, heave and pitch free):
#: mean and first-harmonic GM [m] of xdyn and of hp's tables with the level flat across each
#: section, by case label; demo ship, loading "full load", H 8 m only (:data:`QUOTED_FOR`).
QUOTED = {"60/12": {"xdyn": (2.27, 0.68), "hp": (2.16, 0.64)},
          "90/10": {"xdyn": (2.87, 0.32), "hp": (2.63, 0.25)},
          "180/Lpp/Te12": {"xdyn": (2.172, 0.766), "hp": (2.173, 0.776)}}
QUOTED_FOR = ("demo", "full load", 8.0)
#: Largest error of the beam-sea slope series against a k sinc(k B / 2) |sin(phase)|, relative
#: to a k. [-]
SLOPE_TOL = 1e-9
#: Largest error a closed-form check may show (the fk modes carry exp(k z) - 1 of a wave
#: 1e8 m long). [m or -]
CHECK_TOL = 1e-6
_GL = np.polynomial.legendre.leggauss(3)
GAUSS_T = 0.5 * (_GL[0] + 1.0)
GAUSS_W = 0.5 * _GL[1]


# ---------------------------------------------------------------------------------------------
# the section contours and their pressure integral


@dataclass(frozen=True)
class Pieces:
    """Every section's closed polygon cut into short straight pieces (body axes: y to port,
    z up from the keel point; counter-clockwise seen from aft).

    Attributes
    ----------
    station : numpy.ndarray
        Station index of each piece. [-]
    y0, z0, y1, z1 : numpy.ndarray
        Ends of each piece. [m]
    x, weights : numpy.ndarray
        Station positions and trapezoid weights. [m]
    """

    station: np.ndarray
    y0: np.ndarray
    z0: np.ndarray
    y1: np.ndarray
    z1: np.ndarray
    x: np.ndarray
    weights: np.ndarray


def section_pieces(poly_y: np.ndarray, poly_z: np.ndarray, x: np.ndarray,
                   piece_m: float = PIECE_M) -> Pieces:
    """Cut the closed polygons ``poly_y[s], poly_z[s]`` (padded with repeated vertices) into
    pieces no longer than ``piece_m`` [m]; zero-length edges are dropped."""
    st, y0, z0, y1, z1 = [], [], [], [], []
    for s in range(poly_y.shape[0]):
        ya, za = poly_y[s], poly_z[s]
        yb, zb = np.roll(ya, -1), np.roll(za, -1)
        ln = np.hypot(yb - ya, zb - za)
        for i in np.nonzero(ln > 1e-12)[0]:
            n = int(math.ceil(ln[i] / piece_m))
            t = np.linspace(0.0, 1.0, n + 1)
            py = ya[i] + t * (yb[i] - ya[i])
            pz = za[i] + t * (zb[i] - za[i])
            st.append(np.full(n, s))
            y0.append(py[:-1])
            z0.append(pz[:-1])
            y1.append(py[1:])
            z1.append(pz[1:])
    x = np.asarray(x, float)
    w = np.zeros_like(x)
    w[:-1] += np.diff(x) / 2
    w[1:] += np.diff(x) / 2
    cat = np.concatenate
    return Pieces(station=cat(st), y0=cat(y0), z0=cat(z0), y1=cat(y1), z1=cat(z1), x=x, weights=w)


@dataclass(frozen=True)
class Surface:
    """The water: elevation and pressure head as functions of the strip, across and up.

    ``elevation(x, Y)`` [m] and ``head(x, Y, Zc, zeta)`` = p / (rho g) [m], with ``Y`` the
    horizontal distance to port and ``Zc`` the height above the calm surface, arrays of one
    shape; a point is wet where ``Zc < elevation``.
    """

    elevation: object
    head: object


def regular_surface(amplitude_m: float, k_rad_m: float, heading_rad: float, phase_rad: float,
                    x_ref_m: float, mode: str, slope_weights: tuple | None = None,
                    plane_slope: float | None = None) -> Surface:
    """The incident wave ``a cos(k cos(mu) (x - x_ref) + k sin(mu) Y - phase)`` in one of
    :data:`MODES` (``phase`` = omega_e t); ``slope_weights`` = (station x [m], weights [-]
    summing to 1) of the ``surface_plane_mean`` mode; ``plane_slope`` [-] the slope of the
    ``hp_slope`` mode's plane at this phase."""
    qx = k_rad_m * math.cos(heading_rad)
    qy = 0.0 if mode in ("centreline", "fk_centreline") else k_rad_m * math.sin(heading_rad)
    a = float(amplitude_m)

    def arg(x, y):
        return qx * (x - x_ref_m) + qy * y - phase_rad

    def elevation(x, y):
        return a * np.cos(arg(x, y))

    if mode == "surface_plane_mean":
        xw, ww = slope_weights
        s_mean = float(np.sum(ww * -a * qy * np.sin(qx * (xw - x_ref_m) - phase_rad)))

        def elevation(x, y):  # noqa: F811
            return a * np.cos(arg(x, 0.0)) + s_mean * y

    if mode == "hp_slope":
        if plane_slope is None:
            raise ValueError("mode 'hp_slope' needs plane_slope")
        s_hull = float(plane_slope)

        def elevation(x, y):  # noqa: F811
            return a * np.cos(arg(x, 0.0)) + s_hull * y

    if mode in ("surface_plane", "surface_quadratic"):
        # the surface across each section by its Taylor series about the centreline
        order = 1 if mode == "surface_plane" else 2

        def elevation(x, y):  # noqa: F811
            th = arg(x, 0.0)
            z = a * (np.cos(th) - np.sin(th) * qy * y)
            return z - 0.5 * a * np.cos(th) * (qy * y) ** 2 if order == 2 else z

    if mode in ("centreline", "surface", "surface_plane", "surface_quadratic",
                "surface_plane_mean", "hp_slope"):
        def head(x, y, zc, zeta):
            return zeta - zc
    elif mode in ("fk", "fk_centreline"):
        def head(x, y, zc, zeta):
            return -zc + a * np.exp(k_rad_m * zc) * np.cos(arg(x, y))
    elif mode == "fk_wheeler":
        def head(x, y, zc, zeta):  # deep water: the decay counted from the local surface
            return -zc + a * np.exp(k_rad_m * (zc - zeta)) * np.cos(arg(x, y))
    else:
        raise ValueError(f"mode {mode!r}: one of {MODES}")
    return Surface(elevation=elevation, head=head)


def beam_slope(amplitude_m: float, k_rad_m: float, breadth_m: float, phase_rad):
    """Magnitude of the transverse slope of a beam-sea wave averaged over the breadth B,
    ``a k sinc(k B / 2) |sin(phase)|``, for ``a cos(k Y - phase)``. [-]"""
    return (amplitude_m * k_rad_m * np.sinc(k_rad_m * breadth_m / (2 * np.pi))
            * np.abs(np.sin(phase_rad)))


def roll_moment(pc: Pieces, heel_rad: float, calm_level_m: np.ndarray, surface: Surface,
                kg_m: float, about_m: float) -> tuple[float, float, float]:
    """Pressure force and roll moment about G of the strips, per rho g.

    Parameters
    ----------
    pc : Pieces
    heel_rad : float
        Heel, starboard down positive. [rad]
    calm_level_m : numpy.ndarray
        Height of the calm surface above each station's keel point, earth vertical. [m]
    surface : Surface
    kg_m : float
        Height of G above the keel point (the moment's axis). [m]
    about_m : float
        Height above the keel point of the axis the hull is heeled about, held on the
        centreline's vertical (G: kg_m; the keel point: 0). [m]

    Returns
    -------
    tuple of float
        Righting moment about G (positive: turns the starboard side up) [m4], vertical
        force [m3], horizontal force to starboard [m3], each per rho g.
    """
    sp, cp = math.sin(heel_rad), math.cos(heel_rad)
    # earth axes: Yh horizontal to starboard from the heel axis, Zk height above the keel point
    ya = -pc.y0 * cp + (pc.z0 - about_m) * sp
    yb = -pc.y1 * cp + (pc.z1 - about_m) * sp
    za = pc.y0 * sp + pc.z0 * cp
    zb = pc.y1 * sp + pc.z1 * cp
    lev = calm_level_m[pc.station]
    xs = pc.x[pc.station]
    ga = surface.elevation(xs, -ya) - (za - lev)
    gb = surface.elevation(xs, -yb) - (zb - lev)
    # wet part [t0, t1] of each piece: where the interpolant of (surface - height) is >= 0
    wa, wb = ga >= 0.0, gb >= 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        tc = np.where(wa != wb, ga / (ga - gb), 0.0)
    t0 = np.where(wa, 0.0, np.where(wb, tc, 1.0))
    t1 = np.where(wa, np.where(wb, 1.0, tc), np.where(wb, 1.0, 0.0))
    keep = t1 > t0
    ya, yb, za, zb = ya[keep], yb[keep], za[keep], zb[keep]
    t0, t1, lev, xs = t0[keep], t1[keep], lev[keep], xs[keep]
    w_st = pc.weights[pc.station[keep]]
    dy, dz = yb - ya, zb - za
    # the polygon is counter-clockwise in (y, z); (y, z) -> (Yh, Zk) reverses orientation, so
    # the outward normal times the length element is (-dZ, dY) per unit of the parameter
    ny, nz = -dz, dy
    yg, zg = (kg_m - about_m) * sp, kg_m * cp
    fz = fy = mom = 0.0
    for tg, wg in zip(GAUSS_T, GAUSS_W):
        t = t0 + tg * (t1 - t0)
        py = ya + t * dy
        pz = za + t * dz
        zc = pz - lev
        p = surface.head(xs, -py, zc, surface.elevation(xs, -py))
        q = w_st * wg * (t1 - t0) * p  # dF = -p n dl
        fy -= np.sum(q * ny)
        fz -= np.sum(q * nz)
        mom -= np.sum(q * ((py - yg) * nz - (pz - zg) * ny))
    return float(mom), float(fz), float(fy)


def gm_series(pc: Pieces, levels_plus: np.ndarray, levels_minus: np.ndarray, surfaces: list,
              kg_m: float, about_m: float, volume_m3: float,
              phi_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """GM in waves [m] (odd part of the moment in heel over V0 sin phi) and V(t) / V0 [-]
    over the phases of ``surfaces``, with calm levels ``levels_*[n, s]`` at +-phi."""
    gm, vol = [], []
    for n, sf in enumerate(surfaces):
        mp, vp, _ = roll_moment(pc, phi_rad, levels_plus[n], sf, kg_m, about_m)
        mm, vm, _ = roll_moment(pc, -phi_rad, levels_minus[n], sf, kg_m, about_m)
        gm.append((mp - mm) / (2 * volume_m3 * math.sin(phi_rad)))
        vol.append(0.5 * (vp + vm) / volume_m3)
    return np.array(gm), np.array(vol)


def harmonics(series: np.ndarray) -> tuple[float, float, float]:
    """Mean, first- and second-harmonic amplitude of a series over one period."""
    n = series.size
    f = np.fft.rfft(series) / n
    return float(f[0].real), float(2 * abs(f[1])), float(2 * abs(f[2]))


# ---------------------------------------------------------------------------------------------
# closed-form checks


def box_closed_form_gm(breadth_m: float, draft_m: float, level_m: np.ndarray, kg_m: float,
                       phi_rad: float) -> np.ndarray:
    """Wall-sided box held at heel phi under a uniform level: righting moment about G over
    V0 sin(phi) [m], V0 the volume at ``draft_m``:

        (d / T) [d / 2 + B^2 (1 + tan^2(phi) / 2) / (12 d) - KG],

    d = level / cos(phi) the immersion on the centre plane (the level is the earth-vertical
    height of the surface above the keel point)."""
    d = np.asarray(level_m, float) / math.cos(phi_rad)
    return d / draft_m * (d / 2 + breadth_m ** 2 * (1 + math.tan(phi_rad) ** 2 / 2)
                          / (12 * d) - kg_m)


def clip_polygon(y: np.ndarray, z: np.ndarray, a: float, b: float,
                 c: float) -> tuple[np.ndarray, np.ndarray]:
    """Part of a polygon where ``a y + b z <= c`` (Sutherland-Hodgman, one half-plane)."""
    out_y, out_z = [], []
    n = len(y)
    for i in range(n):
        j = (i + 1) % n
        fi, fj = a * y[i] + b * z[i] - c, a * y[j] + b * z[j] - c
        if fi <= 0:
            out_y.append(y[i])
            out_z.append(z[i])
        if (fi < 0 < fj) or (fj < 0 < fi):
            t = fi / (fi - fj)
            out_y.append(y[i] + t * (y[j] - y[i]))
            out_z.append(z[i] + t * (z[j] - z[i]))
    return np.array(out_y), np.array(out_z)


def area_centroid(y: np.ndarray, z: np.ndarray) -> tuple[float, float, float]:
    """Area and centroid of a polygon (shoelace), any orientation."""
    yb, zb = np.roll(y, -1), np.roll(z, -1)
    cr = y * zb - yb * z
    a = 0.5 * np.sum(cr)
    return abs(a), float(np.sum((y + yb) * cr) / (6 * a)), float(np.sum((z + zb) * cr) / (6 * a))


def planar_surface(slope: float) -> Surface:
    """A plane ``zeta = slope Y`` (Y to port) with pressure hydrostatic to it."""
    return Surface(elevation=lambda x, y: slope * y + 0.0 * x,
                   head=lambda x, y, zc, zeta: zeta - zc)


def planar_reference(py: np.ndarray, pz: np.ndarray, heel_rad: float, level_m: float,
                     slope: float, kg_m: float, about_m: float) -> tuple[float, float, float]:
    """Closed form of one section under ``zeta = slope Y`` with p = rho g (zeta - Z'): the body
    force -grad p / (rho g) = (-slope, 1) (port, up) on the immersed area, so the force is that
    times the area and the moment about G that of the force at the area's centroid."""
    sp, cp = math.sin(heel_rad), math.cos(heel_rad)
    ey = -py * cp + (pz - about_m) * sp      # to starboard
    ez = py * sp + pz * cp
    # wet: ez - level <= slope * (-ey)  <=>  slope * ey + ez <= level
    cy, cz = clip_polygon(ey, ez, slope, 1.0, level_m)
    a, yc, zc = area_centroid(cy, cz)
    fy, fz = slope * a, a                     # -slope to port is +slope to starboard
    yg, zg = (kg_m - about_m) * sp, kg_m * cp
    return (yc - yg) * fz - (zc - zg) * fy, fz, fy


def run_checks(verbose: bool = True) -> dict:
    """The closed-form checks: a box barge under a uniform level (every mode with k -> 0 at
    90 deg is a uniform level) and a section under a sloped plane; returns the worst errors."""
    from polarguide.ship.hull import box_hull

    length, breadth, depth, draft, kg = 100.0, 20.0, 14.0, 6.0, 7.0
    hull = box_hull(length, breadth, depth, n_stations=5)
    pc = section_pieces(hull.poly_y, hull.poly_z, hull.x)
    v0 = length * breadth * draft
    phi = math.radians(PHI_DEG)
    out = {}
    amp = 1.5
    phases = 2 * np.pi * np.arange(12) / 12
    levels = np.full((12, hull.n_stations), draft)
    k_long = 2 * np.pi / 1e8
    for mode in MODES:
        # a wave 1e8 m long: uniform over the box; its level draft + a cos(phase); the hp_slope
        # plane by its beam-sea closed form a k sinc(k B / 2) |sin(phase)|
        uniform = (hull.x, np.full(hull.n_stations, 1.0 / hull.n_stations))
        sfs = [regular_surface(amp, k_long, math.radians(90.0), ph, 50.0, mode, uniform,
                               beam_slope(amp, k_long, breadth, ph)) for ph in phases]
        for about in (0.0, kg):
            gm, _ = gm_series(pc, levels, levels, sfs, kg, about, v0, phi)
            ref = box_closed_form_gm(breadth, draft, draft + amp * np.cos(-phases), kg, phi)
            out[f"box {mode} about {about:g}"] = float(np.max(np.abs(gm - ref)))
    # calm water: force = volume, GM = KB + BM - KG
    sf0 = regular_surface(0.0, 0.01, 0.0, 0.0, 50.0, "surface")
    m, fz, fy = roll_moment(pc, phi, np.full(hull.n_stations, draft), sf0, kg, kg)
    out["box calm volume (relative)"] = abs(fz * math.cos(phi) - v0) / v0
    # a section under sloped planes, several heels and slopes, about G and K
    py, pz = hull.poly_y[0], hull.poly_z[0]
    cut = section_pieces(py[None], pz[None], np.array([0.0]))
    single = Pieces(station=cut.station, y0=cut.y0, z0=cut.z0, y1=cut.y1, z1=cut.z1,
                    x=cut.x, weights=np.array([1.0]))  # one strip of unit length
    worst = 0.0
    for heel_deg in (-5.0, 2.0, 10.0):
        for slope in (-0.12, 0.05, 0.2):
            for about in (0.0, kg):
                got = roll_moment(single, math.radians(heel_deg), np.array([draft]),
                                  planar_surface(slope), kg, about)
                ref = planar_reference(py, pz, math.radians(heel_deg), draft, slope, kg, about)
                worst = max(worst, max(abs(g - r) for g, r in zip(got, ref))
                            / (breadth * draft * breadth))
    out["sloped plane (relative to B^2 T)"] = worst
    if verbose:
        for k, v in out.items():
            print(f"  check {k}: {v:.2e}")
    return out


# ---------------------------------------------------------------------------------------------
# the ship


@dataclass
class ShipSetup:
    """A ship (default the demo ship), one loading at its GM (free-surface correction as solid
    KG); ``slug``: the ship file's stem, ``draft``: the loading's upright draft [m]."""

    pc: Pieces
    x: np.ndarray
    x_ref: float
    x_g: float
    volume: float
    kg_eff: float
    fsc: float
    h_eq: dict
    ship_lcg: float
    slope_weights: np.ndarray
    hp: object
    rc: object
    ship: object
    loading: str
    slug: str = "demo"
    draft: float = 12.0


def ship_setup(ship_ref: str = "demo", loading: str = "full load") -> ShipSetup:
    from polarguide.hydro import bem
    from polarguide.roll.heavepitch import heave_pitch_model
    from polarguide.roll.threedof import build_model
    from polarguide.ship.sections import section_tables
    from polarguide.ship import hydrostatics as H
    from polarguide.ship.model import load_ship, resolve_ship_path

    ship = load_ship(ship_ref)
    st = H.resolve_loading(ship, loading)
    rc = bem.ensure_coefficients(ship, loading)
    tables = section_tables(ship.hull)
    m3 = build_model(ship, loading, radiation=rc, tables=tables)
    hp = heave_pitch_model(m3, rc, lpp_m=ship.lpp_m)
    hull = ship.hull
    x_ref = float(tables.x_ref_m)
    h_eq = {}
    for deg in (0.0, PHI_DEG):
        eq = H.balance(hull, st.volume_m3, st.lcg_m, math.radians(deg), x_ref_m=x_ref)
        if not bool(np.all(eq.converged)):
            raise SystemExit("calm-water balance not found")
        h_eq[deg] = float(eq.level_m) + (x_ref - hull.x) * float(eq.tan_trim)
    wb3 = tables.weights_m * hull.half_breadth_at(st.upright.draft_m) ** 3
    return ShipSetup(pc=section_pieces(hull.poly_y, hull.poly_z, hull.x), x=np.array(hull.x),
                     x_ref=x_ref, x_g=float(hp.x_g_m), volume=float(st.volume_m3),
                     kg_eff=float(st.kg_m + st.free_surface_correction_m),
                     fsc=float(st.free_surface_correction_m), h_eq=h_eq,
                     ship_lcg=float(st.lcg_m), slope_weights=wb3 / wb3.sum(), hp=hp, rc=rc,
                     ship=ship, loading=loading, slug=resolve_ship_path(ship_ref).stem,
                     draft=float(st.upright.draft_m))


def make_case(label: str, heading_deg: float, period_s: float | None = None,
              length_m: float | None = None, encounter_s: float | None = None,
              height_m: float = HEIGHT_M) -> dict:
    """A regular-wave case: by its wave period at 0 kn, or by its wave length and encounter
    period (the speed that gives it); wave height ``height_m``. [deg, s, m, s, m]"""
    from polarguide.constants import G

    if length_m is None:
        length_m = G * period_s ** 2 / (2 * np.pi)
    k = 2 * np.pi / length_m
    omega = math.sqrt(G * k)
    speed = 0.0
    if encounter_s is not None:
        speed = (2 * np.pi / encounter_s - omega) / (-k * math.cos(math.radians(heading_deg)))
    we = omega - k * speed * math.cos(math.radians(heading_deg))
    return {"label": label, "heading_deg": float(heading_deg),
            "period_s": round(2 * np.pi / omega, 3),
            "length_m": float(length_m), "speed_m_s": float(speed),
            "encounter_s": round(2 * np.pi / we, 3), "k": k, "omega_e": we,
            "height_m": float(height_m)}


def case_times(case: dict) -> np.ndarray:
    """The :data:`N_PHASE` instants [s] of one encounter period, t = phase / omega_e (omega_e
    signed), at which ``regular_surface`` is evaluated with ``phase`` = omega_e t."""
    return np.arange(N_PHASE) * 2 * np.pi / case["omega_e"] / N_PHASE


def hull_slope_series(su: ShipSetup, case: dict) -> np.ndarray:
    """The hull's transverse slope s(t) >= 0 at :func:`case_times` from the package's
    :func:`polarguide.roll.heavepitch.regular_transverse_slope` (the series the hp model
    reads its tables with), its wave's crest at x_ref at t = 0 as in ``regular_surface``. [-]"""
    from polarguide.roll.heavepitch import regular_transverse_slope

    return regular_transverse_slope(su.hp, case["height_m"], case["length_m"],
                                    case["speed_m_s"], math.radians(case["heading_deg"]),
                                    case_times(case), crest_x0_m=su.x_ref)


def slope_check(su: ShipSetup, cases: list) -> float | None:
    """Largest difference, relative to a k, of :func:`hull_slope_series` from the beam-sea
    closed form ``a k sinc(k B / 2) |sin(phase)|`` (B the largest rest waterline breadth of
    the heave-pitch model, the breadth ``heavepitch.slope_transfer`` averages over) over the
    beam cases; None without a beam case."""
    worst = None
    breadth = float(np.max(su.hp.breadth_m))
    for case in cases:
        if abs(case["heading_deg"] - 90.0) > 1e-9:
            continue
        a, k = 0.5 * case["height_m"], case["k"]
        ref = beam_slope(a, k, breadth, case["omega_e"] * case_times(case))
        err = float(np.max(np.abs(hull_slope_series(su, case) - ref)) / (a * k))
        worst = err if worst is None else max(worst, err)
    return worst


def motion_levels(su: ShipSetup, case: dict, heave_scale: float = 1.0, fitted: bool = False):
    """Phases (omega_e t) and the calm levels above each station's keel point at +-PHI over one
    encounter period, with hp's linear heave and pitch (times ``heave_scale``); ``fitted``: the
    tables' levels (centreline wave minus motion fitted by c0..c3) less the wave, whose
    centreline mode gives the tables' sums at the nodes."""
    from polarguide.roll.heavepitch import fit_shapes, regular_relative_series

    mu = math.radians(case["heading_deg"])
    we = case["omega_e"]
    height = case["height_m"]
    t = case_times(case)
    ser = regular_relative_series(su.hp, height, case["length_m"], case["speed_m_s"], mu, t,
                                  crest_x0_m=su.x_ref)
    z, th = heave_scale * ser[:, 0], heave_scale * ser[:, 1]
    motion = -z[:, None] + (su.x_g - su.x[None, :]) * th[:, None]
    if fitted:
        shapes = fit_shapes(su.x - su.x_ref, su.ship.lpp_m)
        wave = 0.5 * height * np.cos(case["k"] * math.cos(mu) * (su.x[None, :] - su.x_ref)
                                     - we * t[:, None])
        motion = ser[:, 2:] @ shapes.T - wave
    # heave of G (up) and the wave at x_ref on the centreline: z / a = |z| e^{i arg}
    zc = np.fft.rfft(z)[1] / np.fft.rfft(0.5 * height * np.cos(-we * t))[1]
    return we * t, su.h_eq[PHI_DEG][None, :] + motion, {
        "heave_amp_m": float(np.ptp(z) / 2), "heave_phase_deg": float(np.degrees(np.angle(zc))),
        "pitch_amp_deg": float(np.degrees(np.ptp(th) / 2))}


def case_gm(su: ShipSetup, case: dict, mode: str, about: str = "G", heave_scale: float = 1.0,
            fitted: bool = False) -> dict:
    """GM in waves of one case and pressure mode (see the module docstring)."""
    phases, lev, mot = motion_levels(su, case, heave_scale, fitted)
    slopes = hull_slope_series(su, case) if mode == "hp_slope" else np.full(phases.size, None)
    sfs = [regular_surface(0.5 * case["height_m"], case["k"], math.radians(case["heading_deg"]),
                           ph, su.x_ref, mode, (su.x, su.slope_weights), sl)
           for ph, sl in zip(phases, slopes)]
    about_m = su.kg_eff if about == "G" else 0.0
    gm, vol = gm_series(su.pc, lev, lev, sfs, su.kg_eff, about_m, su.volume,
                        math.radians(PHI_DEG))
    m0, m1, m2 = harmonics(gm)
    v0, v1, _ = harmonics(vol)
    # the FSC as a weight moment instead of solid KG: + FSC (V / V0 - 1)
    gm_w = gm + su.fsc * (vol - 1.0)
    w0, w1, _ = harmonics(gm_w)
    # phase of GM's first harmonic against the wave crest at x_ref (GM largest at that phase)
    ph1 = float(np.degrees(np.angle(np.fft.rfft(gm)[1] / np.fft.rfft(np.cos(-phases))[1])))
    return {**{k: case[k] for k in ("label", "heading_deg", "period_s", "length_m", "speed_m_s",
                                    "encounter_s")},
            "mode": mode, "about": about, "heave_scale": heave_scale, "fitted_levels": fitted,
            "gm_mean_m": m0, "gm_first_m": m1, "gm_first_phase_deg": ph1, "gm_second_m": m2,
            "volume_mean": v0, "volume_first": v1, "gm_fsc_moment_mean_m": w0,
            "gm_fsc_moment_first_m": w1, **mot,
            **({"slope_max": float(np.max(slopes))} if mode == "hp_slope" else {}),
            "gm_series_m": [round(float(g), 5) for g in gm]}


#: Roll amplitude of the equivalent linear damping of the Mathieu check. [deg]
MATHIEU_ROLL_DEG = 10.0
#: Largest first harmonic over mean GM searched for the one that makes a case unstable. [-]
H_NEEDED_MAX = 2.0


def mathieu_check(su: ShipSetup, rows: list) -> tuple[list, dict]:
    """Damped Mathieu stability of each row's mean / first-harmonic GM (rows: dicts with
    label, mode, encounter_s, gm_mean_m, gm_first_m): hp's roll inertia and the ship's roll
    damping at 0 kn (at the loading's GM), as b1 alone (the onset from a small roll) and as the
    equivalent linear damping ``b1 + 8 / (3 pi) w0 phi_a b2`` at phi_a = MATHIEU_ROLL_DEG."""
    from polarguide.constants import G
    from polarguide.roll import simulate as S
    from polarguide.roll.mathieu import floquet_multiplier, mathieu_unstable

    def h_needed(ratio: float, zeta: float) -> float | None:
        """Smallest h (bisection, 1e-4) that makes the upright position unstable at this
        tuning and damping; None above H_NEEDED_MAX."""
        if not bool(mathieu_unstable(ratio, H_NEEDED_MAX, zeta)):
            return None
        lo, hi = 0.0, H_NEEDED_MAX
        while hi - lo > 1e-4:
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if bool(mathieu_unstable(ratio, mid, zeta)) else (mid, hi)
        return hi

    lm = S.loading_model(su.ship, su.loading)
    gm_calm = float(lm.km_m - su.kg_eff)
    p = S.roll_parameters(su.ship, lm, gm_calm, 0.0)
    out = []
    for r in rows:
        c44 = p.mass_kg * G * r["gm_mean_m"]
        w0 = math.sqrt(c44 / p.inertia_kg_m2)
        crit = 2 * math.sqrt(c44 * p.inertia_kg_m2)
        b_eq = p.b1 + 8 / (3 * math.pi) * w0 * math.radians(MATHIEU_ROLL_DEG) * p.b2
        ratio = 2 * math.pi / r["encounter_s"] / w0
        h = r["gm_first_m"] / r["gm_mean_m"]
        z1, z2 = p.b1 / crit, b_eq / crit
        out.append({"label": r["label"], "mode": r["mode"], "T_roll_s": 2 * math.pi / w0,
                    "ratio_we_w0": ratio, "h": h, "zeta_b1": z1, "zeta_eq": z2,
                    "floquet_b1": float(floquet_multiplier(ratio, h, z1)),
                    "floquet_eq": float(floquet_multiplier(ratio, h, z2)),
                    "unstable_b1": bool(mathieu_unstable(ratio, h, z1)),
                    "unstable_eq": bool(mathieu_unstable(ratio, h, z2)),
                    "h_needed_b1": h_needed(ratio, z1), "h_needed_eq": h_needed(ratio, z2)})
    return out, {"inertia_kg_m2": p.inertia_kg_m2, "b1_nms": p.b1, "b2_nms2": p.b2,
                 "damping_source": p.damping_source, "gm_m": gm_calm, "mass_kg": p.mass_kg}


def kernel_check(su: "ShipSetup", case: dict) -> float:
    """Largest relative difference of the centreline mode's moment and force from the
    package's hydrostatic kernel (``hydrostatics.hull_integrals`` at the same station levels,
    heeled about the keel point), over the case's phases at +-PHI."""
    from polarguide.ship import hydrostatics as H

    phases, lev, _ = motion_levels(su, case)
    mu = math.radians(case["heading_deg"])
    worst = 0.0
    for n in range(0, N_PHASE, 6):
        a = 0.5 * case["height_m"]
        zeta = a * np.cos(case["k"] * math.cos(mu) * (su.x - su.x_ref) - phases[n])
        sf = regular_surface(a, case["k"], mu, phases[n], su.x_ref, "centreline")
        for phi in (math.radians(PHI_DEG), -math.radians(PHI_DEG)):
            m, fz, _ = roll_moment(su.pc, phi, lev[n], sf, su.kg_eff, 0.0)
            it = H.hull_integrals(su.ship.hull, phi, 0.0, 0.0, lev[n] + zeta, x_ref_m=su.x_ref)
            vol = float(it.volume)
            m_ref = float(it.mom_xi) - su.kg_eff * math.sin(phi) * vol
            worst = max(worst, abs(m - m_ref) / (vol * su.kg_eff), abs(fz - vol) / vol)
    return worst


def relative_heel_check(su: "ShipSetup") -> float:
    """Largest relative difference between a section under a plane of slope s across it
    (hydrostatic, heeled about the keel point) and the package's sectional kernel at the
    relative heel ``phi - atan(s)`` and level ``zeta0 cos(atan(s))``, times sqrt(1 + s^2): the
    identity behind the hp model's slope (a transverse slope is a heel relative to the
    surface). Levels 10, 12 and 14 m scaled by the loading's draft over 12 m."""
    from polarguide.ship import _section_kernel as K

    hull = su.ship.hull
    worst = 0.0
    for i in range(5, hull.n_stations - 5, 20):
        py, pz = hull.poly_y[i], hull.poly_z[i]
        cut = section_pieces(py[None], pz[None], np.array([0.0]))
        one = Pieces(station=cut.station, y0=cut.y0, z0=cut.z0, y1=cut.y1, z1=cut.z1,
                     x=cut.x, weights=np.array([1.0]))
        for heel_deg in (-2.0, 2.0, 10.0):
            for slope in (-0.16, 0.1):
                for level in (lv * su.draft / 12.0 for lv in (10.0, 12.0, 14.0)):
                    phi, al = math.radians(heel_deg), math.atan(slope)
                    m, fz, _ = roll_moment(one, phi, np.array([level]),
                                           planar_surface(slope), su.kg_eff, 0.0)
                    a, sxi, _, _, _, _ = K._station(py, pz, math.sin(phi - al),
                                                    math.cos(phi - al), level * math.cos(al))
                    f = math.sqrt(1 + slope ** 2)
                    ref_m = f * (sxi - su.kg_eff * math.sin(phi - al) * a)
                    scale = max(a, 1.0)
                    worst = max(worst, abs(m - ref_m) / (scale * su.kg_eff),
                                abs(fz - f * a * math.cos(al)) / scale)
    return worst


def calm_gz_slopes(su: "ShipSetup", heels_deg: tuple = (0.0, 3.0, 6.0, 9.0)) -> dict:
    """Slope of the calm-water GZ curve (free trim, KG as the script's) at some heels:
    dGZ/dphi [m per rad] by central differences of 0.5 deg."""
    from polarguide.ship import hydrostatics as H

    out = {}
    for deg in heels_deg:
        ph = np.radians([deg - 0.5, deg + 0.5])
        eq = H.balance(su.ship.hull, su.volume, su.ship_lcg, ph, x_ref_m=su.x_ref)
        gz = H.kn_from_integrals(eq.integrals) - su.kg_eff * np.sin(ph)
        out[f"{deg:g}"] = float((gz[1] - gz[0]) / (ph[1] - ph[0]))
    return out


def _fmt(r: dict | None) -> str:
    return "" if r is None else f"{r['gm_mean_m']:.3f} / {r['gm_first_m']:.3f}"


def _label(mode: str) -> str:
    """A mode's name in the report's tables."""
    return DISPLAY.get(mode, mode)


def _is_demo_set(res: dict) -> bool:
    """The run is the demo ship's default one: the findings that name its cases apply."""
    labels = {c["label"] for c in res["cases"]}
    return (res.get("ship_slug", "demo") == "demo" and bool(res.get("quoted"))
            and labels >= {c[0] for c in CASES} | {HEAD_CONTROL[0]})


def write_report(res: dict, path_md: Path) -> None:
    """The markdown report of a run's results (``res``: the json's content)."""
    rows = res["rows"]
    get = {(r["label"], r["mode"], r["about"], r["heave_scale"], r["fitted_levels"]): r
           for r in rows}
    base = lambda lab, m: get.get((lab, m, "G", 1.0, False))  # noqa: E731
    labels = [c["label"] for c in res["cases"]]
    quoted = res.get("quoted") or {}
    demo = res.get("ship_slug", "demo") == "demo"
    height = res["height_m"]
    who = ("Demo ship" if demo else f"Ship {res['ship']} (`{res['ship_file']}`)")
    title = ("the demo ship" if demo else res["ship"])
    head = ("; 180/Lpp/Te12 = head seas, wave length Lpp, encounter period 12 s"
            if HEAD_CONTROL[0] in labels else "")
    L = [f"# GM in waves of {title} in beam and oblique seas: the level across the section",
         "",
         f"Made by `{res['command']}` ({res['elapsed_s']:.0f} s). {who}, loading "
         f"\"{res.get('loading', 'full load')}\" "
         f"(KG {res['kg_eff_m']:.3f} m with the free-surface correction as solid KG, GM "
         f"{res['gm_calm_m']:.3f} m), regular waves H {height:g} m; the hull held at "
         f"+-{PHI_DEG:g} deg heel, heave and pitch hp's linear response "
         "(`heavepitch.regular_relative_series`, BEM), heel sinkage and trim the calm balance; "
         f"{N_PHASE} phases per encounter period. GM(t) = odd part in heel of the pressure's roll "
         "moment about G / (rho g V0 sin phi); 'mean / first' are its mean and first-harmonic "
         "amplitude over the period. The integration is this script's own (section contours "
         "cut where they leave the surface, Gauss on the wet parts; see its docstring). "
         "Modes: `centreline` = hydrostatic to a level flat across each section at the "
         "centreline elevation (what the hp tables sum); `surface` = hydrostatic to the true "
         "surface across the section; `fk` = calm hydrostatics + the linear Froude-Krylov "
         "pressure decaying as exp(kz), wet below the true surface (xdyn's two models, "
         "stretching delta 1); `fk_centreline` = `fk` with the transverse phase dropped (the "
         "depth decay alone); `hp_slope`, shown as \"hp (slope, this model)\" = the centreline "
         "level plus one plane of slope s(t) across every section, hydrostatic to it, s(t) "
         "the package's `heavepitch.regular_transverse_slope` (root mean square over the "
         "stations of the slope averaged over the waterline breadth, weights w b^3): the "
         "surface at which the hp model reads its GZ tables, whose arm under such a plane is "
         "sqrt(1 + s^2) (GZ0(phi - atan s) + GZ0(phi + atan s)) / 2. The hull is heeled about "
         "G held on the centreline (xdyn blocks sway at G). Cases: heading / wave period at "
         f"0 kn{head}.", "",
         "## Closed-form checks", "", "| check | largest error |", "|---|---|"]
    for k, v in res["checks"].items():
        L.append(f"| {k} | {v:.1e} |")
    L += ["", "box: 100 x 20 m box barge (5 stations), draft 6 m, KG 7 m, under a uniform level "
          "6 + 1.5 cos (a wave 1e8 m long, each mode; heeled about K and about G) against "
          "(d/T)[d/2 + B^2 (1 + tan^2 phi / 2)/(12 d) - KG] [m] (d = level / cos phi); "
          "sloped plane: one box section at heels -5, 2, 10 deg under planes of slope -0.12, "
          "0.05, 0.2 against the clipped polygon's area and centroid (body force "
          "rho g (slope, 1) per unit area), relative to B^2 T; beam-sea slope: "
          "`heavepitch.regular_transverse_slope` at this script's phases against "
          "a k sinc(k B / 2) |sin(phase)| (B the largest rest waterline breadth), relative to "
          "a k."]
    qcol = bool(quoted)
    L += ["", "## GM in waves [m]: hp's sloped surface against the true surface", "",
          "Mean / first harmonic; s_max = the largest hull slope over the period (atan, deg)."
          + (" xdyn (quoted): the comparison's held-roll runs." if qcol else ""), "",
          "| case | s_max [deg] | " + " | ".join(_label(m) for m in VERDICT_MODES)
          + (" | xdyn (quoted) |" if qcol else " |"),
          "|---|---|" + "---|" * (len(VERDICT_MODES) + qcol)]
    qf = lambda v: f"{v[0]:g} / {v[1]:g}" if v else ""  # noqa: E731
    for lab in labels:
        r_s = base(lab, "hp_slope")
        L.append(f"| {lab} | {math.degrees(math.atan(r_s['slope_max'])):.2f} | "
                 + " | ".join(_fmt(base(lab, m)) for m in VERDICT_MODES)
                 + (f" | {qf(quoted.get(lab, {}).get('xdyn'))} |" if qcol else " |"))
    L += ["", "## GM in waves [m]: mean / first harmonic", "",
          "| case | heave amp. [m] / phase [deg] | pitch amp. [deg] | "
          + " | ".join(_label(m) for m in MODES)
          + (" | xdyn (quoted) | hp (quoted) |" if qcol else " |"),
          "|---|---|---|" + "---|" * (len(MODES) + 2 * qcol)]
    for lab in labels:
        r0 = base(lab, "fk")
        q = quoted.get(lab, {})
        L.append(f"| {lab} | {r0['heave_amp_m']:.2f} / {r0['heave_phase_deg']:.0f} | "
                 f"{r0['pitch_amp_deg']:.2f} | "
                 + " | ".join(_fmt(base(lab, m)) for m in MODES)
                 + (f" | {qf(q.get('xdyn'))} | {qf(q.get('hp'))} |" if qcol else " |"))
    L += ["", "Phase of GM's first harmonic [deg] (0: largest GM when the crest is at "
          "midship on the centreline):", "", "| case | " + " | ".join(_label(m) for m in MODES)
          + " |", "|---|" + "---|" * len(MODES)]
    for lab in labels:
        L.append(f"| {lab} | " + " | ".join(f"{base(lab, m)['gm_first_phase_deg']:.0f}"
                                            for m in MODES) + " |")
    sens = [lab for lab in SENSITIVITY if lab in labels]
    if sens:
        L += ["", "## Sensitivities [m]: mean / first harmonic", "",
              "| case | variant | centreline | surface | fk |", "|---|---|---|---|---|"]
    for lab in sens:
        for text, key in (("as above (about G)", ("G", 1.0, False)),
                          ("heeled about K", ("K", 1.0, False)),
                          ("heave and pitch x 1.05 (H-b)", ("G", 1.05, False)),
                          ("the tables' fitted levels (c0..c3)", ("G", 1.0, True))):
            cells = [_fmt(get.get((lab, m) + key)) for m in ("centreline", "surface", "fk")]
            L.append(f"| {lab} | {text} | " + " | ".join(cells) + " |")
    L += ["", "## Free-surface correction (H-c): solid KG against hp's weight moment", "",
          f"FSC {res['fsc_m']:g} m of the loading. GM [m] mean / first harmonic with the FSC as "
          "a rise of the solid KG (xdyn) and as hp's constant weight moment m g FSC sin(phi) "
          "(the cube); they differ by FSC (V(t)/V0 - 1). V(t)/V0: mean / first harmonic.", "",
          "| case | mode | solid KG | FSC as weight moment | V/V0 |", "|---|---|---|---|---|"]
    for lab in labels:
        for m in ("centreline", "fk"):
            r = base(lab, m)
            L.append(f"| {lab} | {m} | {_fmt(r)} | {r['gm_fsc_moment_mean_m']:.3f} / "
                     f"{r['gm_fsc_moment_first_m']:.3f} | {r['volume_mean']:.4f} / "
                     f"{r['volume_first']:.4f} |")
    mp = res["mathieu_parameters"]
    L += ["", "## Mathieu check of the 2:1 band", "",
          "phi'' + 2 zeta w0 phi' + w0^2 (1 + h cos(we t)) phi = 0 with w0^2 = m g GM_mean / I, "
          f"h = GM_first / GM_mean, I = {mp['inertia_kg_m2']:.4g} kg m2 (with added inertia); "
          f"damping ({mp['damping_source']}) b1 = {mp['b1_nms']:.4g} N m s alone (the onset "
          f"from a small roll) and the equivalent linear b1 + 8/(3 pi) w0 phi_a b2 at phi_a = "
          f"{MATHIEU_ROLL_DEG:g} deg (b2 = {mp['b2_nms2']:.3g} N m s2). Floquet multiplier "
          "per encounter period; above 1 the upright position is unstable (roll grows). The "
          "principal (2:1) zone is near we/w0 = 2.", "",
          "| case | GM from | T_roll [s] | we/w0 | h | zeta b1 / eq. | multiplier b1 | "
          "multiplier eq. |", "|---|---|---|---|---|---|---|---|"]
    for r in sorted(res["mathieu"], key=lambda r: labels.index(r["label"])):
        L.append(f"| {r['label']} | {_label(r['mode'])} | {r['T_roll_s']:.2f} | "
                 f"{r['ratio_we_w0']:.3f} | "
                 f"{r['h']:.3f} | {r['zeta_b1']:.4f} / {r['zeta_eq']:.4f} | "
                 f"{r['floquet_b1']:.4f} | {r['floquet_eq']:.4f} |")
    tail = findings(res) if _is_demo_set(res) else verdicts(res)
    path_md.write_text("\n".join(L + [""] + tail) + "\n")


def findings(res: dict) -> list:
    """The hypotheses, each with the figures above that confirm or refute it."""
    get = {(r["label"], r["mode"], r["about"], r["heave_scale"], r["fitted_levels"]): r
           for r in res["rows"]}
    g = lambda lab, m, **kw: get[(lab, m, kw.get("about", "G"), kw.get("hs", 1.0),  # noqa: E731
                                  False)]
    mean = lambda lab, m, **kw: g(lab, m, **kw)["gm_mean_m"]  # noqa: E731
    first = lambda lab, m, **kw: g(lab, m, **kw)["gm_first_m"]  # noqa: E731
    mth = {(r["label"], r["mode"]): r for r in res["mathieu"]}
    fl = lambda lab, m: mth[(lab, m)]["floquet_eq"]  # noqa: E731
    q = res["quoted"]
    d_x = {lab: q[lab]["xdyn"][0] - q[lab]["hp"][0] for lab in q}
    kb2 = math.pi * res["breadth_m"] / g("90/10", "fk")["length_m"]  # k B / 2 at 90/10
    def rises(mode, labelled=False, labels=("90/10", "90/12", "60/12", "120/12")):
        """The mean GM's rise of ``mode`` over the centreline level, per case, as text."""
        return ", ".join(f"{mean(lab, mode) - mean(lab, 'centreline'):+.3f} m"
                         + (f" ({lab})" if labelled else "") for lab in labels)

    L = ["## Findings", "",
         "**H-a (the level on the centreline only): confirmed for the mean GM in waves, the "
         "quantity that places the 2:1 band.** Letting the surface vary across the section "
         "raises the mean GM by "
         + rises("fk", labelled=True)
         + " with xdyn's pressure (`fk`), and by "
         + rises("surface")
         + " with the hydrostatic pressure to the true surface (`surface`); the depth decay "
         "alone (`fk_centreline`) moves it by "
         + ", ".join(f"{mean(lab, 'fk_centreline') - mean(lab, 'centreline'):+.3f} m"
                     for lab in ("90/10", "60/12"))
         + ". xdyn's mean exceeds hp's by "
         + ", ".join(f"{d_x[lab]:+.2f} m ({lab})" for lab in ("90/10", "60/12", "180/Lpp/Te12"))
         + f"; in the head-sea control the transverse variation changes nothing "
         f"({mean('180/Lpp/Te12', 'surface'):.3f} = {mean('180/Lpp/Te12', 'centreline'):.3f} m). "
         "The centreline mode reproduces hp's quoted figures "
         f"({_fmt(g('90/10', 'centreline'))} against 2.63 / 0.25 at 90/10, "
         f"{_fmt(g('60/12', 'centreline'))} against 2.16 / 0.64 at 60/12; with the tables' "
         f"fitted levels {_fmt(get[('60/12', 'centreline', 'G', 1.0, True)])}), so the "
         "difference is the physics of the level, not this integration. The first harmonic "
         f"at 60/12 becomes {first('60/12', 'fk'):.3f} m (xdyn 0.68, hp 0.64); at 90/10 "
         f"(heave resonance: hp's heave {g('90/10', 'fk')['heave_amp_m']:.1f} m in a 4 m "
         f"amplitude wave, V/V0 swinging +-{g('90/10', 'fk')['volume_first']:.2f}) it is "
         f"ill-conditioned: {first('90/10', 'fk'):.3f} m with the pressure extrapolated above "
         f"the calm level, {first('90/10', 'fk_wheeler'):.3f} m with Wheeler's stretching, "
         f"{first('90/10', 'fk', about='K'):.3f} m heeled about K instead of G; xdyn's 0.32 "
         "lies inside that spread.", "",
         "Mechanism: under a plane of slope s across a section the hydrostatic moment is "
         "exactly the flat-water one at the heel relative to the surface, phi - atan(s), "
         "times sqrt(1 + s^2) (checked above against the package's sectional kernel), so the "
         "odd part in heel reads the slope of the GZ curve around the heel relative to the "
         "surface, which swings by the wave slope k a = "
         f"{math.degrees(0.5 * res['height_m'] * (2 * math.pi / 10.0) ** 2 / 9.80665):.1f} deg "
         f"at T 10 s ({math.degrees(0.5 * res['height_m'] * (2 * math.pi / 12.0) ** 2 / 9.80665):.1f} deg "
         "at T 12 s) times sin(mu); the demo ship's calm GZ curve steepens with heel (dGZ/dphi "
         + ", ".join(f"{v:.2f} m at {k} deg" for k, v in res["calm_gz_slope_m_per_rad"].items())
         + "), so the mean rises. A plane per section (`surface_plane`) carries the mean "
         "rise ("
         + ", ".join(f"{mean(lab, 'surface_plane') - mean(lab, 'centreline'):+.3f} m ({lab})"
                     for lab in ("90/10", "60/12", "120/12"))
         + f"; at 90/10, k B / 2 = {math.pi * 40.0 / (9.80665 * 10.0 ** 2 / (2 * math.pi)):.2f}, the "
         "plane overshoots the exact surface's rise"
         + "); the curvature across the section (`surface_quadratic`) is needed for the first "
         "harmonic in oblique seas ("
         + ", ".join(f"{lab}: plane {first(lab, 'surface_plane'):.3f}, quadratic "
                     f"{first(lab, 'surface_quadratic'):.3f}, exact {first(lab, 'surface'):.3f} m"
                     for lab in ("60/12", "120/12"))
         + "); one slope for the whole hull (`surface_plane_mean`) keeps "
         + ", ".join(f"{mean(lab, 'surface_plane_mean') - mean(lab, 'centreline'):+.3f} m ({lab})"
                     for lab in ("90/10", "60/12", "120/12"))
         + " of the mean rise.", "",
         "**The 2:1 bands move the right way** (Mathieu, equivalent damping at "
         f"{MATHIEU_ROLL_DEG:g} deg): 90/10, where xdyn rolls 2:1 and hp misses it, goes from "
         f"stable ({fl('90/10', 'centreline'):.3f}, T_roll "
         f"{mth[('90/10', 'centreline')]['T_roll_s']:.2f} s) to unstable "
         f"({fl('90/10', 'fk'):.3f}, T_roll {mth[('90/10', 'fk')]['T_roll_s']:.2f} s; "
         f"xdyn's quoted GM {fl('90/10', 'xdyn (quoted)'):.3f}); 120/12, hp's spurious roll, "
         f"from {fl('120/12', 'centreline'):.3f} to {fl('120/12', 'fk'):.3f}; 60/12, where hp "
         f"rolls twice xdyn's amplitude, from {fl('60/12', 'centreline'):.3f} to "
         f"{fl('60/12', 'fk'):.3f} (xdyn's quoted GM {fl('60/12', 'xdyn (quoted)'):.3f}: the "
         "shift is in the right direction and somewhat too large); the head-sea control stays "
         f"({fl('180/Lpp/Te12', 'centreline'):.3f} / {fl('180/Lpp/Te12', 'fk'):.3f}). The "
         "mean sets w0 (the tuning we/w0), which is what moves.", "",
         "**The hp model's surface (`hp_slope`, one slope s(t) for the whole hull from "
         "`heavepitch.regular_transverse_slope`)** raises the mean GM over the centreline "
         "level by "
         + rises("hp_slope", labelled=True) + ", against " + rises("fk")
         + " with `fk`; its first harmonic is "
         + ", ".join(f"{first(lab, 'hp_slope'):.3f} m ({lab}; fk {first(lab, 'fk'):.3f})"
                     for lab in ("90/10", "60/12", "120/12"))
         + ". In beam seas its slope is the same at every station, the surface's slope "
         "averaged over the breadth: sinc(k B / 2) = "
         + f"{math.sin(kb2) / kb2:.2f}"
         + " times the centreline slope of `surface_plane_mean` at 90/10, hence the smaller "
         "rise there; in oblique seas the root mean square over the stations exceeds their "
         "mean. Mathieu "
         "(equivalent damping): "
         + ", ".join(f"{lab} {fl(lab, 'hp_slope'):.3f} (centreline {fl(lab, 'centreline'):.3f}, "
                     f"fk {fl(lab, 'fk'):.3f}"
                     + (f", xdyn quoted {fl(lab, 'xdyn (quoted)'):.3f})" if (lab, 'xdyn (quoted)')
                        in mth else ")")
                     for lab in ("90/10", "60/12", "120/12", "180/Lpp/Te12"))
         + ".", "",
         "**H-b (xdyn's larger heave): a second effect of the same sign, not the cause alone.** "
         "Heave and pitch x 1.05 raise the mean by "
         + ", ".join(f"{mean(lab, 'centreline', hs=1.05) - mean(lab, 'centreline'):+.3f} m "
                     f"({lab})" for lab in ("90/10", "60/12", "120/12", "180/Lpp/Te12"))
         + " on the centreline level: at 90/10 that is "
         f"{(mean('90/10', 'centreline', hs=1.05) - mean('90/10', 'centreline')) / d_x['90/10']:.0%}"
         " of xdyn's excess; with the transverse variation it overshoots xdyn's mean "
         f"({mean('90/10', 'fk', hs=1.05):.3f} against 2.87 m), so xdyn's heave excess, if "
         "real in the held-roll runs, is compensated elsewhere (its mesh: every second station, "
         "22 points per half-section; its heave phase, not known here).", "",
         "**H-c (free-surface correction as a weight moment against a solid KG): refuted as "
         "the cause.** The two differ by FSC (V/V0 - 1): the mean GM by at most "
         + f"{max(abs(r['gm_fsc_moment_mean_m'] - r['gm_mean_m']) for r in res['rows']):.3f} m"
         + "; the first harmonic in beam seas by "
         + ", ".join(f"{first_fsc(g(lab, 'centreline')):+.3f} m "
                     f"({first_fsc(g(lab, 'centreline')) / first(lab, 'centreline'):+.0%}, {lab})"
                     for lab in ("90/10", "90/12"))
         + ", in oblique and head seas by under 0.03 m. hp's comparison runs with xdyn give hp "
         "the solid KG (`validate_ship.py`), so this is not in the gap; and the band's "
         "position follows the mean, which does not move.", "",
         "## What the package takes, and what it leaves out", "",
         "1. The hp tables are read at the heel relative to one plane for the whole hull "
         "(`hp_slope` above): by the identity above, the existing sectional sums serve "
         "unchanged at the relative heel phi - atan(s), times sqrt(1 + s^2); s is the root "
         "mean square of the stations' breadth-averaged slopes, weighted by w b^3 "
         "(`heavepitch.transverse_slope_of_shapes`), synthesised from four shape series like "
         "c0..c3. The level is not scaled by cos(atan(s)) (a change of at most 1.3 % of the "
         "level at the steepest slopes here). The 3-DOF strips keep the flat level.",
         "2. One slope for the hull is exact in beam seas; in oblique seas it keeps most of the "
         "mean rise (compare `hp_slope` with `surface` and `fk` above) but not the shape of "
         "the slope along the hull.",
         "3. The curvature across the section (second Taylor term, -a (k sin mu)^2 cos(.) / 2) "
         "matters for the first harmonic in oblique seas; it would need its own table "
         "dimension (it is not a heel shift).",
         "4. With the surface sloped across the section the moment depends on the heel axis "
         f"(90/10 fk: {_fmt(g('90/10', 'fk'))} about G, {_fmt(g('90/10', 'fk', about='K'))} "
         "about K): the tables would have to fix it (xdyn: G, sway blocked); a free-swaying "
         "ship is neither, and the comparison with xdyn is then on its set-up only.",
         "5. The free-surface treatment needs no change for this: its effect on the mean is "
         f"at most {max(abs(r['gm_fsc_moment_mean_m'] - r['gm_mean_m']) for r in res['rows']):.3f}"
         " m.", "",
         "Agreement scale: in the head-sea control, where the surface is uniform across the "
         f"section, `fk` gives {_fmt(g('180/Lpp/Te12', 'fk'))} against xdyn's 2.172 / 0.766 "
         f"and the centreline {_fmt(g('180/Lpp/Te12', 'centreline'))}: differences of this "
         "script's strips from xdyn's mesh and motions reach about 0.05 m in the first "
         "harmonic; the mean rises above are 2-5 times that.", "",
         "Not measured here: xdyn's own held-roll runs (the quoted figures are taken as given; "
         "the head-sea control's case, wave length Lpp met at Te 12 s, is the one whose "
         "centreline figures match the quoted hp ones), the sway a free ship would have, "
         "irregular and short-crested seas."]
    return L


def steady_roll(slug: str, cases: list) -> dict:
    """Steady roll of xdyn and hp [deg] by case label from ``results/<slug>/report.json``
    (``validate_ship.py``), for the cases it holds at 0 kn and the same wave height."""
    path = RESULTS / slug / "report.json"
    if not path.is_file():
        return {}
    rep = json.loads(path.read_text())
    out = {}
    for c in cases:
        for r in rep.get("cases", []):
            if (abs(r.get("heading_deg", -1e9) - c["heading_deg"]) < 1e-6
                    and abs(r.get("U_m_s", 1.0)) < 1e-9 and abs(c["speed_m_s"]) < 1e-9
                    and abs(r.get("Te_s", -1e9) - c["period_s"]) < 6e-3
                    and abs(r.get("H_m", -1e9) - c["height_m"]) < 1e-6):
                out[c["label"]] = {k: r.get(k) for k in ("xdyn_steady_deg", "hp_steady_deg",
                                                         "hp_flat_steady_deg")}
                out[c["label"]]["source"] = path.relative_to(HERE.parent).as_posix()
                out[c["label"]]["argv"] = rep.get("info", {}).get("argv", "")
    return out


#: Paragraph break of the findings' text.
PARA = "\x00"
#: Steady roll above which a case is counted as rolling (the band of ``validate_ship.py``). [deg]
ROLLING_DEG = 10.0


def mth_gm(res: dict, label: str, mode: str, heave_scale: float) -> float:
    """Mean GM in waves [m] of a case and mode at a scale of hp's heave and pitch (about G,
    the stations' own levels)."""
    return next(r["gm_mean_m"] for r in res["rows"] if r["label"] == label and r["mode"] == mode
                and r["about"] == "G" and not r["fitted_levels"] and r["heave_scale"] == heave_scale)


def verdicts(res: dict) -> list:
    """The per-case Mathieu verdicts of the centreline, hp_slope and fk modes and the finding:
    whether the true-surface Froude-Krylov GM in waves is unstable where hp's is not."""
    get = {(r["label"], r["mode"]): r for r in res["rows"]
           if (r["about"], r["heave_scale"], r["fitted_levels"]) == ("G", 1.0, False)}
    mth = {(r["label"], r["mode"]): r for r in res["mathieu"]}
    labels = [c["label"] for c in res["cases"]]
    heading = {c["label"]: c["heading_deg"] for c in res["cases"]}
    period = {c["label"]: c["period_s"] for c in res["cases"]}
    roll = res.get("steady_roll") or {}
    modes = list(VERDICT_MODES)
    if all((lab, FITTED) in mth for lab in labels):
        modes.insert(modes.index("hp_slope") + 1, FITTED)
    name = lambda m: (f"{_label('hp_slope')}, fitted levels" if m == FITTED  # noqa: E731
                      else _label(m))
    word = lambda u: "unstable" if u else "stable"  # noqa: E731
    hn = lambda v: f"{v:.3f}" if v is not None else f"> {H_NEEDED_MAX:g}"  # noqa: E731
    src = next(iter(roll.values()), None)
    L = ["## Mathieu verdict per case", "",
         "Upright position unstable (Floquet multiplier above 1) with b1 alone (the onset from "
         f"a small roll) / with the equivalent damping at {MATHIEU_ROLL_DEG:g} deg; h = GM "
         "first harmonic / mean; 'needs' = the smallest h that would make the case unstable "
         "at that mode's tuning we/w0 with b1 alone. 'fitted levels': `hp_slope` on the "
         "levels of hp's tables (the centreline wave minus the motion fitted by the four "
         "shapes c0..c3) instead of each station's own."
         + (f" Steady roll of xdyn and hp from `{src['source']}` (`validate_ship.py "
            f"{src['argv']}`)." if src else ""), "",
         "| case | xdyn steady [deg] | hp steady [deg] | "
         + " | ".join(name(m) for m in modes) + " |",
         "|---|---|---|" + "---|" * len(modes)]
    sr = lambda lab, k: (f"{roll[lab][k]:.2f}" if lab in roll  # noqa: E731
                         and roll[lab].get(k) is not None else "")
    for lab in labels:
        cells = []
        for m in modes:
            r = mth[(lab, m)]
            cells.append(f"{word(r['unstable_b1'])} / {word(r['unstable_eq'])}; we/w0 "
                         f"{r['ratio_we_w0']:.3f}, h {r['h']:.3f} (needs {hn(r['h_needed_b1'])})")
        L.append(f"| {lab} | {sr(lab, 'xdyn_steady_deg')} | {sr(lab, 'hp_steady_deg')} | "
                 + " | ".join(cells) + " |")
    scales = [sc for sc in MOTION_SCALES
              if all((lab, scaled(m, sc)) in mth for lab in labels for m in ("hp_slope", "fk"))]
    if scales:
        L += ["", "Sensitivity to hp's heave and pitch (the wave unchanged): GM mean / first "
              "[m], verdict with b1 alone, h / the h that would make the case unstable.", "",
              "| case | heave and pitch x | " + _label("hp_slope") + " | fk |",
              "|---|---|---|---|"]
        for lab in labels:
            for sc in (1.0, *scales):
                cells = []
                for m in ("hp_slope", "fk"):
                    r = mth[(lab, m if sc == 1.0 else scaled(m, sc))]
                    g = next(x for x in res["rows"] if x["label"] == lab and x["mode"] == m
                             and x["about"] == "G" and not x["fitted_levels"]
                             and x["heave_scale"] == sc)
                    cells.append(f"{_fmt(g)}; {word(r['unstable_b1'])}, h {r['h']:.3f} / "
                                 f"{hn(r['h_needed_b1'])}")
                L.append(f"| {lab} | {sc:g} | " + " | ".join(cells) + " |")
    # the cases to explain: where xdyn rolls (from its report), else the oblique ones
    rolling = [lab for lab in labels if lab in roll and roll[lab].get("xdyn_steady_deg")
               is not None and roll[lab]["xdyn_steady_deg"] > ROLLING_DEG]
    oblique = [lab for lab in labels if abs(math.sin(math.radians(heading[lab]))) > 1e-6
               and abs(heading[lab] - 90.0) > 1e-6]
    target = rolling if roll else oblique
    u = lambda lab, m: mth[(lab, m)]["unstable_b1"]  # noqa: E731
    ueq = lambda lab, m: mth[(lab, m)]["unstable_eq"]  # noqa: E731
    listing = lambda labs: ", ".join(labs) if labs else "no case"  # noqa: E731
    margin = lambda lab, m: (mth[(lab, m)]["h"] / mth[(lab, m)]["h_needed_b1"]  # noqa: E731
                             if mth[(lab, m)]["h_needed_b1"] else 0.0)
    d_mean = {lab: get[(lab, "fk")]["gm_mean_m"] - get[(lab, "hp_slope")]["gm_mean_m"]
              for lab in labels}
    d_first = {lab: get[(lab, "fk")]["gm_first_m"] - get[(lab, "hp_slope")]["gm_first_m"]
               for lab in labels}
    d_slope = {lab: get[(lab, "hp_slope")]["gm_mean_m"] - get[(lab, "centreline")]["gm_mean_m"]
               for lab in labels}
    restoring = [lab for lab in target if u(lab, "fk") and not u(lab, "hp_slope")]
    both = [lab for lab in target if u(lab, "fk") and u(lab, "hp_slope")]
    neither = [lab for lab in target if not u(lab, "fk") and not u(lab, "hp_slope")]
    hp_only = [lab for lab in target if u(lab, "hp_slope") and not u(lab, "fk")]
    nearer = [lab for lab in neither if margin(lab, "fk") > margin(lab, "hp_slope") + 0.02]
    text = ["**Restoring or dynamics.** Against hp's sloped surface (`hp_slope`) the "
            "true-surface Froude-Krylov pressure (`fk`) changes the mean GM in waves by "
            + ", ".join(f"{d_mean[lab]:+.3f} m ({lab})" for lab in labels)
            + " and its first harmonic by "
            + ", ".join(f"{d_first[lab]:+.3f} m" for lab in labels)
            + "; hp's slope itself moves the mean from the centreline level by "
            + ", ".join(f"{d_slope[lab]:+.3f} m" for lab in labels) + ". "
            "Unstable from a small roll (b1 alone): "
            + "; ".join(f"{m if m != FITTED else 'hp_slope on fitted levels'} "
                        + listing([lab for lab in labels if u(lab, m)]) for m in modes)
            + f"; with the equivalent damping at {MATHIEU_ROLL_DEG:g} deg: "
            + "; ".join(f"{m if m != FITTED else 'hp_slope on fitted levels'} "
                        + listing([lab for lab in labels if ueq(lab, m)]) for m in modes)
            + ". "]
    # the tuning: every mode's mean GM in waves against the calm GM
    mp = res["mathieu_parameters"]
    means = [get[(lab, m)]["gm_mean_m"] for lab in labels for m in VERDICT_MODES]
    troll = [mth[(lab, m)]["T_roll_s"] for lab in labels for m in VERDICT_MODES]
    if "mass_kg" in mp:
        t_calm = 2 * math.pi * math.sqrt(mp["inertia_kg_m2"] / (mp["mass_kg"] * 9.80665
                                                                 * res["gm_calm_m"]))
        still = [mth_gm(res, lab, m, 0.0) for lab in labels for m in ("hp_slope", "fk")] \
            if 0.0 in scales else []
        slopes = res.get("calm_gz_slope_m_per_rad", {})
        text.append(PARA)
        text.append(
            f"Every mode's mean GM in waves, {min(means):.3f} to {max(means):.3f} m, lies above "
            f"the calm GM {res['gm_calm_m']:.3f} m"
            + (f" (hp's heave {min(get[(lab, 'fk')]['heave_amp_m'] for lab in labels):.2f} to "
               f"{max(get[(lab, 'fk')]['heave_amp_m'] for lab in labels):.2f} m and pitch up to "
               f"{max(get[(lab, 'fk')]['pitch_amp_deg'] for lab in labels):.1f} deg in a "
               f"{0.5 * res['height_m']:g} m amplitude wave; with them removed it is still "
               f"{min(still):.3f} to {max(still):.3f} m: the wave alone raises it, on a hull "
               "whose calm GZ curve steepens with heel, dGZ/dphi "
               + ", ".join(f"{v:.2f} m at {k} deg" for k, v in slopes.items()) + ")"
               if still else "")
            + f", so the roll period in waves is {min(troll):.2f} to {max(troll):.2f} s against "
            f"{t_calm:.2f} s at the calm GM with the same inertia: the 2:1 tuning we/w0 = 2 "
            f"falls at a wave period of about {min(troll) / 2:.2f} to {max(troll) / 2:.2f} s "
            f"instead of {t_calm / 2:.2f} s. ")
    text.append(PARA)
    if roll:
        text.append("xdyn rolls above "
                    f"{ROLLING_DEG:g} deg at "
                    + (", ".join(f"{lab} ({roll[lab]['xdyn_steady_deg']:.1f} deg"
                                 + (", a capsize" if roll[lab]["xdyn_steady_deg"] > 90 else "")
                                 + f"; hp {roll[lab]['hp_steady_deg']:.1f})" for lab in target)
                       if target else "no case of this run") + ". ")
    else:
        text.append("No steady roll of xdyn for these cases: the oblique cases are examined. ")
    if not target:
        text.append("There is no case to explain.")
    elif restoring and len(restoring) == len(target):
        text.append("Diagnosis: a GM-in-waves (restoring) difference. At every one of those "
                    "cases the true-surface Froude-Krylov GM in waves makes the upright "
                    "position unstable and hp's sloped surface does not: the roll hp misses "
                    "is in the restoring its tables hold.")
    elif not restoring:
        text.append(
            "Diagnosis: not a GM-in-waves (restoring) difference. At " + listing(target)
            + " the true-surface Froude-Krylov GM in waves gives the same verdict as hp's "
            "sloped surface ("
            + "; ".join(filter(None, (
                f"both stable at {listing(neither)}" if neither else "",
                f"both unstable at {listing(both)}" if both else "",
                f"hp_slope alone unstable at {listing(hp_only)}" if hp_only else "")))
            + "); h over the h that would make the case unstable: "
            + ", ".join(f"{lab} hp_slope {margin(lab, 'hp_slope'):.2f}, fk "
                        f"{margin(lab, 'fk'):.2f} (we/w0 {mth[(lab, 'fk')]['ratio_we_w0']:.3f})"
                        for lab in target)
            + ", with the heave and pitch of hp's linear model"
            + (f"; the true-surface pressure brings {listing(nearer)} nearer the boundary "
               "without crossing it" if nearer else "")
            + ". The difference from xdyn is then in the dynamics: the heave and pitch "
            "themselves (they move the first harmonic and the tuning; sensitivity above), the "
            "roll damping, or the coupling of roll with the other motions (the direct wave "
            "roll moment, sway and yaw), none of which this held-roll integration changes.")
    else:
        text.append("Diagnosis: in part a GM-in-waves difference. The true-surface "
                    "Froude-Krylov GM in waves is unstable where hp's sloped surface is not at "
                    + listing(restoring) + "; at "
                    + listing([lab for lab in target if lab not in restoring])
                    + " the two agree, so there the difference from xdyn is in the dynamics "
                    "(heave and pitch, damping, the coupling).")
    text.append(PARA)
    for sc in scales:
        text.append(
            f" With hp's heave and pitch times {sc:g} the upright position is unstable with "
            "hp_slope at " + listing([lab for lab in labels if u(lab, scaled("hp_slope", sc))])
            + ", with fk at " + listing([lab for lab in labels if u(lab, scaled("fk", sc))])
            + "; the mean GM in waves of fk is then "
            + ", ".join(f"{mth_gm(res, lab, 'fk', sc):.3f} m ({lab})" for lab in target)
            + ".")
    lost = [lab for lab in labels if u(lab, "hp_slope") and lab in roll
            and roll[lab].get("hp_steady_deg") is not None
            and roll[lab]["hp_steady_deg"] < ROLLING_DEG]
    if lost:
        text.append(
            " With hp's own sloped surface the upright position is unstable at "
            + ", ".join(f"{lab} (multiplier {mth[(lab, 'hp_slope')]['floquet_b1']:.4f} per "
                        f"encounter period, wave period {period[lab]:g} s)" for lab in lost)
            + ", where hp's simulation stays at "
            + ", ".join(f"{roll[lab]['hp_steady_deg']:.1f} deg" for lab in lost)
            + ": there the growth this linear check finds in hp's restoring does not appear "
            "in hp's run either, another sign that the gap lies outside the GM in waves.")
    paras = [q.strip() for q in "".join(text).split(PARA) if q.strip()]
    return L + ["", "## Findings", ""] + "\n\n".join(paras).split("\n")


def first_fsc(r: dict) -> float:
    """Change of the first harmonic when the FSC is a weight moment instead of solid KG. [m]"""
    return r["gm_fsc_moment_first_m"] - r["gm_first_m"]


def parse_cases(items: list, height_m: float) -> list:
    """``heading:period`` pairs [deg:s] (wave period at 0 kn), given as separate arguments or
    separated by commas, as cases labelled ``heading/period``."""
    out = []
    for item in items:
        for pair in filter(None, (p.strip() for p in item.split(","))):
            try:
                h, t = (float(v) for v in pair.split(":"))
            except ValueError:
                raise SystemExit(f"--cases: {pair!r} is not heading:period") from None
            if t <= 0:
                raise SystemExit(f"--cases: the period of {pair!r} must be positive")
            out.append(make_case(f"{h:g}/{t:g}", h, t, height_m=height_m))
    return out


def output_stem(slug: str) -> str:
    """Stem of the outputs in results/: beam_sea_gm for the demo ship, else with the slug."""
    return "beam_sea_gm" if slug == "demo" else f"beam_sea_gm_{slug}"


def main(argv: list | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--check", action="store_true",
                    help="the closed-form checks only (and the ship's beam-sea slope series)")
    ap.add_argument("--report-only", action="store_true",
                    help="rewrite the report from the run's json in results/")
    ap.add_argument("--ship", default="demo", metavar="PATH_OR_NAME",
                    help="ship file or shipped ship's name (default demo)")
    ap.add_argument("--loading", default="full load", help="loading (default 'full load')")
    ap.add_argument("--wave-height", type=float, default=HEIGHT_M, metavar="M",
                    help=f"wave height [m] (default {HEIGHT_M:g})")
    ap.add_argument("--cases", nargs="+", metavar="HEADING:PERIOD",
                    help="cases as heading [deg]:wave period at 0 kn [s], e.g. 90:10,60:12 "
                         "(default the demo set and the head-sea control)")
    args = ap.parse_args(argv)
    from polarguide.ship.model import resolve_ship_path

    ship_path = resolve_ship_path(args.ship)
    slug = ship_path.stem
    stem = output_stem(slug)
    if args.report_only:
        write_report(json.loads((RESULTS / f"{stem}.json").read_text()), RESULTS / f"{stem}.md")
        return 0
    if not args.wave_height > 0:
        raise SystemExit("--wave-height must be positive")
    given = parse_cases(args.cases, args.wave_height) if args.cases else None
    t0 = time.perf_counter()
    print("closed-form checks")
    checks = run_checks()
    if max(checks.values()) > CHECK_TOL:
        raise SystemExit(f"a closed-form check exceeds {CHECK_TOL:g}")
    su = ship_setup(args.ship, args.loading)
    if given:
        cases = given
    else:
        cases = [make_case(*c, height_m=args.wave_height) for c in CASES]
        cases.append(make_case(HEAD_CONTROL[0], HEAD_CONTROL[1], length_m=su.ship.lpp_m,
                               encounter_s=HEAD_CONTROL[2], height_m=args.wave_height))
    if len({c["label"] for c in cases}) != len(cases):
        raise SystemExit("--cases: a case is given twice")
    slope_err = slope_check(su, cases if any(abs(c["heading_deg"] - 90.0) < 1e-9
                                             for c in cases)
                            else [make_case("90/10", 90.0, 10.0, height_m=args.wave_height)])
    print(f"  check beam-sea slope series (relative to a k): {slope_err:.2e}")
    if slope_err > SLOPE_TOL:
        raise SystemExit(f"the beam-sea slope series differs from a k sinc(k B / 2) |sin| by "
                         f"{slope_err:.2e} (> {SLOPE_TOL:g})")
    if args.check:
        return 0
    quoted = ({lab: q for lab, q in QUOTED.items() if lab in {c["label"] for c in cases}}
              if (slug, args.loading, args.wave_height) == QUOTED_FOR else {})
    rows = []
    for case in cases:
        for mode in MODES:
            rows.append(case_gm(su, case, mode))
            print(f"  {case['label']:13s} {mode:18s} GM {_fmt(rows[-1])}", flush=True)
    for case in cases:
        if case["label"] not in SENSITIVITY:
            continue
        for mode in ("centreline", "surface", "fk"):
            rows.append(case_gm(su, case, mode, about="K"))
            rows.append(case_gm(su, case, mode, heave_scale=1.05))
        rows.append(case_gm(su, case, "centreline", fitted=True))
    demo_set = slug == "demo" and not args.cases
    if not demo_set:  # hp's sloped surface on the levels its tables hold; the motions' share
        rows += [case_gm(su, case, "hp_slope", fitted=True) for case in cases]
        rows += [case_gm(su, case, m, heave_scale=sc) for case in cases for sc in MOTION_SCALES
                 for m in ("hp_slope", "fk")]
    main_rows = [r for r in rows if (r["about"], r["heave_scale"], r["fitted_levels"])
                 == ("G", 1.0, False) and r["mode"] in MATHIEU_MODES]
    main_rows += [{**r, "mode": FITTED} for r in rows if r["fitted_levels"]
                  and r["mode"] == "hp_slope"]
    main_rows += [{**r, "mode": scaled(r["mode"], r["heave_scale"])} for r in rows
                  if not demo_set and r["heave_scale"] in MOTION_SCALES]
    te = {c["label"]: c["encounter_s"] for c in cases}
    main_rows += [{"label": lab, "mode": f"{who} (quoted)", "encounter_s": te[lab],
                   "gm_mean_m": v[0], "gm_first_m": v[1]}
                  for lab, q in quoted.items() for who, v in q.items()]
    mrows, mpar = mathieu_check(su, main_rows)
    kcase = next((c for c in cases if c["label"] == "60/12"),
                 next((c for c in cases if abs(math.sin(math.radians(c["heading_deg"])))
                       < 0.99), cases[0]))
    checks[f"{slug} centreline against hydrostatics.hull_integrals (relative)"] = \
        kernel_check(su, kcase)
    checks[f"{slug} sections under a sloped plane against the sectional kernel at the relative "
           "heel (relative)"] = relative_heel_check(su)
    checks[f"{slug} beam-sea slope series against a k sinc(k B / 2) |sin(phase)| (relative "
           "to a k)"] = slope_err
    cmd = "NUMBA_NUM_THREADS=1 python validation/beam_sea_gm.py"
    try:
        ship_file = ship_path.resolve().relative_to(HERE.parent).as_posix()
    except ValueError:
        ship_file = str(ship_path)
    if args.ship != "demo":
        cmd += f" --ship {ship_file}"
    if args.loading != "full load":
        cmd += f" --loading '{args.loading}'" if " " in args.loading else \
            f" --loading {args.loading}"
    if args.wave_height != HEIGHT_M:
        cmd += f" --wave-height {args.wave_height:g}"
    if args.cases:
        cmd += " --cases " + ",".join(f"{c['heading_deg']:g}:{c['label'].split('/')[1]}"
                                      for c in cases)
    res = {"command": cmd,
           "elapsed_s": time.perf_counter() - t0, "phi_deg": PHI_DEG,
           "height_m": args.wave_height, "ship": su.ship.name, "ship_slug": slug,
           "ship_file": ship_file, "loading": args.loading,
           "n_phase": N_PHASE, "piece_m": PIECE_M, "kg_eff_m": su.kg_eff, "fsc_m": su.fsc,
           "gm_calm_m": mpar["gm_m"], "volume_m3": su.volume,
           "breadth_m": float(np.max(su.hp.breadth_m)), "checks": checks,
           "cases": cases, "rows": rows, "mathieu": mrows, "mathieu_parameters": mpar,
           "quoted": quoted, "calm_gz_slope_m_per_rad": calm_gz_slopes(su),
           "steady_roll": {} if slug == "demo" else steady_roll(slug, cases)}
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / f"{stem}.json").write_text(json.dumps(res, indent=1) + "\n")
    write_report(res, RESULTS / f"{stem}.md")
    print(f"wrote {RESULTS / (stem + '.md')} ({res['elapsed_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
