"""Numba kernels of the heave-pitch-driven roll model: flat arrays in, flat arrays out.

The validated entry point is :func:`polarguide.roll.hproll.simulate_hproll`. Per case::

    (I44 + A44) phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3 + m g GZ(phi, c0, c1, c2) = M(t)

``GZ`` is a table per (loading, KG) on uniform axes: the relative-position coefficients
(c0, c1, c2) (:mod:`polarguide.heavepitch`) and heel ``|phi|`` (odd in phi), laid out
``table[t, j0, j1, j2, i]`` so that the two heel nodes of a stage are adjacent in memory. It is
interpolated linearly in all four (clipped to the axes' ends). The series ``rel[c, n, :]`` =
(c0, c1, c2) and ``moment[c, n]`` are sampled at the solver step: the RK4 mid-step value is the
mean of two samples (the series' linear interpolant), and the eight corner weights of a time node
are computed once per node and shared by the stages that use it.

Classical fixed-step RK4 on (phi, phi'), time ``n * dt``. Cases are independent and every
output element is written by one iteration, so ``*_parallel`` (prange) and ``*_serial`` give the
same bits.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..constants import G
from .kernels import _after_step, _damping_moment

_JIT = dict(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})


@njit(inline="always", **_JIT)
def _axis_weight(x, first, inv_step, n):
    """Lower node and weight on a uniform axis, clipped to its ends."""
    u = (x - first) * inv_step
    if u <= 0.0:
        return 0, 0.0
    if u >= n - 1:
        return n - 2, 1.0
    j = int(u)
    return j, u - j


@njit(inline="always", **_JIT)
def _corners(rel, c, n, first, inv_step, n0, n1, n2, idx, wgt, a, b):
    """Fill the eight corner offsets (flat, without heel) and weights of time node value
    ``a * rel[c, n] + b * rel[c, n + 1]``."""
    v0 = a * rel[c, n, 0] + b * rel[c, n + 1, 0] if b != 0.0 else rel[c, n, 0]
    v1 = a * rel[c, n, 1] + b * rel[c, n + 1, 1] if b != 0.0 else rel[c, n, 1]
    v2 = a * rel[c, n, 2] + b * rel[c, n + 1, 2] if b != 0.0 else rel[c, n, 2]
    j0, u0 = _axis_weight(v0, first[0], inv_step[0], n0)
    j1, u1 = _axis_weight(v1, first[1], inv_step[1], n1)
    j2, u2 = _axis_weight(v2, first[2], inv_step[2], n2)
    k = 0
    for d0 in range(2):
        w0 = u0 if d0 else 1.0 - u0
        for d1 in range(2):
            w1 = u1 if d1 else 1.0 - u1
            for d2 in range(2):
                w2 = u2 if d2 else 1.0 - u2
                idx[k] = ((j0 + d0) * n1 + (j1 + d1)) * n2 + (j2 + d2)
                wgt[k] = w0 * w1 * w2
                k += 1


@njit(inline="always", **_JIT)
def _gz(flat, phi, inv_heel_step, n_heel, idx, wgt):
    """GZ [m] at heel phi from the eight corner heel profiles, odd in phi."""
    x = abs(phi) * inv_heel_step
    if x >= n_heel - 1:
        i = n_heel - 2
        v = 1.0
    else:
        i = int(x)
        v = x - i
    acc = 0.0
    for k in range(8):
        base = idx[k] * n_heel + i
        g0 = flat[base]
        acc += wgt[k] * (g0 + v * (flat[base + 1] - g0))
    return acc if phi >= 0.0 else -acc


@njit(inline="always", **_JIT)
def _acc(flat, phi, p, inv_heel_step, n_heel, idx, wgt, weight, b1, b2, b3, inv_i, m):
    return (m - _damping_moment(p, b1, b2, b3)
            - weight * _gz(flat, phi, inv_heel_step, n_heel, idx, wgt)) * inv_i


@njit(**_JIT)
def _one_case(c, table, heel_step, first, step_c, table_index, inertia, mass, b1, b2, b3, phi0,
              dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment, history, history_row,
              max_abs, capsized, time_capsize):
    n0 = table.shape[1]
    n1 = table.shape[2]
    n2 = table.shape[3]
    n_heel = table.shape[4]
    flat = table[table_index[c]].ravel()
    inv_heel_step = 1.0 / heel_step
    inv_step = np.empty(3)
    for d in range(3):
        inv_step[d] = 1.0 / step_c[d]
    inv_i = 1.0 / inertia[c]
    weight = mass[c] * G
    cb1 = b1[c]
    cb2 = b2[c]
    cb3 = b3[c]
    step = dt[c]
    half = 0.5 * step
    sixth = step / 6.0
    cap = capsize_angle[c]
    skip = t_skip[c]
    has_moment = moment.shape[0] > 0
    row = history_row[c]
    idx_s = np.empty(8, np.int64)
    wgt_s = np.empty(8)
    idx_m = np.empty(8, np.int64)
    wgt_m = np.empty(8)
    idx_e = np.empty(8, np.int64)
    wgt_e = np.empty(8)

    phi = phi0[c]
    p = dphi0[c]
    peak = abs(phi) if skip <= 0.0 else 0.0
    if row >= 0:
        history[row, 0] = phi
    _corners(rel, c, 0, first, inv_step, n0, n1, n2, idx_s, wgt_s, 1.0, 0.0)
    m_start = moment[c, 0] if has_moment else 0.0
    t_cap = math.nan
    is_capsized = abs(phi) > cap
    if is_capsized:
        t_cap = 0.0
    n = 0
    while n < n_steps[c] and not is_capsized:
        t = n * step
        t_end = (n + 1) * step
        _corners(rel, c, n, first, inv_step, n0, n1, n2, idx_m, wgt_m, 0.5, 0.5)
        _corners(rel, c, n + 1, first, inv_step, n0, n1, n2, idx_e, wgt_e, 1.0, 0.0)
        if has_moment:
            m_end = moment[c, n + 1]
            m_mid = 0.5 * (m_start + m_end)
        else:
            m_end = 0.0
            m_mid = 0.0
        a1 = _acc(flat, phi, p, inv_heel_step, n_heel, idx_s, wgt_s, weight, cb1, cb2, cb3,
                  inv_i, m_start)
        phi_b = phi + half * p
        p_b = p + half * a1
        a2 = _acc(flat, phi_b, p_b, inv_heel_step, n_heel, idx_m, wgt_m, weight, cb1, cb2, cb3,
                  inv_i, m_mid)
        phi_c = phi + half * p_b
        p_c = p + half * a2
        a3 = _acc(flat, phi_c, p_c, inv_heel_step, n_heel, idx_m, wgt_m, weight, cb1, cb2, cb3,
                  inv_i, m_mid)
        phi_d = phi + step * p_c
        p_d = p + step * a3
        a4 = _acc(flat, phi_d, p_d, inv_heel_step, n_heel, idx_e, wgt_e, weight, cb1, cb2, cb3,
                  inv_i, m_end)
        phi_new = phi + sixth * (p + 2.0 * p_b + 2.0 * p_c + p_d)
        p = p + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        n += 1
        if row >= 0:
            history[row, n] = phi_new
        peak, is_capsized, t_cap = _after_step(phi, phi_new, t, step, t_end, skip, cap, peak,
                                               t_cap)
        phi = phi_new
        for k in range(8):
            idx_s[k] = idx_e[k]
            wgt_s[k] = wgt_e[k]
        m_start = m_end
    max_abs[c] = peak
    capsized[c] = is_capsized
    time_capsize[c] = t_cap


@njit(parallel=True, **_JIT)
def roll_hp_parallel(table, heel_step, first, step_c, table_index, inertia, mass, b1, b2, b3,
                     phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment, history,
                     history_row, max_abs, capsized, time_capsize):
    """Batched heave-pitch-driven roll, ``prange`` over cases.

    ``table`` float64[n_tab, n0, n1, n2, n_heel]: GZ [m] on the heel axis ``i * heel_step`` and
    the coefficient axes ``first[d] + j * step_c[d]``. Per case (float64[n_case] unless said):
    table_index int64, inertia (with added) [kg m2], mass [kg], b1 [N m s], b2 [N m s2],
    b3 [N m s3], phi0 [rad], dphi0 [rad s-1], capsize_angle [rad], dt [s], n_steps int64,
    t_skip [s], history_row int64 (-1 = none). ``rel`` float64[n_case, n_t, 3] (c0 [m], c1 [-],
    c2 [m]) and ``moment`` [N m] float64[n_case, n_t] (or [0, 2] for none), sampled at dt, with
    n_t > n_steps. ``history`` float64[n_record, max(n_steps) + 1], NaN-filled by the caller.
    """
    for c in prange(inertia.shape[0]):
        _one_case(c, table, heel_step, first, step_c, table_index, inertia, mass, b1, b2, b3,
                  phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment, history,
                  history_row, max_abs, capsized, time_capsize)


@njit(**_JIT)
def roll_hp_serial(table, heel_step, first, step_c, table_index, inertia, mass, b1, b2, b3,
                   phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment, history,
                   history_row, max_abs, capsized, time_capsize):
    """Same as :func:`roll_hp_parallel`, one thread."""
    for c in range(inertia.shape[0]):
        _one_case(c, table, heel_step, first, step_c, table_index, inertia, mass, b1, b2, b3,
                  phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment, history,
                  history_row, max_abs, capsized, time_capsize)


# ---------------------------------------------------------------------------------------------
# the tables: sums of the sectional table over stations at the fitted relative levels
# ---------------------------------------------------------------------------------------------


@njit(parallel=True, **_JIT)
def relative_sums(sections, lev_first, inv_lev_step, weights, h_eq, xi, shape2, c0, c1, c2,
                  out_n, out_v):
    """``out_n[i, j0, j1, j2] = sum_s w_s S_xi,s`` and ``out_v = sum_s w_s A_s`` at heel node i
    and levels ``h_eq[i, s] + c0[j0] + c1[j1] xi_s + c2[j2] shape2_s`` (linear in level, clipped:
    beyond the table's level range the section values are constant)."""
    n_heel = h_eq.shape[0]
    n_st = xi.shape[0]
    n_lev = sections.shape[2]
    for i in prange(n_heel):
        for j0 in range(c0.shape[0]):
            for j1 in range(c1.shape[0]):
                for j2 in range(c2.shape[0]):
                    sn = 0.0
                    sv = 0.0
                    for s in range(n_st):
                        lev = h_eq[i, s] + c0[j0] + c1[j1] * xi[s] + c2[j2] * shape2[s]
                        j, v = _axis_weight(lev, lev_first, inv_lev_step, n_lev)
                        a0 = sections[s, i, j, 0]
                        x0 = sections[s, i, j, 1]
                        sv += weights[s] * (a0 + v * (sections[s, i, j + 1, 0] - a0))
                        sn += weights[s] * (x0 + v * (sections[s, i, j + 1, 1] - x0))
                    out_n[i, j0, j1, j2] = sn
                    out_v[i, j0, j1, j2] = sv
