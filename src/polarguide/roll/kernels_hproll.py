"""Numba kernels of the heave-pitch-driven roll model: flat arrays in, flat arrays out.

The validated entry point is :func:`polarguide.roll.hproll.simulate_hproll`. Per case::

    (I44 + A44) phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3 + m g GZ(phi, c) = M(t)

``GZ`` is a table per (loading, KG) on uniform axes: the four relative-position coefficients
c = (c0, c1, c2, c3) (:mod:`polarguide.heavepitch`) and heel ``|phi|`` (odd in phi), laid out
``table[t, j0, j1, j2, j3, i]`` so that the two heel nodes of a stage are adjacent in memory.
In c it is interpolated on the Kuhn simplex holding the point (5 reads instead of the 16 of
multilinear interpolation; clipped to the axes' ends), linearly in heel. The series
``rel[c, n, :]`` and ``moment[c, n]`` are sampled at the solver step: the RK4 mid-step value is
the mean of two samples (the series' linear interpolant), and the simplex of a time node is
found once per node and shared by the stages that use it and by every *member* of the sea: the
cube runs the GMs of a loading on the same relative-position series, so they step in lockstep
(each member's arithmetic is exactly that of a case run alone: same bits, tested).

Classical fixed-step RK4 on (phi, phi'), time ``n * dt``. Seas are independent and every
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

#: Relative-position coefficients of the tables (c0, c1, c2, c3) and vertices of a simplex.
N_COEF = 4
N_VERT = N_COEF + 1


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
def _corners(rel, c, n, first, inv_step, dims, strides, idx, wgt, a, b, j, u):
    """Vertices (flat offsets without heel) and barycentric weights of the simplex holding the
    time-node value ``a * rel[c, n] + b * rel[c, n + 1]`` (``j, u``: scratch of N_COEF).

    Kuhn (simplex) interpolation: with the fractional parts sorted u_(1) >= ... >= u_(N), the
    vertices walk from the cell's low corner one axis at a time in that order, with weights
    1 - u_(1), u_(1) - u_(2), ..., u_(N). N + 1 table reads instead of 2^N; exact for linear
    data and continuous across cells, like multilinear interpolation.
    """
    base = 0
    for d in range(N_COEF):
        v = a * rel[c, n, d] + b * rel[c, n + 1, d] if b != 0.0 else rel[c, n, d]
        jd, ud = _axis_weight(v, first[d], inv_step[d], dims[d])
        base += jd * strides[d]
        j[d] = d
        u[d] = ud
    # stable descending order of the fractional parts by branch-free ranks (ties keep the axis
    # order, as a stable sort): data-dependent branches here cost more than the whole step
    for d in range(N_COEF):
        r = 0
        for e in range(N_COEF):
            r += (u[e] > u[d]) | ((e < d) & (u[e] == u[d]))
        j[r] = d
    idx[0] = base
    prev = 1.0
    for k in range(N_COEF):
        d = j[k]
        wgt[k] = prev - u[d]
        prev = u[d]
        idx[k + 1] = idx[k] + strides[d]
    wgt[N_COEF] = prev


@njit(inline="always", **_JIT)
def _gz(flat, off, phi, inv_heel_step, n_heel, idx, wgt):
    """GZ [m] at heel phi from the simplex vertices' heel profiles (of the table starting at flat
    offset ``off``), odd in phi."""
    x = abs(phi) * inv_heel_step
    if x >= n_heel - 1:
        i = n_heel - 2
        v = 1.0
    else:
        i = int(x)
        v = x - i
    acc = 0.0
    for k in range(N_VERT):
        base = off + idx[k] * n_heel + i
        g0 = flat[base]
        acc += wgt[k] * (g0 + v * (flat[base + 1] - g0))
    return acc if phi >= 0.0 else -acc


@njit(inline="always", **_JIT)
def _acc(flat, off, phi, p, inv_heel_step, n_heel, idx, wgt, weight, b1, b2, b3, inv_i, m):
    return (m - _damping_moment(p, b1, b2, b3)
            - weight * _gz(flat, off, phi, inv_heel_step, n_heel, idx, wgt)) * inv_i


@njit(**_JIT)
def _one_sea(c, table, heel_step, first, step_c, table_index, active, inertia, mass, b1, b2, b3,
             moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment,
             history, history_row, max_abs, capsized, time_capsize):
    """Every member (GM, ...) of sea ``c`` in lockstep: the simplex of a time node is found once
    for all of them (the members differ only in table, mass, inertia, damping and moment scale)."""
    n_member = inertia.shape[1]
    dims = np.empty(N_COEF, np.int64)
    strides = np.empty(N_COEF, np.int64)
    inv_step = np.empty(N_COEF)
    n_heel = table.shape[1 + N_COEF]
    stride = 1
    for d in range(N_COEF - 1, -1, -1):
        dims[d] = table.shape[1 + d]
        inv_step[d] = 1.0 / step_c[d]
        strides[d] = stride
        stride *= dims[d]
    flat = table.ravel()
    table_size = stride * n_heel
    inv_heel_step = 1.0 / heel_step
    step = dt[c]
    half = 0.5 * step
    sixth = step / 6.0
    skip = t_skip[c]
    has_moment = moment.shape[0] > 0
    jj = np.empty(N_COEF, np.int64)
    uu = np.empty(N_COEF)
    idx_s = np.empty(N_VERT, np.int64)
    wgt_s = np.empty(N_VERT)
    idx_m = np.empty(N_VERT, np.int64)
    wgt_m = np.empty(N_VERT)
    idx_e = np.empty(N_VERT, np.int64)
    wgt_e = np.empty(N_VERT)
    phi = np.empty(n_member)
    p = np.empty(n_member)
    peak = np.zeros(n_member)
    t_cap = np.full(n_member, math.nan)
    running = np.zeros(n_member, np.bool_)
    n_running = 0
    for g in range(n_member):
        if not active[c, g]:
            continue
        phi[g] = phi0[c, g]
        p[g] = dphi0[c, g]
        if skip <= 0.0:
            peak[g] = abs(phi[g])
        if history_row[c, g] >= 0:
            history[history_row[c, g], 0] = phi[g]
        if abs(phi[g]) > capsize_angle[c, g]:
            t_cap[g] = 0.0
        else:
            running[g] = True
            n_running += 1
    _corners(rel, c, 0, first, inv_step, dims, strides, idx_s, wgt_s, 1.0, 0.0, jj, uu)
    s_start = moment[c, 0] if has_moment else 0.0
    n = 0
    while n < n_steps[c] and n_running > 0:
        t = n * step
        t_end = (n + 1) * step
        _corners(rel, c, n, first, inv_step, dims, strides, idx_m, wgt_m, 0.5, 0.5, jj, uu)
        _corners(rel, c, n + 1, first, inv_step, dims, strides, idx_e, wgt_e, 1.0, 0.0, jj, uu)
        s_end = moment[c, n + 1] if has_moment else 0.0
        for g in range(n_member):
            if not running[g]:
                continue
            off = table_index[c, g] * table_size
            inv_i = 1.0 / inertia[c, g]
            weight = mass[c, g] * G
            cb1 = b1[c, g]
            cb2 = b2[c, g]
            cb3 = b3[c, g]
            m_start = moment_scale[c, g] * s_start
            m_end = moment_scale[c, g] * s_end
            m_mid = 0.5 * (m_start + m_end)
            ph = phi[g]
            pg = p[g]
            a1 = _acc(flat, off, ph, pg, inv_heel_step, n_heel, idx_s, wgt_s, weight, cb1, cb2,
                      cb3, inv_i, m_start)
            phi_b = ph + half * pg
            p_b = pg + half * a1
            a2 = _acc(flat, off, phi_b, p_b, inv_heel_step, n_heel, idx_m, wgt_m, weight, cb1,
                      cb2, cb3, inv_i, m_mid)
            phi_c = ph + half * p_b
            p_c = pg + half * a2
            a3 = _acc(flat, off, phi_c, p_c, inv_heel_step, n_heel, idx_m, wgt_m, weight, cb1,
                      cb2, cb3, inv_i, m_mid)
            phi_d = ph + step * p_c
            p_d = pg + step * a3
            a4 = _acc(flat, off, phi_d, p_d, inv_heel_step, n_heel, idx_e, wgt_e, weight, cb1,
                      cb2, cb3, inv_i, m_end)
            phi_new = ph + sixth * (pg + 2.0 * p_b + 2.0 * p_c + p_d)
            p[g] = pg + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            if history_row[c, g] >= 0:
                history[history_row[c, g], n + 1] = phi_new
            pk, is_capsized, tc = _after_step(ph, phi_new, t, step, t_end, skip,
                                              capsize_angle[c, g], peak[g], t_cap[g])
            peak[g] = pk
            t_cap[g] = tc
            phi[g] = phi_new
            if is_capsized:
                running[g] = False
                n_running -= 1
        n += 1
        for k in range(N_VERT):
            idx_s[k] = idx_e[k]
            wgt_s[k] = wgt_e[k]
        s_start = s_end
    for g in range(n_member):
        if active[c, g]:
            max_abs[c, g] = peak[g]
            capsized[c, g] = not running[g]
            time_capsize[c, g] = t_cap[g]


@njit(parallel=True, **_JIT)
def roll_hp_parallel(table, heel_step, first, step_c, table_index, active, inertia, mass, b1,
                     b2, b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel,
                     moment, history, history_row, max_abs, capsized, time_capsize):
    """Batched heave-pitch-driven roll, ``prange`` over seas, each with its members in lockstep.

    ``table`` float32 or float64[n_tab, n0, n1, n2, n3, n_heel]: GZ [m] on the heel axis
    ``i * heel_step`` and the coefficient axes ``first[d] + j * step_c[d]``.
    Per sea c (float64[n_case] unless said): dt [s], n_steps int64, t_skip [s]; ``rel``
    float64[n_case, n_t, 4] (c0 [m], c1 [-], c2 [m], c3 [m]) and the moment series ``moment``
    float64[n_case, n_t] (or [0, 2] for none), sampled at dt, with n_t > n_steps.
    Per member (c, g) (float64[n_case, n_member] unless said): table_index int64, active bool,
    inertia (with added) [kg m2], mass [kg], b1 [N m s], b2 [N m s2], b3 [N m s3],
    moment_scale [-] (the member's moment is ``moment_scale * moment``), phi0 [rad],
    dphi0 [rad s-1], capsize_angle [rad], history_row int64 (-1 = none); outputs max_abs,
    capsized, time_capsize (left untouched where not active). ``history``
    float64[n_record, max(n_steps) + 1], NaN-filled by the caller.
    """
    for c in prange(inertia.shape[0]):
        _one_sea(c, table, heel_step, first, step_c, table_index, active, inertia, mass, b1, b2,
                 b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment,
                 history, history_row, max_abs, capsized, time_capsize)


@njit(**_JIT)
def roll_hp_serial(table, heel_step, first, step_c, table_index, active, inertia, mass, b1, b2,
                   b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel,
                   moment, history, history_row, max_abs, capsized, time_capsize):
    """Same as :func:`roll_hp_parallel`, one thread."""
    for c in range(inertia.shape[0]):
        _one_sea(c, table, heel_step, first, step_c, table_index, active, inertia, mass, b1, b2,
                 b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel, moment,
                 history, history_row, max_abs, capsized, time_capsize)


# ---------------------------------------------------------------------------------------------
# the tables: sums of the sectional table over stations at the fitted relative levels
# ---------------------------------------------------------------------------------------------


@njit(parallel=True, **_JIT)
def relative_sums(sections, lev_first, inv_lev_step, weights, h_eq, xi, shapes, c0, c1, c2, c3,
                  out_n, out_v):
    """``out_n[i, j0, j1, j2, j3] = sum_s w_s S_xi,s`` and ``out_v = sum_s w_s A_s`` at heel
    node i and levels ``h_eq[i, s] + c0[j0] + c1[j1] xi_s + c2[j2] shapes[0, s]
    + c3[j3] shapes[1, s]`` (linear in level, clipped: beyond the table's level range the
    section values are constant)."""
    n_heel = h_eq.shape[0]
    n_st = xi.shape[0]
    n_lev = sections.shape[2]
    for i in prange(n_heel):
        for j0 in range(c0.shape[0]):
            for j1 in range(c1.shape[0]):
                for j2 in range(c2.shape[0]):
                    for j3 in range(c3.shape[0]):
                        sn = 0.0
                        sv = 0.0
                        for s in range(n_st):
                            lev = (h_eq[i, s] + c0[j0] + c1[j1] * xi[s] + c2[j2] * shapes[0, s]
                                   + c3[j3] * shapes[1, s])
                            j, v = _axis_weight(lev, lev_first, inv_lev_step, n_lev)
                            a0 = sections[s, i, j, 0]
                            x0 = sections[s, i, j, 1]
                            sv += weights[s] * (a0 + v * (sections[s, i, j + 1, 0] - a0))
                            sn += weights[s] * (x0 + v * (sections[s, i, j + 1, 1] - x0))
                        out_n[i, j0, j1, j2, j3] = sn
                        out_v[i, j0, j1, j2, j3] = sv
