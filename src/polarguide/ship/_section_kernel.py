"""Compiled kernel: immersed-section integrals of many hull positions at once.

For each case (heel, level, trim, surface elevation at each station) and each station, the
section polygon is expressed in waterline axes (xi horizontal, eta = depth below the local
water surface) and clipped to eta >= 0 edge by edge. Green's theorem with integrands that vanish
on eta = 0 makes the clipped waterline segments contribute nothing, so area and moments are exact
sums over the submerged parts of the edges; the waterline itself comes from the edge crossings.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

# output columns of case_integrals (each integrated over the length with trapezoid weights)
N_OUT = 11
(VOL, MOM_X, MOM_XI, MOM_W, WL_LEN, WL_X, WL_XX, WL_XI, WL_XIXI, WL_XXI, MOM_XX) = range(N_OUT)


@njit(cache=True, fastmath=False)
def _station(py, pz, sinp, cosp, level):
    """Integrals of one section below the line  y sin(phi) + z cos(phi) = level.

    Returns area, first moments about the xi axis origin (S_xi) and of w = level - eta (S_w),
    and waterline integrals: length, int xi, int xi^2.
    """
    n = py.shape[0]
    area = 0.0
    s_xi = 0.0
    s_eta = 0.0
    wl0 = 0.0
    wl1 = 0.0
    wl2 = 0.0
    for i in range(n):
        j = i + 1
        if j == n:
            j = 0
        ya = py[i]
        za = pz[i]
        yb = py[j]
        zb = pz[j]
        xa = -ya * cosp + za * sinp
        xb = -yb * cosp + zb * sinp
        ea = level - (ya * sinp + za * cosp)
        eb = level - (yb * sinp + zb * cosp)
        if ea < 0.0 and eb < 0.0:
            continue
        if ea >= 0.0 and eb >= 0.0:
            x1, e1, x2, e2 = xa, ea, xb, eb
        else:
            t = ea / (ea - eb)
            xc = xa + t * (xb - xa)
            if ea >= 0.0:
                x1, e1, x2, e2 = xa, ea, xc, 0.0
                sgn = -1.0
            else:
                x1, e1, x2, e2 = xc, 0.0, xb, eb
                sgn = 1.0
            wl0 += sgn * xc
            wl1 += sgn * xc * xc * 0.5
            wl2 += sgn * xc * xc * xc / 3.0
        dx = x2 - x1
        area -= dx * (e1 + e2) * 0.5
        s_xi -= dx * (2.0 * x1 * e1 + x1 * e2 + x2 * e1 + 2.0 * x2 * e2) / 6.0
        s_eta -= dx * (e1 * e1 + e1 * e2 + e2 * e2) / 6.0
    s_w = level * area - s_eta
    return area, s_xi, s_w, wl0, wl1, wl2


@njit(cache=True, parallel=True)
def case_integrals(poly_y, poly_z, x, weights, heel, level, tan_trim, zeta, x_ref, out):
    """Hull integrals for many cases.

    Parameters
    ----------
    poly_y, poly_z : (n_st, n_v) float arrays
        Closed section polygons. [m]
    x, weights : (n_st,) float arrays
        Station positions and trapezoid weights along the length. [m]
    heel, level, tan_trim : (n_case,) float arrays
        Heel [rad]; height of the calm water surface above the keel point K at x_ref, measured
        on the earth vertical [m] (the draft when upright); slope of that surface along the
        hull, tan(trim) (by the stern > 0).
    zeta : (n_case, n_st) float array
        Water surface elevation above the calm level at each station (earth vertical). [m]
    x_ref : float
        Reference position for the level (midship). [m]
    out : (n_case, N_OUT) float array
        Filled with the integrals (see the column constants).
    """
    n_case = heel.shape[0]
    n_st = x.shape[0]
    for c in prange(n_case):
        sinp = np.sin(heel[c])
        cosp = np.cos(heel[c])
        acc = np.zeros(N_OUT)
        for s in range(n_st):
            lev = level[c] + (x_ref - x[s]) * tan_trim[c] + zeta[c, s]
            a, sxi, sw, w0, w1, w2 = _station(poly_y[s], poly_z[s], sinp, cosp, lev)
            w = weights[s]
            xs = x[s]
            acc[VOL] += w * a
            acc[MOM_X] += w * a * xs
            acc[MOM_XX] += w * a * xs * xs
            acc[MOM_XI] += w * sxi
            acc[MOM_W] += w * sw
            acc[WL_LEN] += w * w0
            acc[WL_X] += w * w0 * xs
            acc[WL_XX] += w * w0 * xs * xs
            acc[WL_XI] += w * w1
            acc[WL_XIXI] += w * w2
            acc[WL_XXI] += w * w1 * xs
        for k in range(N_OUT):
            out[c, k] = acc[k]


@njit(cache=True, parallel=True)
def station_integrals(poly_y, poly_z, x, heel, level, tan_trim, zeta, x_ref, out):
    """Per-station integrals (area, S_xi, S_w, waterline length) for many cases.

    ``out`` has shape (n_case, n_st, 4). Used for sectional tables (3-DOF model).
    """
    n_case = heel.shape[0]
    n_st = x.shape[0]
    for c in prange(n_case):
        sinp = np.sin(heel[c])
        cosp = np.cos(heel[c])
        for s in range(n_st):
            lev = level[c] + (x_ref - x[s]) * tan_trim[c] + zeta[c, s]
            a, sxi, sw, w0, w1, w2 = _station(poly_y[s], poly_z[s], sinp, cosp, lev)
            out[c, s, 0] = a
            out[c, s, 1] = sxi
            out[c, s, 2] = sw
            out[c, s, 3] = w0
